"""A shared registry of example trace problems: every recording of every reference case and example.

Problems of a case's later recordings are built the way a session builds them: in the world
changed by the earlier recordings and with their states as rejoin targets (solved with A*).
Hints come from :mod:`reference_hints` for reference cases, so synthesis tests do not depend
on the language front end.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

from reference_hints import REFERENCE_HINTS

from tabula.model.load import load_case
from tabula.session import Session
from tabula.synthesis import TraceProblem

REFERENCE_CASES = sorted((Path(__file__).resolve().parent / "reference" / "cases").glob("*.json"))


@dataclass(frozen=True)
class Example:
    id: str
    problem: TraceProblem
    astar_cost: int | None  # what the reference backend found (None: infeasible)


def reference_hints(utterance, domain, world):
    return REFERENCE_HINTS[utterance]


@functools.cache
def reference_examples() -> tuple[Example, ...]:
    found = []
    for path in REFERENCE_CASES:
        session = Session.from_case(load_case(path), hints=reference_hints)
        for o in session.outcomes:
            cost = o.result.cost.total if o.result.cost else None
            found.append(Example(f"{path.stem}#{o.index}", o.problem, cost))
    return tuple(found)

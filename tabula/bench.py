"""Trace problems of case files as a session builds them, and benchmarks over them.

:func:`recording_problems` and :func:`recording_problem` give a case's recordings' problems (later
recordings in the world the earlier ones left; the latter with hints from a file,
:func:`read_hints`), for exported encodings and their regeneration. :func:`case_problems` names
them as benchmark jobs; :func:`ladder` generates scaling problems (more regions, more core
commands, with and without a loop); :func:`run` times every backend on every problem and says
whether they agree on status and cost. Times are medians over ``repeat`` runs in this one process.
"""

from __future__ import annotations

import itertools
import statistics
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

from pydantic import ValidationError

from tabula.errors import InputError
from tabula.model import (
    ActionCall, Case, Clause, CommandHint, Domain, Hints, Hole, Region, Speech, World, WorldObject,
)
from tabula.model.load import load_case, load_domain, read_json
from tabula.session import Outcome, Session
from tabula.sketch import waypoints_from_regions
from tabula.synthesis import Status, TraceProblem, build_problem, get_backend

__all__ = [
    "Job", "Row", "case_problems", "ladder", "ladder_problem", "read_hints", "recording_problem",
    "recording_problems", "run",
]


@dataclass(frozen=True)
class Job:
    """One problem to time: a name and the problem."""

    name: str
    problem: TraceProblem


@dataclass(frozen=True)
class Row:
    """One problem on one backend: status, cost, the gap to the proven lower bound (0: optimal cost;
    None: no bound) and the median time over the repeats."""

    job: str
    backend: str
    status: str
    cost: int | None
    median_ms: float
    agree: bool = True
    gap: int | None = None


def _outcomes(path: str | Path) -> tuple[Case, tuple[Outcome, ...]]:
    case = load_case(path)
    return case, Session.from_case(case).outcomes


def recording_problems(path: str | Path) -> list[TraceProblem]:
    """Every recording's problem of a case, as a session builds them (language front end hints)."""
    return [o.problem for o in _outcomes(path)[1]]


def case_problems(paths: Iterable[str | Path]) -> list[Job]:
    """Every recording's problem of every case (later recordings in the world the earlier ones left)."""
    jobs = []
    for path in paths:
        case, outcomes = _outcomes(path)
        for o in outcomes:
            suffix = f"#{o.index}" if len(case.recordings) > 1 else ""
            jobs.append(Job(f"{case.name}{suffix}", o.problem))
    return jobs


class _HintsFor:
    """A hint source: ``hints`` for the recording at ``index``, the language front end's parse for the
    others. A session asks once per recording, in order, so the ``index``-th request is that one."""

    def __init__(self, index: int, hints: Hints) -> None:
        self.index = index
        self.hints = hints
        self._requests = itertools.count()

    def __call__(self, utterance: str, domain: Domain, world: World) -> Hints:
        if next(self._requests) == self.index:
            return self.hints
        from tabula.language import parse_utterance  # here: only a parse needs nltk and WordNet

        return parse_utterance(utterance, domain, world)


def recording_problem(case: Case, index: int, hints: Hints | None = None, base_dir: str | Path | None = None) -> TraceProblem:
    """The trace problem of recording ``index`` as a session builds it (earlier recordings solved
    first: their world changes and states count), with ``hints`` replacing its parsed hints."""
    if not 0 <= index < len(case.recordings):
        raise InputError("--recording", index + 1, f"the case has {len(case.recordings)} recording(s)")
    earlier = case.model_copy(update={"recordings": case.recordings[: index + 1]})
    options = {"hints": _HintsFor(index, hints)} if hints is not None else {}
    session = Session.from_case(earlier, base_dir, **options)
    if len(session.outcomes) <= index:
        failed = session.failed
        raise InputError("--recording", index + 1, f"recording {failed.index + 1} before it has no admissible "
                         f"trace ({failed.result.reason})")
    return session.outcomes[index].problem


def read_hints(path: str | Path, domain: Domain, field: str = "--hints") -> Hints:
    """Hints from a JSON file: the output of ``tabula parse --format json`` (arguments by parameter
    name, read with ``domain``) or a serialized :class:`~tabula.model.Hints`."""
    data = read_json(path, field)
    if not isinstance(data, dict) or not isinstance(data.get("clauses"), list):
        raise InputError(field, str(path), "expected a JSON object with a list of clauses")
    try:
        return Hints.model_validate(data, context={"domain": domain})
    except ValidationError as exc:
        first = exc.errors()[0]
        where = field + "".join(f"[{part}]" if isinstance(part, int) else f".{part}" for part in first["loc"])
        raise InputError(where, first.get("input"), first["msg"]) from None


ITEMS = ("groceries", "toy", "groceries_cold")
CONTAINERS = ("cabinets", "chest", "countertop")


def ladder_problem(regions: int, commands: int, loop: bool) -> TraceProblem:
    """A home-domain problem sketching ``regions`` rooms in a row (and back to the first if ``loop``)
    with ``commands`` core commands: put groceries away (a hole, a grab to insert), say hello, tell a story."""
    domain = load_domain("home")
    names = [f"room {i + 1}" for i in range(regions)]
    contents: dict[str, list[WorldObject]] = {n: [] for n in names}
    contents[names[0]].append(WorldObject(name="car", objects=(WorldObject(name="groceries"),)))
    contents[names[-1]].append(WorldObject(name="cabinets"))
    contents[names[len(names) // 2]].append(WorldObject(name="person"))
    world = World(regions=(Region(name="home base"),) + tuple(Region(name=n, objects=tuple(contents[n])) for n in names))
    menu = [
        CommandHint(alternatives=(ActionCall(action="put", args=("groceries", Hole(category="container"))),)),
        CommandHint(alternatives=(ActionCall(action="say", args=(Speech(text="hello"),)),)),
        CommandHint(alternatives=(ActionCall(action="tell", args=("Cinderella",)),)),
    ]
    hints = Hints(clauses=(Clause(text="ladder", kind="command", commands=tuple(menu[:commands])),))
    sketch = ["home base", *names, *([names[0]] if loop else [])]
    return build_problem(domain, world, waypoints_from_regions(sketch), hints)


def ladder(region_counts: Iterable[int] = (2, 4, 6, 8, 10, 12), command_counts: Iterable[int] = (1, 2, 3)) -> list[Job]:
    """The scaling ladder: every size, with and without a loop."""
    return [
        Job(f"ladder r{r} c{c}{' loop' if loop else ''}", ladder_problem(r, c, loop))
        for r in region_counts
        for c in command_counts
        for loop in (False, True)
    ]


def _time(backend, problem: TraceProblem, repeat: int, time_limit: float | None):
    times, result = [], None
    for _ in range(repeat):
        started = time.perf_counter()
        result = backend.solve(problem, time_limit=time_limit)
        times.append((time.perf_counter() - started) * 1000)
    return result, statistics.median(times)


def run(
    jobs: list[Job],
    backends: Iterable[str],
    repeat: int = 3,
    time_limit: float | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    workers: int = 1,
) -> list[Row]:
    """Solve every job with every backend; rows in job order, backends in the given order.
    ``workers``: CP-SAT's search workers."""
    from tabula.synthesis.limits import check_time_limit

    if time_limit is not None:
        time_limit = check_time_limit(time_limit)
    solvers = [(name, get_backend(name, **({"workers": workers} if name == "cpsat" else {}))) for name in backends]
    rows: list[Row] = []
    total = len(jobs) * len(solvers)
    for i, job in enumerate(jobs):
        group = []
        for j, (name, solver) in enumerate(solvers):
            if progress:
                progress(i * len(solvers) + j, total, f"{job.name} / {name}")
            result, median = _time(solver, job.problem, repeat, time_limit)
            cost = result.cost.total if result.cost else None
            group.append(Row(job.name, name, result.status.value, cost, median, gap=result.gap))
        proven = [(r.status, r.cost) for r in group if r.status in (Status.optimal.value, Status.infeasible.value)]
        agree = len(set(proven)) <= 1
        rows.extend(Row(**{**r.__dict__, "agree": agree}) for r in group)
    if progress:
        progress(total, total, "done")
    return rows

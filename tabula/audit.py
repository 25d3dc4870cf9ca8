"""Auditing what a session or a file holds: loading a program to verify or simulate, and verifying a session.

This is the session layer's side of verification: :mod:`tabula.verify` reads programs and never
synthesizes; here a case is synthesized first (with the language front end) and its world and sketches
are handed to the checks.

>>> from tabula.audit import load_input, verify_session  # doctest: +SKIP
>>> loaded = load_input("examples/groceries.json")  # doctest: +SKIP
>>> verify_session(session, ["always (put -> carrying)"]).ok  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

from tabula.errors import SynthesisError
from tabula.files import CASE_FILE_LIMIT, read_text
from tabula.model import Domain, World
from tabula.model.load import load_domain, parse_case, parse_json_text
from tabula.model.program import Program
from tabula.program.render import PROGRAM_FORMAT, program_from_json
from tabula.session import Outcome, Session
from tabula.verify import Property, VerificationReport, verify_program

__all__ = ["LoadedProgram", "load_input", "session_waypoints", "session_worlds", "verify_session"]


@dataclass(frozen=True)
class LoadedProgram:
    """A program ready to verify or simulate, with what a case adds: its world and each recording's
    sketched regions (None for a program file). ``failed`` is the first recording of a case without an
    admissible trace; ``program`` is None when that is the first recording."""

    program: Program | None
    domain: Domain
    world: World | None = None
    waypoints: Mapping[int, tuple[str, ...]] | None = None
    failed: Outcome | None = None
    worlds: Mapping[int, World] | None = None
    """The world each recording saw (a branch sees objects where the program left them), for the regions check."""

    @property
    def ok(self) -> bool:
        """Whether there is a program of every recording to work on."""
        return self.program is not None and self.failed is None


def load_input(path: str | Path, domain_name: str | None = None, backend: str = "astar") -> LoadedProgram:
    """A program file (``tabula-program/1``) as it is, or a case synthesized with the language front end.

    ``domain_name`` overrides the program's or the case's domain; ``backend`` synthesizes a case.
    """
    text = read_text(path, "input", limit=CASE_FILE_LIMIT)
    data = parse_json_text(text, str(path), "input")
    if isinstance(data, dict) and data.get("format") == PROGRAM_FORMAT:
        program = program_from_json(text)
        return LoadedProgram(program, load_domain(domain_name or program.domain))
    case = parse_case(data, name=Path(path).stem, base_dir=Path(path).parent)
    session = Session.from_case(case, base_dir=Path(path).parent, backend=backend)
    domain = case.domain if domain_name is None else load_domain(domain_name)
    return LoadedProgram(session.program, domain, session.world, session_waypoints(session), session.failed,
                         session_worlds(session))


def session_waypoints(session: Session) -> dict[int, tuple[str, ...]]:
    """Recording index -> its sketched regions (after loop extension), for the synthesized recordings."""
    return {o.index: tuple(o.waypoints.points) for o in session.outcomes if o.ok}


def session_worlds(session: Session) -> dict[int, World]:
    """Recording index -> the world it was synthesized in, for the synthesized recordings."""
    return {o.index: o.problem.world for o in session.outcomes if o.ok}


def verify_session(session: Session, properties: Sequence[str | Property] = (), *,
                   constraints: bool = True) -> VerificationReport:
    """:func:`tabula.verify.verify_program` on a session's program, with its world and sketches (and, unless
    ``constraints`` is False, its spoken constraints and the world's avoid regions)."""
    program = session.program
    if program is None:
        raise SynthesisError("no program to verify: the first recording has no admissible trace")
    return verify_program(program, session.domain, properties, world=session.world,
                          waypoints=session_waypoints(session), worlds=session_worlds(session), constraints=constraints)

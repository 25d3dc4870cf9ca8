"""Verification of program automata: structure, precondition safety, temporal properties, SPIN export.

>>> from tabula.verify import verify_session  # doctest: +SKIP
>>> report = verify_session(session, ["always (put -> carrying)"])  # doctest: +SKIP
>>> report.ok, [r.holds for r in report.properties]  # doctest: +SKIP

The semantics (steps, events, waiting, infinite runs) is described in ``docs/verify.md`` and in
:mod:`tabula.program.simulate`, which executes programs the same way.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable, Mapping, Sequence

from tabula.model import Domain, World
from tabula.model.program import Program
from tabula.program.simulate import StepGraph
from tabula.verify.configs import ConfigGraph, PathStep
from tabula.verify.ltl import Counterexample, Property, PropertyError, PropertyResult, check_property, parse_property
from tabula.verify.ltl.parser import known_names
from tabula.verify.safety import SafetyResult, Violation, check_safety
from tabula.verify.structure import Finding, check_structure

if TYPE_CHECKING:  # pragma: no cover
    from tabula.session import Session

__all__ = [
    "VerificationReport", "verify_program", "verify_session", "session_waypoints", "parse_properties", "Finding",
    "SafetyResult", "Violation", "Property", "PropertyError", "PropertyResult", "Counterexample", "PathStep",
    "ConfigGraph", "StepGraph", "check_structure", "check_safety", "check_property", "parse_property",
]


@dataclass(frozen=True)
class VerificationReport:
    """Everything :func:`verify_program` found. ``ok``: no structural error, safe, every property holds
    (nondeterminism is a warning and does not count against ``ok``)."""

    program: Program
    findings: tuple[Finding, ...]
    safety: SafetyResult
    properties: tuple[PropertyResult, ...]
    configs: ConfigGraph

    @property
    def errors(self) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if f.severity == "error")

    @property
    def warnings(self) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if f.severity == "warning")

    @property
    def nondeterministic(self) -> bool:
        return any(f.check == "nondeterminism" for f in self.findings)

    @property
    def ok(self) -> bool:
        return not self.errors and self.safety.ok and all(r.holds for r in self.properties)


def parse_properties(texts: Iterable[str | Property], program: Program, domain: Domain,
                     world: World | None = None) -> tuple[Property, ...]:
    """Parse property texts (all of them, before checking any)."""
    names = known_names(program, domain, world)
    return tuple(t if isinstance(t, Property) else parse_property(t, domain, names) for t in texts)


def verify_program(
    program: Program,
    domain: Domain,
    properties: Sequence[str | Property] = (),
    *,
    world: World | None = None,
    waypoints: Mapping[int, Sequence[str]] | None = None,
) -> VerificationReport:
    """Check the structure, precondition safety and ``properties`` of a program.

    ``world`` gives inside-ness (``at(kitchen)`` holds in the cabinets; a sketched kitchen is matched by
    a visit of the cabinets); ``waypoints`` (recording index -> sketched regions) enables the regions check.
    """
    props = parse_properties(properties, program, domain, world)
    steps = StepGraph(program, domain)
    configs = ConfigGraph(steps)
    findings = tuple(check_structure(program, waypoints, world))
    safety = check_safety(configs)
    results = tuple(check_property(configs, p, world) for p in props)
    return VerificationReport(program, findings, safety, results, configs)


def session_waypoints(session: "Session") -> dict[int, tuple[str, ...]]:
    """Recording index -> its sketched regions (after loop extension), for the synthesized recordings."""
    return {o.index: tuple(o.waypoints.points) for o in session.outcomes if o.ok}


def verify_session(session: "Session", properties: Sequence[str | Property] = ()) -> VerificationReport:
    """:func:`verify_program` on a session's program, with its world and sketches."""
    program = session.program
    if program is None:
        from tabula.errors import SynthesisError

        raise SynthesisError("no program to verify: the first recording has no admissible trace")
    return verify_program(program, session.domain, properties, world=session.world,
                          waypoints=session_waypoints(session))

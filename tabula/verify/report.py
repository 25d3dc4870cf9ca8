"""Verifying a program: every check at once, and the report of what they found (as JSON too).

The checks are those of ``docs/verify.md`` ("Checks"): structure (:mod:`tabula.verify.structure`),
precondition safety (:mod:`tabula.verify.safety`) and temporal properties (:mod:`tabula.verify.ltl`),
all over one configuration graph (:mod:`tabula.verify.configs`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence

from tabula.model import Domain, World
from tabula.model.program import Program
from tabula.program.simulate import StepGraph
from tabula.verify.configs import ConfigGraph
from tabula.verify.ltl import Property, PropertyResult, check_property, known_names, parse_property
from tabula.verify.ltl.parser import known_events
from tabula.verify.safety import SafetyResult, check_safety
from tabula.verify.structure import Finding, check_structure

__all__ = ["VerificationReport", "verify_program", "parse_properties"]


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

    def as_json(self, source: str, spin: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The report as ``tabula verify --format json`` prints it: ``source`` names the input; ``spin``, when
        given, is SPIN's verdicts (:meth:`tabula.verify.crosscheck.SpinVerdicts.as_json`)."""
        graph = self.configs.steps
        return {
            "input": source,
            "ok": self.ok,
            "states": len(self.program.states),
            "transitions": len(self.program.transitions),
            "configurations": len(self.configs),
            "findings": [f.as_json() for f in self.findings],
            "safety": {"ok": self.safety.ok, "violations": [v.as_json(graph) for v in self.safety.violations]},
            "properties": [
                {"property": r.property.text, "holds": r.holds,
                 **({"counterexample": r.counterexample.as_json(graph)} if r.counterexample else {})}
                for r in self.properties
            ],
            **({"spin": dict(spin)} if spin is not None else {}),
        }


def parse_properties(texts: Iterable[str | Property], program: Program, domain: Domain,
                     world: World | None = None) -> tuple[Property, ...]:
    """Parse property texts (all of them, before checking any); names are checked against the program's."""
    names, events = known_names(program, domain, world), known_events(program)
    return tuple(t if isinstance(t, Property) else parse_property(t, domain, names, events) for t in texts)


def verify_program(
    program: Program,
    domain: Domain,
    properties: Sequence[str | Property] = (),
    *,
    world: World | None = None,
    waypoints: Mapping[int, Sequence[str]] | None = None,
    worlds: Mapping[int, World] | None = None,
) -> VerificationReport:
    """Check the structure, precondition safety and ``properties`` of a program.

    ``world`` gives inside-ness (``at(kitchen)`` holds in the cabinets; a sketched kitchen is matched by
    a visit of the cabinets); ``waypoints`` (recording index -> sketched regions) enables the regions check, in
    the world each recording saw when ``worlds`` gives it (:func:`tabula.verify.structure.check_structure`).
    """
    props = parse_properties(properties, program, domain, world)
    steps = StepGraph(program, domain)
    configs = ConfigGraph(steps)
    findings = tuple(check_structure(program, waypoints, world, worlds))
    safety = check_safety(configs)
    results = tuple(check_property(configs, p, world) for p in props)
    return VerificationReport(program, findings, safety, results, configs)

"""Verifying a program: every check at once, and the report of what they found (as JSON too).

The checks are those of ``docs/verify.md`` ("Checks"): structure (:mod:`tabula.verify.structure`),
precondition safety (:mod:`tabula.verify.safety`) and temporal properties (:mod:`tabula.verify.ltl`),
all over one configuration graph (:mod:`tabula.verify.configs`). Besides the properties it is given, a program
is checked by default against the spoken constraints it carries and the regions the world marks ``avoid``
(:func:`default_properties`; ``docs/verify.md``, "Spoken constraints and avoid regions").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence

from tabula.model import Constraint, Domain, Hole, Speech, World
from tabula.model.program import Program
from tabula.program.simulate import StepGraph, event_token, token_key
from tabula.verify.configs import ConfigGraph
from tabula.verify.ltl import (
    Always, And, Atom, Eventually, Formula, Not, Or, Property, PropertyResult, Until, check_property, known_names,
    parse_property,
)
from tabula.verify.ltl.parser import known_events
from tabula.verify.safety import SafetyResult, check_safety
from tabula.verify.structure import Finding, check_structure

__all__ = ["VerificationReport", "verify_program", "parse_properties", "constraint_property", "default_properties"]


@dataclass(frozen=True)
class VerificationReport:
    """Everything :func:`verify_program` found. ``ok``: no structural error, safe, every property holds
    (nondeterminism is a warning and does not count against ``ok``)."""

    program: Program
    findings: tuple[Finding, ...]
    safety: SafetyResult
    properties: tuple[PropertyResult, ...]
    configs: ConfigGraph
    origins: tuple[str, ...] = ()
    """Where each property came from, by position: the words of a spoken constraint, or the avoid region ("" or
    missing: a property the caller gave)."""

    def origin(self, n: int) -> str:
        """Where property ``n`` (0-based) came from ("" for one the caller gave)."""
        return self.origins[n] if n < len(self.origins) else ""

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
                 **({"from": self.origin(n)} if self.origin(n) else {}),
                 **({"counterexample": r.counterexample.as_json(graph)} if r.counterexample else {})}
                for n, r in enumerate(self.properties)
            ],
            **({"spin": dict(spin)} if spin is not None else {}),
        }


def parse_properties(texts: Iterable[str | Property], program: Program, domain: Domain,
                     world: World | None = None) -> tuple[Property, ...]:
    """Parse property texts (all of them, before checking any); names are checked against the program's."""
    names, events = known_names(program, domain, world), known_events(program)
    return tuple(t if isinstance(t, Property) else parse_property(t, domain, names, events) for t in texts)


def _at(place: str) -> Atom:
    return Atom("at", place, text=f"at({place})")


def _never(f: Formula) -> Formula:
    return Always(Not(f))


def _each(formulas: Sequence[Formula]) -> Formula:
    """``f1 & f2 & ...``, left-associated as the parser reads it."""
    out = formulas[0]
    for f in formulas[1:]:
        out = And(out, f)
    return out


def _action_atom(c: Constraint) -> Atom:
    """A forbid constraint's action as an atom: holes match anything, speech compares without case or spacing."""
    call = c.action  # a forbid constraint always names one (Constraint validates it)
    args = tuple(None if isinstance(a, Hole) else Speech(text=a.text) if isinstance(a, Speech) else a
                 for a in call.args)  # type: ignore[union-attr]
    text = c.property.removeprefix("always !")
    return Atom("action", call.action, args or None, text=text)  # type: ignore[union-attr]


def constraint_property(c: Constraint) -> Property:
    """A spoken constraint as a property: its text is :attr:`Constraint.property`, its formula is built from the
    constraint itself (so any place name works, even one the property syntax could not spell)."""
    if c.kind == "avoid":
        formula = _each([_never(_at(p)) for p in c.places])
    elif c.kind == "order":
        first, then = c.places
        formula = Or(Until(Not(_at(then)), _at(first)), _never(_at(then)))
    elif c.kind == "forbid":
        formula = _never(_action_atom(c))
    else:
        formula = patrol_formula(_each([Always(Eventually(_at(p))) for p in c.places]), c)
    return Property(c.property, formula)


def patrol_formula(keep: Formula, c: Constraint) -> Formula:
    """``keep``, or else one of the events that end the patrol ``c`` ("until I say stop") is heard."""
    for event in c.until:
        token = event_token(event)
        keep = Or(keep, Eventually(Atom("event", token_key(token), text=f"event({token})")))
    return keep


def default_properties(program: Program, world: World | None) -> tuple[tuple[Property, str], ...]:
    """What ``tabula verify`` checks by default, with where each came from: every spoken constraint the program
    carries, then ``always !at(region)`` for each region the world marks avoid (one property per text)."""
    found: dict[str, tuple[Property, list[str]]] = {}
    for c in program.constraints:
        prop = constraint_property(c)
        found.setdefault(prop.text, (prop, []))[1].append(f"said: {c.text!r}")
    for region in (r.name for r in (world.regions if world is not None else ()) if r.avoid):
        prop = Property(f"always !at({region})", _never(_at(region)))
        found.setdefault(prop.text, (prop, []))[1].append(f"the world marks {region} avoid")
    return tuple((prop, "; ".join(origins)) for prop, origins in found.values())


def verify_program(
    program: Program,
    domain: Domain,
    properties: Sequence[str | Property] = (),
    *,
    world: World | None = None,
    waypoints: Mapping[int, Sequence[str]] | None = None,
    worlds: Mapping[int, World] | None = None,
    constraints: bool = True,
) -> VerificationReport:
    """Check the structure, precondition safety and ``properties`` of a program, then (unless ``constraints`` is
    False) its spoken constraints and the world's avoid regions (:func:`default_properties`).

    ``world`` gives inside-ness (``at(kitchen)`` holds in the cabinets; a sketched kitchen is matched by
    a visit of the cabinets); ``waypoints`` (recording index -> sketched regions) enables the regions check, in
    the world each recording saw when ``worlds`` gives it (:func:`tabula.verify.structure.check_structure`).
    """
    props = parse_properties(properties, program, domain, world)
    defaults = default_properties(program, world) if constraints else ()
    steps = StepGraph(program, domain)
    configs = ConfigGraph(steps)
    findings = tuple(check_structure(program, waypoints, world, worlds))
    safety = check_safety(configs)
    checked = (*props, *(p for p, _ in defaults))
    results = tuple(check_property(configs, p, world) for p in checked)
    origins = ("",) * len(props) + tuple(origin for _, origin in defaults)
    return VerificationReport(program, findings, safety, results, configs, origins)

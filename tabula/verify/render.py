"""A verification report as text: ``tabula verify``'s output, each failure with the run that shows it.

A counterexample or an unsafe run is printed step by step (the state changes of each step, the steps
that repeat marked ``->``) with a ``tabula simulate`` command line that reproduces it.
"""

from __future__ import annotations

import shlex
from typing import Sequence

from tabula.model import Domain
from tabula.model.names import shown
from tabula.program.simulate import RobotState, event_token, show_value
from tabula.verify.configs import PathStep
from tabula.verify.ltl import PropertyResult
from tabula.verify.report import VerificationReport

__all__ = ["render_report", "describe_steps", "simulate_command", "SHOWN_RUNS"]

SHOWN_RUNS = 20
"""Unsafe steps whose run the text report prints in full (the rest by their message; the JSON has every run):
the output of a large unsafe program stays proportional to its size."""


def _changes(domain: Domain, before: RobotState, after: RobotState) -> str:
    return ", ".join(f"{v.name}={shown(show_value(b))}" for v, a, b in zip(domain.state, before, after) if a != b)


def describe_steps(steps: Sequence[PathStep], domain: Domain, loop_start: int | None = None) -> list[str]:
    """Path steps, one line each: number, action, event, place, state changes (the whole state at first)."""
    lines = []
    previous = None
    for st in steps:
        p = st.position
        event = f"on {shown(event_token(p.event))}" if p.event is not None else ""
        if previous is None:
            state = ", ".join(f"{v.name}={shown(show_value(x))}" for v, x in zip(domain.state, st.robot))
        else:
            state = _changes(domain, previous, st.robot)
        mark = "->" if loop_start is not None and st.index == loop_start else "  "
        failed = f"  !! precondition fails: {shown('; '.join(st.failed))}" if st.failed else ""
        lines.append(f"   {mark}{st.index:3}  {shown(p.describe()):<34} {event:<16} at {shown(p.location):<20} "
                     f"{state}{failed}".rstrip())
        previous = st.robot
    return lines


def simulate_command(source: str, events: Sequence[str], steps: int) -> str:
    """The ``tabula simulate`` command line that follows a run of the program in ``source``.

    The script is written ``--events=...`` so that a script starting with ``-`` (nothing happens) is not
    read as an option; a source or script that holds a line break is shown escaped (one line, always)."""
    script = ",".join(events)
    parts = ["tabula", "simulate", shlex.quote(source)]
    if script:
        parts.append(shlex.quote(f"--events={script}"))
    parts += ["--steps", str(steps)]
    return shown(" ".join(parts))


def _structure_lines(report: VerificationReport, regions_checked: bool) -> list[str]:
    checks = "every state reachable, no dead end" + (", every sketched region visited" if regions_checked else "")
    lines = [f"structure: {'ok (' + checks + ')' if not report.errors else 'FAILS'}"]
    lines += [f"  error: {shown(f.message)}" for f in report.errors]
    lines.append("determinism: " + ("ok" if not report.warnings else
                                    "warning (nondeterminism is reported, not a failure)"))
    lines += [f"  warning: {shown(f.message)}" for f in report.warnings]
    return lines


def _safety_lines(report: VerificationReport, source: str, domain: Domain) -> list[str]:
    if report.safety.ok:
        return ["safety: ok (every precondition holds on every run, loops and branches included)"]
    lines = ["safety: FAILS"]
    for n, v in enumerate(report.safety.violations):
        if n >= SHOWN_RUNS:
            lines.append(f"  {shown(v.message)}")
            continue
        lines.append(f"  {shown(v.message)}; a run that gets there:")
        lines += describe_steps(v.path, domain)
        lines.append(f"  reproduce: {simulate_command(source, v.events, len(v.path) - 1)}")
    if len(report.safety.violations) > SHOWN_RUNS:
        lines.append(f"  (runs shown for the first {SHOWN_RUNS} unsafe steps of {len(report.safety.violations)}; "
                     f"--format json has every run)")
    return lines


def _property_lines(n: int, r: PropertyResult, source: str, domain: Domain, origin: str = "") -> list[str]:
    cx, text = r.counterexample, shown(r.property.text + (f" ({origin})" if origin else ""))
    if cx is None:
        return [f"property {n}: {text}: holds"]
    return [f"property {n}: {text}: FAILS",
            f"  counterexample (from step {cx.loop_start} on, the steps marked -> repeat forever):",
            *describe_steps(cx.steps, domain, cx.loop_start),
            f"  reproduce: {simulate_command(source, cx.events, cx.sim_steps)}"]


def render_report(report: VerificationReport, source: str, *, regions_checked: bool, spin_agrees: bool = False) -> str:
    """The text of ``tabula verify``: ``source`` names the input; ``regions_checked`` says whether sketches
    were known; ``spin_agrees`` adds the line saying SPIN's verdicts were the same."""
    program, domain = report.program, report.configs.steps.domain
    lines = [f"{shown(source)}: program with {len(program.states)} states, {len(program.transitions)} transitions "
             f"({len(report.configs)} robot configurations)"]
    lines += _structure_lines(report, regions_checked)
    lines += _safety_lines(report, source, domain)
    for n, r in enumerate(report.properties, 1):
        lines += _property_lines(n, r, source, domain, report.origin(n - 1))
    failing = sum(not r.holds for r in report.properties)
    verdict = "ok" if report.ok else "FAILS"
    if report.properties:
        verdict += f" ({len(report.properties) - failing} of {len(report.properties)} properties hold)"
    lines.append(f"verdict: {verdict}")
    if spin_agrees:
        lines.append("spin: agrees on safety and every property")
    return "\n".join(lines) + "\n"

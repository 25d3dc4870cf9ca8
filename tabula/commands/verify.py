"""Verify a program: structure, precondition safety on every run, and temporal properties.

The input is a case (synthesized first) or a program file (``tabula synthesize --format json``).
Exit status 0 when every check and property holds, 1 when one fails (its counterexample is printed;
also when a recording has no admissible trace), 2 for bad input (a property that does not parse names
the property and the position). Nondeterminism is reported as a warning and does not fail the check.
See docs/verify.md for the property language and its semantics.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from dataclasses import dataclass
from typing import Any


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", metavar="CASE_OR_PROGRAM", help="case file, or a program JSON file")
    parser.add_argument("-p", "--property", action="append", default=[], metavar="P",
                        help="a temporal property, e.g. 'always (put -> carrying)' (repeatable)")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    parser.add_argument("--domain", help="domain name or file for a program file (default: the program's domain)")
    parser.add_argument("--backend", default="astar", help="synthesis backend for a case (default: astar)")
    parser.add_argument("--export-yasmin", metavar="FILE", help="also write the program as YASMIN-style XML")
    parser.add_argument("--export-promela", metavar="FILE", help="also write the Promela model (with the properties)")
    parser.add_argument("--spin", action="store_true",
                        help="cross-check every verdict with SPIN (needs spin and gcc); a disagreement exits 2")


# ---------------------------------------------------------------- loading (shared with simulate)


@dataclass
class Loaded:
    """A program ready to verify or simulate, with what the case adds (world, sketches)."""

    program: Any
    domain: Any
    world: Any = None
    waypoints: dict | None = None
    session: Any = None
    failed: Any = None  # the first outcome without an admissible trace


def load_input(path: str, domain_name: str | None = None, backend: str = "astar") -> Loaded:
    """A program file as it is, or a case synthesized with the language front end."""
    from tabula.model.load import load_case, load_domain, read_json
    from tabula.program.render import PROGRAM_FORMAT, program_from_json

    data = read_json(path, "input")
    if isinstance(data, dict) and data.get("format") == PROGRAM_FORMAT:
        with open(path, encoding="utf-8") as handle:
            program = program_from_json(handle.read())
        domain = load_domain(domain_name or program.domain)
        return Loaded(program, domain)
    from tabula.session import Session
    from tabula.verify import session_waypoints

    from pathlib import Path

    case = load_case(path)
    session = Session.from_case(case, base_dir=Path(path).parent, backend=backend)
    domain = case.domain if domain_name is None else load_domain(domain_name)
    return Loaded(session.program, domain, session.world, session_waypoints(session), session, session.failed)


def no_trace_message(command: str, failed) -> str:
    return f"tabula {command}: recording {failed.index} has no admissible trace: {failed.result.reason}"


# ---------------------------------------------------------------- rendering


def _changes(domain, before, after) -> str:
    from tabula.program.simulate import show_value

    diff = [f"{v.name}={show_value(b)}" for v, a, b in zip(domain.state, before, after) if a != b]
    return ", ".join(diff)


def describe_steps(steps, domain, loop_start: int | None = None) -> list[str]:
    """Counterexample steps, one line each: number, action, event, place, state changes."""
    from tabula.program.simulate import event_token, show_value

    lines = []
    previous = None
    for st in steps:
        p = st.position
        event = f"on {event_token(p.event)}" if p.event is not None else ""
        if previous is None:
            state = ", ".join(f"{v.name}={show_value(x)}" for v, x in zip(domain.state, st.robot))
        else:
            state = _changes(domain, previous, st.robot)
        mark = "->" if loop_start is not None and st.index == loop_start else "  "
        failed = f"  !! precondition fails: {'; '.join(st.failed)}" if st.failed else ""
        lines.append(f"   {mark}{st.index:3}  {p.describe():<34} {event:<16} at {p.location:<20} {state}{failed}".rstrip())
        previous = st.robot
    return lines


def _simulate_hint(path: str, events, steps: int) -> str:
    script = ",".join(events)
    parts = ["tabula", "simulate", shlex.quote(path)]
    if script:
        parts += ["--events", shlex.quote(script)]
    parts += ["--steps", str(steps)]
    return " ".join(parts)


def render_text(path: str, loaded: Loaded, report) -> str:
    program = loaded.program
    lines = [f"{path}: program with {len(program.states)} states, {len(program.transitions)} transitions "
             f"({len(report.configs)} robot configurations)"]
    errors = [f for f in report.findings if f.severity == "error"]
    checks = "every state reachable, no dead end" + (", every sketched region visited" if loaded.waypoints is not None
                                                      else "")
    lines.append(f"structure: {'ok (' + checks + ')' if not errors else 'FAILS'}")
    for f in errors:
        lines.append(f"  error: {f.message}")
    warnings = [f for f in report.findings if f.severity == "warning"]
    lines.append("determinism: " + ("ok" if not warnings else "warning (nondeterminism is reported, not a failure)"))
    for f in warnings:
        lines.append(f"  warning: {f.message}")
    if report.safety.ok:
        lines.append("safety: ok (every precondition holds on every run, loops and branches included)")
    else:
        lines.append("safety: FAILS")
        for v in report.safety.violations:
            lines.append(f"  {v.message}; a run that gets there:")
            lines += describe_steps(v.path, loaded.domain)
            lines.append(f"  reproduce: {_simulate_hint(path, v.events, len(v.path) - 1)}")
    for n, r in enumerate(report.properties, 1):
        if r.holds:
            lines.append(f"property {n}: {r.property.text}: holds")
            continue
        cx = r.counterexample
        lines.append(f"property {n}: {r.property.text}: FAILS")
        lines.append(f"  counterexample (from step {cx.loop_start} on, the steps marked -> repeat forever):")
        lines += describe_steps(cx.steps, loaded.domain, cx.loop_start)
        lines.append(f"  reproduce: {_simulate_hint(path, cx.events, cx.sim_steps)}")
    failing = sum(not r.holds for r in report.properties)
    verdict = "ok" if report.ok else "FAILS"
    if report.properties:
        verdict += f" ({len(report.properties) - failing} of {len(report.properties)} properties hold)"
    lines.append(f"verdict: {verdict}")
    return "\n".join(lines) + "\n"


def render_json(path: str, loaded: Loaded, report, spin: dict | None = None) -> str:
    graph = report.configs.steps

    def cx_json(cx):
        return {"steps": [s.as_json(graph) for s in cx.steps], "loop_start": cx.loop_start, "events": list(cx.events),
                "simulate_steps": cx.sim_steps}

    data = {
        "input": path,
        "ok": report.ok,
        "states": len(loaded.program.states),
        "transitions": len(loaded.program.transitions),
        "configurations": len(report.configs),
        "findings": [f.as_json() for f in report.findings],
        "safety": {
            "ok": report.safety.ok,
            "violations": [{"message": v.message, "state": v.state, "action": v.action, "failed": list(v.failed),
                            "path": [s.as_json(graph) for s in v.path], "events": list(v.events)}
                           for v in report.safety.violations],
        },
        "properties": [
            {"property": r.property.text, "holds": r.holds,
             **({"counterexample": cx_json(r.counterexample)} if r.counterexample else {})}
            for r in report.properties
        ],
        **({"spin": spin} if spin is not None else {}),
    }
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


# ---------------------------------------------------------------- running


def run(args: argparse.Namespace) -> int:
    from tabula.commands.output import emit
    from tabula.errors import TabulaError
    from tabula.verify import parse_properties, verify_program

    loaded = load_input(args.input, args.domain, args.backend)
    if loaded.program is None or loaded.failed is not None:
        print(no_trace_message("verify", loaded.failed), file=sys.stderr)
        return 1
    properties = parse_properties(args.property, loaded.program, loaded.domain, loaded.world)
    report = verify_program(loaded.program, loaded.domain, properties, world=loaded.world, waypoints=loaded.waypoints)
    spin = None
    if args.spin or args.export_promela:
        from tabula.verify.promela import SAFETY, export_promela, run_spin

        model = export_promela(report.configs.steps, properties, world=loaded.world)
        if args.export_promela:
            emit(model.text, args.export_promela)
        if args.spin:
            verdicts = run_spin(model)
            spin = {"safety": verdicts[SAFETY], "properties": [verdicts[f"p{i}"] for i in range(len(properties))]}
            ours = [r.holds for r in report.properties]
            if spin["safety"] != report.safety.ok or spin["properties"] != ours:
                raise TabulaError(f"verify: SPIN disagrees: SPIN says safety {spin['safety']}, properties "
                                  f"{spin['properties']}; Tabula says safety {report.safety.ok}, properties {ours}")
    if args.export_yasmin:
        from tabula.program.yasmin import render_yasmin

        emit(render_yasmin(loaded.program), args.export_yasmin)
    if args.format == "json":
        sys.stdout.write(render_json(args.input, loaded, report, spin))
    else:
        text = render_text(args.input, loaded, report)
        if spin is not None:
            text += "spin: agrees on safety and every property\n"
        sys.stdout.write(text)
    return 0 if report.ok else 1

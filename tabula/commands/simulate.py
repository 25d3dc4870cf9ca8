"""Simulate a program on an event script: the action stream a robot would receive, with its state after each step.

Events (``--events approach,hear:yes,...``) are read in order at the points where the program has a
choice: an event takes the way out it labels, ``-`` means nothing happens there (the robot goes on, or
waits), ``to:STATE`` picks a way out by its target. A looping program stops at the step limit
(``--steps``, default 50). Exit status 0, 1 when a simulated step breaks a precondition (or a recording
has no admissible trace), 2 for bad input. See docs/verify.md.
"""

from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from tabula.program.simulate import DEFAULT_STEPS

    parser.add_argument("input", metavar="CASE_OR_PROGRAM", help="case file, or a program JSON file")
    parser.add_argument("--events", action="append", default=[], metavar="E,E,...",
                        help="event script, comma-separated (repeatable): approach, hear:yes, -, to:STATE")
    parser.add_argument("--steps", type=int, default=DEFAULT_STEPS,
                        help=f"stop after this many steps (default {DEFAULT_STEPS})")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    parser.add_argument("--domain", help="domain name or file for a program file (default: the program's domain)")
    parser.add_argument("--backend", default="astar", help="synthesis backend for a case (default: astar)")


def render_text(sim, domain) -> str:
    from tabula.program.simulate import show_value

    lines = [f"{'step':>4}  {'action':<36} {'event':<14} {'at':<20} robot state after the step"]
    for s in sim.steps:
        state = " ".join(f"{k}={show_value(v)}" for k, v in s.robot.items())
        lines.append(f"{s.index:>4}  {s.action:<36} {s.event or '':<14} {s.location:<20} {state}".rstrip())
        for f in s.failed:
            lines.append(f"      !! precondition fails: {f}")
        for note in s.notes:
            lines.append(f"      note: {note}")
    lines.append(f"end: {sim.message}")
    if sim.unused:
        lines.append(f"unused events: {', '.join(sim.unused)}")
    return "\n".join(lines) + "\n"


def render_json(sim) -> str:
    data = {"steps": [s.as_json() for s in sim.steps], "end": sim.end, "message": sim.message,
            "actions": list(sim.actions), "unused_events": list(sim.unused)}
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


def run(args: argparse.Namespace) -> int:
    from tabula.commands.verify import load_input, no_trace_message
    from tabula.program.simulate import parse_events, simulate

    loaded = load_input(args.input, args.domain, args.backend)
    if loaded.program is None or loaded.failed is not None:
        print(no_trace_message("simulate", loaded.failed), file=sys.stderr)
        return 1
    sim = simulate(loaded.program, loaded.domain, parse_events(args.events), args.steps)
    sys.stdout.write(render_json(sim) if args.format == "json" else render_text(sim, loaded.domain))
    return 1 if any(s.failed for s in sim.steps) else 0

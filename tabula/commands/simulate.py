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

STEP_LIMIT = 10_000
"""Largest ``--steps``: a looping program runs to the limit, so the limit bounds the time and the output."""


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


def run(args: argparse.Namespace) -> int:
    from tabula.audit import load_input
    from tabula.commands.verify import no_trace_message
    from tabula.program.simulate import parse_events, simulate

    from tabula.errors import InputError

    if args.steps > STEP_LIMIT:
        raise InputError("steps", args.steps, f"at most {STEP_LIMIT} steps")
    loaded = load_input(args.input, args.domain, args.backend)
    if not loaded.ok:
        print(no_trace_message("simulate", loaded.failed), file=sys.stderr)
        return 1
    sim = simulate(loaded.program, loaded.domain, parse_events(args.events), args.steps)
    if args.format == "json":
        sys.stdout.write(json.dumps(sim.as_json(), indent=2, ensure_ascii=False) + "\n")
    else:
        sys.stdout.write(sim.as_text())
    return 1 if sim.failed else 0

"""Verify a program: structure, precondition safety on every run, and temporal properties.

The input is a case (synthesized first) or a program file (``tabula synthesize --format json``).
Exit status 0 when every check and property holds, 1 when one fails (its counterexample is printed;
also when a recording has no admissible trace), 2 for bad input (a property that does not parse names
the property and the position). Nondeterminism is reported as a warning and does not fail the check. The
program's spoken constraints and the world's avoid regions are checked too, unless ``--no-constraints``.
See docs/verify.md for the property language and its semantics.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from tabula.session import Outcome


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", metavar="CASE_OR_PROGRAM", help="case file, or a program JSON file")
    parser.add_argument("-p", "--property", action="append", default=[], metavar="P",
                        help="a temporal property, e.g. 'always (put -> carrying)' (repeatable)")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    parser.add_argument("--domain", help="domain name or file for a program file (default: the program's domain)")
    parser.add_argument("--backend", default="astar", help="synthesis backend for a case (default: astar)")
    parser.add_argument("--export-yasmin", metavar="FILE", help="also write the program as YASMIN-style XML")
    parser.add_argument("--export-promela", metavar="FILE", help="also write the Promela model (with the properties)")
    parser.add_argument("--no-constraints", action="store_true",
                        help="skip the default checks: the spoken constraints and the world's avoid regions")
    parser.add_argument("--spin", action="store_true",
                        help="cross-check every verdict with SPIN (needs spin and gcc); a disagreement exits 2")


def no_trace_message(command: str, failed: Outcome) -> str:
    """The line ``tabula COMMAND`` prints when a recording of the case has no admissible trace."""
    return f"tabula {command}: recording {failed.index} has no admissible trace: {failed.result.reason}"


def run(args: argparse.Namespace) -> int:
    from tabula.audit import load_input
    from tabula.commands.output import emit
    from tabula.verify import parse_properties, verify_program
    from tabula.verify.render import render_report

    from tabula.files import check_output

    check_output(args.export_yasmin, "--export-yasmin")  # before the work, not after it
    check_output(args.export_promela, "--export-promela")
    loaded = load_input(args.input, args.domain, args.backend)
    if not loaded.ok:
        print(no_trace_message("verify", loaded.failed), file=sys.stderr)
        return 1
    properties = parse_properties(args.property, loaded.program, loaded.domain, loaded.world)
    report = verify_program(loaded.program, loaded.domain, properties, world=loaded.world, waypoints=loaded.waypoints,
                            worlds=loaded.worlds, constraints=not args.no_constraints)
    properties = tuple(r.property for r in report.properties)  # the default checks too
    spin = None
    if args.spin or args.export_promela:
        from tabula.verify.crosscheck import spin_cross_check
        from tabula.verify.promela import export_promela

        model = export_promela(report.configs.steps, properties, world=loaded.world)
        if args.export_promela:
            emit(model.text, args.export_promela, "--export-promela")
        if args.spin:
            spin = spin_cross_check(report, model)
    if args.export_yasmin:
        from tabula.program.yasmin import render_yasmin

        emit(render_yasmin(loaded.program), args.export_yasmin, "--export-yasmin")
    if args.format == "json":
        data = report.as_json(args.input, spin.as_json() if spin is not None else None)
        sys.stdout.write(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    else:
        sys.stdout.write(render_report(report, args.input, regions_checked=loaded.waypoints is not None,
                                       spin_agrees=spin is not None))
    return 0 if report.ok else 1

"""Synthesize the program of a case: every recording's cheapest admissible trace, folded into an automaton.

Exit status 0 with the program, 1 when a recording has no admissible trace (the reason is
printed), 2 for bad input. Feedback goes to stderr as ``tabula synthesize: warning: ...`` lines: holes
filled by a guess among equally cheap candidates, objects the synthesis created, nondeterministic
branches, and for an infeasible recording the smallest set of requirements that cannot hold together.
``--insert strict|default|liberal`` says how much synthesis may insert that the utterance does not name
(docs/language.md, "Adjustable automation"); with ``strict`` every inferred step is a warning too.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

FORMATS = ("text", "json", "dot", "legacy")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", help="case file (Tabula format or the original suite's)")
    parser.add_argument("--backend", default="astar", help="synthesis backend: astar (default), cpsat, z3")
    parser.add_argument("--format", choices=FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", "--output", help="write the program to this file instead of stdout")
    parser.add_argument("--time-limit", type=float, default=None, help="seconds per recording")
    parser.add_argument("--stats", action="store_true", help="print cost and solver statistics to stderr")
    parser.add_argument("--insert", choices=("strict", "default", "liberal"), default="default",
                        help="how much synthesis may insert that the utterance does not name: strict (only what a "
                             "said step needs; every inferred step is reported), default, or liberal (anything, as "
                             "the original system)")
    parser.add_argument("--no-feedback", action="store_true",
                        help="skip the feedback warnings (guessed holes, created objects, nondeterminism, conflicts, "
                             "sketch tails)")


def render(program, fmt: str) -> str:
    from tabula.program import render as r
    from tabula.program.legacy import render_legacy

    return {"text": r.render_text, "json": r.render_json, "dot": r.render_dot, "legacy": render_legacy}[fmt](program)


def _warn(warnings) -> None:
    for warning in warnings:
        print(f"tabula synthesize: warning: {warning.message}", file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    from tabula.feedback import synthesis_warnings
    from tabula.model.load import load_case
    from tabula.session import Session

    from tabula.files import check_output

    check_output(args.output)  # before the work, not after it
    case = load_case(args.case)
    session = Session.from_case(case, Path(args.case).parent, backend=args.backend, time_limit=args.time_limit,
                                 insert=args.insert)
    if args.stats:
        for o in session.outcomes:
            r = o.result
            cost = f"cost {r.cost.total}" if r.cost else "no trace"
            print(f"recording {o.index}: {r.status.value}, {cost}, {r.stats.nodes} nodes, "
                  f"{r.stats.seconds * 1000:.1f} ms ({r.stats.backend})", file=sys.stderr)
    _warn(synthesis_warnings(session, with_feedback=not args.no_feedback))
    failed = session.failed
    if failed is not None:
        print(f"tabula synthesize: recording {failed.index} has no admissible trace: "
              f"{failed.result.reason}", file=sys.stderr)
        return 1
    from tabula.commands.output import emit

    emit(render(session.program, args.format), args.output)
    return 0

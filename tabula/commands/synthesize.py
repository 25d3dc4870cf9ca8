"""Synthesize the program of a case: every recording's cheapest admissible trace, folded into an automaton.

Exit status 0 with the program, 1 when a recording has no admissible trace (the reason is
printed), 2 for bad input. Feedback goes to stderr as ``tabula synthesize: warning: ...`` lines: holes
filled by a guess among equally cheap candidates, objects the synthesis created, nondeterministic
branches, and for an infeasible recording the smallest set of requirements that cannot hold together.
Each recording has a time limit (10 s unless ``--time-limit`` says otherwise); a recording that
reaches it keeps the best trace found, and one line on stderr says the program is not proven optimal.
``--insert strict|default|liberal`` says how much synthesis may insert that the utterance does not name
(docs/language.md, "Adjustable automation"); with ``strict`` every inferred step is a warning too.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

FORMATS = ("text", "json", "dot", "legacy")
DEFAULT_TIME_LIMIT = 10.0
"""Seconds per recording (``tabula.synthesis.limits.DEFAULT_TIME_LIMIT``, repeated here so that the
parser needs no import of the synthesis package)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", help="case file (Tabula format or the original suite's)")
    parser.add_argument("--backend", default="astar", help="synthesis backend: astar (default), cpsat, z3")
    parser.add_argument("--format", choices=FORMATS, default="text", help="output format (default: text)")
    parser.add_argument("-o", "--output", help="write the program to this file instead of stdout")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        help=f"seconds per recording (default {DEFAULT_TIME_LIMIT:g}); when it is reached the best "
                             "trace found is used and the program is marked not proven optimal")
    parser.add_argument("--workers", type=int, default=1,
                        help="CP-SAT search workers (default 1: deterministic search; more may be faster)")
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


def backend_of(args: argparse.Namespace):
    """The backend the options ask for, with the time limit and worker count checked."""
    from tabula.errors import InputError
    from tabula.synthesis import get_backend
    from tabula.synthesis.limits import check_time_limit, check_workers

    seconds = check_time_limit(args.time_limit, "--time-limit")
    workers = check_workers(args.workers, "--workers")
    if workers != 1 and args.backend != "cpsat":
        raise InputError("--workers", workers, "only the cpsat backend runs several workers")
    options = {"workers": workers} if args.backend == "cpsat" else {}
    return get_backend(args.backend, time_limit=seconds, **options)


def run(args: argparse.Namespace) -> int:
    from tabula.feedback import synthesis_warnings
    from tabula.files import check_output
    from tabula.model.load import load_case
    from tabula.session import Session

    check_output(args.output)  # before the work, not after it
    backend = backend_of(args)
    case = load_case(args.case)
    session = Session.from_case(case, Path(args.case).parent, backend=backend, time_limit=args.time_limit,
                                insert=args.insert)
    if args.stats:
        _print_stats(session)
    _unproven(session, args.time_limit)
    _warn(synthesis_warnings(session, with_feedback=not args.no_feedback))
    failed = session.failed
    if failed is not None:
        if failed.result.status.value == "timeout":
            print(f"tabula synthesize: recording {failed.index}: time limit of {args.time_limit:g} s reached before "
                  "any trace was found (give more with --time-limit)", file=sys.stderr)
        else:
            print(f"tabula synthesize: recording {failed.index} has no admissible trace: "
                  f"{failed.result.reason}", file=sys.stderr)
        return 1
    from tabula.commands.output import emit

    emit(render(session.program, args.format), args.output)
    return 0


def _print_stats(session) -> None:
    for o in session.outcomes:
        r = o.result
        cost = f"cost {r.cost.total}" if r.cost else "no trace"
        gap = f", gap {r.gap}" if r.gap else ""
        print(f"recording {o.index}: {r.status.value}, {cost}{gap}, {r.stats.nodes} nodes, "
              f"{r.stats.seconds * 1000:.1f} ms ({r.stats.backend})", file=sys.stderr)


def _unproven(session, seconds: float) -> None:
    """One line per recording that reached the time limit: its trace is not proven optimal."""
    from tabula.synthesis import Status

    for o in session.outcomes:
        r = o.result
        if r.status is Status.feasible:
            bound = "its cost is optimal, its tie-break not proved" if r.gap == 0 else (
                f"cost {r.cost.total}, at most {r.gap} above the optimum" if r.gap is not None else f"cost {r.cost.total}")
            print(f"tabula synthesize: recording {o.index}: time limit of {seconds:g} s reached; the program is "
                  f"not proven optimal ({bound})", file=sys.stderr)

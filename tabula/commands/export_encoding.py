"""Export one recording's bounded encoding as SMT-LIB 2 (with minimize) or a CP-SAT model file.

The model is written at the bound on first-visit positions where a solve proves its optimum
(see encodings/README.md); its optimum is the recording's minimum cost, then fewest actions.
Hints come from the language front end, or from --hints FILE (JSON: the output of
``tabula parse --format json``, or a serialized tabula.model.Hints).
"""

from __future__ import annotations

import argparse

FORMATS = ("smt2", "cpsat")
BOUND_LIMIT = 64
"""Largest ``--bound`` (first-visit positions): the model grows with its square, and no sketch needs more."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", help="case file (Tabula format or the original suite's)")
    parser.add_argument("--to", choices=FORMATS, default="smt2", help="smt2 (default) or cpsat (protobuf text)")
    parser.add_argument("-o", "--output", help="write to this file instead of stdout")
    parser.add_argument("--recording", type=int, default=1, metavar="N", help="which recording, from 1 (default 1)")
    parser.add_argument("--hints", metavar="FILE", help="hints of that recording as JSON (instead of parsing its utterance)")
    parser.add_argument("--bound", type=int, metavar="N", help="encode at this first-visit bound (no solve needed)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tabula.bench import read_hints, recording_problem
    from tabula.commands.output import emit
    from tabula.errors import InputError
    from tabula.model.load import load_case
    from tabula.synthesis.backends.export import export_text

    from tabula.files import check_output

    check_output(args.output)  # before the work, not after it
    case = load_case(args.case)
    if args.bound is not None and not 1 <= args.bound <= BOUND_LIMIT:
        raise InputError("--bound", args.bound, f"must be at least 1 and at most {BOUND_LIMIT}")
    hints = read_hints(args.hints, case.domain) if args.hints else None
    problem = recording_problem(case, args.recording - 1, hints, Path(args.case).parent)
    title = f"{case.name}, recording {args.recording} ({args.to})"
    emit(export_text(problem, args.to, args.bound, title=title), args.output)
    return 0

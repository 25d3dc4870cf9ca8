"""Check a case file and print a one-line summary (domain, regions, recordings)."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", nargs="+", help="case file(s): Tabula format or the original suite's")


def run(args: argparse.Namespace) -> int:
    from tabula.model.load import load_case

    cases = [load_case(path) for path in args.case]  # all validated before anything is printed
    for path, case in zip(args.case, cases):
        objects = sum(len(case.world.objects_inside(r)) for r in case.world.region_names)
        print(
            f"{path}: ok: domain {case.domain.name}, {len(case.world.regions)} regions, "
            f"{objects} objects, {len(case.recordings)} recording{'s' if len(case.recordings) != 1 else ''}"
        )
    return 0

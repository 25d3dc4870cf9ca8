"""Check a case file and print a one-line summary (domain, regions, recordings)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", nargs="+", help="case file(s): Tabula format or the original suite's")


def run(args: argparse.Namespace) -> int:
    from tabula.errors import InputError
    from tabula.model.load import load_case

    from tabula.sketch.geometry import validate_case_geometry

    cases = []
    for path in args.case:  # all validated before anything is printed
        try:
            case = load_case(path)
            if case.map is not None or any(r.polygon is not None for r in case.world.regions):
                validate_case_geometry(case, Path(path).parent)
            cases.append(case)
        except InputError as exc:
            if len(args.case) == 1:
                raise
            raise type(exc)(f"{path}: {exc.field}", exc.value, exc.message) from None
    for path, case in zip(args.case, cases):
        objects = sum(len(case.world.objects_inside(r)) for r in case.world.region_names)
        print(
            f"{path}: ok: domain {case.domain.name}, {_count(len(case.world.regions), 'region')}, "
            f"{_count(objects, 'object')}, {_count(len(case.recordings), 'recording')}"
        )
    return 0


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"

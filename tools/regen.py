"""Regenerate the files the repository keeps derived from the code, or check that they are current.

    python tools/regen.py [--check] [TARGET ...]     # TARGET: schemas, encodings, pictures, studio (default: all)

Each target is a module ``tools/regen_<target>.py`` with ``regenerate(root, check) -> list[Path]``
returning the files that were stale (with ``--check`` nothing is written). Exit status 1 when
``--check`` finds a stale file. This is a developer tool: it is not part of the installed package.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ("schemas", "encodings", "pictures", "studio")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="tools/regen.py", description=__doc__.splitlines()[0])
    parser.add_argument("targets", nargs="*", metavar="TARGET", help=f"one of {', '.join(TARGETS)} (default: all)")
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file is stale")
    args = parser.parse_args(argv)
    unknown = [t for t in args.targets if t not in TARGETS]
    if unknown:
        parser.error(f"unknown target {unknown[0]!r}; known: {', '.join(TARGETS)}")
    sys.path.insert(0, str(ROOT / "tools"))
    stale: list[Path] = []
    for target in args.targets or TARGETS:
        module = importlib.import_module(f"regen_{target}")
        for path in module.regenerate(ROOT, args.check):
            stale.append(path)
            print(f"{'stale' if args.check else 'wrote'}: {path.relative_to(ROOT)}")
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())

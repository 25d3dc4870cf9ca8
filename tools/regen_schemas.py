"""Regenerate the committed JSON Schemas from the models (:data:`tabula.model.schema.SCHEMA_FILES`).

    python tools/regen.py [--check] schemas            # the usual way
    python tools/regen_schemas.py [--root DIR] [--check]  # another source tree
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from tabula.files import write_text_atomic
from tabula.model.schema import SCHEMA_FILES, render

ROOT = Path(__file__).resolve().parents[1]


def regenerate(root: Path, check: bool) -> list[Path]:
    """The schema files under ``root`` that differ from the models; unless ``check``, rewrite them."""
    stale = []
    for rel, generate in SCHEMA_FILES.items():
        path = root / rel
        text = render(generate())
        if path.is_file() and path.read_text(encoding="utf-8") == text:
            continue
        stale.append(path)
        if not check:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_text_atomic(text, path, rel)
    return stale


def main(argv: Sequence[str] | None = None) -> int:
    """Write (or with ``--check`` compare) the schema files of a source tree; exit 1 when ``--check`` finds one stale."""
    parser = argparse.ArgumentParser(prog="tools/regen_schemas.py", description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=ROOT, help="source tree (default: %(default)s)")
    parser.add_argument("--check", action="store_true", help="only compare; exit status 1 when a file is stale")
    args = parser.parse_args(argv)
    stale = regenerate(args.root, args.check)
    for path in stale:
        print(f"{'stale' if args.check else 'wrote'}: {path}", file=sys.stderr if args.check else sys.stdout)
    if args.check and stale:
        print("run: python tools/regen.py schemas", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

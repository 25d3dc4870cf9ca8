"""Regenerate docs/pictures/ from examples/*.json: each example's map picture and program automaton, SVG and PNG.

    python tools/regen.py pictures            # writes docs/pictures/
    python tools/regen.py --check pictures    # exit status 1 if a picture is out of date

The automaton pictures need graphviz ``dot``; without it they are neither written nor checked.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from tabula.commands.render import picture_files
from tabula.files import write_bytes_atomic


def regenerate(root: Path, check: bool) -> list[Path]:
    """Draw every example's pictures; write the ones that differ (unless ``check``); return those."""
    out_dir = root / "docs" / "pictures"
    has_dot = shutil.which("dot") is not None
    stale: list[Path] = []
    for case_path in sorted((root / "examples").glob("*.json")):
        for path, data in picture_files(case_path, out_dir, program=has_dot).items():
            if path.is_file() and path.read_bytes() == data:
                continue
            stale.append(path)
            if not check:
                out_dir.mkdir(parents=True, exist_ok=True)
                write_bytes_atomic(data, path, "output")
    return stale

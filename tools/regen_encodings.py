"""Target ``encodings`` of ``tools/regen.py``: the exported bounded models of the examples.

Every recording of every ``examples/*.json`` (hints from the language front end, as a session
builds them) in both formats, ``encodings/<example>-<recording>.smt2`` and ``.cpsat.txt``, each
written at the bound a solve settles on with the optimum in its header (see encodings/README.md).
"""

from __future__ import annotations

from pathlib import Path

from tabula.bench import recording_problems
from tabula.files import write_text_atomic
from tabula.synthesis.backends.export import FORMATS, SUFFIX, cpsat_text, settled_bound, smt2_text


def example_exports(examples: Path, out: Path) -> dict[Path, str]:
    """``{file: text}`` for every recording of every example, in both formats."""
    files: dict[Path, str] = {}
    for case in sorted(examples.glob("*.json")):
        for k, problem in enumerate(recording_problems(case), start=1):
            N, cost, length = settled_bound(problem)
            for fmt in FORMATS:
                title = f"{case.name}, recording {k} ({fmt})"
                make = smt2_text if fmt == "smt2" else cpsat_text
                files[out / f"{case.stem}-{k}{SUFFIX[fmt]}"] = make(problem, N, title=title, expected=(cost, length))
    return files


def regenerate(root: Path, check: bool) -> list[Path]:
    """Write the stale files of ``root/encodings`` (only report them with ``check``); return them."""
    out = root / "encodings"
    files = example_exports(root / "examples", out)
    stale = [f for f, text in files.items() if not f.is_file() or f.read_text(encoding="utf-8") != text]
    if not check:
        out.mkdir(parents=True, exist_ok=True)
        for f in stale:
            write_text_atomic(files[f], f)
    return stale

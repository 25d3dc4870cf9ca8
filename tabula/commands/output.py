"""Writing command output: to stdout, or to a file written whole or not at all."""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path


def emit(text: str, output: str | None) -> None:
    """Print ``text`` or write it atomically to ``output`` (nothing half-written on failure)."""
    if not output or output == "-":
        sys.stdout.write(text)
        return
    target = Path(output)
    directory = target.parent if str(target.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as handle:
            handle.write(text)
        os.chmod(tmp, target.stat().st_mode & 0o777 if target.exists() else 0o644)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise

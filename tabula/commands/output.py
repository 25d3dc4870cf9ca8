"""Writing command output: to stdout, or to a file written whole or not at all."""

from __future__ import annotations

import sys

from tabula.files import write_text_atomic


def emit(text: str, output: str | None, field: str = "output") -> None:
    """Print ``text`` or write it atomically to ``output`` (nothing half-written on failure)."""
    if not output or output == "-":
        sys.stdout.write(text)
        return
    write_text_atomic(text, output, field)

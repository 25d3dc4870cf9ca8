"""The program automaton as a picture, drawn by graphviz ``dot`` from :func:`tabula.program.render.render_dot`."""

from __future__ import annotations

import shutil
import subprocess

from tabula.errors import TabulaError
from tabula.model.program import Program
from tabula.program.render import render_dot

__all__ = ["RenderError", "program_picture"]


class RenderError(TabulaError):
    """A picture cannot be drawn in this environment (graphviz missing or failing)."""


def program_picture(program: Program, fmt: str = "svg") -> bytes:
    """The program automaton drawn by graphviz ``dot`` (SVG or PNG bytes)."""
    dot = shutil.which("dot")
    if dot is None:
        raise RenderError("graphviz is not installed: 'dot' was not found on PATH (install graphviz to draw programs)")
    args = [dot, f"-T{fmt}"] + (["-Gdpi=110"] if fmt == "png" else [])
    try:
        done = subprocess.run(args, input=render_dot(program).encode("utf-8"), capture_output=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise RenderError(f"graphviz dot failed: {exc}") from None
    if done.returncode != 0:
        message = done.stderr.decode("utf-8", "replace").strip().splitlines()
        raise RenderError(f"graphviz dot failed: {message[0] if message else f'exit status {done.returncode}'}")
    return done.stdout

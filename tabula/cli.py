"""The ``tabula`` command line: a thin layer over the library.

Each subcommand lives in :mod:`tabula.commands` as a module with ``add_arguments(parser)`` and
``run(args) -> int``; this file only dispatches. Any :class:`~tabula.errors.TabulaError` becomes
one line on stderr and exit status 2 (bad input or unusable environment); a command returns 0 on
success and 1 when the answer is "no" (no admissible trace, a property fails).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from typing import Sequence

from tabula import __version__
from tabula.errors import TabulaError

COMMANDS = ("validate", "parse", "synthesize", "bench", "export-encoding", "verify", "simulate", "render", "serve")
"""Subcommands, in the order ``tabula --help`` lists them; each is a module of tabula.commands, but for
those in :data:`ELSEWHERE`."""

ELSEWHERE = {"serve": "tabula.studio.command"}
"""Subcommands whose module lives beside what it starts (the studio sits above tabula.commands)."""


BLAS_THREADS = {"OPENBLAS_NUM_THREADS": "1"}
"""Set for a command's process unless the caller set them: numpy (which shapely loads) starts OpenBLAS
with a thread per core that spins between calls, and Tabula makes no BLAS call (measured: 0.2-0.25 s of CPU per
``tabula synthesize`` on 2 cores, README.md, "Command line")."""


def _command_module(name: str):
    module = ELSEWHERE.get(name, f"tabula.commands.{name.replace('-', '_')}")
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name == module:
            return None
        raise


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The whole command line; with ``only`` (a subcommand), the other subcommands are placeholders
    whose modules are not imported: a command starts with what it needs."""
    parser = argparse.ArgumentParser(prog="tabula", description="Synthesize robot programs from speech and sketches.")
    parser.add_argument("--version", action="version", version=f"tabula {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        if only is not None and name != only:
            sub.add_parser(name)
            continue
        module = _command_module(name)
        if module is None:
            continue
        doc = (module.__doc__ or "").strip().splitlines()[0] if module.__doc__ else ""
        p = sub.add_parser(name, help=doc, description=module.__doc__)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status (0 ok, 1 a negative answer, 2 bad input)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    for variable, value in BLAS_THREADS.items():
        os.environ.setdefault(variable, value)
    chosen = argv[0] if argv and argv[0] in COMMANDS else None
    parser = build_parser(chosen)
    args = parser.parse_args(argv)
    if not getattr(args, "_run", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args._run(args) or 0)
    except TabulaError as exc:
        from tabula.model.names import shown  # a name in the message cannot break the line

        print(f"tabula {args.command}: error: {shown(str(exc))}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"tabula {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

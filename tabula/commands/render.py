"""Draw a case as a picture: its map, regions, sketches and the synthesized program's steps (SVG or PNG).

With ``--program`` the program automaton is drawn instead (graphviz ``dot`` must be installed).
The format follows the output file's extension (``.svg`` or ``.png``), or ``--format``; without
``-o`` an SVG is printed (a PNG needs ``-o`` or a redirected stdout).

Exit status 0 with the picture, 1 when a recording has no admissible trace (the picture is still
written, showing why), 2 for bad input or when graphviz is missing.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

FORMATS = ("svg", "png")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", help="case file (Tabula format or the original suite's)")
    parser.add_argument("-o", "--output", help="picture file to write, .svg or .png (default: SVG on stdout)")
    parser.add_argument("--format", choices=FORMATS, help="picture format (default: from the output's extension, else svg)")
    parser.add_argument("--program", action="store_true", help="draw the program automaton (graphviz) instead of the map")
    parser.add_argument("--no-trace", action="store_true", help="draw the map, regions and sketches only (no synthesis)")
    parser.add_argument("--backend", default="astar", help="synthesis backend: astar (default), cpsat, z3")


def _format(args: argparse.Namespace) -> str:
    from tabula.errors import InputError

    if args.format:
        return args.format
    if not args.output or args.output == "-":
        return "svg"
    suffix = Path(args.output).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise InputError("output", args.output, "unknown picture format: the file name must end in .svg or .png "
                                                "(or pass --format)")
    return suffix


def run(args: argparse.Namespace) -> int:
    from tabula.errors import InputError
    from tabula.model.load import load_case
    from tabula.sketch.geometry import validate_case_geometry
    from tabula.sketch.picture import case_scene, program_picture, scene_to_png, scene_to_svg

    fmt = _format(args)
    if args.program and args.no_trace:
        raise InputError("--no-trace", True, "--program draws the synthesized program; it cannot skip synthesis")
    if fmt == "png" and (not args.output or args.output == "-") and sys.stdout.isatty():
        raise InputError("output", None, "a PNG picture needs -o FILE.png (or stdout redirected to a file)")
    path = Path(args.case)
    case = load_case(path)
    occupancy = validate_case_geometry(case, path.parent)
    session = None
    if not args.no_trace:
        from tabula.session import Session

        session = Session.from_case(case, backend=args.backend)
    program = session.program if session is not None else None
    failed = session.failed if session is not None else None
    if args.program:
        if program is None:
            print(_failure(failed), file=sys.stderr)
            return 1
        data: bytes | str = program_picture(program, fmt)
    else:
        scene = case_scene(case, occupancy, session=session, program=program)
        data = scene_to_svg(scene) if fmt == "svg" else scene_to_png(scene)
    _write(data, args.output)
    if failed is not None:
        print(_failure(failed), file=sys.stderr)
        return 1
    return 0


def _failure(failed) -> str:
    if failed is None:
        return "tabula render: no program"
    return f"tabula render: recording {failed.index} has no admissible trace: {failed.result.reason}"


def _write(data: bytes | str, output: str | None) -> None:
    from tabula.commands.output import emit
    from tabula.sketch.maps import write_bytes_atomic

    if isinstance(data, str):
        emit(data, output)
    elif not output or output == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
    else:
        write_bytes_atomic(data, output)

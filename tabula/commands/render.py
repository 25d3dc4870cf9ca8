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


def case_results(session, program=None, note: str | None = None):
    """What the session synthesized, as a case picture takes it."""
    from tabula.picture import CaseResults, RecordingResult

    recordings = tuple(RecordingResult(o.index, o.waypoints, o.result) for o in session.outcomes)
    return CaseResults(world=session.world, recordings=recordings, program=program, note=note)


def run(args: argparse.Namespace) -> int:
    from tabula.errors import InputError
    from tabula.model.load import load_case
    from tabula.picture import case_picture, program_picture
    from tabula.session import Session
    from tabula.sketch.geometry import validate_case_geometry

    from tabula.files import check_output

    check_output(args.output)  # before the work, not after it
    fmt = _format(args)
    if args.program and args.no_trace:
        raise InputError("--no-trace", True, "--program draws the synthesized program; it cannot skip synthesis")
    if fmt == "png" and (not args.output or args.output == "-") and sys.stdout.isatty():
        raise InputError("output", None, "a PNG picture needs -o FILE.png (or stdout redirected to a file)")
    path = Path(args.case)
    case = load_case(path)
    if args.no_trace:
        _write(case_picture(case, validate_case_geometry(case, path.parent), None, fmt), args.output)
        return 0
    session = Session.from_case(case, path.parent, backend=args.backend)  # validates the geometry first
    program = session.program
    if args.program:
        if program is None:
            print(_failure(session.failed), file=sys.stderr)
            return 1
        data: bytes | str = program_picture(program, fmt)
    else:
        data = case_picture(case, session.bounds, case_results(session, program), fmt)
    _write(data, args.output)
    if session.failed is not None:
        print(_failure(session.failed), file=sys.stderr)
        return 1
    return 0


def picture_files(case_path: Path, out_dir: Path, *, program: bool = True, png: bool = True,
                  backend: str = "astar") -> dict[Path, bytes]:
    """Every picture of one case (map picture, program automaton; SVG and PNG), by output path; nothing is written.

    A program that cannot be assembled, or a recording without an admissible trace, is shown as a note.
    """
    from tabula.errors import InputError
    from tabula.model.load import load_case
    from tabula.picture import case_picture, program_picture
    from tabula.session import Session

    case = load_case(case_path)
    session = Session.from_case(case, case_path.parent, backend=backend)
    note, prog = None, None
    try:
        prog = session.program
    except InputError as exc:
        note = f"no program: {exc}"
    if session.failed is not None:
        note = f"recording {session.failed.index + 1} has no admissible trace: {session.failed.result.reason}"
    results = case_results(session, prog, note)
    stem = case_path.stem
    files = {out_dir / f"{stem}.svg": case_picture(case, session.bounds, results, "svg").encode("utf-8")}  # type: ignore[union-attr]
    if png:
        files[out_dir / f"{stem}.png"] = case_picture(case, session.bounds, results, "png")  # type: ignore[assignment]
    if program and prog is not None:
        files[out_dir / f"{stem}-program.svg"] = program_picture(prog, "svg")
        if png:
            files[out_dir / f"{stem}-program.png"] = program_picture(prog, "png")
    return files


def _failure(failed) -> str:
    if failed is None:
        return "tabula render: no program"
    return f"tabula render: recording {failed.index} has no admissible trace: {failed.result.reason}"


def _write(data: bytes | str, output: str | None) -> None:
    from tabula.commands.output import emit
    from tabula.files import write_bytes_atomic

    if isinstance(data, str):
        emit(data, output)
    elif not output or output == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
    else:
        write_bytes_atomic(data, output, "output")

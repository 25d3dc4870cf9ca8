"""Export one recording's bounded encoding as SMT-LIB 2 (with minimize) or a CP-SAT model file.

The model is written at the bound on first-visit positions where a solve proves its optimum
(see encodings/README.md); its optimum is the recording's minimum cost, then fewest actions.
Hints come from the language front end, or from --hints FILE (JSON: the output of
``tabula parse --format json``, or a serialized tabula.model.Hints).
"""

from __future__ import annotations

import argparse
import json

FORMATS = ("smt2", "cpsat")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", help="case file (Tabula format or the original suite's)")
    parser.add_argument("--to", choices=FORMATS, default="smt2", help="smt2 (default) or cpsat (protobuf text)")
    parser.add_argument("-o", "--output", help="write to this file instead of stdout")
    parser.add_argument("--recording", type=int, default=1, metavar="N", help="which recording, from 1 (default 1)")
    parser.add_argument("--hints", metavar="FILE", help="hints of that recording as JSON (instead of parsing its utterance)")
    parser.add_argument("--bound", type=int, metavar="N", help="encode at this first-visit bound (no solve needed)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from tabula.commands.output import emit
    from tabula.errors import InputError
    from tabula.model.load import load_case
    from tabula.synthesis.backends.export import export_text

    case = load_case(args.case)
    if not 1 <= args.recording <= len(case.recordings):
        raise InputError("--recording", args.recording, f"the case has {len(case.recordings)} recording(s)")
    if args.bound is not None and args.bound < 1:
        raise InputError("--bound", args.bound, "must be at least 1")
    hints = load_hints(args.hints, case.domain) if args.hints else None
    problem = recording_problem(case, args.recording - 1, hints, Path(args.case).parent)
    title = f"{case.name}, recording {args.recording} ({args.to})"
    emit(export_text(problem, args.to, args.bound, title=title), args.output)
    return 0


def recording_problem(case, index: int, hints, base_dir):
    """The trace problem of recording ``index`` as a session builds it (earlier recordings solved
    first: their world changes and states count), with ``hints`` replacing its parsed hints."""
    from tabula.errors import InputError
    from tabula.session import Session

    earlier = Session(case.domain, case.world, case.penalties, map_ref=case.map)
    if case.map is not None or any(r.polygon is not None for r in case.world.regions):
        from tabula.sketch.geometry import validate_case_geometry

        earlier.bounds = validate_case_geometry(case)
    if hints is not None:
        fixed = hints
        original = earlier.hint_source
        position = {"n": 0}

        def source(utterance, domain, world):
            n = position["n"]
            position["n"] += 1
            return fixed if n == index else original(utterance, domain, world)

        earlier.hint_source = source
    for recording in case.recordings[: index + 1]:
        earlier.add_recording(recording)
    outcomes = earlier.outcomes
    if len(outcomes) <= index:
        failed = earlier.failed
        raise InputError("--recording", index + 1, f"recording {failed.index + 1} before it has no admissible "
                         f"trace ({failed.result.reason})")
    return outcomes[index].problem


def load_hints(path: str, domain):
    """Hints from JSON: ``tabula parse --format json`` output, or a serialized :class:`~tabula.model.Hints`."""
    from tabula.errors import InputError
    from tabula.model import ActionCall, Clause, CommandHint, Hints, Hole, Speech
    from tabula.model.load import read_json

    data = read_json(path, "--hints")
    if not isinstance(data, dict) or not isinstance(data.get("clauses"), list):
        raise InputError("--hints", path, "expected a JSON object with a list of clauses")
    try:
        return Hints.model_validate(data)
    except Exception:  # noqa: BLE001 - not the pydantic form: try the documented parse form
        pass

    def call(obj: dict, where: str) -> ActionCall:
        schema = domain.action(obj.get("action", ""))
        args = obj.get("args", {})
        if not isinstance(args, dict):
            raise InputError(f"{where}.args", args, "expected an object of parameter -> value (null for a hole)")
        out = []
        for p in schema.params:
            value = args.get(p.name)
            if value is None:
                out.append(Hole(category=p.category))
            elif p.is_speech:
                out.append(Speech(text=str(value)))
            else:
                out.append(str(value))
        return ActionCall(action=schema.name, args=tuple(out))

    clauses = []
    for i, c in enumerate(data["clauses"]):
        where = f"--hints.clauses[{i}]"
        commands = tuple(
            CommandHint(alternatives=tuple(call(a, f"{where}.commands[{j}]") for a in h.get("alternatives", [])))
            for j, h in enumerate(c.get("commands", []))
        )
        trigger = call(c["trigger"], f"{where}.trigger") if c.get("trigger") else None
        try:
            clauses.append(Clause(text=c.get("text", ""), kind=c.get("kind", "command"), commands=commands,
                                  detached=tuple(c.get("detached", [])), trigger=trigger))
        except Exception as exc:  # pydantic validation
            raise InputError(where, json.dumps(c)[:80], f"not a clause: {exc}") from None
    return Hints(clauses=tuple(clauses))

"""What a session gives, as JSON: the program with its steps and warnings, verdicts, runs, pictures, exports.

The JSON reuses the documented forms of the command line: ``program`` is exactly what
``tabula synthesize --format json`` prints (parsed), warnings are the feedback the command prints
(docs/verify.md, "Feedback from synthesis"), a verification is ``tabula verify --format json`` and a
run ``tabula simulate --format json``; what the page needs beyond them (numbered steps, each
recording's regions and parse) is added beside, never inside, those forms.
"""

from __future__ import annotations

import json
import re
from typing import Any, Sequence

from tabula.errors import InputError
from tabula.feedback import synthesis_warnings
from tabula.model import Case, Domain
from tabula.model.program import Program
from tabula.picture import CaseResults, RecordingResult, case_picture, program_picture
from tabula.program.legacy import render_legacy
from tabula.program.render import render_dot, render_json, render_text
from tabula.program.simulate import StepGraph, event_token, parse_events, simulate
from tabula.program.yasmin import render_yasmin
from tabula.session import Outcome, Session
from tabula.verify import VerificationReport
from tabula.verify.render import render_report

__all__ = ["synthesis_answer", "outcome_json", "program_parts", "verification_answer", "simulation_answer",
           "program_events", "map_picture", "export_program", "EXPORTS", "MAX_SIM_STEPS"]

EXPORTS = ("json", "text", "dot", "legacy", "yasmin", "svg", "png")
"""Formats :func:`export_program` writes: the CLI's program formats, YASMIN XML, the automaton picture."""
MAX_SIM_STEPS = 1000
"""Longest simulated run a client may ask for (steps)."""

_STEP_LINE = re.compile(r"^  (\d+)\. (.*)$")


def failure_message(outcome: Outcome) -> str:
    """The CLI's line for a recording without an admissible trace."""
    return f"recording {outcome.index} has no admissible trace: {outcome.result.reason}"


def outcome_json(outcome: Outcome, domain: Domain) -> dict[str, Any]:
    """One recording's synthesis: status, cost, the regions its sketch gave, its parse, what it created."""
    result = outcome.result
    return {
        "index": outcome.index, "status": result.status.value,
        "cost": result.cost.total if result.cost is not None else None,
        "regions": [outcome.waypoints.start, *outcome.waypoints.drawn],
        "tail": list(outcome.waypoints.tail), "hints": outcome.hints.as_json(domain),
        "created": [list(c) for c in result.created],
    }


def synthesis_answer(session: Session, feedback_time: float | None = 10.0) -> dict[str, Any]:
    """``{"program", "warnings", ...}``: the program as ``tabula synthesize --format json`` prints it (None
    when a recording has no admissible trace), the warnings it prints, and the page's extras (``keeps``: the text
    form's line for each spoken constraint the program keeps)."""
    warnings = synthesis_warnings(session, with_feedback=bool(feedback_time), time_limit=feedback_time or 0.0)
    failed = session.failed
    program = session.program if failed is None else None
    return {
        "program": json.loads(render_json(program)) if program is not None else None,
        "warnings": [w.as_json() for w in warnings],
        "failed": None if failed is None else {"recording": failed.index, "reason": failed.result.reason,
                                               "message": failure_message(failed)},
        "text": render_text(program) if program is not None else None,
        "steps": program_parts(program) if program is not None else [],
        "keeps": [line for line in render_text(program).splitlines() if line.startswith("keeps: ")]
        if program is not None else [],
        "recordings": [outcome_json(o, session.domain) for o in session.outcomes],
    }


def program_parts(program: Program) -> list[dict[str, Any]]:
    """The program recording by recording, as ``tabula synthesize`` lists it: a head line, how it is
    entered, numbered steps (each with its state's actions as the program JSON has them), how it ends."""
    data = json.loads(render_json(program))
    actions = {s["id"]: s["actions"] for s in data["states"]}
    blocks: list[list[str]] = []
    for line in render_text(program).splitlines():
        if line.startswith("  ") and blocks:
            blocks[-1].append(line)
        else:
            blocks.append([line])
    parts = []
    for part, (head, *lines) in zip(program.recordings, blocks):
        numbered = [i for i, line in enumerate(lines) if _STEP_LINE.match(line)]
        first, last = (numbered[0], numbered[-1] + 1) if numbered else (len(lines), len(lines))
        steps = []
        for state_id, line in zip(part.visits, lines[first:last]):
            number, text = _STEP_LINE.match(line).groups()  # type: ignore[union-attr]
            steps.append({"number": int(number), "state": state_id, "location": program.state(state_id).location,
                          "text": text, "actions": actions[state_id]})
        parts.append({"recording": part.index, "kind": part.kind, "head": head,
                      "entry": [s.strip() for s in lines[:first]], "steps": steps,
                      "ending": [s.strip() for s in lines[last:]]})
    return parts


def verification_answer(report: VerificationReport, source: str, regions_checked: bool) -> dict[str, Any]:
    """``tabula verify --format json`` with the text the command prints beside it."""
    return {**report.as_json(source), "text": render_report(report, source, regions_checked=regions_checked)}


def program_events(program: Program) -> list[str]:
    """The event tokens the program listens for (``approach``, ``hear:"go home"``), in program order."""
    return list(dict.fromkeys(event_token(t.event) for t in program.transitions if t.event is not None))


def simulation_answer(program: Program, domain: Domain, events: Sequence[str], steps: int) -> dict[str, Any]:
    """``tabula simulate --format json`` for an event script, with the events the program knows and the
    choices open where the run stopped (the page's event buttons)."""
    if not isinstance(steps, int) or isinstance(steps, bool) or not 0 <= steps <= MAX_SIM_STEPS:
        raise InputError("steps", steps, f"the step limit is a whole number from 0 to {MAX_SIM_STEPS}")
    if not isinstance(events, (list, tuple)) or not all(isinstance(e, str) for e in events):
        raise InputError("events", events, "must be a list of event tokens (approach, hear:yes, -, to:STATE, #N)")
    tokens = parse_events(events)
    run = simulate(program, domain, tokens, steps)
    graph = StepGraph(program, domain)
    last = run.steps[-1]
    choices: list[str] = []
    if graph.is_last(last.position):
        choices = [event_token(graph.transition(i).event) for i in graph.guarded(last.state)]  # type: ignore[arg-type]
    return {**run.as_json(), "text": run.as_text(), "script": list(tokens), "events": program_events(program),
            "choices": choices}


def map_picture(case: Case, session: Session, fmt: str = "svg") -> str | bytes:
    """The case on its map with the synthesized steps (``tabula render``), from the session's results."""
    note, program = None, None
    try:
        program = session.program
    except InputError as exc:
        note = f"no program: {exc}"
    if session.failed is not None:
        note = failure_message(session.failed)
    recordings = tuple(RecordingResult(o.index, o.waypoints, o.result) for o in session.outcomes)
    results = CaseResults(world=session.world, recordings=recordings, program=program, note=note)
    return case_picture(case, session.bounds, results, fmt)


def export_program(program: Program, fmt: str) -> str | bytes:
    """The program in one of :data:`EXPORTS`: JSON, text, DOT, the original format, YASMIN XML, SVG or PNG."""
    writers = {"json": render_json, "text": render_text, "dot": render_dot, "legacy": render_legacy,
               "yasmin": render_yasmin}
    if fmt in writers:
        return writers[fmt](program)
    if fmt in ("svg", "png"):
        return program_picture(program, fmt)
    raise InputError("format", fmt, f"unknown export format; known: {', '.join(EXPORTS)}")

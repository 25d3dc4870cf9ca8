"""Rendering programs: JSON (round-trips), DOT, and a readable text form.

The JSON form is ``Program.model_dump(mode="json")`` with a ``format`` tag, documented in
``docs/program.md``; :func:`program_from_json` reads it back.
"""

from __future__ import annotations

import json

from tabula.model import ActionCall, GroundAction, Hole, Speech
from tabula.model.names import shown
from tabula.model.program import START, Program, ProgramState, RecordingPart

__all__ = [
    "PROGRAM_FORMAT", "describe_action", "describe_event", "render_json", "program_from_json", "render_dot",
    "render_text", "to_networkx", "marked", "state_actions",
]

PROGRAM_FORMAT = "tabula-program/1"


def describe_action(action: GroundAction | ActionCall) -> str:
    """``put(groceries, cabinets)``, ``say("hello")``."""
    args = [json.dumps(a.text) if isinstance(a, Speech) else "_" if isinstance(a, Hole) else shown(str(a))
            for a in action.args]  # type: ignore[union-attr]
    return f"{shown(action.action)}({', '.join(args)})"


def describe_event(event: ActionCall | None) -> str:
    """How an event reads on a transition: ``approach``, ``hear "yes"``, or "" for none."""
    if event is None:
        return ""
    if event.args and all(isinstance(a, Speech) for a in event.args):
        return "hear " + " ".join(json.dumps(a.text) for a in event.args)  # type: ignore[union-attr]
    name = shown(event.action.removeprefix("when_"))
    return name if not event.args else describe_action(event)


def to_networkx(program: Program):
    """The automaton as a networkx MultiDiGraph: nodes carry location/actions, edges their event."""
    import networkx as nx

    graph = nx.MultiDiGraph(domain=program.domain, initial=program.initial)
    for s in program.states:
        graph.add_node(s.id, location=s.location, actions=s.actions, recording=s.recording)
    for t in program.transitions:
        graph.add_edge(t.source, t.target, event=t.event)
    return graph


def render_json(program: Program) -> str:
    """Deterministic JSON of the program (sorted keys, two-space indent, trailing newline)."""
    data = {"format": PROGRAM_FORMAT, **program.model_dump(mode="json")}
    return json.dumps(data, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def program_from_json(text: str) -> Program:
    """Read a program written by :func:`render_json`."""
    from tabula.errors import CaseFormatError, InputError
    from tabula.model.load import parse_json_text

    data = parse_json_text(text, "program", "program")
    if not isinstance(data, dict) or data.get("format") != PROGRAM_FORMAT:
        raise CaseFormatError("format", data.get("format") if isinstance(data, dict) else None,
                              f"not a {PROGRAM_FORMAT} file")
    from pydantic import ValidationError

    try:
        return Program.model_validate({k: v for k, v in data.items() if k != "format"})
    except ValidationError as exc:
        first = exc.errors()[0]
        raise InputError(".".join(str(x) for x in first["loc"]), first.get("input"), first["msg"]) from None


def _dot_id(text: str) -> str:
    """A DOT quoted string (an id or a label) showing ``text`` literally: ``\\`` and ``"`` escaped, a line
    break as graphviz's ``\\n``, other control characters shown escaped (graphviz reads any output)."""
    return '"' + _escape_label(text) + '"'


def render_dot(program: Program) -> str:
    """Graphviz DOT: one box per visit (location, numbered actions), edges labelled with events."""
    lines = ["digraph program {", "  rankdir=LR;", '  node [shape=box, fontname="Helvetica"];',
             '  edge [fontname="Helvetica"];']
    stops = {s for part in program.recordings for s in part.stops}
    for s in program.states:
        if s.id == START:
            lines.append(f"  {_dot_id(s.id)} [shape=circle, label={_dot_id('start: ' + s.location)}];")
            continue
        if s.id in stops:
            lines.append(f"  {_dot_id(s.id)} [shape=octagon, label={_dot_id('stop: ' + s.location)}];")
            continue
        body = "\n".join([s.location, *(f"{i}. {describe_action(a)}" for i, a in enumerate(s.actions, 1))])
        lines.append(f"  {_dot_id(s.id)} [label={_dot_id(body)}];")
    everywhere = _heard_everywhere(program)
    for t in program.transitions:
        label = describe_event(t.event)
        if (t.target, t.event) in everywhere:
            label += " (anywhere in the main program)"
        attrs = f" [label={_dot_id(label)}]" if label else ""
        lines.append(f"  {_dot_id(t.source)} -> {_dot_id(t.target)}{attrs};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _escape_label(text: str) -> str:
    lines = text.split("\n")
    return "\\n".join(shown(line).replace("\\", "\\\\").replace('"', '\\"') for line in lines)


def _heard_everywhere(program: Program) -> set[tuple[str, ActionCall | None]]:
    """(first state, trigger) of the branches heard at every state of the main program."""
    return {(_first(p), p.trigger) for p in program.recordings if p.scope == "main"}  # type: ignore[misc]


def _first(part: RecordingPart) -> str | None:
    return part.visits[0] if part.visits else part.rejoins


def _heading(program: Program, part: RecordingPart) -> str:
    if part.kind == "main":
        head = "main program"
    elif part.scope == "main":
        head = f"branch {part.index}, heard at every state of the main program"
    else:
        head = f"branch {part.index} from {shown(program.state(part.source).location)}"
    return f"{head} (recording {part.index}: {json.dumps(part.utterance)})"


def _ending(program: Program, part: RecordingPart) -> str:
    """The last line of a recording: how it goes on after its last visit."""
    if part.loop_to:
        back = next((t for t in program.transitions if t.source == part.visits[-1] and t.target == part.loop_to), None)
        when = describe_event(back.event) if back is not None else ""
        place = shown(program.state(part.loop_to).location)
        return f"  then, on {when}: repeat from {place}" if when else f"  then repeat from {place}"
    target = part.rejoins or part.returns_to
    if target:
        return f"  then continue at {shown(program.state(target).location)} (recording {program.state(target).recording})"
    stops = set(part.stops)
    if part.visits and any(t.source == part.visits[-1] and t.target not in stops for t in program.transitions):
        return "  then wait for a branch below"
    return "  then stop"


def marked(text: str, mark: str | None) -> str:
    """``text`` followed by its mark when the step was not said: ``grab(groceries) (inferred)``."""
    return f"{text} ({mark})" if mark in ("inferred", "created") else text


def state_actions(state: ProgramState) -> str:
    """A state's actions with their marks, ``grab(toy) (inferred); put(toy, chest)``, or ``(nothing)``."""
    marks = state.marks or (None,) * len(state.actions)
    return "; ".join(marked(describe_action(a), m) for a, m in zip(state.actions, marks)) or "(nothing)"


def render_text(program: Program) -> str:
    """A readable listing: per recording, its visits with actions (each step not said marked ``(inferred)`` or
    ``(created)``, docs/program.md "Marks") and where each goes next; then each spoken constraint it keeps."""
    lines: list[str] = []
    for part in program.recordings:
        lines.append(_heading(program, part))
        first = _first(part)
        for t in program.transitions:
            if t.source == part.source and t.target == first:
                when = describe_event(t.event)
                lines.append(f"  {'on ' + when if when else 'then'}: go to {shown(program.state(t.target).location)}")
                break
        for n, state_id in enumerate(part.visits, 1):
            state = program.state(state_id)
            lines.append(f"  {n}. at {marked(shown(state.location), state.move_mark)}: {state_actions(state)}")
        for event in part.until:
            lines.append(f"  at any of these steps, on {describe_event(event)}: stop there")
        lines.append(_ending(program, part))
    lines += [f"keeps: {shown(c.property)} (said: {shown(json.dumps(c.text))})" for c in program.constraints]
    return "\n".join(lines) + "\n"

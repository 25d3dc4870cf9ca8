"""Rendering programs: JSON (round-trips), DOT, and a readable text form.

The JSON form is ``Program.model_dump(mode="json")`` with a ``format`` tag, documented in
``docs/program.md``; :func:`program_from_json` reads it back.
"""

from __future__ import annotations

import json

from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.names import shown
from tabula.model.program import START, Program

__all__ = [
    "PROGRAM_FORMAT", "describe_action", "describe_event", "render_json", "program_from_json", "render_dot",
    "render_text", "to_networkx",
]

PROGRAM_FORMAT = "tabula-program/1"


def describe_action(action: GroundAction | ActionCall) -> str:
    """``put(groceries, cabinets)``, ``say("hello")``."""
    args = [json.dumps(a.text) if isinstance(a, Speech) else shown(str(a)) for a in action.args]  # type: ignore[union-attr]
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
    for s in program.states:
        if s.id == START:
            lines.append(f"  {_dot_id(s.id)} [shape=circle, label={_dot_id('start: ' + s.location)}];")
            continue
        body = "\n".join([s.location, *(f"{i}. {describe_action(a)}" for i, a in enumerate(s.actions, 1))])
        lines.append(f"  {_dot_id(s.id)} [label={_dot_id(body)}];")
    for t in program.transitions:
        label = describe_event(t.event)
        attrs = f" [label={_dot_id(label)}]" if label else ""
        lines.append(f"  {_dot_id(t.source)} -> {_dot_id(t.target)}{attrs};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _escape_label(text: str) -> str:
    lines = text.split("\n")
    return "\\n".join(shown(line).replace("\\", "\\\\").replace('"', '\\"') for line in lines)


def render_text(program: Program) -> str:
    """A readable listing: per recording, its visits with actions and where each goes next."""
    names = {s.id: shown(s.location) for s in program.states}
    lines: list[str] = []
    for part in program.recordings:
        head = "main program" if part.kind == "main" else f"branch {part.index} from {names[part.source]}"
        lines.append(f"{head} (recording {part.index}: {json.dumps(part.utterance)})")
        for t in program.transitions:
            if t.source == part.source and (t.target in part.visits or t.target == part.rejoins):
                when = describe_event(t.event)
                lines.append(f"  {'on ' + when if when else 'then'}: go to {names[t.target]}")
                break
        for n, state_id in enumerate(part.visits, 1):
            state = program.state(state_id)
            acts = "; ".join(describe_action(a) for a in state.actions) or "(nothing)"
            lines.append(f"  {n}. at {shown(state.location)}: {acts}")
        if part.loop_to:
            lines.append(f"  then repeat from {names[part.loop_to]}")
        elif part.rejoins or part.returns_to:
            target = part.rejoins or part.returns_to
            lines.append(f"  then continue at {names[target]} (recording {program.state(target).recording})")
        elif part.visits and any(t.source == part.visits[-1] for t in program.transitions):
            lines.append("  then wait for a branch below")
        else:
            lines.append("  then stop")
    return "\n".join(lines) + "\n"

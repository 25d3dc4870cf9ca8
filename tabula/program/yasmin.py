"""Export a program as a YASMIN-style XML state machine (the layout ``yasmin_factory`` reads).

One ``<State>`` per program state, named by its id; the state's ``location`` and ``<Action>`` children say
what the robot does there (a robot stack implements them in the state class named by ``module``/``class``).
Each way out is an **outcome** of the state with a ``<Transition from="OUTCOME" to="TARGET"/>``:

* ``done`` — the unguarded way out (``done_2``, ... when there are several: a nondeterministic state);
* ``on_<event>`` — a guarded way out, e.g. ``on_approach``, ``on_hear_yes`` (the state waits for or
  reacts to the event);
* ``finished`` — a state with no unguarded way out may also end the machine: its ``finished`` outcome goes
  to the machine's final outcome ``finished``.

The root ``<StateMachine>`` lists its final outcomes (``finished``) and its ``start_state`` (the ``start``
state). Documented in ``docs/verify.md``.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from tabula.model import ActionCall, Speech
from tabula.model.names import shown
from tabula.model.program import Program
from tabula.program.simulate import event_token

__all__ = ["FINISHED", "render_yasmin", "outcome_names", "YASMIN_MODULE", "YASMIN_CLASS"]

FINISHED = "finished"
YASMIN_MODULE = "tabula_yasmin.states"
YASMIN_CLASS = "VisitState"


def _xml(text: str) -> str:
    """``text`` fit for an XML 1.0 attribute: characters XML forbids (most control characters, U+FFFE,
    U+FFFF, lone surrogates) and line breaks shown escaped (``\\x1b``); ElementTree escapes the rest."""
    return shown(text).replace("\ufffe", "\ufffd").replace("\uffff", "\ufffd")


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_") or "event"


def _event_outcome(event: ActionCall) -> str:
    return "on_" + _slug(event_token(event))


def outcome_names(program: Program) -> dict[int, str]:
    """Transition index -> the outcome name of its source state (unique within that state)."""
    names: dict[int, str] = {}
    for state in program.states:
        used: dict[str, int] = {}
        for i, t in enumerate(program.transitions):
            if t.source != state.id:
                continue
            base = "done" if t.event is None else _event_outcome(t.event)
            used[base] = used.get(base, 0) + 1
            names[i] = base if used[base] == 1 else f"{base}_{used[base]}"
    return names


def render_yasmin(program: Program) -> str:
    """The program as YASMIN-style XML (deterministic: states and transitions in program order)."""
    root = ET.Element("StateMachine", {"outcomes": FINISHED, "start_state": _xml(program.initial),
                                       "domain": _xml(program.domain)})
    names = outcome_names(program)
    for state in program.states:
        outs = [i for i, t in enumerate(program.transitions) if t.source == state.id]
        unguarded = [i for i in outs if program.transitions[i].event is None]
        outcomes = [names[i] for i in outs] + ([] if unguarded else [FINISHED])
        elem = ET.SubElement(root, "State", {
            "name": _xml(state.id), "type": "py", "module": YASMIN_MODULE, "class": YASMIN_CLASS,
            "location": _xml(state.location), "recording": str(state.recording), "outcomes": " ".join(outcomes),
        })
        for action in state.actions:
            attrs = {"name": _xml(action.action)}
            for n, arg in enumerate(action.args):
                attrs[f"arg{n}"] = _xml(arg.text if isinstance(arg, Speech) else arg)
                if isinstance(arg, Speech):
                    attrs[f"arg{n}_kind"] = "speech"
            ET.SubElement(elem, "Action", attrs)
        for i in outs:
            t = program.transitions[i]
            attrs = {"from": names[i], "to": _xml(t.target)}
            if t.event is not None:
                attrs["event"] = _xml(event_token(t.event))
            ET.SubElement(elem, "Transition", attrs)
        if not unguarded:
            ET.SubElement(elem, "Transition", {"from": FINISHED, "to": FINISHED})
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"

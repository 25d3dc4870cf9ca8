"""The YASMIN-style XML export: its structure matches the automaton, state by state and way out by way out."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from functools import lru_cache

import pytest

from conftest import REFERENCE_CASES
from reference_hints import REFERENCE_HINTS
from tabula.model import Speech
from tabula.model.load import load_case
from tabula.model.program import Program
from tabula.program.render import render_json
from tabula.program.simulate import event_token
from tabula.program.yasmin import FINISHED, YASMIN_CLASS, YASMIN_MODULE, render_yasmin
from tabula.session import Session


@lru_cache(maxsize=None)
def program_of(name: str) -> Program:
    path = next(p for p in REFERENCE_CASES if p.stem == name)
    return Session.from_case(load_case(path), hints=lambda u, d, w: REFERENCE_HINTS[u]).program


def programs():
    from test_verify import tidy_three_rooms

    yield from ((p.stem, program_of(p.stem)) for p in REFERENCE_CASES)
    yield "tidy three rooms", tidy_three_rooms().program


def check_structure(program: Program, xml: str) -> None:
    root = ET.fromstring(xml)
    assert root.tag == "StateMachine"
    assert root.get("outcomes") == FINISHED and root.get("start_state") == program.initial
    elements = root.findall("State")
    assert [e.get("name") for e in elements] == [s.id for s in program.states]
    for state, elem in zip(program.states, elements):
        assert (elem.get("type"), elem.get("module"), elem.get("class")) == ("py", YASMIN_MODULE, YASMIN_CLASS)
        assert elem.get("location") == state.location and elem.get("recording") == str(state.recording)
        actions = [(a.get("name"), [a.get(f"arg{i}") for i in range(len(state.actions[n].args))])
                   for n, a in enumerate(elem.findall("Action"))]
        assert actions == [(a.action, [x.text if isinstance(x, Speech) else x for x in a.args]) for a in state.actions]
        outs = program.outgoing(state.id)
        transitions = elem.findall("Transition")
        unguarded = [t for t in outs if t.event is None]
        expected = [(t.target, event_token(t.event) if t.event else None) for t in outs]
        if not unguarded:
            expected.append((FINISHED, None))
        assert [(t.get("to"), t.get("event")) for t in transitions] == expected
        outcomes = elem.get("outcomes").split()
        assert [t.get("from") for t in transitions] == outcomes  # one transition per outcome, in order
        assert len(set(outcomes)) == len(outcomes)
        for t, outcome in zip(outs, outcomes):
            assert outcome.startswith("done") if t.event is None else outcome.startswith("on_")
        targets = {s.id for s in program.states} | {FINISHED}
        assert all(t.get("to") in targets for t in transitions)


@pytest.mark.parametrize("name, program", list(programs()), ids=lambda x: x if isinstance(x, str) else "")
def test_yasmin_structure_matches_the_automaton(name, program):
    check_structure(program, render_yasmin(program))


def test_yasmin_outcome_names():
    root = ET.fromstring(render_yasmin(program_of("T10_groceries_extra_exit_condition")))
    groceries = next(e for e in root.findall("State") if e.get("name") == "r0v0")
    assert groceries.get("outcomes") == "done on_hear_exit"
    home = next(e for e in root.findall("State") if e.get("name") == "r1v0")
    assert home.get("outcomes") == "finished"
    from test_verify import tidy_three_rooms

    root = ET.fromstring(render_yasmin(tidy_three_rooms().program))
    bedroom = next(e for e in root.findall("State") if e.get("name") == "r0v0")
    assert bedroom.get("outcomes") == "done done_2 done_3"  # nondeterministic: three unguarded ways out


def test_yasmin_is_deterministic_and_escapes_speech():
    program = program_of("social_interaction_approach_error")
    xml = render_yasmin(program)
    assert xml == render_yasmin(program)
    say = ET.fromstring(xml).find("State[@name='r0v0']/Action[@name='say']")
    assert say.get("arg0") == "would you like me to escort you there" and say.get("arg0_kind") == "speech"


def test_cli_export_yasmin(run_cli, tmp_path):
    path = tmp_path / "t10.json"
    program = program_of("T10_groceries_extra_exit_condition")
    path.write_text(render_json(program), encoding="utf-8")
    out = tmp_path / "t10.xml"
    r = run_cli("verify", path, "--export-yasmin", out)
    assert r.code == 0, r.err
    check_structure(program, out.read_text(encoding="utf-8"))

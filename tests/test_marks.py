"""Marks: every step of a program is ``said``, ``inferred`` or ``created`` (docs/program.md, "Marks").

Computed once from the trace and its problem (tabula/synthesis/provenance.py), stored on the program's states,
shown in the text form, the JSON and the pictures' step panel; the original format (legacy) shows none.
"""

from __future__ import annotations

import json

import pytest
from conftest import EXAMPLES_DIR, REFERENCE, REPO

from tabula.errors import InputError
from tabula.model import ActionCall, Clause, CommandHint, Hints, Recording, Region, RegionSketch, SketchPoint, Speech, World
from tabula.model import WorldObject
from tabula.model.load import load_case, load_domain
from tabula.model.program import ProgramState
from tabula.program.render import program_from_json, render_json, render_text
from tabula.session import Session
from tabula.synthesis.provenance import VisitMarks, step_marks

GROCERIES = EXAMPLES_DIR / "groceries.json"
CASES = REPO / "tests" / "cases"


def _states(path) -> dict[str, tuple]:
    program = Session.from_case(load_case(path)).program
    return {s.id: (s.location, s.move_mark, s.marks) for s in program.states}


def test_groceries_text_marks_the_inferred_grab(run_cli):
    result = run_cli("synthesize", GROCERIES, "--no-feedback")
    assert result.out == [
        'main program (recording 0: "When I arrive, bring in the groceries.")',
        "  on approach: go to groceries",
        "  1. at groceries: grab(groceries) (inferred)",
        "  2. at cabinets: put(groceries, cabinets)",
        "  then, on approach: repeat from groceries",
    ]


def test_groceries_json_marks_every_step(run_cli):
    result = run_cli("synthesize", GROCERIES, "--format", "json", "--no-feedback")
    states = {s["id"]: s for s in json.loads("\n".join(result.out))["states"]}
    assert (states["start"]["move_mark"], states["start"]["marks"]) == (None, [])
    assert (states["r0v0"]["move_mark"], states["r0v0"]["marks"]) == ("said", ["inferred"]), "the sketch is said"
    assert (states["r0v1"]["move_mark"], states["r0v1"]["marks"]) == ("said", ["said"])


def test_marks_come_from_the_trace_and_the_problem():
    outcome = Session.from_case(load_case(GROCERIES)).outcomes[0]
    assert step_marks(outcome.problem, outcome.result.trace) == (
        VisitMarks("said", ("inferred",)), VisitMarks("said", ("said",)))


def test_a_move_nothing_sketched_is_inferred(run_cli, write_case):
    data = {"format": "tabula-case/1", "domain": "home", "recordings": [
                {"utterance": "Take the toy to the chest.", "sketch": ["home base", "bedroom"]}],
            "world": {"regions": ["home base", {"name": "bedroom", "objects": ["toy"]},
                                  {"name": "living room", "objects": ["chest"]}]}}
    result = run_cli("synthesize", write_case(data), "--no-feedback")
    assert result.out[2:4] == ["  1. at toy: grab(toy) (inferred)", "  2. at chest (inferred): put(toy, chest)"]


def test_a_step_that_creates_an_object_is_created():
    states = _states(EXAMPLES_DIR / "tidy.json")
    assert states["r0v0"] == ("bedroom", "said", ("created",)), "grab(toy) creates the toy in the bedroom"
    assert states["r0v3"] == ("chest", "said", ("said",))


def test_a_move_that_creates_a_place_is_created_though_it_was_said(run_cli):
    result = run_cli("synthesize", CASES / "hallway_created.json", "--no-feedback")
    assert result.out[2:4] == ["  1. at garage: (nothing)", "  2. at hallway (created): (nothing)"]
    assert _states(CASES / "hallway_created.json")["r0v1"] == ("hallway", "created", ())


def test_a_move_covering_an_entity_the_utterance_names_is_said():
    world = World(regions=(Region(name="kitchen"), Region(name="living room", objects=(WorldObject(name="person"),))))
    say = ActionCall(action="say", args=(Speech(text="hi"),))
    hints = Hints(clauses=(Clause(kind="command", text="say hi to the person", commands=(
        CommandHint(alternatives=(say,)),), detached=("person",)),))
    session = Session(load_domain("home"), world, hints=lambda *_: hints)
    sketch = RegionSketch(points=(SketchPoint(region="kitchen"), SketchPoint(region="kitchen")))
    session.add_recording(Recording(utterance="say hi to the person", sketch=sketch))
    marks = [(s.location, s.move_mark, s.marks) for s in session.program.states[1:]]
    assert marks == [("kitchen", "said", ("said",)), ("person", "said", ())], "person is no waypoint, but named"


def test_replays_count_for_the_step_they_repeat():
    states = _states(CASES / "hello_forever.json")
    assert states["r0v0"] == ("kitchen", "said", ("said",)), "the second 'Say hello.' is the replay"


def test_legacy_output_shows_no_marks(run_cli):
    for name in ("T1_groceries", "T25_tidy_one_room", "T31_simple_story"):
        result = run_cli("synthesize", REFERENCE / "cases" / f"{name}.json", "--format", "legacy")
        golden = (REPO / "tests" / "golden" / "reference" / f"{name}.txt").read_text()
        assert "\n".join(result.out) + "\n" == golden


def test_marks_round_trip_and_old_program_files_still_read():
    program = Session.from_case(load_case(GROCERIES)).program
    text = render_json(program)
    assert program_from_json(text) == program
    data = json.loads(text)
    for state in data["states"]:
        del state["marks"], state["move_mark"]
    old = program_from_json(json.dumps(data))
    assert all(s.marks == () and s.move_mark is None for s in old.states)
    assert "(inferred)" not in render_text(old) and "grab(groceries)" in render_text(old)


def test_one_mark_per_action():
    with pytest.raises(InputError, match="one mark per action") as info:
        ProgramState(id="a", location="kitchen", recording=0, marks=("said",))
    assert info.value.field == "marks"
    with pytest.raises(ValueError):
        ProgramState(id="a", location="kitchen", recording=0, move_mark="guessed")


def test_the_picture_panel_shows_the_marks(run_cli, tmp_path):
    for name, wanted in (("groceries", "at groceries (in garage): grab(groceries) (inferred)"),
                         ("tidy", "at bedroom: grab(toy) (created)")):
        out = tmp_path / f"{name}.svg"
        assert run_cli("render", EXAMPLES_DIR / f"{name}.json", "-o", out).code == 0
        assert wanted in out.read_text()

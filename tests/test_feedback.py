"""Feedback: guessed holes, created objects, nondeterministic branches, minimal conflicts; and the CLI."""

from __future__ import annotations

import dataclasses
import json
from functools import lru_cache

import pytest

from conftest import EXAMPLES, REFERENCE_CASES, REPO
from reference_hints import REFERENCE_HINTS
from tabula.model import Clause, CommandHint, ActionCall, Hints, Speech
from tabula.model.load import load_case, load_domain, parse_case
from tabula.session import Session
from tabula.synthesis.backends.astar import AStarBackend
from tabula.feedback import conflict, creations, feedback, guesses, minimal_conflict, sketch_tails, synthesis_warnings
from tabula.synthesis.result import Status


def reference_hints(utterance, domain, world):
    return REFERENCE_HINTS[utterance]


@lru_cache(maxsize=None)
def session(name: str) -> Session:
    path = next(p for p in REFERENCE_CASES if p.stem == name)
    return Session.from_case(load_case(path), hints=reference_hints)


def test_the_papers_guessed_groceries():
    [guess] = guesses(session("groceries_conditional_error").outcomes[0])
    assert guess.kind == "guess" and guess.recording == 0
    assert guess.details == ("groceries_cold", "groceries", "toy")  # the chosen one first, then catalog order
    assert "the item was guessed: groceries_cold was chosen among equally cheap groceries_cold, groceries, toy" \
        in guess.message


def test_guessed_candidates_really_cost_the_same():
    outcome = session("groceries_conditional_error").outcomes[0]
    problem = outcome.problem
    alt = problem.hints[0].alternatives[0]
    costs = {}
    for item in outcome.problem.domain.entities_of("grabbable"):
        pinned = alt.model_copy(update={"args": (item, alt.args[1])})
        result = AStarBackend().solve(dataclasses.replace(problem, hints=(CommandHint(alternatives=(pinned,)),)))
        costs[item] = result.cost.total
    assert costs == {"groceries_cold": 3, "groceries": 3, "toy": 3}


def test_a_named_or_clearly_best_hole_is_not_a_guess():
    assert guesses(session("T1_groceries").outcomes[0]) == []  # cabinets: the only container in the sketch
    assert guesses(session("T15_simple_hello").outcomes[0]) == []  # no hole


def test_created_objects_are_reported():
    assert [w.details for w in creations(session("T25_tidy_one_room").outcomes[0])] == [("toy", "bedroom"),
                                                                                        ("chest", "living room")]
    [w] = creations(session("groceries_conditional_error").outcomes[0])
    assert w.message == ("recording 0: creates 'groceries_cold' at 'garage': the world has no 'groceries_cold' there "
                         "(add it to the world, or say where it is)")
    assert creations(session("T1_groceries").outcomes[0]) == []


def test_feedback_of_a_session_lists_everything_in_order():
    kinds = [(w.kind, w.details) for w in feedback(session("T25_tidy_one_room"))]
    assert kinds == [("created", ("toy", "bedroom")), ("created", ("chest", "living room"))]


def test_nondeterministic_branches_are_reported():
    from test_verify import tidy_three_rooms

    warnings = [w for w in feedback(tidy_three_rooms()) if w.kind == "nondeterminism"]
    assert len(warnings) == 1 and warnings[0].details == ("r0v0",)
    assert "3 ways out without an event" in warnings[0].message


# ---------------------------------------------------------------- conflicts

PARK_DOMAIN_ACTION = {"name": "park", "types": ["command"], "params": [{"name": "place", "category": "location"}],
                      "preconditions": {"currLocation": {"param": "place"}}, "postconditions": {"canTravel": False},
                      "lemmas": ["park"]}


@pytest.fixture
def park_case(tmp_path):
    """Parking in the garage stops the robot, yet the sketch goes on to the kitchen: no trace exists."""
    domain = json.loads((REPO / "domains" / "home.json").read_text(encoding="utf-8"))
    domain["name"] = "parking"
    domain["actions"].append(PARK_DOMAIN_ACTION)
    (tmp_path / "parking.json").write_text(json.dumps(domain), encoding="utf-8")
    case = {"format": "tabula-case/1", "domain": "parking.json",
            "world": {"regions": ["home base", "garage", {"name": "kitchen", "objects": ["cabinets"]}]},
            "recordings": [{"utterance": "park in the garage", "sketch": ["home base", "garage", "kitchen"]}]}
    path = tmp_path / "park.json"
    path.write_text(json.dumps(case), encoding="utf-8")
    return path


def park_hints(utterance, domain, world):
    call = ActionCall(action="park", args=("garage",))
    return Hints(clauses=(Clause(text=utterance, kind="command", commands=(CommandHint(alternatives=(call,)),)),))


def test_minimal_conflict_of_three_requirements(park_case):
    s = Session.from_case(load_case(park_case), hints=park_hints)
    outcome = s.failed
    assert outcome is not None and outcome.result.status is Status.infeasible
    found = minimal_conflict(outcome.problem)
    assert found.minimal
    assert [(r.kind, r.index) for r in found.requirements] == [("waypoint", 0), ("waypoint", 1), ("command", 0)]
    # minimal: without any one of them, a program exists
    from tabula.feedback import _restrict, _requirements

    everything = _requirements(outcome.problem)
    for dropped in everything:
        rest = [r for r in everything if r != dropped]
        assert AStarBackend().solve(_restrict(outcome.problem, rest)).ok
    [w] = conflict(outcome)
    assert w.kind == "conflict" and w.message == (
        "recording 0: these 3 requirements cannot all hold together: visiting 'garage' (waypoint 1 of the sketch); "
        "visiting 'kitchen' (waypoint 2 of the sketch); doing park(garage) (command 1 of the utterance); dropping any "
        "one of them makes a program possible")


def test_a_single_impossible_requirement():
    case = {"format": "tabula-case/1", "domain": "home",
            "world": {"regions": ["home base", {"name": "kitchen", "objects": ["cabinets"]}, "garage"]},
            "recordings": [{"utterance": "tell the story of Cinderella", "sketch": ["home base", "kitchen", "garage"]}]}
    s = Session.from_case(parse_case(case), hints=reference_hints)
    [w] = feedback(s)
    assert w.kind == "conflict" and w.details == ("doing tell(Cinderella) (command 1 of the utterance)",)
    assert w.message.startswith("recording 0: this requirement cannot be met: doing tell(Cinderella)")


def test_feasible_recordings_have_no_conflict():
    assert minimal_conflict(session("T1_groceries").outcomes[0].problem) is None
    assert conflict(session("T1_groceries").outcomes[0]) == []


TAIL_CASE = {"format": "tabula-case/1", "domain": "home",
             "world": {"regions": ["home base", "kitchen", "garage", "bedroom"]},
             "recordings": [{"utterance": "", "sketch": ["home base", "kitchen", "garage", "kitchen", "bedroom"]}]}


def test_a_sketch_going_on_after_its_loop_is_reported_apart_from_feedback():
    s = Session.from_case(parse_case(TAIL_CASE), hints=lambda u, d, w: Hints(clauses=()))
    [w] = sketch_tails(s)
    assert w.kind == "tail" and w.recording == 0 and w.details == ("bedroom",)
    assert w.message == ("recording 0: the sketch goes on after its loop closes; bedroom not synthesized "
                         "(record them as a branch)")
    assert all(f.kind != "tail" for f in feedback(s))
    assert sketch_tails(session("T1_groceries")) == ()


# ---------------------------------------------------------------- CLI


def test_cli_synthesize_warns_of_a_sketch_tail_and_no_feedback_silences_it(run_cli, tmp_path):
    path = tmp_path / "tail.json"
    path.write_text(json.dumps(TAIL_CASE))
    r = run_cli("synthesize", path)
    assert r.code == 0 and r.err == [
        "tabula synthesize: warning: recording 0: the sketch goes on after its loop closes; bedroom not synthesized "
        "(record them as a branch)"]
    quiet = run_cli("synthesize", path, "--no-feedback")
    assert quiet.code == 0 and quiet.err == [] and quiet.out == r.out


def test_cli_synthesize_prints_warnings_and_keeps_stdout(run_cli):
    path = next(p for p in REFERENCE_CASES if p.stem == "T25_tidy_one_room")
    with_feedback = run_cli("synthesize", path)
    without = run_cli("synthesize", path, "--no-feedback")
    assert with_feedback.code == without.code == 0
    assert with_feedback.out == without.out and without.err == []
    assert with_feedback.err == [
        "tabula synthesize: warning: recording 0: creates 'toy' at 'bedroom': the world has no 'toy' there "
        "(add it to the world, or say where it is)",
        "tabula synthesize: warning: recording 0: creates 'chest' at 'living room': the world has no 'chest' there "
        "(add it to the world, or say where it is)",
    ]


def test_cli_synthesize_reports_the_guess(run_cli):
    path = next(p for p in REFERENCE_CASES if p.stem == "groceries_conditional_error")
    r = run_cli("synthesize", path)
    assert r.code == 0
    assert any(line.startswith("tabula synthesize: warning: recording 0: command 1 put(_, _): the item was guessed: "
                               "groceries_cold was chosen among equally cheap groceries_cold, groceries, toy")
               for line in r.err), r.err


def test_cli_synthesize_infeasible_prints_the_conflict_and_exits_1(run_cli, park_case):
    r = run_cli("synthesize", park_case)
    assert r.code == 1 and r.out == []
    assert r.err[0].startswith("tabula synthesize: warning: recording 0: these 3 requirements cannot all hold together")
    assert r.err[-1].startswith("tabula synthesize: recording 0 has no admissible trace: ")


def test_cli_synthesize_example_tidy(run_cli):
    path = next(p for p in EXAMPLES if p.stem == "tidy")
    r = run_cli("synthesize", path)
    assert r.code == 0, r.err
    assert "tabula synthesize: warning: recording 0: creates 'toy' at 'bedroom': the world has no 'toy' there " \
           "(add it to the world, or say where it is)" in r.err


# ---------------------------------------------------------------- issue 11 warnings


def test_ruled_out_rejoins_and_programs_ending_in_hand_are_reported():
    s = Session.from_case(load_case(REPO / "tests" / "cases" / "badge_rejoin.json"))
    kinds = [(w.kind, w.recording) for w in feedback(s) if w.kind in ("ruled-out", "holding")]
    assert kinds == [("ruled-out", 1), ("holding", 1)]
    [held] = [w for w in feedback(s) if w.kind == "holding"]
    assert held.details == ("r1v1", "visitor badge")


def test_openers_read_other_than_literally_are_reported():
    from tabula.model import Recording, Region, RegionSketch, SketchPoint, World

    stop = ActionCall(action="say", args=(Speech(text="stop"),))
    hints = Hints(clauses=(Clause(text="unless I say stop", kind="event", trigger=stop, opener="unless"),
                           Clause(text="say hello", kind="command",
                                  commands=(CommandHint(alternatives=(ActionCall(action="say", args=(Speech(text="hello"),)),)),))))
    s = Session(load_domain("home"), World(regions=(Region(name="home base"), Region(name="kitchen"))),
                hints=lambda u, d, w: hints)
    s.add_recording(Recording(utterance="x", sketch=RegionSketch(points=(SketchPoint(region="home base"),
                                                                         SketchPoint(region="kitchen")))))
    [w] = [w for w in synthesis_warnings(s) if w.kind == "opener"]  # event words: reported even with --no-feedback
    assert w.message.startswith("recording 0: 'unless I say stop' is read as 'until'")

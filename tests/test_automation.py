"""The automation knob, ``--insert strict|default|liberal`` and ``Session(insert=...)`` (docs/language.md,
"Adjustable automation"): how much synthesis may insert that the utterance does not name.

tests/cases/insert_knob.json makes empty visits dear (5) and actions cheap (1), so each level fills the visit to
the person differently: liberal with a story nobody asked for, default with a put-down that creates a countertop,
strict not at all.
"""

from __future__ import annotations

import pytest
from conftest import EXAMPLES_DIR, REPO

from tabula.errors import InputError
from tabula.feedback import inferred_steps, synthesis_warnings
from tabula.model import ActionCall, Clause, CommandHint, Hints, Region, World, WorldObject
from tabula.model.load import load_case, load_domain
from tabula.session import Session
from tabula.sketch import waypoints_from_regions
from tabula.synthesis import build_problem, evaluate
from tabula.synthesis.automation import needed, restrict

KNOB = REPO / "tests" / "cases" / "insert_knob.json"
GROCERIES = EXAMPLES_DIR / "groceries.json"
HOME = load_domain("home")
STEP_2 = {
    "liberal": "  2. at person: tell(Three Little Pigs) (inferred)",
    "default": "  2. at living room: put(toy, countertop) (created)",
    "strict": "  2. at living room: (nothing)",
}


@pytest.mark.parametrize("level", sorted(STEP_2))
def test_the_three_levels_differ(level, run_cli):
    result = run_cli("synthesize", KNOB, "--insert", level, "--no-feedback", "--stats")
    assert result.code == 0, result.err
    assert result.out[2:4] == ["  1. at toy: grab(toy)", STEP_2[level]]
    cost = {"liberal": 2, "default": 3, "strict": 6}[level]
    assert f"optimal, cost {cost}," in result.err[0]


def test_default_is_the_default(run_cli):
    assert run_cli("synthesize", KNOB, "--no-feedback").out == run_cli(
        "synthesize", KNOB, "--insert", "default", "--no-feedback").out


@pytest.mark.parametrize("backend", ["astar", "cpsat", "z3"])
def test_every_backend_agrees_at_every_level(backend):
    for level, cost in (("liberal", 2), ("default", 3), ("strict", 6)):
        outcome = Session.from_case(load_case(KNOB), backend=backend, insert=level).outcomes[0]
        assert outcome.result.cost.total == cost
        assert evaluate(outcome.problem, outcome.result.trace).admissible


def test_strict_reports_every_inferred_step(run_cli):
    strict = run_cli("synthesize", GROCERIES, "--insert", "strict", "--no-feedback")
    assert strict.code == 0
    assert strict.err == ["tabula synthesize: warning: recording 0: step 1: grab(groceries) at groceries was inferred "
                          "(nothing said names it)"]
    assert run_cli("synthesize", GROCERIES, "--no-feedback").err == [], "default marks the step but does not warn"


def test_strict_reports_an_inferred_move(write_case):
    data = {"format": "tabula-case/1", "domain": "home", "recordings": [
                {"utterance": "Take the toy to the chest.", "sketch": ["home base", "bedroom"]}],
            "world": {"regions": ["home base", {"name": "bedroom", "objects": ["toy"]},
                                  {"name": "living room", "objects": ["chest"]}]}}
    session = Session.from_case(load_case(write_case(data)), insert="strict")
    assert [w.message for w in inferred_steps(session)] == [
        "recording 0: step 1: grab(toy) at toy was inferred (nothing said names it)",
        "recording 0: step 2: the move to chest was inferred (neither said nor sketched)"]
    kinds = [w.kind for w in synthesis_warnings(session, with_feedback=False)]
    assert kinds == ["inferred", "inferred"]


def test_strict_warns_about_nothing_in_the_knob_case():
    session = Session.from_case(load_case(KNOB), insert="strict")
    assert inferred_steps(session) == (), "every step there is said: the toy, its waypoint, the living room"


def test_a_session_checks_its_insert_level():
    with pytest.raises(InputError) as info:
        Session(HOME, World(regions=(Region(name="home base"),)), insert="eager")
    assert (info.value.field, info.value.value) == ("insert", "eager")
    assert "strict, default, liberal" in info.value.message


def test_the_cli_refuses_an_unknown_level(run_cli):
    with pytest.raises(SystemExit) as info:
        run_cli("synthesize", KNOB, "--insert", "eager")
    assert info.value.code == 2


# ---------------------------------------------------------------- the candidates of each level


WORLD = World(regions=(Region(name="home base"), Region(name="bedroom", objects=(
    WorldObject(name="toy"), WorldObject(name="groceries"))), Region(name="living room", objects=(WorldObject(name="person"),))))


def _problem(*calls: ActionCall, insert: str = "liberal"):
    hints = Hints(clauses=(Clause(kind="command", text="...", commands=tuple(
        CommandHint(alternatives=(c,)) for c in calls)),))
    return build_problem(HOME, WORLD, waypoints_from_regions(("home base", "bedroom")), hints, insert=insert)


def _names(problem) -> list[str]:
    return [str(g.action) for g in problem.non_moves]


def test_build_problem_is_liberal_unless_told():
    grab = ActionCall(action="grab", args=("toy",))
    assert _names(_problem(grab)) == _names(_problem(grab, insert="liberal"))
    assert "tell(Hamlet)" in _names(_problem(grab))


def test_default_drops_what_matters_to_nothing():
    names = _names(_problem(ActionCall(action="grab", args=("toy",)), insert="default"))
    assert not any(n.startswith("tell(") for n in names), "a story achieves no precondition"
    assert "put(toy, chest)" in names, "a put-down empties the hand a pick-up needs (delete-relaxed)"


def test_strict_keeps_only_what_a_said_step_needs():
    alone = _problem(ActionCall(action="grab", args=("toy",)), insert="strict")
    assert _names(alone) == ["grab(toy)"], "nothing else fills the hand, so no put-down is needed"
    both = _problem(ActionCall(action="grab", args=("toy",)), ActionCall(action="grab", args=("groceries",)),
                    insert="strict")
    names = _names(both)
    assert {"grab(toy)", "grab(groceries)", "put(toy, chest)", "put(groceries, chest)"} <= set(names)
    assert not any("groceries_cold" in n for n in names), "no put-down of what the robot never holds"
    put = _problem(ActionCall(action="put", args=("toy", "chest")), insert="strict")
    assert _names(put) == ["grab(toy)", "put(toy, chest)"], "the pick-up a put-down needs"


def test_moves_are_always_allowed_and_candidates_are_reindexed():
    liberal = _problem(ActionCall(action="grab", args=("toy",)))
    strict = restrict(liberal, "strict")
    assert [g.action for g in strict.moves] == [g.action for g in liberal.moves]
    assert [g.index for g in strict.candidates] == list(range(len(strict.candidates)))
    assert len(needed(liberal)) == len(strict.candidates)


def test_strict_takes_an_unknown_hand_into_account():
    """A branch that starts with something in hand must put it down before a pick-up."""
    hints = Hints(clauses=(Clause(kind="command", text="grab the toy", commands=(
        CommandHint(alternatives=(ActionCall(action="grab", args=("toy",)),)),)),))
    start = {v.name: v.initial for v in HOME.state} | {"currLocation": "home base", "carryingItem": "groceries"}
    problem = build_problem(HOME, WORLD, waypoints_from_regions(("home base", "bedroom")), hints,
                            start_state=start, insert="strict")
    assert {"grab(toy)", "put(groceries, chest)"} <= set(_names(problem))
    assert not any(n.startswith("put(toy") for n in _names(problem))

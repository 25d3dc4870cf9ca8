"""Simulation: the action stream on an event script, decision points, step limits, and reproducing
every counterexample ``verify`` returns."""

from __future__ import annotations

import json
import random
from functools import lru_cache

import pytest

from conftest import REFERENCE_CASES
from reference_hints import REFERENCE_HINTS
from tabula.audit import verify_session
from tabula.errors import InputError
from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.load import load_case, load_domain
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition
from tabula.program.render import render_json
from tabula.program.simulate import parse_events, simulate, token_key
from tabula.session import Session
from tabula.verify import verify_program


@lru_cache(maxsize=None)
def session(name: str) -> Session:
    path = next(p for p in REFERENCE_CASES if p.stem == name)
    return Session.from_case(load_case(path), hints=lambda u, d, w: REFERENCE_HINTS[u])


@lru_cache(maxsize=None)
def home():
    return load_domain("home")


def run(name: str, events=(), steps=50):
    s = session(name)
    return simulate(s.program, s.domain, events, steps)


def test_action_stream_of_the_groceries_loop():
    # the loop waits for the next arrival at the top of every round (docs/synthesis.md, "Program assembly")
    sim = run("T8_groceries_conditional", ["approach"] * 3, steps=9)
    assert sim.actions == ("moveTo(groceries)", "grab(groceries)", "moveTo(cabinets)", "put(groceries, cabinets)") * 2 \
        + ("moveTo(groceries)",)
    assert sim.steps[1].event == "approach" and sim.steps[2].event is None and sim.steps[5].event == "approach"
    assert [s.robot["carryingItem"] for s in sim.steps[1:5]] == ["", "groceries", "groceries", ""]
    assert sim.end == "limit" and sim.message == "stopped after 9 steps (the step limit)"
    once = run("T8_groceries_conditional", ["approach"])
    assert len(once.actions) == 4 and once.end == "waiting" and once.message == "waiting at cabinets for approach"


def test_default_step_limit_is_50():
    sim = run("T1_groceries")
    assert len(sim.steps) == 51 and sim.end == "limit"


def test_waiting_for_an_event_that_never_comes():
    sim = run("T8_groceries_conditional")
    assert [s.action for s in sim.steps] == ["start"]
    assert sim.end == "waiting" and sim.message == "waiting at home base for approach"


def test_a_finished_program_is_done():
    sim = run("T31_simple_story")
    assert sim.actions == ("moveTo(person)", "tell(Cinderella)")
    assert sim.end == "done"


def test_events_are_read_at_choice_points_only():
    # T10: the robot loops groceries -> cabinets; at the groceries it may hear "exit"
    sim = run("T10_groceries_extra_exit_condition", ["-", 'hear "EXIT"'])
    assert sim.actions == ("moveTo(groceries)", "grab(groceries)", "moveTo(cabinets)", "put(groceries, cabinets)",
                           "moveTo(groceries)", "grab(groceries)", "moveTo(home base)")
    assert sim.steps[-1].event == "hear:exit" and sim.end == "done"


def test_unawaited_events_are_ignored_with_a_note():
    sim = run("T10_groceries_extra_exit_condition", ["approach", "hear:exit"], steps=5)
    assert sim.actions[-1] == "moveTo(home base)"
    assert any("ignored event 'approach'" in n for s in sim.steps for n in s.notes)


def test_to_state_picks_a_nondeterministic_branch():
    states = (ProgramState(id=START, location="home base", recording=-1),
              ProgramState(id="a", location="kitchen", recording=0), ProgramState(id="b", location="garage", recording=1))
    prog = Program(domain="home", states=states,
                   transitions=(Transition(source=START, target="a"), Transition(source=START, target="b")),
                   recordings=(RecordingPart(index=0, kind="main", start="home base", source=START, visits=("a",)),
                               RecordingPart(index=1, kind="branch", start="home base", source=START, visits=("b",))))
    assert simulate(prog, home()).actions == ("moveTo(kitchen)",)
    assert simulate(prog, home(), ["to:b"]).actions == ("moveTo(garage)",)
    assert simulate(prog, home(), ["#2"]).actions == ("moveTo(garage)",)


def test_broken_preconditions_are_marked():
    prog = Program(domain="home",
                   states=(ProgramState(id=START, location="home base", recording=-1),
                           ProgramState(id="a", location="kitchen", recording=0,
                                        actions=(GroundAction(action="put", args=("toy", "cabinets")),))),
                   transitions=(Transition(source=START, target="a"),),
                   recordings=(RecordingPart(index=0, kind="main", start="home base", source=START, visits=("a",)),))
    sim = simulate(prog, home())
    assert sim.steps[2].failed == ('carryingItem = toy (it is "")',)
    assert sim.failed and '      !! precondition fails: carryingItem = toy (it is "")' in sim.as_text().splitlines()


def test_parse_events():
    assert parse_events(["approach,hear:yes", ' hear:"a, b" ,, -']) == ("approach", "hear:yes", 'hear:"a, b"', "-")


def test_token_key_is_the_form_events_match_in():
    assert token_key('hear "Yes  Please"') == token_key("HEAR:yes please") == "hear:yes please"
    assert token_key(" when_approach ") == token_key("approach") == "approach"
    assert token_key("say 'go home'") == "hear:go home" and token_key("receive:toy") == "receive:toy"


def test_a_simulation_prints_itself():
    sim = run("T8_groceries_conditional", ["approach", "hear:nothing"], steps=2)
    assert not sim.failed
    text = sim.as_text().splitlines()
    assert text[0].split() == ["step", "action", "event", "at", "robot", "state", "after", "the", "step"]
    assert text[2].split()[:4] == ["1", "moveTo(groceries)", "approach", "groceries"]
    assert text[-2:] == ["end: stopped after 2 steps (the step limit)", "unused events: hear:nothing"]
    data = sim.as_json()
    assert list(data) == ["steps", "end", "message", "actions", "unused_events"]
    assert data["actions"] == list(sim.actions) and data["unused_events"] == ["hear:nothing"]


def test_negative_step_limit_is_bad_input():
    with pytest.raises(InputError, match="steps"):
        run("T1_groceries", steps=-1)


# ---------------------------------------------------------------- counterexamples reproduce

COUNTEREXAMPLES = [
    ("T10_groceries_extra_exit_condition", "always (at(home base) -> !carrying)"),
    ("T10_groceries_extra_exit_condition", "eventually moveTo(home base)"),
    ("T10_groceries_extra_exit_condition", "always !event(hear:exit)"),
    ("T8_groceries_conditional", "eventually put"),
    ("T8_groceries_conditional", "eventually event(approach) -> always !grab"),
    ("T1_groceries", "always (grab -> next next moveTo(_))"),
    ("T24_store_two_recordings", "always (say -> next !moveTo(_))"),
    ("social_interaction_approach_error", "always !at(bar)"),
    ("T25_tidy_one_room", "eventually always carrying"),
]


def reproduce(program, domain, cx):
    sim = simulate(program, domain, cx.events, cx.sim_steps)
    expected = [(s.position.describe(), s.position.state, s.robot) for s in cx.unrolled() if s.position.kind != "wait"]
    got = [(s.action, s.state, tuple(s.robot.values())) for s in sim.steps]
    return sim, expected, got


@pytest.mark.parametrize("name, text", COUNTEREXAMPLES)
def test_counterexamples_reproduce_in_simulate(name, text):
    s = session(name)
    [result] = verify_session(s, [text]).properties
    assert not result.holds
    cx = result.counterexample
    sim, expected, got = reproduce(s.program, s.domain, cx)
    assert got == expected
    assert sim.end == ("waiting" if cx.steps[-1].position.kind == "wait" and s.program.outgoing(cx.steps[-1].position.state)
                       else "done" if cx.steps[-1].position.kind == "wait" else "limit")


def test_the_failing_step_of_an_invariant_appears():
    s = session("T10_groceries_extra_exit_condition")
    [result] = verify_session(s, ["always (at(home base) -> !carrying)"]).properties
    sim = simulate(s.program, s.domain, result.counterexample.events, result.counterexample.sim_steps)
    # the step that breaks it: moving home (on "exit") while still carrying the groceries
    failing = [st for st in sim.steps if st.action == "moveTo(home base)"]
    assert failing and failing[0].event == "hear:exit"
    before = sim.steps[failing[0].index - 1]
    assert before.robot["carryingItem"] == "groceries"


def test_safety_violations_reproduce_in_simulate():
    from test_verify import unsafe_tidy_program

    program = unsafe_tidy_program()
    report = verify_program(program, home())
    assert report.safety.violations
    for v in report.safety.violations:
        sim = simulate(program, home(), v.events, len(v.path) - 1)
        assert [st.action for st in sim.steps] == [p.position.describe() for p in v.path]
        assert sim.steps[-1].failed == v.failed


def _random_program(rng: random.Random) -> Program:
    events = [None, None, ActionCall(action="when_approach"), ActionCall(action="say", args=(Speech(text="yes"),))]
    acts = [GroundAction(action="grab", args=("groceries",)), GroundAction(action="put", args=("groceries", "cabinets")),
            GroundAction(action="say", args=(Speech(text="hi"),))]
    n = rng.randint(1, 4)
    states = [ProgramState(id=START, location="home base", recording=-1)]
    states += [ProgramState(id=f"s{i}", location=rng.choice(["kitchen", "garage", "cabinets"]),
                            actions=tuple(rng.choice(acts) for _ in range(rng.randint(0, 2))), recording=0)
               for i in range(n)]
    ids = [s.id for s in states]
    trans = [Transition(source=START, target="s0", event=rng.choice(events))]
    trans += [Transition(source=rng.choice(ids), target=rng.choice(ids[1:]), event=rng.choice(events))
              for _ in range(rng.randint(1, 5))]
    part = RecordingPart(index=0, kind="main", start="home base", source=START, visits=tuple(ids[1:]))
    return Program(domain="home", states=tuple(states), transitions=tuple(trans), recordings=(part,))


def test_counterexamples_of_random_programs_reproduce():
    rng = random.Random(11)
    texts = ["always !put", "eventually waiting", "always eventually grab", "always (grab -> next carrying)",
             "eventually event(hear:yes)", "always (carrying -> eventually put)", "!say until put"]
    checked = 0
    for _ in range(40):
        prog = _random_program(rng)
        report = verify_program(prog, home(), texts)
        for r in report.properties:
            if r.holds:
                continue
            sim, expected, got = reproduce(prog, home(), r.counterexample)
            assert got == expected, (prog, r.property.text)
            checked += 1
    assert checked > 50


# ---------------------------------------------------------------- CLI


@pytest.fixture
def program_file(tmp_path):
    def write(name):
        path = tmp_path / f"{name}.json"
        path.write_text(render_json(session(name).program), encoding="utf-8")
        return path

    return write


def test_cli_simulate_text(run_cli, program_file):
    r = run_cli("simulate", program_file("T8_groceries_conditional"), "--events", "approach", "--steps", "3")
    assert r.code == 0
    assert r.out[0].split() == ["step", "action", "event", "at", "robot", "state", "after", "the", "step"]
    assert r.out[2].split()[:4] == ["1", "moveTo(groceries)", "approach", "groceries"]
    assert "carryingItem=groceries" in r.out[3]
    assert r.out[-1] == "end: stopped after 3 steps (the step limit)"


def test_cli_simulate_json(run_cli, program_file):
    r = run_cli("simulate", program_file("T10_groceries_extra_exit_condition"), "--events", "hear:exit", "--format", "json")
    assert r.code == 0
    data = json.loads("\n".join(r.out))
    assert data["actions"] == ["moveTo(groceries)", "grab(groceries)", "moveTo(home base)"]
    assert data["end"] == "done" and data["steps"][3]["event"] == "hear:exit"


def test_cli_simulate_exit_1_when_a_precondition_fails(run_cli, tmp_path):
    from test_verify import unsafe_tidy_program

    path = tmp_path / "tidy3.json"
    path.write_text(render_json(unsafe_tidy_program()), encoding="utf-8")
    r = run_cli("simulate", path, "--events", "to:r1v0")
    assert r.code == 1
    assert any("!! precondition fails: carryingItem" in line for line in r.out)
    assert run_cli("simulate", path).code == 0  # the main way is safe


def test_cli_reproduce_line_runs(run_cli, program_file):
    path = program_file("T10_groceries_extra_exit_condition")
    r = run_cli("verify", path, "-p", "always (at(home base) -> !carrying)")
    line = next(x for x in r.out if x.strip().startswith("reproduce:"))
    import shlex

    argv = shlex.split(line.split("reproduce:", 1)[1])[1:]  # drop "tabula"
    sim = run_cli(*argv)
    assert sim.code == 0 and any("moveTo(home base)" in x and "hear:exit" in x for x in sim.out)


def test_cli_simulate_bad_input(run_cli, program_file, tmp_path):
    r = run_cli("simulate", program_file("T1_groceries"), "--steps", "-3")
    assert (r.code, len(r.err)) == (2, 1) and r.err[0].startswith("tabula simulate: error: steps:")
    r = run_cli("simulate", tmp_path / "nope.json")
    assert r.code == 2 and "no such file" in r.err[0]

"""Issue 11: programs right by construction. One regression test per defect, through the CLI, on the case
files in tests/cases/ (each rebuilt from the issue's one-line repro) or on programs written by hand.

Event clauses with an opener the language front end does not set yet are given by hand: ``openers`` wraps the
real parser and sets ``Clause.opener`` from the clause's first word, as the parser will.
"""

from __future__ import annotations

import json
from pathlib import Path

from conftest import EXAMPLES_DIR, REPO

from tabula.model import ActionCall, Clause, CommandHint, GroundAction, Hints, Speech
from tabula.model.load import load_case
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition
from tabula.program.render import render_json
from tabula.session import Session

CASES = REPO / "tests" / "cases"
RECEIVE = ActionCall(action="when_receive", args=("groceries",))
STOP = ActionCall(action="say", args=(Speech(text="stop"),))


def write_program(tmp_path: Path, program: Program, name: str = "program.json") -> Path:
    path = tmp_path / name
    path.write_text(render_json(program), encoding="utf-8")
    return path


def program(states, transitions, parts) -> Program:
    """A program by hand: ``states`` (id, location, actions, recording) after ``start`` at home base."""
    return Program(domain="home",
                   states=(ProgramState(id=START, location="home base", recording=-1),
                           *(ProgramState(id=i, location=loc, actions=tuple(a), recording=r) for i, loc, a, r in states)),
                   transitions=tuple(Transition(source=a, target=b, event=e) for a, b, e in transitions),
                   recordings=parts)


def act(name: str, *args) -> GroundAction:
    return GroundAction(action=name, args=tuple(Speech(text=a[1:]) if a.startswith("=") else a for a in args))


# ---------------------------------------------------------------- trigger postconditions


def test_receiving_the_groceries_puts_them_in_hand(run_cli):
    r = run_cli("synthesize", CASES / "receive_groceries.json")
    assert r.code == 0 and r.err == []
    assert r.out == [
        'main program (recording 0: "When you receive the groceries, put them in the cabinets.")',
        "  on when_receive(groceries): go to cabinets",
        "  1. at cabinets: put(groceries, cabinets)",
        "  then stop",
    ], "no grab: the groceries are in hand once received"
    v = run_cli("verify", CASES / "receive_groceries.json", "-p", "always (event(receive:groceries) -> carrying(groceries))")
    assert v.code == 0 and v.out[-1] == "verdict: ok (1 of 1 properties hold)"


def test_the_old_program_grabbed_while_holding_and_verify_rejects_it(run_cli, tmp_path):
    # what synthesis printed before the trigger's effects were part of the start state
    old = program([("r0v0", "groceries", [act("grab", "groceries")], 0), ("r0v1", "cabinets", [act("put", "groceries", "cabinets")], 0)],
                  [(START, "r0v0", RECEIVE), ("r0v0", "r0v1", None)],
                  (RecordingPart(index=0, kind="main", start="garage", source=START, trigger=RECEIVE, visits=("r0v0", "r0v1")),))
    r = run_cli("verify", write_program(tmp_path, old))
    assert r.code == 1 and "safety: FAILS" in r.out


def test_an_item_received_on_a_hole_is_unknown(run_cli):
    """'the package' is no entity of the domain: what arrives is unknown, so no named item can be put away."""
    r = run_cli("synthesize", CASES / "receive_something.json", "--no-feedback")
    assert r.code == 1 and r.out == []
    assert r.err[-1].endswith("carryingItem is unknown when the recording starts (after when_receive(_))")


# ---------------------------------------------------------------- the state at an event step


def test_state_atoms_at_an_event_step_read_the_state_after_the_event(run_cli, tmp_path):
    prog = program([("r0v0", "cabinets", [act("put", "groceries", "cabinets")], 0)], [(START, "r0v0", RECEIVE)],
                   (RecordingPart(index=0, kind="main", start="garage", source=START, trigger=RECEIVE, visits=("r0v0",)),))
    path = write_program(tmp_path, prog)
    r = run_cli("verify", path, "-p", "always (event(receive:groceries) -> carrying(groceries))",
                "-p", "always (moveTo(cabinets) -> carrying)")
    assert r.code == 0 and r.out[-1] == "verdict: ok (2 of 2 properties hold)"
    sim = run_cli("simulate", path, "--events", "receive:groceries", "--format", "json")
    steps = json.loads("\n".join(sim.out))["steps"]
    assert sim.code == 0 and steps[1]["event"] == "receive:groceries" and steps[1]["robot"]["carryingItem"] == "groceries"
    assert steps[2]["action"] == "put(groceries, cabinets)" and steps[2]["failed_preconditions"] == []


def test_the_actions_of_start_run_first_and_when_start_is_entered_again(run_cli, tmp_path):
    hi = act("say", "=hi")
    prog = Program(domain="home",
                   states=(ProgramState(id=START, location="home base", actions=(hi,), recording=-1),
                           ProgramState(id="r0v0", location="kitchen", recording=0)),
                   transitions=(Transition(source=START, target="r0v0"), Transition(source="r0v0", target=START)),
                   recordings=(RecordingPart(index=0, kind="main", start="home base", source=START, visits=("r0v0",)),))
    sim = run_cli("simulate", write_program(tmp_path, prog), "--steps", "5", "--format", "json")
    assert json.loads("\n".join(sim.out))["actions"] == [
        'say("hi")', "moveTo(kitchen)", "moveTo(home base)", 'say("hi")', "moveTo(kitchen)"]


# ---------------------------------------------------------------- unsafe rejoins


def test_an_unsafe_rejoin_is_ruled_out_and_the_branch_ends_in_a_new_state(run_cli):
    r = run_cli("synthesize", CASES / "badge_rejoin.json")
    assert r.code == 0
    assert r.out[-4:] == ["  on approach: go to lobby", '  1. at lobby: say("welcome")', "  2. at front desk: (nothing)",
                          "  then stop"]
    assert any("rejoining r0v0 (visitor badge) would not be safe" in line and "ruled out" in line for line in r.err)
    assert run_cli("verify", CASES / "badge_rejoin.json").code == 0
    session = Session.from_case(load_case(CASES / "badge_rejoin.json"))
    branch = session.outcomes[1]
    assert "visitor badge" not in branch.problem.rejoin and "visitor badge" in branch.problem.move_targets
    assert branch.problem.initial_state[2] == "visitor badge", "the branch starts with the badge in hand"


def _whenever_grab(utterance, domain, world, previous=None):
    clauses = (Clause(text="whenever someone approaches", kind="event", trigger=ActionCall(action="when_approach"),
                      opener="whenever"),
               Clause(text="grab the toy", kind="command",
                      commands=(CommandHint(alternatives=(ActionCall(action="grab", args=("toy",)),)),)))
    return Hints(clauses=clauses)


def test_no_safe_program_is_exit_1_with_the_reason(run_cli, monkeypatch, write_case):
    """Whenever someone approaches, grab the toy: doing it again means grabbing while holding the toy."""
    monkeypatch.setattr("tabula.session._parse_with_language", _whenever_grab)
    path = write_case({"format": "tabula-case/1", "domain": "home",
                       "world": {"regions": ["home base", {"name": "bedroom", "objects": ["toy"]}]},
                       "recordings": [{"utterance": "whenever", "sketch": ["home base", "bedroom"]}]})
    r = run_cli("synthesize", path, "--no-feedback")
    assert r.code == 1 and r.out == []
    assert r.err == ["tabula synthesize: recording 0 has no admissible trace: no safe program: doing it again on "
                     "approach ('whenever') would not be safe: grab(toy) at toy (state r0v0, recording 0) can run when "
                     "its precondition fails: carryingItem = \"\" (it is toy)"]
    assert run_cli("verify", path).code == 1


# ---------------------------------------------------------------- branches see the world the program leaves


def test_a_branch_plans_where_the_program_left_the_objects(run_cli):
    r = run_cli("synthesize", CASES / "wet_floor_sign.json")
    assert r.code == 0
    assert r.out[-3:] == ["  on approach: go to wet floor sign",
                          '  1. at wet floor sign: grab(wet floor sign); say("careful, wet floor")', "  then stop"]
    assert run_cli("verify", CASES / "wet_floor_sign.json").code == 0
    session = Session.from_case(load_case(CASES / "wet_floor_sign.json"))
    main, branch = session.outcomes
    assert branch.problem.world.container_of("wet floor sign") == "shelves", "put on the shelves by the main program"
    assert main.problem.world.container_of("wet floor sign") == "stockroom"
    assert session.world.container_of("wet floor sign") == "stockroom", "the case's world itself is unchanged"
    assert branch.problem.initial_state[2] == "", "the main program put the sign down"


# ---------------------------------------------------------------- the tail warning


def test_no_tail_warning_when_the_loop_goes_through_the_tail(run_cli):
    r = run_cli("synthesize", CASES / "kitchenette_loop.json")
    assert r.code == 0 and r.err == []
    assert r.out[-1] == "  then repeat from hall" and "  2. at kitchenette: (nothing)" in r.out


# ---------------------------------------------------------------- loops that wait again


def test_a_loop_with_a_trigger_waits_for_it_every_round(run_cli, tmp_path):
    r = run_cli("synthesize", CASES / "receive_loop.json")
    assert r.code == 0
    assert r.out[1:] == ["  on when_receive(groceries): go to cabinets", "  1. at cabinets: put(groceries, cabinets)",
                         "  2. at garage: (nothing)", "  then, on when_receive(groceries): repeat from cabinets"]
    out = tmp_path / "loop.json"
    assert run_cli("synthesize", CASES / "receive_loop.json", "--format", "json", "-o", out).code == 0
    once = run_cli("simulate", out, "--events", "receive:groceries")
    assert once.code == 0 and once.out[-1] == "end: waiting at garage for receive:groceries"
    twice = run_cli("simulate", out, "--events", "receive:groceries,receive:groceries", "--format", "json")
    assert json.loads("\n".join(twice.out))["actions"] == ["moveTo(cabinets)", "put(groceries, cabinets)",
                                                          "moveTo(garage)"] * 2
    assert run_cli("verify", out, "-p", "always (put -> carrying(groceries))").code == 0


def test_the_groceries_example_waits_for_the_next_arrival(run_cli):
    r = run_cli("synthesize", EXAMPLES_DIR / "groceries.json", "--format", "json")
    data = json.loads("\n".join(r.out))
    back = [t for t in data["transitions"] if t["source"] == "r0v1"]
    assert back == [{"source": "r0v1", "target": "r0v0", "event": {"action": "when_approach", "args": []}}]


# ---------------------------------------------------------------- branch scope


def openers(utterance, domain, world, previous=None):
    """The language front end, with ``Clause.opener`` set from each event clause's first word."""
    from tabula.language import parse_utterance

    hints = parse_utterance(utterance, domain, world, previous)
    clauses = tuple(c.model_copy(update={"opener": c.text.split()[0].lower()}) if c.kind == "event" else c
                    for c in hints.clauses)
    return hints.model_copy(update={"clauses": clauses})


PATROL = {"format": "tabula-case/1", "domain": "store",
          "world": {"regions": ["cashiers", "aisle_1", "aisle_2", "charging station"]},
          "recordings": [{"utterance": "", "sketch": ["cashiers", "aisle_1", "aisle_2", "aisle_1"]},
                         {"utterance": "Whenever I say stop, go to the charging station",
                          "sketch": ["aisle_1", "charging station"]}]}


def test_whenever_listens_at_every_state_of_the_main_program(run_cli, monkeypatch, write_case, tmp_path):
    monkeypatch.setattr("tabula.session._parse_with_language", openers)
    case = write_case(PATROL)
    r = run_cli("synthesize", case)
    assert r.code == 0 and r.out[-4:] == [
        'branch 1, heard at every state of the main program (recording 1: "Whenever I say stop, go to the charging station")',
        '  on hear "stop": go to charging station', "  1. at charging station: (nothing)", "  then stop"]
    out = tmp_path / "p.json"
    run_cli("synthesize", case, "--format", "json", "-o", out)
    data = json.loads(out.read_text())
    assert data["recordings"][1]["scope"] == "main" and data["recordings"][0]["scope"] == "state"
    stops = sorted(t["source"] for t in data["transitions"] if t["event"] and t["target"] == "r1v0")
    assert stops == ["r0v0", "r0v1", "start"]
    dot = run_cli("synthesize", case, "--format", "dot")
    assert dot.out.count('  "r0v1" -> "r1v0" [label="hear \\"stop\\" (anywhere in the main program)"];') == 1
    v = run_cli("verify", case, "-p", "always (event(hear:stop) -> moveTo(charging station))")
    assert v.code == 0
    sim = run_cli("simulate", out, "--events=-,-,hear:stop", "--format", "json")
    assert json.loads("\n".join(sim.out))["actions"] == [
        "moveTo(aisle_1)", "moveTo(aisle_2)", "moveTo(charging station)"], "heard at aisle_2, a state it was not drawn from"


def test_until_ends_the_loop_at_a_stop(run_cli, monkeypatch, write_case, tmp_path):
    monkeypatch.setattr("tabula.session._parse_with_language", openers)
    case = write_case({**PATROL, "recordings": [{"utterance": "Patrol the aisles until I say stop",
                                                 "sketch": ["cashiers", "aisle_1", "aisle_2", "aisle_1"]}]})
    r = run_cli("synthesize", case)
    assert r.code == 0 and r.out[0].startswith("main program") and r.out[1] == "  then: go to aisle_1", "no waiting"
    assert '  at any of these steps, on hear "stop": stop there' in r.out
    out = tmp_path / "p.json"
    run_cli("synthesize", case, "--format", "json", "-o", out)
    part = json.loads(out.read_text())["recordings"][0]
    assert part["until"] == [{"action": "say", "args": [{"kind": "speech", "text": "stop"}]}]
    assert part["stops"] == ["r0s0", "r0s1"] and part["trigger"] is None
    v = run_cli("verify", case, "-p", "always (event(hear:stop) -> next always waiting)")
    assert v.code == 0, v.out


def test_unless_is_read_as_until_and_says_so(run_cli, monkeypatch, write_case):
    monkeypatch.setattr("tabula.session._parse_with_language", openers)
    case = write_case({**PATROL, "recordings": [{"utterance": "Unless I say stop, patrol the aisles",
                                                 "sketch": ["cashiers", "aisle_1", "aisle_2", "aisle_1"]}]})
    r = run_cli("synthesize", case)
    assert r.code == 0 and '  at any of these steps, on hear "stop": stop there' in r.out
    assert any("is read as 'until'" in line for line in r.err)


# ---------------------------------------------------------------- legacy output of a rejoining branch


def test_legacy_output_prints_the_rejoined_location_as_the_last_waypoint(run_cli):
    r = run_cli("synthesize", EXAMPLES_DIR / "hospital.json", "--format", "legacy")
    assert r.code == 0
    assert r.out[-10:] == [
        "from: entrance", "branch condition: ACTION (trigger): say : ['Param:\\nspeech: yes']",
        "branch destination: visitor center", "", "waypoint: visitor center", "  >> acts ", "  goto >> person", "",
        "waypoint: person", "  >> acts "]


# ---------------------------------------------------------------- warnings


def test_a_program_that_ends_holding_something_is_reported(run_cli):
    r = run_cli("synthesize", CASES / "wet_floor_sign.json")
    assert r.err == ["tabula synthesize: warning: recording 1: the program can end at wet floor sign still holding "
                     "wet floor sign (say where to put it)"]


def test_a_loop_saying_the_same_line_forever_is_reported(run_cli):
    r = run_cli("synthesize", CASES / "hello_forever.json")
    assert r.code == 0 and r.err == [
        "tabula synthesize: warning: recording 0: the program says 'hello' over and over, forever, waiting for "
        "nothing (say it once without a loop, or start it on an event)"]
    assert run_cli("synthesize", CASES / "hello_forever.json", "--no-feedback").err == []


def test_event_plan_of_each_opener():
    from tabula.program.events import plan_events

    def hints(opener, trigger=STOP):
        return Hints(clauses=(Clause(text=f"{opener} I say stop", kind="event", trigger=trigger, opener=opener),))

    assert plan_events(hints("when"), main=False).scope == "state"
    assert plan_events(hints("Whenever"), main=False).scope == "main"
    assert plan_events(hints("whenever"), main=True).rearm and plan_events(hints("whenever"), main=True).scope == "state"
    for opener in ("every time", "Each  time"):  # the language front end's other re-arming openers
        assert plan_events(hints(opener), main=False).scope == "main" and plan_events(hints(opener), main=True).rearm
    assert not plan_events(hints("once"), main=True).rearm
    until = plan_events(hints("until"), main=True)
    assert until.trigger is None and until.until == (STOP,) and until.notes == ()
    unless = plan_events(hints("unless"), main=False)
    assert unless.trigger is None and unless.until == (STOP,) and "read as 'until'" in unless.notes[0]
    before = plan_events(hints("before"), main=False)
    assert before.trigger == STOP and "cannot act before an event" in before.notes[0]
    assert plan_events(hints(None), main=False) == plan_events(hints("if"), main=False)


# ---------------------------------------------------------------- lassos repeat forever


def test_a_loop_is_admissible_only_if_it_can_repeat_forever(run_cli, tmp_path):
    """A trace may end before its replay comes round to a grab again; the program does not. The trace that ends
    there (moving back to the cabinets completes the sketch) would grab the toy twice on the robot."""
    from test_closed_loop import HOME, WORLD, sketch

    from tabula.model import Recording, Trace
    from tabula.synthesis import evaluate, get_backend

    grab = Hints(clauses=(Clause(text="grab the toy", kind="command",
                                 commands=(CommandHint(alternatives=(ActionCall(action="grab", args=("toy",)),)),)),))
    session = Session(HOME, WORLD, hints=lambda u, d, w: grab)
    session.add_recording(Recording(utterance="grab", sketch=sketch("home base", "cabinets", "living room", "garage",
                                                                     "kitchen")))
    problem = session.outcomes[0].problem
    moves = [("cabinets",), ("living room",), ("garage",), ("toy",)]
    unsafe = Trace(actions=(*(act("moveTo", *m) for m in moves[:3]), act("moveTo", "toy"), act("grab", "toy"),
                            act("moveTo", "cabinets")), first_visits=4, loop_start=0)
    assert evaluate(problem, unsafe).violations == [
        "rule 4: the loop cannot repeat: in a later round, before grab(toy), carryingItem is 'toy', not ''"]
    traces = {b: get_backend(b).solve(problem).trace for b in ("astar", "cpsat", "z3")}
    assert len(set(traces.values())) == 1 and traces["astar"] != unsafe
    assert evaluate(problem, traces["astar"]).admissible
    assert run_cli("verify", write_program(tmp_path, session.program)).code == 0

"""Verification of programs: structural checks, precondition safety, property verdicts, the CLI.

Reference cases are synthesized with the reference hints (so these tests do not depend on the
language front end); examples go through the language front end.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import pytest

from conftest import EXAMPLES, REFERENCE_CASES
from reference_hints import REFERENCE_HINTS
from tabula.audit import verify_session
from tabula.errors import InputError
from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.load import load_case, parse_case
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition
from tabula.program.render import render_json
from tabula.session import Session
from tabula.verify import check_structure, verify_program


def reference_hints(utterance, domain, world):
    return REFERENCE_HINTS[utterance]


@lru_cache(maxsize=None)
def reference_session(name: str) -> Session:
    path = next(p for p in REFERENCE_CASES if p.stem == name)
    return Session.from_case(load_case(path), hints=reference_hints)


@lru_cache(maxsize=None)
def example_session(path: Path) -> Session:
    return Session.from_case(load_case(path), base_dir=path.parent)


TIDY_THREE_ROOMS = {
    "format": "tabula-case/1", "name": "tidy three rooms", "domain": "home",
    "world": {"regions": ["home base", "bedroom", "kitchen", "hallway", {"name": "living room", "objects": ["chest"]}]},
    "recordings": [
        {"utterance": "put the toys in the chest", "sketch": ["home base", "bedroom", "living room"]},
        {"utterance": "put the toys in the chest", "sketch": ["bedroom", "kitchen", "living room"]},
        {"utterance": "put the toys in the chest", "sketch": ["bedroom", "hallway", "living room"]},
    ],
}


@lru_cache(maxsize=None)
def tidy_three_rooms() -> Session:
    return Session.from_case(parse_case(TIDY_THREE_ROOMS), hints=reference_hints)


def unsafe_tidy_program() -> Program:
    """The program Tabula printed for TIDY_THREE_ROOMS before branches planned from the robot state the program
    leaves them in: each branch hangs from the bedroom, right after grab(toy), and grabs the toy again."""
    grab, put = GroundAction(action="grab", args=("toy",)), GroundAction(action="put", args=("toy", "chest"))
    states = [ProgramState(id=START, location="home base", recording=-1)]
    for r, room in enumerate(("bedroom", "kitchen", "hallway")):
        states += [ProgramState(id=f"r{r}v0", location=room, actions=(grab,), recording=r),
                   ProgramState(id=f"r{r}v1", location="chest", actions=(put,), recording=r)]
    pairs = [(START, "r0v0"), ("r0v0", "r0v1"), ("r0v0", "r1v0"), ("r1v0", "r1v1"), ("r0v0", "r2v0"), ("r2v0", "r2v1")]
    parts = tuple(RecordingPart(index=r, kind="main" if r == 0 else "branch", start="home base" if r == 0 else "bedroom",
                                source=START if r == 0 else "r0v0", visits=(f"r{r}v0", f"r{r}v1"),
                                utterance="put the toys in the chest") for r in range(3))
    return Program(domain="home", states=tuple(states), transitions=tuple(Transition(source=a, target=b) for a, b in pairs),
                   recordings=parts)


# ---------------------------------------------------------------- reference cases and examples

# Expected verdicts beyond "structure ok, deterministic, safe" (which every reference case must give).
REFERENCE_VERDICTS = {
    "T1_groceries": {"always (put -> carrying)": True, "always eventually grab": True,
                     "eventually moveTo(home base)": False, "always (at(kitchen) -> carrying)": True},
    # the loop waits for "approach" again at the top of every round, so nobody arriving is a run too
    "T8_groceries_conditional": {"always eventually grab": False, "eventually event(approach) -> always eventually put": False,
                                 "always (event(approach) -> next grab)": True},
    "T10_groceries_extra_exit_condition": {
        "always (event(hear:exit) -> moveTo(home base))": True,
        "always (at(home base) -> !carrying)": False,  # "stop when I say exit" goes home with the groceries
        "eventually moveTo(home base)": False,  # nobody may say exit
    },
    "T17_social_interaction_greeting": {"always (say -> at(entry))": True, "eventually say": False},
    "T25_tidy_one_room": {"always (put(toy, chest) -> at(living room))": True, "always (grab -> next at(chest))": False},
    "T31_simple_story": {"eventually (tell & at(person))": True, "eventually end": True},
    "groceries_conditional_error": {"always (grab -> grab(groceries))": False},
    "social_interaction_approach_error": {"always (event(hear:yes) -> moveTo(bar))": True, "eventually at(bar)": False},
}


@pytest.mark.parametrize("path", REFERENCE_CASES, ids=lambda p: p.stem)
def test_every_reference_case_verifies(path):
    session = reference_session(path.stem)
    expected = REFERENCE_VERDICTS.get(path.stem, {})
    report = verify_session(session, list(expected))
    assert report.findings == ()  # reachable, no dead end, every region visited, deterministic
    assert report.safety.ok, [v.message for v in report.safety.violations]
    assert {r.property.text: r.holds for r in report.properties} == expected


EXAMPLE_VERDICTS = {
    "groceries": {"always (put -> carrying)": True, "eventually moveTo(home base)": False,
                  "always (event(approach) -> next always eventually put(groceries, cabinets))": False,
                  "always (event(approach) -> eventually put(groceries, cabinets))": True},
    "tidy": {"always eventually grab(toy)": True, "always (put -> at(living room))": True,
             "always (grab -> next moveTo(kitchen))": True},
    "spill": {"always (say -> at(beverages_section))": True, "eventually moveTo(cashiers)": False,
              "always (event(approach) -> next say)": True},
    "hospital": {"always (tell -> at(person))": True, "eventually event(hear:yes)": False},
}


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_verifies(path):
    session = example_session(path)
    expected = EXAMPLE_VERDICTS[path.stem]
    report = verify_session(session, list(expected))
    assert not report.errors
    assert not report.nondeterministic
    assert report.safety.ok
    given, defaults = report.properties[:len(expected)], report.properties[len(expected):]
    assert {r.property.text: r.holds for r in given} == expected
    assert {r.property.text: r.holds for r in defaults} == EXAMPLE_DEFAULT_CHECKS.get(path.stem, {})


EXAMPLE_DEFAULT_CHECKS = {"spill": {"always !at(spill)": True}}
"""What ``tabula verify`` checks besides the given properties: the spill is an avoid region of the world."""


# ---------------------------------------------------------------- nondeterminism and unsafe branches


def test_branches_without_events_are_nondeterministic_and_unsafe():
    from tabula.model.load import load_domain

    report = verify_program(unsafe_tidy_program(), load_domain("home"))
    assert not report.errors
    [warning] = report.warnings
    assert warning.check == "nondeterminism" and warning.state == "r0v0"
    assert "3 ways out without an event" in warning.message
    # each branch starts right after grab(toy) in the bedroom: its own grab breaks "carrying nothing"
    found = [(v.state, v.action) for v in report.safety.violations]
    assert found == [("r1v0", "grab(toy)"), ("r2v0", "grab(toy)")]
    v = report.safety.violations[0]
    assert [s.position.describe() for s in v.path] == ["start", "moveTo(bedroom)", "grab(toy)", "moveTo(kitchen)",
                                                         "grab(toy)"]
    assert v.path[-1].failed and "carryingItem" in v.failed[0]
    assert v.events == ("to:r1v0",)
    assert not report.ok


def test_branches_plan_from_the_robot_state_the_program_leaves():
    """The same three recordings synthesized now: each branch starts with the toy in hand, so it only puts it away."""
    session = tidy_three_rooms()
    assert [o.problem.initial_state[2] for o in session.outcomes] == ["", "toy", "toy"]
    report = verify_session(session)
    assert report.ok and [w.state for w in report.warnings] == ["r0v0"]  # still nondeterministic, now safe
    assert [a.action for p in session.program.recordings[1:] for v in p.visits
            for a in session.program.state(v).actions] == ["put", "put"]


def test_a_guarded_branch_beside_the_main_way_is_deterministic():
    program = reference_session("T10_groceries_extra_exit_condition").program
    outs = program.outgoing("r0v0")
    assert {t.event is None for t in outs} == {True, False}
    assert check_structure(program) == []


def _program(states, transitions, parts=None) -> Program:
    ps = [ProgramState(id=START, location="home base", recording=-1)]
    ps += [ProgramState(id=i, location=loc, actions=tuple(acts), recording=0) for i, loc, acts in states]
    ts = tuple(Transition(source=a, target=b, event=e) for a, b, e in transitions)
    parts = parts or (RecordingPart(index=0, kind="main", start="home base", source=START,
                                    visits=tuple(s[0] for s in states)),)
    return Program(domain="home", states=tuple(ps), transitions=ts, recordings=parts)


YES = ActionCall(action="say", args=(Speech(text="yes"),))


def test_unreachable_states_and_dead_ends_are_errors():
    program = _program([("a", "kitchen", []), ("b", "garage", []), ("c", "bedroom", [])],
                       [(START, "a", None), ("b", "c", None)])
    findings = {(f.check, f.state) for f in check_structure(program)}
    assert findings == {("reachability", "b"), ("reachability", "c"), ("dead-end", "a")}
    # "c" is the recording's last visit: a declared end, not a dead end


def test_two_ways_out_on_the_same_event():
    program = _program([("a", "kitchen", []), ("b", "garage", [])],
                       [(START, "a", YES), (START, "b", YES), ("a", "b", None)])
    [f] = check_structure(program)
    assert f.check == "nondeterminism" and f.state == START and 'same event hear "yes"' in f.message


def test_an_unguarded_branch_beside_a_guarded_way_out_is_reported():
    parts = (RecordingPart(index=0, kind="main", start="home base", source=START, visits=("a",), trigger=YES),
             RecordingPart(index=1, kind="branch", start="home base", source=START, visits=("b",)))
    program = _program([("a", "kitchen", []), ("b", "garage", [])], [(START, "a", YES), (START, "b", None)], parts)
    [f] = check_structure(program)
    assert f.check == "nondeterminism" and f.recording == 1 and "branch of recording 1" in f.message


def test_a_sketched_region_no_state_visits_is_an_error():
    session = reference_session("T1_groceries")
    waypoints = {0: ("garage", "kitchen", "bedroom")}
    findings = check_structure(session.program, waypoints, session.world)
    assert [(f.check, f.recording) for f in findings] == [("regions", 0)]
    assert "'bedroom'" in findings[0].message
    assert check_structure(session.program, {0: ("garage", "kitchen")}, session.world) == []
    # without a world, the cabinets do not count as the kitchen
    assert [f.check for f in check_structure(session.program, {0: ("kitchen",)}, None)] == ["regions"]


def test_events_carry_state_into_branches():
    """A branch taken on an event starts in the state the main recording left (here: carrying)."""
    program = _program([("a", "garage", [GroundAction(action="grab", args=("groceries",))]),
                        ("b", "kitchen", [GroundAction(action="grab", args=("toy",))])],
                       [(START, "a", None), ("a", "b", YES)])
    from tabula.model.load import load_domain

    report = verify_program(program, load_domain("home"))
    [v] = report.safety.violations
    assert v.state == "b" and v.events == ("hear:yes",)


def test_program_checks_reject_unknown_actions():
    from tabula.model.load import load_domain

    program = _program([("a", "garage", [GroundAction(action="fly", args=())])], [(START, "a", None)])
    with pytest.raises(InputError, match=r"states\[1\]\.actions\[0\]\.action"):
        verify_program(program, load_domain("home"))


# ---------------------------------------------------------------- CLI


@pytest.fixture
def program_file(tmp_path):
    def write(name: str) -> Path:
        path = tmp_path / f"{name}.program.json"
        path.write_text(render_json(reference_session(name).program), encoding="utf-8")
        return path

    return write


def test_cli_all_hold_exits_0(run_cli, program_file):
    r = run_cli("verify", program_file("T1_groceries"), "--property", "always (put -> carrying)")
    assert r.code == 0, r.err
    assert "property 1: always (put -> carrying): holds" in r.out
    assert r.out[-1] == "verdict: ok (1 of 1 properties hold)"


def test_cli_failing_property_exits_1_with_counterexample(run_cli, program_file):
    path = program_file("T10_groceries_extra_exit_condition")
    r = run_cli("verify", path, "-p", "always (at(home base) -> !carrying)")
    assert r.code == 1
    text = "\n".join(r.out)
    assert "property 1: always (at(home base) -> !carrying): FAILS" in text
    assert any("moveTo(home base)" in line and "on hear:exit" in line for line in r.out)
    assert any(line.strip().startswith("reproduce: tabula simulate") and "hear:exit" in line for line in r.out)


def test_cli_unsafe_program_exits_1(run_cli, tmp_path):
    path = tmp_path / "unsafe.json"
    path.write_text(render_json(unsafe_tidy_program()), encoding="utf-8")
    r = run_cli("verify", path)
    assert r.code == 1
    assert "safety: FAILS" in r.out and "determinism: warning (nondeterminism is reported, not a failure)" in r.out


def test_cli_nondeterminism_alone_is_a_warning(run_cli, tmp_path):
    parts = (RecordingPart(index=0, kind="main", start="home base", source=START, visits=("a",)),
             RecordingPart(index=1, kind="branch", start="home base", source=START, visits=("b",)))
    program = _program([("a", "kitchen", []), ("b", "garage", [])], [(START, "a", None), (START, "b", None)], parts)
    path = tmp_path / "nd.json"
    path.write_text(render_json(program), encoding="utf-8")
    r = run_cli("verify", path)
    assert r.code == 0
    assert any(line.startswith("  warning: state start (home base) is nondeterministic") for line in r.out)


@pytest.mark.parametrize("prop, position", [("always (put ->", 15), ("eventually at(attic)", 15), ("fly", 1)])
def test_cli_bad_property_is_one_line_exit_2(run_cli, program_file, prop, position):
    r = run_cli("verify", program_file("T1_groceries"), "-p", "always put", "-p", prop)
    assert r.code == 2
    assert r.out == []
    assert len(r.err) == 1
    assert r.err[0].startswith(f"tabula verify: error: property: {prop!r}: position {position}: ")


def test_cli_bad_inputs_exit_2(run_cli, tmp_path):
    r = run_cli("verify", tmp_path / "missing.json")
    assert (r.code, len(r.err)) == (2, 1) and "no such file" in r.err[0]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "tabula-program/1", "domain": "home", "states": []}), encoding="utf-8")
    r = run_cli("verify", bad)
    assert (r.code, len(r.err)) == (2, 1) and r.err[0].startswith("tabula verify: error: transitions")
    good = tmp_path / "good.json"
    good.write_text(render_json(reference_session("T1_groceries").program), encoding="utf-8")
    r = run_cli("verify", good, "--domain", "moon")
    assert (r.code, len(r.err)) == (2, 1) and "'moon'" in r.err[0] and "unknown domain" in r.err[0]


def test_cli_json_output(run_cli, program_file):
    r = run_cli("verify", program_file("T10_groceries_extra_exit_condition"), "--format", "json",
                "-p", "eventually moveTo(home base)", "-p", "always (put -> carrying)")
    assert r.code == 1
    data = json.loads("\n".join(r.out))
    assert data["ok"] is False and data["safety"]["ok"] is True
    assert [p["holds"] for p in data["properties"]] == [False, True]
    cx = data["properties"][0]["counterexample"]
    assert cx["steps"][0]["kind"] == "start" and cx["steps"][0]["robot"]["carryingItem"] == ""
    assert 0 < cx["loop_start"] < len(cx["steps"])


def test_cli_verifies_a_case(run_cli):
    path = next(p for p in EXAMPLES if p.stem == "tidy")
    r = run_cli("verify", path, "-p", "always (put -> carrying)")
    assert r.code == 0, r.err
    assert "structure: ok (every state reachable, no dead end, every sketched region visited)" in r.out


def test_cli_infeasible_case_exits_1(run_cli, write_case):
    case = {"format": "tabula-case/1", "domain": "home",
            "world": {"regions": ["home base", {"name": "kitchen", "objects": ["cabinets"]}]},
            "recordings": [{"utterance": "tell the story of Cinderella", "sketch": ["home base", "kitchen"]}]}
    r = run_cli("verify", write_case(case))
    assert r.code == 1
    assert r.err == ["tabula verify: recording 0 has no admissible trace: core command 1 (tell(Cinderella)) can never "
                     "run: no reachable state has currLocation = 'person'"]


def test_cli_export_promela_and_spin(run_cli, program_file, tmp_path):
    from tabula.verify.promela import spin_available

    out = tmp_path / "model.pml"
    args = ["verify", program_file("T1_groceries"), "-p", "always (grab -> next moveTo(cabinets))",
            "--export-promela", out]
    if spin_available():
        args.append("--spin")
    r = run_cli(*args)
    assert r.code == 0, r.err
    text = out.read_text(encoding="utf-8")
    assert "ltl p0 {" in text and "ltl safe { [] (!bad) }" in text and "active proctype robot()" in text
    if spin_available():
        assert r.out[-1] == "spin: agrees on safety and every property"


def test_cli_output_is_deterministic_across_hash_seeds(tmp_path):
    import os
    import subprocess
    import sys

    path = tmp_path / "t10.json"
    path.write_text(render_json(reference_session("T10_groceries_extra_exit_condition").program), encoding="utf-8")
    argv = [sys.executable, "-m", "tabula.cli", "verify", str(path), "--format", "json",
            "-p", "eventually moveTo(home base)", "-p", "always (at(home base) -> !carrying) | eventually always grab",
            "-p", "(eventually event(hear:exit)) until put"]
    outputs = set()
    for seed in ("1", "2", "3"):
        done = subprocess.run(argv, capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": seed})
        assert done.returncode == 1, done.stderr
        outputs.add(done.stdout)
    assert len(outputs) == 1


# ---------------------------------------------------------------- the library behind the CLI


def test_load_input_reads_a_program_file_as_it_is(program_file):
    from tabula.audit import load_input

    loaded = load_input(program_file("T1_groceries"))
    assert loaded.ok and loaded.program == reference_session("T1_groceries").program
    assert (loaded.domain.name, loaded.world, loaded.waypoints, loaded.failed) == ("home", None, None, None)
    assert load_input(program_file("T1_groceries"), "office").domain.name == "office"


def test_load_input_synthesizes_a_case_with_its_world_and_sketches():
    from tabula.audit import load_input, session_waypoints

    path = next(p for p in EXAMPLES if p.stem == "groceries")
    loaded = load_input(path)
    session = example_session(path)
    assert loaded.ok and loaded.program == session.program and loaded.world == session.world
    assert loaded.waypoints == session_waypoints(session) and set(loaded.waypoints) == {0}


def test_load_input_names_the_recording_without_a_trace(write_case):
    from tabula.audit import load_input

    case = {"format": "tabula-case/1", "domain": "home",
            "world": {"regions": ["home base", {"name": "kitchen", "objects": ["cabinets"]}]},
            "recordings": [{"utterance": "tell the story of Cinderella", "sketch": ["home base", "kitchen"]}]}
    loaded = load_input(write_case(case))
    assert not loaded.ok and loaded.program is None and loaded.failed.index == 0


def test_verify_session_without_a_program_is_a_synthesis_error(write_case):
    from tabula.audit import verify_session
    from tabula.errors import SynthesisError

    case = {"format": "tabula-case/1", "domain": "home", "world": {"regions": ["home base", "kitchen"]},
            "recordings": [{"utterance": "tell the story of Cinderella", "sketch": ["home base", "kitchen"]}]}
    session = Session.from_case(parse_case(case))
    with pytest.raises(SynthesisError, match="no program to verify"):
        verify_session(session)


def test_report_as_json_names_the_input_and_adds_spin_only_when_given():
    session = reference_session("T10_groceries_extra_exit_condition")
    report = verify_session(session, ["eventually moveTo(home base)", "always (put -> carrying)"])
    data = report.as_json("t10.json")
    assert list(data) == ["input", "ok", "states", "transitions", "configurations", "findings", "safety", "properties"]
    assert data["input"] == "t10.json" and data["configurations"] == len(report.configs)
    assert [p["holds"] for p in data["properties"]] == [False, True] and "counterexample" not in data["properties"][1]
    cx = report.properties[0].counterexample
    assert data["properties"][0]["counterexample"]["simulate_steps"] == cx.sim_steps
    spin = {"safety": True, "properties": [False, True]}
    assert report.as_json("t10.json", spin)["spin"] == spin


def test_spin_verdicts_are_compared_with_the_report():
    from tabula.verify.crosscheck import SpinDisagreement, compare_with_spin

    report = verify_session(reference_session("T1_groceries"), ["always (put -> carrying)", "eventually end"])
    spin = compare_with_spin(report, {"safe": True, "p0": True, "p1": False})
    assert spin.as_json() == {"safety": True, "properties": [True, False]}
    with pytest.raises(SpinDisagreement, match=r"SPIN says safety True, properties \[True, True\]; Tabula says "
                                               r"safety True, properties \[True, False\]"):
        compare_with_spin(report, {"safe": True, "p0": True, "p1": True})


def test_render_report_is_the_cli_text(run_cli, program_file):
    from tabula.verify.render import render_report

    path = program_file("T10_groceries_extra_exit_condition")
    report = verify_session(reference_session("T10_groceries_extra_exit_condition"), ["eventually moveTo(home base)"])
    r = run_cli("verify", path, "-p", "eventually moveTo(home base)")
    assert render_report(report, str(path), regions_checked=False).splitlines() == r.out
    assert "every sketched region visited" in render_report(report, "x", regions_checked=True)


def _imports(path: Path) -> set[str]:
    import ast

    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
    return found


def test_verification_reads_programs_and_never_synthesizes():
    root = Path(__file__).resolve().parent.parent / "tabula" / "verify"
    above = ("tabula.session", "tabula.audit", "tabula.feedback", "tabula.bench", "tabula.synthesis",
             "tabula.language", "tabula.picture", "tabula.commands", "tabula.cli")
    for path in sorted(root.rglob("*.py")):
        bad = sorted(m for m in _imports(path) if m.startswith(above))
        assert not bad, f"{path.relative_to(root)} imports {bad}"

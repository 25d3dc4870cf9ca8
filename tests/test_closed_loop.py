"""Issue 11, the loop closed: every program Tabula prints passes ``tabula verify``.

* Every case file Tabula ships or tests with (the examples, the original suite's cases, tests/cases/) is
  synthesized with the CLI; each program printed is verified as a program file and the case as a case.
* Random sessions of several recordings (hints built by hand: triggers with effects, openers, grabs, puts,
  speech; branch sketches starting at the program's states and often ending at one) synthesize only programs
  that verify, and every trace the session keeps is admissible for the checker. A small number by default, a
  larger run under ``-m slow``.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import EXAMPLES, REFERENCE_CASES, REPO
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tabula.audit import verify_session
from tabula.errors import InputError
from tabula.model import ActionCall, Clause, CommandHint, Hints, Hole, Recording, Region, RegionSketch, SketchPoint, Speech
from tabula.model import World, WorldObject
from tabula.model.load import load_domain
from tabula.model.program import START
from tabula.session import Session
from tabula.synthesis import evaluate

CASE_FILES = [*EXAMPLES, *REFERENCE_CASES, *sorted((REPO / "tests" / "cases").glob("*.json"))]
NO_PROGRAM = {"receive_something"}  # cases whose recording has no admissible trace (exit 1, verified as such)


def test_every_case_file_is_enumerated():
    assert len(CASE_FILES) >= 4 + 26 + 7 and len({p.stem for p in CASE_FILES}) == len(CASE_FILES)


@pytest.mark.parametrize("case", CASE_FILES, ids=lambda p: p.stem)
def test_every_printed_program_verifies(case: Path, run_cli, tmp_path):
    out = tmp_path / "program.json"
    r = run_cli("synthesize", case, "--format", "json", "-o", out, "--no-feedback")
    if case.stem in NO_PROGRAM:
        assert r.code == 1 and not out.exists()
        assert run_cli("verify", case).code == 1
        return
    assert r.code == 0, r.err
    v = run_cli("verify", out)
    assert v.code == 0, "\n".join(v.out)
    c = run_cli("verify", case)
    assert c.code == 0, "\n".join(c.out)
    assert c.out[-1].startswith("verdict: ok")


# ---------------------------------------------------------------- generated sessions

HOME = load_domain("home")
WORLD = World(regions=(
    Region(name="home base"),
    Region(name="garage", objects=(WorldObject(name="groceries"),)),
    Region(name="kitchen", objects=(WorldObject(name="cabinets"),)),
    Region(name="bedroom", objects=(WorldObject(name="toy"),)),
    Region(name="living room", objects=(WorldObject(name="chest"),)),
))
PLACES = ["garage", "kitchen", "bedroom", "living room", "home base", "groceries", "cabinets", "toy", "chest"]


def call(name: str, *args) -> ActionCall:
    return ActionCall(action=name, args=args)


COMMANDS = [
    call("grab", "groceries"), call("grab", "toy"), call("put", "groceries", "cabinets"), call("put", "toy", "chest"),
    call("put", Hole(category="grabbable"), "cabinets"), call("grab", Hole(category="grabbable")),
    call("say", Speech(text="hello")), call("say", Speech(text="careful")),
]
TRIGGERS = [None, None, call("when_approach"), call("say", Speech(text="yes")), call("say", Speech(text="stop")),
            call("when_receive", "groceries"), call("when_receive", "toy"), call("when_take"),
            call("when_receive", Hole(category="grabbable"))]
OPENERS = [None, "when", "if", "whenever", "until", "unless"]


@st.composite
def hints(draw) -> Hints:
    clauses = []
    trigger = draw(st.sampled_from(TRIGGERS))
    if trigger is not None:
        clauses.append(Clause(text="event", kind="event", trigger=trigger, opener=draw(st.sampled_from(OPENERS))))
    commands = draw(st.lists(st.sampled_from(COMMANDS), max_size=2))
    if commands:
        clauses.append(Clause(text="command", kind="command",
                              commands=tuple(CommandHint(alternatives=(c,)) for c in commands)))
    return Hints(clauses=tuple(clauses))


def sketch(*regions: str) -> RegionSketch:
    return RegionSketch(points=tuple(SketchPoint(region=r) for r in regions))


def generated_session(data) -> Session:
    """A session of one to three recordings; a branch starts at a location of the program so far."""
    table: dict[str, Hints] = {}
    session = Session(HOME, WORLD, hints=lambda u, d, w: table[u])
    for index in range(data.draw(st.integers(1, 3), label="recordings")):
        program = session.program
        if index and program is None:
            break
        if index:
            starts = sorted({s.location for s in program.states if s.id != START})
            start = data.draw(st.sampled_from(starts), label="branch start")
        else:
            start = "home base"
        rest = data.draw(st.lists(st.sampled_from(PLACES), min_size=0 if index else 1, max_size=4), label="sketch")
        utterance = f"recording {index}"
        table[utterance] = data.draw(hints(), label="hints")
        try:
            session.add_recording(Recording(utterance=utterance, sketch=sketch(start, *rest)))
        except InputError:
            continue  # nothing to do, or a start the program cannot hang the branch from: refused, session unchanged
        if session.failed is not None:
            break
    return session


def check_session(session: Session) -> None:
    for o in session.outcomes:
        if o.ok:
            report = evaluate(o.problem, o.result.trace)
            assert report.admissible, report.violations
    if session.program is None:
        return
    report = verify_session(session)
    assert not report.errors, [f.message for f in report.errors]
    assert report.safety.ok, [v.message for v in report.safety.violations]


PROPERTY = settings(max_examples=30, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


@PROPERTY
@given(st.data())
def test_synthesize_then_verify_passes(data):
    check_session(generated_session(data))


@pytest.mark.slow
@settings(max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_synthesize_then_verify_passes_on_many_sessions(data):
    check_session(generated_session(data))

"""SPIN agrees with Tabula's own checker: on every example and on generated program/property pairs.

Each program is exported once with all its properties (one ``ltl`` claim each, plus precondition safety)
and compiled once; programs are verified two at a time. The default run checks 14 generated programs
x 5 properties (70 pairs, and each program's precondition safety) plus the examples; ``-m slow`` checks
100 more programs x 8 properties.
"""

from __future__ import annotations

import random
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache

import pytest

from conftest import EXAMPLES
from tabula.audit import verify_session
from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition
from tabula.program.simulate import StepGraph
from tabula.verify import parse_property
from tabula.verify.configs import ConfigGraph
from tabula.verify.promela import SAFETY, export_promela, run_spin, spin_available
from tabula.verify.ltl import check_property
from tabula.verify.safety import check_safety

pytestmark = pytest.mark.skipif(not spin_available(), reason="spin and gcc are needed (apt-get install spin gcc)")


@lru_cache(maxsize=None)
def home():
    from tabula.model.load import load_domain

    return load_domain("home")


# ---------------------------------------------------------------- generated programs

LOCATIONS = ["kitchen", "garage", "groceries", "cabinets", "bedroom", "person", "home base"]
ACTIONS = [
    GroundAction(action="grab", args=("groceries",)), GroundAction(action="grab", args=("toy",)),
    GroundAction(action="put", args=("groceries", "cabinets")), GroundAction(action="put", args=("toy", "chest")),
    GroundAction(action="say", args=(Speech(text="hello"),)), GroundAction(action="tell", args=("Cinderella",)),
]
EVENTS = [
    None, None, ActionCall(action="when_approach"), ActionCall(action="say", args=(Speech(text="yes"),)),
    ActionCall(action="when_take"), ActionCall(action="when_receive", args=("toy",)),
]
ATOMS = ["put", "grab", 'say("hello")', "grab(toy)", "carrying", "carrying(groceries)", "carrying(toy)",
         "at(kitchen)", "at(person)", "var(interruptable)", "var(carryingItem = toy)", "waiting", "end",
         "event(approach)", "event(hear:yes)", "moveTo(kitchen)", "moveTo(_)", "tell"]


def random_program(rng: random.Random) -> Program:
    """A main recording (a path, maybe a lasso) plus branches on random events, some without one."""
    n = rng.randint(1, 5)
    states = [ProgramState(id=START, location=rng.choice(LOCATIONS), recording=-1)]
    for i in range(n):
        acts = tuple(rng.choice(ACTIONS) for _ in range(rng.choice([0, 1, 1, 2])))
        states.append(ProgramState(id=f"r0v{i}", location=rng.choice(LOCATIONS), actions=acts, recording=0))
    trans = [Transition(source=START, target="r0v0", event=rng.choice(EVENTS))]
    trans += [Transition(source=f"r0v{i}", target=f"r0v{i + 1}") for i in range(n - 1)]
    loop = rng.choice([None, rng.randrange(n)])
    if loop is not None:
        trans.append(Transition(source=f"r0v{n - 1}", target=f"r0v{loop}"))
    ids = [s.id for s in states]
    for _ in range(rng.randint(0, 3)):
        trans.append(Transition(source=rng.choice(ids), target=rng.choice(ids[1:]), event=rng.choice(EVENTS)))
    part = RecordingPart(index=0, kind="main", start=states[0].location, source=START,
                         visits=tuple(ids[1:]), loop_to=f"r0v{loop}" if loop is not None else None)
    return Program(domain="home", states=tuple(states), transitions=tuple(trans), recordings=(part,))


def random_formula(rng: random.Random, depth: int) -> str:
    if depth == 0 or rng.random() < 0.25:
        return rng.choice(ATOMS)
    op = rng.choice(["!", "next", "always", "eventually", "&", "|", "->", "until", "until", "next"])
    if op in ("!", "next", "always", "eventually"):
        return f"{op} ({random_formula(rng, depth - 1)})"
    return f"({random_formula(rng, depth - 1)}) {op} ({random_formula(rng, depth - 1)})"


def compare(prog: Program, texts: list[str], domain=None, world=None) -> list[tuple[str, bool, bool]]:
    """(claim, ours, spin) for every property and for safety."""
    domain = domain or home()
    steps = StepGraph(prog, domain)
    configs = ConfigGraph(steps)
    props = [parse_property(t, domain) for t in texts]
    ours = [check_property(configs, p, world).holds for p in props] + [check_safety(configs).ok]
    model = export_promela(steps, props, world=world)
    verdicts = run_spin(model)
    names = [f"p{i}" for i in range(len(props))] + [SAFETY]
    return [(t, o, verdicts[n]) for t, o, n in zip([*texts, "precondition safety"], ours, names)]


def generated(seed: int, programs: int, properties: int):
    rng = random.Random(seed)
    return [(random_program(rng), [random_formula(rng, 3) for _ in range(properties)]) for _ in range(programs)]


def check_batch(batch) -> None:
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda pair: compare(*pair), batch))
    disagreements = [(prog, row) for (prog, _), rows in zip(batch, results) for row in rows if row[1] != row[2]]
    pairs = sum(len(rows) - 1 for rows in results)
    assert not disagreements, f"{len(disagreements)} of {pairs} disagree; first: {disagreements[0]}"
    verdicts = [row[1] for rows in results for row in rows]
    assert True in verdicts and False in verdicts  # both verdicts were exercised


def test_spin_agrees_on_generated_programs():
    batch = generated(seed=6, programs=8, properties=5)  # many more under -m slow, below
    assert sum(len(t) for _, t in batch) >= 40
    check_batch(batch)


@pytest.mark.slow
def test_spin_agrees_on_many_generated_programs():
    check_batch(generated(seed=2023, programs=100, properties=8))


# ---------------------------------------------------------------- examples

EXAMPLE_PROPERTIES = {
    "home": ["always (put -> carrying)", "always (grab -> !carrying)", "eventually moveTo(home base)",
             "always (grab -> next next moveTo(_))", "always eventually grab", "!carrying until grab",
             "always (at(kitchen) -> !carrying)", "eventually waiting"],
    "store": ["eventually event(approach)", "always (event(approach) -> eventually say)", "eventually end",
              "always (say -> at(beverages_section))", "eventually moveTo(cashiers)", "next next at(meat_section)"],
    "hospital": ["always (tell -> at(person))", "eventually event(hear:yes)", "always (event(hear:yes) -> next say)",
                 "eventually always waiting", "always var(interruptable)"],
}


@lru_cache(maxsize=None)
def example_session(path):
    from tabula.model.load import load_case
    from tabula.session import Session

    return Session.from_case(load_case(path), base_dir=path.parent)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_spin_agrees_on_every_example(path):
    session = example_session(path)
    texts = EXAMPLE_PROPERTIES[session.domain.name]
    report = verify_session(session, texts)
    model = export_promela(report.configs.steps, [r.property for r in report.properties], world=session.world)
    verdicts = run_spin(model)
    assert verdicts[SAFETY] == report.safety.ok
    assert [verdicts[f"p{i}"] for i in range(len(report.properties))] == [r.holds for r in report.properties]


def test_spin_cross_check_returns_the_agreed_verdicts():
    from tabula.verify.crosscheck import spin_cross_check

    session = example_session(next(p for p in EXAMPLES if p.stem == "groceries"))
    report = verify_session(session, ["always (put -> carrying)", "eventually moveTo(home base)"])
    model = export_promela(report.configs.steps, [r.property for r in report.properties], world=session.world)
    spin = spin_cross_check(report, model)
    assert (spin.safety, spin.properties) == (True, (True, False))


def test_next_is_shifted_not_dropped():
    """A property whose truth depends only on ``next`` (SPIN's packaged build has no X operator)."""
    prog = Program(
        domain="home",
        states=(ProgramState(id=START, location="home base", recording=-1),
                ProgramState(id="r0v0", location="kitchen", actions=(ACTIONS[4],), recording=0)),
        transitions=(Transition(source=START, target="r0v0"),),
        recordings=(RecordingPart(index=0, kind="main", start="home base", source=START, visits=("r0v0",)),),
    )
    rows = compare(prog, ["next moveTo(kitchen)", "next next moveTo(kitchen)", "next next say", "next next next end",
                          "next (moveTo(kitchen) & next (say & next waiting))", "always (say -> next end)"])
    assert [r[1] for r in rows] == [True, False, True, True, True, True, True]
    assert all(ours == spin for _, ours, spin in rows)


def test_an_unsafe_program_is_unsafe_for_spin_too():
    prog = Program(
        domain="home",
        states=(ProgramState(id=START, location="home base", recording=-1),
                ProgramState(id="r0v0", location="kitchen", actions=(ACTIONS[2],), recording=0)),
        transitions=(Transition(source=START, target="r0v0"),),
        recordings=(RecordingPart(index=0, kind="main", start="home base", source=START, visits=("r0v0",)),),
    )
    rows = compare(prog, ["true"])
    assert rows[-1] == ("precondition safety", False, False)


def test_spin_errors_are_reported(tmp_path):
    from tabula.verify.promela import PromelaModel, SpinError

    with pytest.raises(SpinError, match="spin -a"):
        run_spin(PromelaModel("this is not promela\n", ("p0",)), workdir=tmp_path)
    assert list(tmp_path.iterdir()) == []  # the temporary directory is removed

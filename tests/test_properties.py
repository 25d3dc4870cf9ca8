"""The property language: parsing (precedence, errors with positions) and exact checking.

The checker (tableau x configuration graph) is compared with an independent oracle: on a deterministic
program there is exactly one run, a lasso, and LTL on a lasso is evaluated directly by fixpoints over
its positions. Every counterexample the checker returns is a lasso that the oracle must reject.
"""

from __future__ import annotations

import random

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition
from tabula.program.simulate import StepGraph
from tabula.verify import parse_property
from tabula.verify.configs import ConfigGraph
from tabula.verify.ltl import (
    Always, And, Atom, AtomEvaluator, Const, Eventually, Iff, Implies, Next, Not, Or, PropertyError, Until,
    check_property, children,
)
from tabula.verify.ltl.nnf import FALSE, TRUE, NAnd, NLit, NNext, NOr, NRelease, NUntil, nnf, untils


@pytest.fixture(scope="module")
def home():
    from tabula.model.load import load_domain

    return load_domain("home")


def program(states, transitions, loop_to=None, domain="home") -> Program:
    """A one-recording program: states as (location, [actions]); transitions as (source, target, event)."""
    ps = [ProgramState(id=START, location="home base", recording=-1)]
    for i, (loc, acts) in enumerate(states):
        ps.append(ProgramState(id=f"r0v{i}", location=loc, actions=tuple(acts), recording=0))
    ts = [Transition(source=a, target=b, event=e) for a, b, e in transitions]
    part = RecordingPart(index=0, kind="main", start="home base", source=START,
                         visits=tuple(f"r0v{i}" for i in range(len(states))), loop_to=loop_to)
    return Program(domain=domain, states=tuple(ps), transitions=tuple(ts), recordings=(part,))


def act(name, *args):
    return GroundAction(action=name, args=tuple(Speech(text=a[1:-1]) if a.startswith('"') else a for a in args))


APPROACH = ActionCall(action="when_approach")
HEAR_YES = ActionCall(action="say", args=(Speech(text="yes"),))

GROCERIES = program(
    [("groceries", [act("grab", "groceries")]), ("cabinets", [act("put", "groceries", "cabinets")])],
    [(START, "r0v0", APPROACH), ("r0v0", "r0v1", None), ("r0v1", "r0v0", None)], loop_to="r0v0",
)
LINE = program(
    [("kitchen", [act("say", '"hello"')]), ("garage", [])],
    [(START, "r0v0", None), ("r0v0", "r0v1", None)],
)


def check(prog: Program, domain, text: str, world=None):
    configs = ConfigGraph(StepGraph(prog, domain))
    return check_property(configs, parse_property(text, domain), world)


# ---------------------------------------------------------------- parsing


def test_precedence_prefix_binds_tighter_than_implication(home):
    f = parse_property("always put -> carrying", home).formula
    assert f == Implies(Always(Atom("action", "put", text="put")), Atom("carrying", text="carrying"))


def test_precedence_and_or_until(home):
    f = parse_property("put | grab & say until tell", home)
    put, grab, say, tell = (Atom("action", n, text=n) for n in ("put", "grab", "say", "tell"))
    assert f.formula == Or(put, And(grab, Until(say, tell)))


def test_implication_and_until_are_right_associative(home):
    put, grab, say = (Atom("action", n, text=n) for n in ("put", "grab", "say"))
    assert parse_property("put -> grab -> say", home).formula == Implies(put, Implies(grab, say))
    assert parse_property("put until grab until say", home).formula == Until(put, Until(grab, say))


def test_aliases(home):
    a = parse_property("[] (put -> <> !grab) && (true || false) <-> next tell", home).formula
    put, grab, tell = (Atom("action", n, text=n) for n in ("put", "grab", "tell"))
    assert a == Iff(And(Always(Implies(put, Eventually(Not(grab)))), Or(Const(True), Const(False))), Next(tell))


def test_atoms_with_arguments(home):
    f = parse_property('say("Hello there") & grab(groceries) & put(_, cabinets) & at(home base) & carrying(toy)'
                       ' & var(interruptable) & var(carryingItem = toy) & var(canTravel=false) & event(hear "yes")'
                       ' & waiting & end', home).formula
    atoms = []

    def walk(g):
        if isinstance(g, Atom):
            atoms.append(g)
        elif isinstance(g, And):
            walk(g.left)
            walk(g.right)

    walk(f)
    assert [(a.kind, a.name, a.args, a.value) for a in atoms] == [
        ("action", "say", (Speech(text="Hello there"),), None),
        ("action", "grab", ("groceries",), None),
        ("action", "put", (None, "cabinets"), None),
        ("at", "home base", None, None),
        ("carrying", "toy", None, None),
        ("var", "interruptable", None, None),
        ("var", "carryingItem", None, "toy"),
        ("var", "canTravel", None, False),
        ("event", "hear:yes", None, None),
        ("waiting", None, None, None),
        ("end", None, None, None),
    ]


@pytest.mark.parametrize("text, position, message", [
    ("", 1, "empty property"),
    ("always (grab ->", 16, "expected a formula"),
    ("always (put -> carrying", 24, "expected ')'"),
    ("put carrying", 5, "unexpected 'carrying'"),
    ("eventually fly", 12, "unknown action or atom 'fly'"),
    ("always var(happy)", 12, "unknown state variable 'happy'"),
    ("at(kitchen, garage)", 1, "at takes one place"),
    ("put(groceries)", 1, "put takes 2 argument(s), got 1"),
    ("var(interruptable = maybe)", 5, "compare it with true or false"),
    ('say("hello)', 5, "unterminated string"),
    ("grab(groceries", 15, "expected ',' or ')'"),
    ("until put", 1, "expected a formula before 'until'"),
    ("put & & grab", 7, "expected a formula"),
    ("waiting(now)", 1, "waiting takes no arguments"),
    ("carrying()", 10, "expected an argument"),
])
def test_parse_errors_name_the_property_and_the_position(home, text, position, message):
    with pytest.raises(PropertyError) as info:
        parse_property(text, home)
    err = info.value
    assert err.position == position, str(err)
    assert message in str(err)
    assert repr(text) in str(err) and "\n" not in str(err)


def test_unknown_names_are_rejected_when_names_are_known(home):
    with pytest.raises(PropertyError, match="position 4: unknown place 'attic'"):
        parse_property("at(attic)", home, names={"kitchen"})
    with pytest.raises(PropertyError, match="unknown entity 'unicorn'"):
        parse_property("always !grab(unicorn)", home, names={"kitchen"})
    parse_property("at(kitchen)", home, names={"kitchen"})


# ---------------------------------------------------------------- negation normal form


def test_children_are_the_direct_subformulas(home):
    put, grab = (Atom("action", n, text=n) for n in ("put", "grab"))
    assert children(Until(put, Not(grab))) == (put, Not(grab))
    assert children(Always(put)) == (put,) and children(put) == () and children(Const(True)) == ()


def test_nnf_pushes_negation_to_the_atoms(home):
    put, grab = (Atom("action", n, text=n) for n in ("put", "grab"))
    assert nnf(Always(put)) == NRelease(FALSE, NLit(put, True))
    assert nnf(Always(put), positive=False) == NUntil(TRUE, NLit(put, False))
    assert nnf(Not(And(put, Next(grab)))) == NOr(NLit(put, False), NNext(NLit(grab, False)))
    assert nnf(Implies(put, grab)) == NOr(NLit(put, False), NLit(grab, True))
    assert nnf(Until(put, grab), positive=False) == NRelease(NLit(put, False), NLit(grab, False))
    assert nnf(Or(Const(True), Const(False)), positive=False) == NAnd(FALSE, TRUE)


def test_nnf_nodes_are_equal_by_structure_and_ordered_by_their_text(home):
    put = Atom("action", "put", text="put")
    a, b = nnf(Eventually(put)), NUntil(TRUE, NLit(put, True))
    assert a == b and hash(a) == hash(b) and a is not b
    assert a.key == f"('U', ('T',), ('lit', {put!r}, True))"
    assert a != NRelease(TRUE, NLit(put, True)) and NLit(put, True) != NLit(put, False)


def test_untils_are_listed_once_in_preorder(home):
    put, grab, say = (Atom("action", n, text=n) for n in ("put", "grab", "say"))
    f = nnf(And(Until(put, Eventually(grab)), Eventually(grab)))
    assert untils(f) == [NUntil(NLit(put, True), NUntil(TRUE, NLit(grab, True))), NUntil(TRUE, NLit(grab, True))]
    assert untils(nnf(Always(say))) == []


# ---------------------------------------------------------------- semantics


def test_state_atoms_read_the_state_a_step_starts_in(home):
    assert check(GROCERIES, home, "always (put -> carrying)").holds
    assert check(GROCERIES, home, "always (grab -> !carrying)").holds
    assert check(GROCERIES, home, "always (grab -> next carrying)").holds
    assert not check(GROCERIES, home, "always (put -> next carrying)").holds


def test_position_zero_is_the_start(home):
    assert check(GROCERIES, home, "at(home base) & !carrying").holds
    assert check(LINE, home, "next moveTo(kitchen)").holds
    assert check(LINE, home, "next next say(\"HELLO\")").holds  # speech compares without case
    assert not check(LINE, home, "next next say(\"bye\")").holds


def test_events_are_environment_choices_and_waiting_is_a_run(home):
    r = check(GROCERIES, home, "eventually grab")
    assert not r.holds  # nobody may ever approach
    assert [s.position.kind for s in r.counterexample.steps] == ["start", "wait"]
    assert r.counterexample.loop_start == 1
    assert check(GROCERIES, home, "(eventually event(approach)) | next always waiting").holds
    assert not check(GROCERIES, home, "(eventually event(approach)) | always waiting").holds  # start is no wait
    assert check(GROCERIES, home, "always (event(approach) -> moveTo(groceries))").holds
    assert check(GROCERIES, home, "always (grab -> always eventually put)").holds


def test_finished_programs_stutter_on_end(home):
    assert check(LINE, home, "eventually always end").holds
    assert check(LINE, home, "eventually (at(garage) & end)").holds
    assert not check(GROCERIES, home, "eventually end").holds  # waiting for an event is not the end


def test_until_is_strong(home):
    assert not check(GROCERIES, home, "!carrying until put").holds  # never approached: put never comes
    assert check(GROCERIES, home, "!carrying until (grab | waiting)").holds


def test_at_uses_inside_ness_only_with_a_world(home):
    from tabula.model import Region, World, WorldObject

    world = World(regions=(Region(name="home base"), Region(name="kitchen", objects=(WorldObject(name="cabinets"),)),
                           Region(name="garage", objects=(WorldObject(name="groceries"),))))
    text = "always (put -> at(kitchen))"
    assert check(GROCERIES, home, text, world).holds
    assert not check(GROCERIES, home, text).holds


def test_var_atoms(home):
    assert check(GROCERIES, home, "always var(interruptable) & always var(canTravel = true)").holds
    assert check(GROCERIES, home, "always (put -> var(carryingItem = groceries))").holds
    assert not check(GROCERIES, home, "always !var(carryingItem)").holds


def test_event_postconditions_change_the_state(home):
    receive = ActionCall(action="when_receive", args=("toy",))
    prog = program([("kitchen", [act("put", "toy", "cabinets")])], [(START, "r0v0", receive)])
    assert check(prog, home, "always (put -> carrying(toy))").holds
    configs = ConfigGraph(StepGraph(prog, home))
    assert not configs.failures  # put(toy) is safe: the toy was received


@pytest.mark.parametrize("text, configs, loop_start, events", [
    ("!(always eventually grab & always eventually put)", (0, 1, 3, 4, 5, 6), 2, ("approach",)),
    ("always (grab -> next !carrying)", (0, 1, 3, 4, 5, 6, 3, 4), 4, ("approach",)),
    ("eventually grab", (0, 2), 1, ("-",)),
])
def test_counterexamples_are_fixed_lassos(home, text, configs, loop_start, events):
    # the lasso is the first accepting component in breadth-first order, entered by a shortest prefix
    cx = check(GROCERIES, home, text).counterexample
    assert (cx.configs, cx.loop_start, cx.events) == (configs, loop_start, events)


# ---------------------------------------------------------------- an independent oracle


def lasso_eval(f, labels, loop: int) -> list[bool]:
    """Truth of ``f`` at every position of the lasso word labels[0..n-1] (labels[n-1] -> labels[loop])."""
    n = len(labels)
    succ = [i + 1 if i + 1 < n else loop for i in range(n)]
    if isinstance(f, Const):
        return [f.value] * n
    if isinstance(f, Atom):
        return [lab(f) for lab in labels]
    if isinstance(f, Not):
        return [not x for x in lasso_eval(f.f, labels, loop)]
    if isinstance(f, (And, Or, Implies, Iff)):
        a, b = lasso_eval(f.left, labels, loop), lasso_eval(f.right, labels, loop)
        op = {And: lambda x, y: x and y, Or: lambda x, y: x or y, Implies: lambda x, y: (not x) or y,
              Iff: lambda x, y: x == y}[type(f)]
        return [op(x, y) for x, y in zip(a, b)]
    if isinstance(f, Next):
        a = lasso_eval(f.f, labels, loop)
        return [a[succ[i]] for i in range(n)]
    if isinstance(f, (Until, Eventually, Always)):
        if isinstance(f, Always):
            return [not x for x in lasso_eval(Eventually(Not(f.f)), labels, loop)]
        left = [True] * n if isinstance(f, Eventually) else lasso_eval(f.left, labels, loop)
        right = lasso_eval(f.f if isinstance(f, Eventually) else f.right, labels, loop)
        sat = list(right)  # least fixpoint of  right | (left & X sat)
        for _ in range(2 * n + 2):
            sat = [right[i] or (left[i] and sat[succ[i]]) for i in range(n)]
        return sat
    raise TypeError(f)


def labels_of(configs: ConfigGraph, path: list, world=None):
    ev = AtomEvaluator(configs.steps, world)
    out = []
    for c in path:
        cfg = configs.configs[c]
        p = configs.steps.positions[cfg.position]
        out.append(lambda atom, p=p, r=cfg.robot: ev.holds(atom, p, r))
    return out


def the_run(configs: ConfigGraph) -> tuple[list[int], int]:
    """The single run of a deterministic configuration graph, as a lasso."""
    seen: dict[int, int] = {}
    path, c = [], 0
    while c not in seen:
        seen[c] = len(path)
        path.append(c)
        assert len(configs.successors[c]) == 1
        c = configs.successors[c][0]
    return path, seen[c]


ATOMS = ["put", "grab", 'say("hello")', "carrying", "carrying(groceries)", "at(kitchen)", "at(garage)",
         "var(interruptable)", "waiting", "end", "event(approach)", "moveTo(kitchen)", "moveTo(_)", "tell"]


def formulas(depth: int = 3):
    atom = st.sampled_from(ATOMS)
    if depth == 0:
        return atom
    sub = formulas(depth - 1)
    return st.one_of(
        atom,
        sub.map(lambda f: f"!{f}"),
        sub.map(lambda f: f"next ({f})"),
        sub.map(lambda f: f"always ({f})"),
        sub.map(lambda f: f"eventually ({f})"),
        st.tuples(sub, sub, st.sampled_from(["&", "|", "->", "until"])).map(lambda t: f"({t[0]}) {t[2]} ({t[1]})"),
    )


LOCATIONS = ["kitchen", "garage", "groceries", "cabinets", "bedroom", "person"]
ACTIONS = [act("grab", "groceries"), act("grab", "toy"), act("put", "groceries", "cabinets"), act("say", '"hello"'),
           act("tell", "Cinderella")]


def deterministic_program(seed: int) -> Program:
    rng = random.Random(seed)
    n = rng.randint(1, 4)
    states = [(rng.choice(LOCATIONS), [rng.choice(ACTIONS) for _ in range(rng.randint(0, 2))]) for _ in range(n)]
    first_event = rng.choice([None, None, APPROACH])
    trans = [(START, "r0v0", first_event)] + [(f"r0v{i}", f"r0v{i + 1}", None) for i in range(n - 1)]
    loop = rng.choice([None, rng.randrange(n)])
    if loop is not None:
        trans.append((f"r0v{n - 1}", f"r0v{loop}", None))
    return program(states, trans, loop_to=f"r0v{loop}" if loop is not None else None)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(seed=st.integers(0, 10_000), text=formulas())
def test_checker_agrees_with_the_lasso_oracle(home, seed, text):
    prog = deterministic_program(seed)
    configs = ConfigGraph(StepGraph(prog, home))
    assume(all(len(s) == 1 for s in configs.successors))  # no event choice: a single run
    prop = parse_property(text, home)
    result = check_property(configs, prop)
    path, loop = the_run(configs)
    assert result.holds == lasso_eval(prop.formula, labels_of(configs, path), loop)[0]


def nondeterministic_program(seed: int) -> Program:
    rng = random.Random(seed)
    prog = deterministic_program(seed)
    states = [(s.location, list(s.actions)) for s in prog.states[1:]]
    trans = [(t.source, t.target, t.event) for t in prog.transitions]
    n = len(states)
    for _ in range(rng.randint(1, 3)):
        trans.append((rng.choice([START] + [f"r0v{i}" for i in range(n)]), f"r0v{rng.randrange(n)}",
                      rng.choice([None, APPROACH, HEAR_YES])))
    return program(states, trans, loop_to=prog.recordings[0].loop_to)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(seed=st.integers(0, 10_000), text=formulas())
def test_every_counterexample_is_a_run_that_breaks_the_property(home, seed, text):
    prog = nondeterministic_program(seed)
    configs = ConfigGraph(StepGraph(prog, home))
    prop = parse_property(text, home)
    result = check_property(configs, prop)
    if result.holds:
        return
    cx = result.counterexample
    ids = list(cx.configs)
    assert [configs.position(c) for c in ids] == [s.position for s in cx.steps]
    assert ids[0] == 0
    for a, b in zip(ids, ids[1:]):
        assert b in configs.successors[a]
    assert ids[cx.loop_start] in configs.successors[ids[-1]]
    assert lasso_eval(prop.formula, labels_of(configs, ids), cx.loop_start)[0] is False

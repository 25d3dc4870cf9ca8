"""The bounded-length backends (CP-SAT, Z3) against the A* reference.

On every reference recording and example, and on generated problems, the three backends agree on
the status and the optimal cost, and every trace passes the independent checker. CP-SAT and Z3
return the same trace (both compute the unique lexicographically smallest optimal trace); against
A* the bounded trace is never worse in (length, order), and on the reference suite it is the same.
"""

from __future__ import annotations

import importlib
import sys
import time

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from problems import reference_examples
from reference_hints import command

from tabula.errors import BackendError
from tabula.model import (
    ActionCall, ActionSchema, ActionType, Clause, CommandHint, Hints, Hole, Parameter, ParamRef, Penalties, Region, Speech,
    World, WorldObject,
)
from tabula.model.load import load_domain
from tabula.model.robot import UNKNOWN
from tabula.sketch import waypoints_from_regions
from tabula.synthesis import Status, build_problem, evaluate, get_backend
from tabula.synthesis.backends.astar import AStarBackend
from tabula.synthesis.bounded.analysis import analyse

HOME = load_domain("home")
BOUNDED = ("cpsat", "z3")


def indices(problem, trace):
    return tuple(problem.by_action[a].index for a in trace.actions)


def order_key(problem, result):
    return (result.cost.total, len(result.trace.actions), indices(problem, result.trace))


def solve_all(problem, astar=None):
    """A*, CP-SAT as configured by default (its lower bound from the exact search), and Z3 without
    that bound, so that its proof does not depend on A*'s bounds."""
    results = {"astar": (astar or AStarBackend(time_limit=20)).solve(problem)}
    results["cpsat"] = get_backend("cpsat").solve(problem)
    results["z3"] = get_backend("z3", exact_bound=False).solve(problem)
    return results


def assert_agree(problem, results, *, same_trace_as_astar=False):
    """Same status and cost; admissible traces; CP-SAT and Z3 identical; never worse than A*."""
    ref = results["astar"]
    cp, z3 = results["cpsat"], results["z3"]
    assert cp.status == z3.status
    assert (cp.trace, cp.cost) == (z3.trace, z3.cost)
    astar_gave_up = ref.status is Status.timeout  # its limits (generated problems only; see _check_generated)
    if astar_gave_up:
        assert cp.status in (Status.infeasible, Status.optimal)
    else:
        assert cp.status == ref.status, (cp.reason, ref.reason)
    if cp.status is Status.infeasible:
        assert cp.reason and z3.reason
        return
    assert cp.status is Status.optimal
    for name, r in results.items():
        if r.trace is None:
            continue
        report = evaluate(problem, r.trace)
        assert report.admissible, (name, r.trace, report.violations)
        assert report.cost == r.cost, name
    if ref.trace is not None and astar_gave_up:
        assert cp.cost.total <= ref.cost.total
    elif ref.trace is not None:
        assert cp.cost.total == ref.cost.total, (str(cp.trace), str(ref.trace))
        assert order_key(problem, cp) <= order_key(problem, ref), (str(cp.trace), str(ref.trace))
        if same_trace_as_astar:
            assert cp.trace == ref.trace


# ---------------------------------------------------------------- registry and options


@pytest.mark.parametrize("name", BOUNDED)
def test_backend_is_registered_with_working_defaults(name):
    backend = get_backend(name)
    assert backend.name == name
    assert get_backend(name, time_limit=5.0).time_limit == 5.0


@pytest.mark.parametrize("name, package", [("cpsat", "ortools"), ("z3", "z3")])
def test_missing_solver_is_reported_not_crashed_on(name, package, monkeypatch):
    module = f"tabula.synthesis.backends.{name}"
    monkeypatch.delitem(sys.modules, module, raising=False)
    for loaded in [m for m in sys.modules if m == package or m.startswith(package + ".")]:
        monkeypatch.delitem(sys.modules, loaded)
    monkeypatch.setitem(sys.modules, package, None)  # makes "import package" fail as if not installed
    with pytest.raises(BackendError, match=package):
        get_backend(name)
    monkeypatch.undo()
    importlib.import_module(module)


# ---------------------------------------------------------------- the reference suite and examples


@pytest.mark.parametrize("example", reference_examples(), ids=lambda e: e.id)
def test_reference_recordings_agree_with_astar(example):
    results = solve_all(example.problem)
    assert results["astar"].status is Status.optimal
    assert_agree(example.problem, results, same_trace_as_astar=True)
    assert results["cpsat"].cost.total == example.astar_cost


def _every_fourth(examples):
    """Every fourth example in the default run (the largest, T29, among them), the rest under ``-m slow``."""
    return [pytest.param(e, id=e.id, marks=() if k % 4 == 0 or e.id.startswith("T29") else pytest.mark.slow)
            for k, e in enumerate(examples)]


@pytest.mark.parametrize("example", _every_fourth(reference_examples()))
def test_z3_answers_alike_on_its_smt_and_sat_cores(example):
    """Z3 runs on its SMT core by default (faster on these models); its SAT core is kept as an option, and
    both prove the same trace (every reference recording in the slow run)."""
    from tabula.synthesis.backends.z3 import Z3Backend

    smt = Z3Backend(core="smt", exact_bound=False).solve(example.problem)
    sat = Z3Backend(core="sat", exact_bound=False).solve(example.problem)
    assert smt.status is sat.status is Status.optimal
    assert (smt.trace, smt.cost) == (sat.trace, sat.cost)
    assert smt.cost.total == example.astar_cost


def test_an_unknown_z3_core_is_bad_input_naming_it():
    from tabula.errors import InputError
    from tabula.synthesis.backends.z3 import Z3Backend

    with pytest.raises(InputError, match=r"^core: .*smt, sat \(got 'lp'\)"):
        Z3Backend(core="lp")


def _example_problems():
    from conftest import EXAMPLES

    from tabula.errors import LanguageError
    from tabula.bench import recording_problems as case_problems

    found = []
    for path in EXAMPLES:
        try:
            problems = case_problems(path)
        except LanguageError as exc:  # no WordNet data installed
            pytest.skip(f"language front end unavailable: {exc}")
        found += [pytest.param(p, id=f"{path.stem}#{k}") for k, p in enumerate(problems)]
    return found


def test_examples_agree_with_astar():
    for param in _example_problems():
        (problem,) = param.values
        assert_agree(problem, solve_all(problem))


# ---------------------------------------------------------------- statuses and reasons


def home_world(**rooms: tuple[str, ...]) -> World:
    return World(regions=tuple(Region(name=r.replace("_", " "), objects=tuple(WorldObject(name=o) for o in objs))
                               for r, objs in rooms.items()))


def hints(*commands: CommandHint, detached: tuple[str, ...] = ()) -> Hints:
    return Hints(clauses=(Clause(text="", kind="command", commands=commands, detached=detached),))


@pytest.mark.parametrize("name", BOUNDED)
def test_hint_matching_no_action_is_infeasible_with_a_reason(name):
    p = build_problem(HOME, home_world(kitchen=()), waypoints_from_regions(["kitchen", "kitchen"]),
                      hints(command("put", "unicorn", "cabinets")))
    result = get_backend(name).solve(p)
    assert result.status is Status.infeasible
    assert "core command 1" in result.reason and "put(unicorn, cabinets)" in result.reason


@pytest.mark.parametrize("name", BOUNDED)
def test_unreachable_precondition_is_infeasible_with_a_reason(name):
    """tell needs the robot at a person; no move target is one (relaxed reachability proves it)."""
    p = build_problem(HOME, home_world(kitchen=(), garage=()), waypoints_from_regions(["kitchen", "garage"]),
                      hints(command("tell", "Cinderella")))
    result = get_backend(name).solve(p)
    assert result.status is Status.infeasible
    assert "tell(Cinderella)" in result.reason and "never" in result.reason


def _lock_problem():
    """Reachability passes (lock is enabled somewhere) but no order works: once the robot locks
    itself in at a waypoint it can no longer travel to the next one; only the full search at the
    structural bound proves it."""
    lock = ActionSchema(
        name="lock", types=(ActionType.command,), params=(Parameter(name="at", category="room"),),
        preconditions={"currLocation": ParamRef(param="at")}, postconditions={"canTravel": False},
    )
    domain = HOME.model_copy(update={"actions": HOME.actions + (lock,)})
    world = home_world(kitchen=(), garage=(), home_base=())
    return build_problem(domain, world, waypoints_from_regions(["home base", "kitchen", "garage"]),
                         hints(command("lock", "kitchen")))


@pytest.mark.parametrize("name", BOUNDED)
def test_infeasibility_found_by_the_search_is_proved_at_the_structural_bound(name):
    p = _lock_problem()
    analysis = analyse(p)
    assert analysis.reason is None
    result = get_backend(name).solve(p)
    assert result.status is Status.infeasible
    assert result.stats.length_bound == analysis.structural_bound
    assert "waypoint 2 ('garage')" in result.reason
    assert AStarBackend().solve(p).status is Status.infeasible


def test_nothing_required_is_infeasible_as_in_astar():
    p = build_problem(HOME, home_world(garage=(), kitchen=()), waypoints_from_regions(["garage"]), Hints(),
                      rejoin=("kitchen",))
    results = solve_all(p)
    assert {r.status for r in results.values()} == {Status.infeasible}
    assert "nothing to do" in results["cpsat"].reason


def test_a_rejoin_may_come_without_first_visits():
    """The attached recording's only waypoint is a state the program already has: move there, done."""
    p = build_problem(HOME, home_world(garage=(), hallway=()), waypoints_from_regions(["hallway", "garage"]),
                      Hints(), rejoin=("garage",))
    results = solve_all(p)
    assert_agree(p, results, same_trace_as_astar=True)
    trace = results["cpsat"].trace
    assert trace.rejoins and trace.first_visits == 0 and results["cpsat"].cost.total == 0


@pytest.mark.parametrize("name", BOUNDED)
def test_timeout_is_a_status_with_the_best_trace_if_any(name):
    example = next(e for e in reference_examples() if e.id.startswith("T29"))
    result = get_backend(name).solve(example.problem, time_limit=1e-6)
    assert result.status in (Status.timeout, Status.optimal)
    if result.status is Status.timeout:
        assert result.reason
    if result.trace is not None:
        assert evaluate(example.problem, result.trace).admissible


@pytest.mark.parametrize("name", BOUNDED)
def test_solving_is_deterministic(name):
    example = next(e for e in reference_examples() if e.id.startswith("T7_"))
    first, second = (get_backend(name).solve(example.problem) for _ in range(2))
    assert (first.status, first.trace, first.cost, first.created) == (second.status, second.trace, second.cost,
                                                                     second.created)
    assert first.stats.length_bound == second.stats.length_bound


@pytest.mark.parametrize("penalties", [Penalties(empty_waypoint=0), Penalties(new_action=0)], ids=["ew0", "na0"])
def test_zero_penalties_use_the_structural_bound(penalties):
    """With free visits or free actions no cost bounds the trace length (the structural bound does),
    but a trace whose cost meets the proved lower bound, and fits within N, settles the bound loop:
    every trace as cheap and no longer fits too."""
    p = build_problem(HOME, home_world(kitchen=("cabinets",), garage=()),
                      waypoints_from_regions(["garage", "kitchen", "garage"]),
                      hints(command("say", Speech(text="hello"))), penalties)
    analysis = analyse(p)
    results = solve_all(p)
    assert_agree(p, results)
    assert analysis.cost_bound(results["z3"].cost.total) == analysis.structural_bound
    for name in BOUNDED:
        r = results[name]
        assert r.stats.lower_bound == r.cost.total and len(r.trace.actions) <= r.stats.length_bound
        assert r.stats.length_bound < analysis.structural_bound


def test_bound_argument_on_a_reference_case():
    """T1: cost 2 bounds the first visits to 4 positions (each visit costs at least 1, so 5
    positions cost at least 3), and the optimum is proved at a bound of at least that."""
    example = next(e for e in reference_examples() if e.id.startswith("T1_"))
    analysis = analyse(example.problem)
    assert analysis.lower_bound(5) == 3 and analysis.cost_bound(2) == 4
    result = get_backend("cpsat").solve(example.problem)
    assert result.stats.length_bound >= 4


# ---------------------------------------------------------------- shared result assembly, solver runs, logging


def _t1():
    return next(e for e in reference_examples() if e.id.startswith("T1_")).problem


def test_a_claimed_cost_the_checker_disagrees_with_is_an_error_at_an_optimum():
    from tabula.errors import SynthesisError
    from tabula.synthesis.backends.base import Answer, assemble
    from tabula.synthesis.result import Stats

    problem = _t1()
    trace = AStarBackend().solve(problem).trace
    stats = Stats(backend="test", seconds=0.0)
    cost = evaluate(problem, trace).cost.total
    assert assemble(problem, Answer(Status.optimal, trace, encoded_cost=cost), stats).trace == trace
    with pytest.raises(SynthesisError, match="disagrees with the checker"):
        assemble(problem, Answer(Status.optimal, trace, encoded_cost=cost + 1), stats)
    timed_out = assemble(problem, Answer(Status.timeout, trace, "late", encoded_cost=cost + 1), stats)
    assert timed_out.trace == trace and timed_out.reason == "late"  # overstated, not understated: kept


def test_an_inadmissible_trace_found_before_a_time_limit_is_dropped():
    from tabula.synthesis.backends.base import Answer, assemble
    from tabula.synthesis.result import Stats

    problem = _t1()
    trace = AStarBackend().solve(problem).trace
    cut = trace.model_copy(update={"actions": trace.actions[:1], "first_visits": 1})
    result = assemble(problem, Answer(Status.timeout, cut, "late", encoded_cost=99), Stats(backend="t", seconds=0))
    assert result.trace is None and result.status is Status.timeout and result.reason == "late"


@pytest.mark.parametrize("name", BOUNDED)
def test_solver_runs_answer_with_statuses(name):
    from tabula.synthesis.bounded.analysis import analyse as analysis_of

    problem = _t1()
    run = get_backend(name).new_run(problem, analysis_of(problem), 4, False)
    status, solution = run.minimize(run.encoding.objective(), 10)
    assert status is Status.optimal and solution.cost == 2
    status, solution = run.satisfy(10)
    assert status is Status.feasible and solution is not None
    run.encoding.formula.clause([])
    assert run.satisfy(10) == (Status.infeasible, None)


@pytest.mark.parametrize("name", BOUNDED)
def test_the_bound_loop_logs_each_solve_at_debug_level(name, caplog):
    with caplog.at_level("DEBUG", logger="tabula.synthesis.bounded.driver"):
        get_backend(name).solve(_t1())
    assert any(r.getMessage().startswith(f"{name}: N=") for r in caplog.records)
    assert any(r.getMessage() == f"{name}: the tie-break is certified by the exact search's bounds"
               for r in caplog.records)
    assert not any(r.getMessage().startswith(f"{name}: lex") for r in caplog.records)
    caplog.clear()
    with caplog.at_level("DEBUG", logger="tabula.synthesis.bounded.driver"):
        get_backend(name, exact_bound=False).solve(_t1())
    assert any(r.getMessage().startswith(f"{name}: lex") for r in caplog.records)
    assert not any("certified" in r.getMessage() for r in caplog.records)


# ---------------------------------------------------------------- generated problems

ROOMS = ("kitchen", "garage", "bedroom")
OBJECTS = ("groceries", "toy", "cabinets", "chest", "person")
SMALL_HINTS = (
    command("put", "groceries", Hole(category="container")),
    command("put", Hole(category="grabbable"), "cabinets"),
    command("grab", "toy"),
    command("say", Speech(text="hi")),
    command("tell", "Cinderella"),
    CommandHint(alternatives=(command("say", Speech(text="hello")).alternatives[0],
                              command("tell", "Hamlet").alternatives[0])),
)
SMALL_CATALOG = frozenset(ROOMS + OBJECTS + ("countertop", "Cinderella", "Hamlet"))


def small_domain():
    return HOME.model_copy(update={"catalog": tuple(e for e in HOME.catalog if e.name in SMALL_CATALOG)})


SMALL_HOME = small_domain()


TRIGGERS = (
    None, ActionCall(action="when_approach"), ActionCall(action="when_take"),
    ActionCall(action="when_receive", args=("groceries",)), ActionCall(action="when_receive", args=("toy",)),
    ActionCall(action="when_receive", args=(Hole(category="grabbable"),)), ActionCall(action="say", args=(Speech(text="yes"),)),
)
CARRIED = ("", "", "toy", "groceries", UNKNOWN)


@st.composite
def small_problems(draw, max_waypoints: int = 3, max_hints: int = 1, events: bool = False):
    rooms = draw(st.lists(st.sampled_from(ROOMS), min_size=2, max_size=3, unique=True))
    placed = draw(st.lists(st.sampled_from(OBJECTS), max_size=2, unique=True))
    where = {o: draw(st.sampled_from(rooms)) for o in placed}
    nested = draw(st.booleans()) and "groceries" not in placed
    regions = []
    for r in rooms:
        objs = [WorldObject(name=o) for o in placed if where[o] == r]
        if nested and r == rooms[0]:
            objs.append(WorldObject(name="car", objects=(WorldObject(name="groceries"),)))
        regions.append(Region(name=r, objects=tuple(objs)))
    sketch = draw(st.lists(st.sampled_from(rooms), min_size=2, max_size=max_waypoints + 1))
    chosen = draw(st.lists(st.sampled_from(SMALL_HINTS), max_size=max_hints))
    detached = draw(st.lists(st.sampled_from(["groceries", "kitchen", "person"]), max_size=1))
    if draw(st.integers(0, 4)) == 0:
        pen = Penalties(**{k: draw(st.integers(0 if k.endswith("creation") else 1, 2))
                           for k in ("creation", "duplicate_creation", "new_action", "empty_waypoint")})
    else:
        pen = Penalties()
    rejoin = tuple(draw(st.lists(st.sampled_from(rooms), max_size=1)))
    h = hints(*chosen, detached=tuple(detached))
    if not events:
        return build_problem(SMALL_HOME, World(regions=tuple(regions)), waypoints_from_regions(sketch), h, pen,
                             rejoin=rejoin)
    return _with_events(draw, World(regions=tuple(regions)), sketch, h, pen, rejoin)


def _with_events(draw, world, sketch, h, pen, rejoin):
    """Main's semantics on top: a trigger with effects (in the start state and at the top of every lasso
    round), a branch's start state, a forbidden rejoin, and the insert knob."""
    trigger = draw(st.sampled_from(TRIGGERS))
    if trigger is not None:
        h = Hints(clauses=(Clause(text="event", kind="event", trigger=trigger), *h.clauses))
    start_state = None
    carried = draw(st.sampled_from(CARRIED))
    if carried:
        start_state = {v.name: v.initial for v in SMALL_HOME.state}
        start_state.update(currLocation=sketch[0], carryingItem=carried)
    forbidden = rejoin if rejoin and draw(st.booleans()) else ()
    insert = draw(st.sampled_from(("liberal", "default", "strict")))
    return build_problem(SMALL_HOME, world, waypoints_from_regions(sketch), h, pen, rejoin=rejoin,
                         start_state=start_state, forbidden_rejoin=forbidden, insert=insert)


def _check_generated(p):
    # generous limits keep a slow A* run from failing the test; a timeout is still checked for soundness
    results = solve_all(p, AStarBackend(node_limit=20_000, time_limit=5))
    assert_agree(p, results, same_trace_as_astar=results["astar"].status is not Status.timeout)


@settings(max_examples=100, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems())
def test_backends_agree_on_generated_problems(p):  # 1,000 more under -m slow, below
    _check_generated(p)


@pytest.mark.slow
@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(max_waypoints=4, max_hints=2))
def test_backends_agree_on_more_generated_problems(p):
    assume(len(p.move_targets) <= 8)
    _check_generated(p)


@settings(max_examples=50, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(max_hints=2, events=True))
def test_backends_agree_on_generated_problems_with_triggers_and_branches(p):
    """Trigger effects in the start state and at every lasso round (whole rounds safe), start states of
    branches (unknown values included), forbidden rejoins and the insert knob: every backend agrees."""
    _check_generated(p)


@pytest.mark.slow
@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(max_waypoints=4, max_hints=2, events=True))
def test_backends_agree_on_more_generated_problems_with_triggers(p):
    assume(len(p.move_targets) <= 8)
    _check_generated(p)


def test_an_object_the_first_move_creates_at_the_start_point_is_free_at_a_later_visit_there():
    """Rule 5 places the first move's creation at the start point, which a later first visit may be at: using
    the object there creates nothing again (found by generated problems; A* once charged it twice)."""
    h = Hints(clauses=(Clause(text="", kind="command", commands=(
        CommandHint(alternatives=(ActionCall(action="put", args=("groceries", Hole(category="container"))),)),)),))
    world = World(regions=(Region(name="kitchen"), Region(name="garage")))
    start = {v.name: v.initial for v in SMALL_HOME.state}
    start.update(currLocation="kitchen", carryingItem="toy")
    p = build_problem(SMALL_HOME, world, waypoints_from_regions(["kitchen", "kitchen", "kitchen"]), h, Penalties(),
                      start_state=start)
    results = solve_all(p)
    assert_agree(p, results)
    r = results["astar"]
    assert r.cost.total == 5 and evaluate(p, r.trace).created == (("countertop", "kitchen"), ("groceries", "kitchen"))
    assert str(r.trace).startswith("moveTo(countertop) put(toy, countertop) moveTo(kitchen)")


# ---------------------------------------------------------------- floors and the level-by-level search


def _root_bounds(problem):
    from tabula.synthesis.search.bounds import Bounds
    from tabula.synthesis.search.space import Space
    from tabula.synthesis.search.tables import Tables

    tables = Tables(problem)
    return Bounds(tables).evaluate(Space(tables).root())


def _assert_floors_hold(problem, result):
    """The floors the bound loop hands the solvers: the root cost bound is at most the optimum, and when
    the optimum equals it, the root length bound is at most the optimal trace's length."""
    cost, length = _root_bounds(problem)
    assert cost <= result.cost.total
    if cost == result.cost.total:
        assert length <= len(result.trace.actions)


@pytest.mark.parametrize("example", reference_examples(), ids=lambda e: e.id)
def test_the_floors_hold_on_reference_recordings(example):
    result = AStarBackend().solve(example.problem)
    assert result.status is Status.optimal
    _assert_floors_hold(example.problem, result)


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(max_hints=2, events=True))
def test_the_floors_hold_on_generated_problems(p):
    result = AStarBackend(node_limit=20_000, time_limit=5).solve(p)
    assume(result.status is Status.optimal)
    _assert_floors_hold(p, result)


@pytest.mark.parametrize("example", reference_examples(), ids=lambda e: e.id)
def test_z3_with_the_floors_gives_astars_trace(example):
    """Z3 as configured by default (floors from the exact search, level-by-level probes) against A*."""
    ref = AStarBackend(time_limit=20).solve(example.problem)
    z3 = get_backend("z3").solve(example.problem)
    assert z3.status is Status.optimal and (z3.trace, z3.cost) == (ref.trace, ref.cost)


def test_a_first_answer_at_both_floors_goes_straight_to_the_tie_break(caplog):
    """On the reference recordings whose first answer costs the root cost bound and is as long as the root
    length bound, no bound-loop solve runs (only the tie-break's), and the answer is still A*'s; on the others the
    bound loop runs. (The driver decides it for every bounded backend; Z3's answers on these recordings are
    checked against A*'s above.)"""
    name = "cpsat"
    shortcut = 0
    for example in reference_examples():
        caplog.clear()
        with caplog.at_level("DEBUG", logger="tabula.synthesis.bounded.driver"):
            result = get_backend(name).solve(example.problem)
        messages = [r.getMessage() for r in caplog.records]
        ref = AStarBackend().solve(example.problem)
        assert result.status is ref.status
        if ref.status is not Status.optimal:
            continue
        assert (result.trace, result.cost) == (ref.trace, ref.cost)
        floors = any("meets the floors" in m for m in messages)
        solves = [m for m in messages if m.startswith(f"{name}: N=") and "meets the floors" not in m]
        assert floors != bool(solves), messages  # either the floors settle it or the bound loop solves
        if floors:
            shortcut += 1
            assert (ref.cost.total, len(ref.trace.actions)) == _root_bounds(example.problem)
    assert shortcut >= 5


def test_beams_sharing_their_bounds_find_what_fresh_beams_find():
    """The first answer's beams of widths 1, 4, 16 share one ``Bounds`` and the cost bounds they met; each
    finds the same trace as a beam of its width on its own."""
    import time

    from tabula.synthesis.search.beam import first_answer
    from tabula.synthesis.search.bounds import Bounds
    from tabula.synthesis.search.tables import Tables

    wide = ("T1_", "T5_", "T11", "T14", "T29", "T32", "groceries_conditional_error", "groceries_incomplete")
    for example in [e for e in reference_examples() if e.id.startswith(wide)]:  # where the wider beams run
        tables = Tables(example.problem)
        bounds, seen = Bounds(tables), {}
        for width in (1, 4, 16):
            deadline = time.perf_counter() + 60
            shared = first_answer(tables, deadline, width=width, bounds=bounds, seen=seen)
            fresh = first_answer(tables, deadline, width=width)
            assert (shared is None) == (fresh is None)
            if shared is not None:
                assert shared[0] == fresh[0] and shared[1].trace == fresh[1].trace, example.id
        assert seen


def test_objective_weights_order_the_sum_as_the_levels():
    from tabula.synthesis.bounded.pb import Objective

    enc = get_backend("cpsat").new_run(_t1(), analyse(_t1()), 4, False).encoding
    objective = enc.objective(2, 5)
    M = enc.max_length + 1
    assert objective.weights == (M, 1) and objective.floors == (2, 5)
    assert objective.weighted() == [(c * M, lit) for c, lit in enc.cost_terms] + list(enc.length_terms)
    assert Objective.single([(3, 7)]).weighted() == [(3, 7)]


def test_z3_meets_a_tight_floor_in_one_probe_and_finds_the_optimum_without_one():
    from tabula.synthesis.bounded.pb import Objective

    problem = _t1()
    optimum = AStarBackend().solve(problem)
    answers = {}
    for floors in ((optimum.cost.total, len(optimum.trace.actions)), (None, None)):
        run = get_backend("z3").new_run(problem, analyse(problem), 4, False)
        enc = run.encoding
        objective = Objective(tuple(enc.objective().levels), enc.objective().weights, floors)
        status, solution = run.minimize(objective, 10)
        assert status is Status.optimal
        answers[floors] = (solution.cost, solution.length, run.objective_bound, run.probes)
    tight, none = answers.values()
    assert tight[:3] == none[:3] == (optimum.cost.total, len(optimum.trace.actions), optimum.cost.total)
    # at most one probe per level, each at its floor, and each bound declared once
    assert tight[3] <= 4


@pytest.mark.parametrize("floor, value, step, probe", [(0, 10, 1, 9), (0, 10, 4, 6), (0, 10, 16, 0), (3, 10, 0, 6),
                                                       (9, 10, 0, 9)])
def test_the_next_probe_steps_down_then_bisects(floor, value, step, probe):
    from tabula.synthesis.backends.z3 import _next_probe

    assert _next_probe(floor, value, step) == probe


@pytest.mark.parametrize("example", [e for e in reference_examples() if e.id.startswith(("T1_", "T29", "T21"))],
                         ids=lambda e: e.id)
def test_z3s_maxsat_engine_races_the_probes_to_astars_trace(example, monkeypatch):
    """With the race started at once (and no floors, which a first answer may meet without a probe), Z3's MaxSAT
    engine runs in its child process beside the probes; whichever proves first, the answer is A*'s."""
    import tabula.synthesis.backends.z3 as z3_backend

    monkeypatch.setattr(z3_backend, "RACE_AFTER", 0.0)
    started = []
    original = z3_backend.Child
    monkeypatch.setattr(z3_backend, "Child", lambda *a, **k: started.append(1) or original(*a, **k))
    ref = AStarBackend().solve(example.problem)
    result = get_backend("z3", exact_bound=False).solve(example.problem)
    assert started and result.status is Status.optimal and (result.trace, result.cost) == (ref.trace, ref.cost)


def _pigeons(holes: int):
    """A solver over ``holes + 1`` pigeons in ``holes`` holes: unsatisfiable, and far too hard to refute in time."""
    import z3

    solver = z3.SimpleSolver()
    p = [[z3.Bool(f"pigeon{i}_{j}") for j in range(holes)] for i in range(holes + 1)]
    for row in p:
        solver.add(z3.Or(row))
    for j in range(holes):
        for i in range(holes + 1):
            for k in range(i + 1, holes + 1):
                solver.add(z3.Or(z3.Not(p[i][j]), z3.Not(p[k][j])))
    return solver


def test_the_maxsat_engines_proof_interrupts_the_probe_under_way(monkeypatch):
    """Every probe made hopeless (a pigeonhole refutation in its place): the MaxSAT engine's proof interrupts the
    one under way, and its optimum is the answer, A*'s trace."""
    import z3

    import tabula.synthesis.backends.z3 as z3_backend

    example = next(e for e in reference_examples() if e.id.startswith("T1_"))
    monkeypatch.setattr(z3_backend, "RACE_AFTER", 0.0)
    hard = _pigeons(12)
    answers = []
    original = z3_backend._check

    def check(solver, seconds, *assumptions):
        if assumptions and str(assumptions[0]).startswith("probe"):
            answer = original(hard, seconds)
            answers.append((answer, hard.reason_unknown()))
            return answer
        return original(solver, seconds, *assumptions)

    monkeypatch.setattr(z3_backend, "_check", check)
    ref = AStarBackend().solve(example.problem)
    result = get_backend("z3", exact_bound=False, time_limit=30).solve(example.problem)
    assert result.status is Status.optimal and (result.trace, result.cost) == (ref.trace, ref.cost)
    assert answers and all(a == z3.unknown and why == "canceled" for a, why in answers)


@pytest.mark.parametrize("example", [e for e in reference_examples() if e.id.startswith(("T1_", "T21", "T29"))],
                         ids=lambda e: e.id)
def test_z3_minimises_alike_from_a_hint_checked_or_from_the_trace_it_describes(example):
    """Z3 takes a hint as its first model after a check under the hint's literals, or, given the admissible trace
    they describe, that trace unchecked: the optimum at the bound is the same, A*'s."""
    from tabula.synthesis.backends.z3 import Z3Backend
    from tabula.synthesis.bounded.decode import Solution
    from tabula.synthesis.search.beam import first_answer
    from tabula.synthesis.search.tables import Tables

    problem = example.problem
    cost, built = first_answer(Tables(problem), time.perf_counter() + 10, width=16)
    trace = Solution(built.indices, built.trace, cost, len(built.indices), built.prefix, built.close, built.rejoin)
    analysis = analyse(problem)
    N = max(analysis.initial_bound(), len(trace.prefix))
    found = []
    for solution in (None, trace):
        run = Z3Backend().new_run(problem, analysis, N, False)
        run.hint(trace.literals(run.encoding), solution)
        status, best = run.minimize(run.encoding.objective(), 20)
        assert status is Status.optimal
        assert evaluate(problem, best.trace).admissible
        found.append((best.cost, best.length))
    ref = AStarBackend().solve(problem)
    assert found[0] == found[1] == (ref.cost.total, len(ref.trace.actions))  # these optima fit their first bound

"""Numbers the backends see: the penalty range, where every backend computes the same answer.

Penalties are whole numbers from PENALTY_MIN to PENALTY_MAX (docs/formats.md, "penalties"); a case
outside that range is bad input naming the field, in both formats. Inside it, A*, CP-SAT and Z3
return the same status, cost and trace, checked at the ends of the range (every combination of the
smallest, a middle and the largest weight in the slow run).
"""

from __future__ import annotations

import itertools
import json

import pytest
from pydantic import ValidationError
from reference_hints import HELLO, PUT_AWAY

from tabula.errors import InputError
from tabula.model import Clause, Hints, Penalties, Region, World, WorldObject
from tabula.model.case import PENALTY_MAX, PENALTY_MIN
from tabula.model.load import load_case, load_domain
from tabula.sketch import waypoints_from_regions
from tabula.synthesis import build_problem, evaluate, get_backend

HOME = load_domain("home")
KEYS = ("creation", "duplicate_creation", "new_action", "empty_waypoint")
LEGACY = {"creation": "PENALTY_CREATION", "duplicate_creation": "PENALTY_DUPLICATE_CREATION",
          "new_action": "PENALTY_NEW_ACTION", "empty_waypoint": "PENALTY_EMPTY_WAYPOINT"}


def _hints(*commands, detached=()):
    return Hints(clauses=(Clause(text="", kind="command", commands=commands, detached=detached),))


WORLD = World(regions=(
    Region(name="home base"),
    Region(name="garage", objects=(WorldObject(name="car", objects=(WorldObject(name="groceries"),)),)),
    Region(name="kitchen", objects=(WorldObject(name="cabinets"),)),
    Region(name="bedroom"),
))

PROBLEMS = {
    # a lasso: groceries put away, sketch drawn as a loop
    "lasso": (["home base", "garage", "kitchen", "garage"], _hints(PUT_AWAY)),
    # a path with speech and an empty visit
    "path": (["home base", "garage", "kitchen", "bedroom"], _hints(HELLO)),
    # a creation: the toy is not in the world
    "creation": (["home base", "bedroom", "kitchen"], _hints(PUT_AWAY, detached=("toy",))),
}


def _problem(name: str, penalties: Penalties):
    sketch, hints = PROBLEMS[name]
    return build_problem(HOME, WORLD, waypoints_from_regions(sketch), hints, penalties)


def _agree(p) -> None:
    results = {b: get_backend(b).solve(p, time_limit=60) for b in ("astar", "cpsat", "z3")}
    statuses = {b: r.status for b, r in results.items()}
    assert len(set(statuses.values())) == 1, statuses
    traces = {b: (r.trace, r.cost) for b, r in results.items()}
    assert traces["astar"] == traces["cpsat"] == traces["z3"], traces
    if results["astar"].trace is not None:
        assert evaluate(p, results["astar"].trace).admissible


ENDS = [
    dict.fromkeys(KEYS, PENALTY_MAX),
    dict.fromkeys(KEYS, PENALTY_MIN) | {"empty_waypoint": 1},
    {"creation": PENALTY_MAX, "duplicate_creation": PENALTY_MAX, "new_action": 1, "empty_waypoint": 1},
    {"creation": 1, "duplicate_creation": 0, "new_action": PENALTY_MAX, "empty_waypoint": 1},
    {"creation": 1, "duplicate_creation": 1, "new_action": 1, "empty_waypoint": PENALTY_MAX},
    {"creation": 0, "duplicate_creation": PENALTY_MAX, "new_action": PENALTY_MAX, "empty_waypoint": 0},
]


@pytest.mark.parametrize("name", sorted(PROBLEMS))
@pytest.mark.parametrize("weights", ENDS, ids=lambda w: "-".join(str(w[k]) for k in KEYS))
def test_backends_agree_at_the_ends_of_the_penalty_range(name, weights):
    _agree(_problem(name, Penalties(**weights)))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PROBLEMS))
@pytest.mark.parametrize("values", list(itertools.product((PENALTY_MIN, 7, PENALTY_MAX), repeat=4)),
                         ids=lambda v: "-".join(map(str, v)))
def test_backends_agree_across_the_penalty_range(name, values):
    _agree(_problem(name, Penalties(**dict(zip(KEYS, values)))))


@pytest.mark.parametrize("key", KEYS)
@pytest.mark.parametrize("value", [PENALTY_MIN - 1, PENALTY_MAX + 1, 2**62])
def test_the_model_rejects_a_penalty_outside_the_range(key, value):
    with pytest.raises(ValidationError):
        Penalties(**{key: value})


@pytest.mark.parametrize("legacy", [False, True])
@pytest.mark.parametrize("value, message", [(PENALTY_MAX + 1, f"penalty must be at most {PENALTY_MAX}"),
                                            (-1, "penalty must not be negative")])
def test_a_case_with_a_penalty_outside_the_range_is_bad_input_naming_the_field(tmp_path, reference_dir, legacy,
                                                                               value, message):
    if legacy:
        data = json.loads((reference_dir / "cases" / "T1_groceries.json").read_text())
        data["penalties"]["PENALTY_NEW_ACTION"] = value
        field = "penalties.PENALTY_NEW_ACTION"
    else:
        data = {"format": "tabula-case/1", "domain": "home", "world": {"regions": [{"name": "kitchen"}]},
                "recordings": [{"utterance": "say hello", "sketch": ["kitchen", "kitchen"]}],
                "penalties": {"new_action": value}}
        field = "penalties.new_action"
    path = tmp_path / "case.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InputError) as error:
        load_case(path)
    assert str(error.value) == f"{field}: {message} (got {value})"


def test_the_largest_weights_load(tmp_path):
    data = {"format": "tabula-case/1", "domain": "home", "world": {"regions": [{"name": "kitchen"}, {"name": "garage"}]},
            "recordings": [{"utterance": "say hello", "sketch": ["kitchen", "garage"]}],
            "penalties": dict.fromkeys(KEYS, PENALTY_MAX)}
    path = tmp_path / "case.json"
    path.write_text(json.dumps(data))
    assert load_case(path).penalties == Penalties(**dict.fromkeys(KEYS, PENALTY_MAX))

"""Time limits are limits: nonsense values are bad input for every backend alike, and a solve with a
small limit on a hard problem comes back with a status, the best trace it has and a lower bound.

The margin past the limit is stated in docs/synthesis.md ("Anytime answers and time limits"); speed is
not asserted here beyond a generous bound on the limit itself.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import pytest

from tabula.bench import ladder_problem
from tabula.commands.synthesize import _unproven
from tabula.errors import InputError
from tabula.synthesis import Status, evaluate, get_backend
from tabula.synthesis.result import Cost, Stats, SynthesisResult

BACKENDS = ("astar", "cpsat", "z3")
NONSENSE = [float("nan"), -1, 0, 0.0, float("inf"), "1", True]
MESSAGE = "a time limit must be a positive, finite number of seconds"


@pytest.mark.parametrize("name", BACKENDS)
@pytest.mark.parametrize("value", NONSENSE, ids=repr)
def test_every_backend_rejects_a_nonsense_time_limit_alike(name, value):
    problem = ladder_problem(2, 1, False)
    with pytest.raises(InputError) as error:
        get_backend(name).solve(problem, time_limit=value)
    assert error.value.field == "time_limit" and str(error.value).startswith("time_limit: a time limit must be")
    with pytest.raises(InputError):
        get_backend(name, time_limit=value)


@pytest.mark.parametrize("value", [0, -2, 65, 1.5, "2"], ids=repr)
def test_cpsat_workers_are_a_whole_number_in_range(value):
    with pytest.raises(InputError, match="workers must be a whole number from 1 to 64"):
        get_backend("cpsat", workers=value)


@pytest.mark.parametrize("command", ["synthesize", "bench"])
@pytest.mark.parametrize("value", ["nan", "-1", "0", "inf"])
def test_the_command_line_rejects_a_nonsense_time_limit_in_one_line(run_cli, command, value):
    result = run_cli(command, "examples/groceries.json", "--time-limit", value)
    assert result.code == 2 and len(result.err) == 1
    assert result.err[0].startswith(f"tabula {command}: error: --time-limit: {MESSAGE} (got ")


def test_workers_are_only_for_cpsat(run_cli):
    result = run_cli("synthesize", "examples/groceries.json", "--workers", "2")
    assert result.code == 2 and result.err == ["tabula synthesize: error: --workers: only the cpsat backend runs "
                                               "several workers (got 2)"]
    assert run_cli("synthesize", "examples/groceries.json", "--backend", "cpsat", "--workers", "2").code == 0


@pytest.mark.parametrize("name, limit", [("astar", 0.05), ("cpsat", 0.5), ("z3", 0.5)])
def test_a_small_limit_on_a_hard_rung_returns_with_a_status(name, limit):
    problem = ladder_problem(12, 3, True)
    started = time.perf_counter()
    result = get_backend(name).solve(problem, time_limit=limit)
    assert time.perf_counter() - started < limit + 5  # generous: the stated margin is 0.5 s
    assert result.status in (Status.optimal, Status.feasible, Status.timeout)
    if result.trace is not None:
        assert evaluate(problem, result.trace).admissible
        assert result.stats.lower_bound is not None and 0 <= result.gap <= result.cost.total
    else:
        assert result.status is Status.timeout and result.reason


@dataclass(frozen=True)
class _Outcome:
    index: int
    result: SynthesisResult


@dataclass(frozen=True)
class _Session:
    outcomes: tuple


def _result(status: Status, cost: int | None, lower: int | None) -> SynthesisResult:
    return SynthesisResult(status=status, cost=Cost(actions=cost) if cost is not None else None,
                           stats=Stats(backend="astar", seconds=1.0, lower_bound=lower))


def test_a_recording_that_reaches_the_limit_is_marked_not_proven_optimal(capsys):
    session = _Session((_Outcome(0, _result(Status.optimal, 2, 2)), _Outcome(1, _result(Status.feasible, 5, 4)),
                        _Outcome(2, _result(Status.feasible, 3, 3))))
    _unproven(session, 10.0)
    assert capsys.readouterr().err.splitlines() == [
        "tabula synthesize: recording 1: time limit of 10 s reached; the program is not proven optimal "
        "(cost 5, at most 1 above the optimum)",
        "tabula synthesize: recording 2: time limit of 10 s reached; the program is not proven optimal "
        "(its cost is optimal, its tie-break not proved)",
    ]

"""Precondition safety: on every run, each step's preconditions hold in the robot state it starts from.

Exact: the configuration graph (:mod:`tabula.verify.configs`) holds every reachable (position, robot
state) pair, loops and branches included, so safety holds iff no edge of it breaks a precondition. Each
violation is reported once per program step, with a shortest path from the start.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tabula.program.simulate import StepGraph
from tabula.verify.configs import ConfigGraph, PathStep

__all__ = ["Violation", "SafetyResult", "check_safety"]


@dataclass(frozen=True)
class Violation:
    """A step that can run with a broken precondition: where, which, and a path that gets there."""

    state: str
    recording: int
    action: str
    failed: tuple[str, ...]
    path: tuple[PathStep, ...]
    events: tuple[str, ...]

    @property
    def message(self) -> str:
        return (f"{self.action} at {self.path[-1].position.location} (state {self.state}, recording {self.recording}) "
                f"can run when its precondition fails: {'; '.join(self.failed)}")

    def as_json(self, graph: StepGraph) -> dict[str, Any]:
        return {"message": self.message, "state": self.state, "action": self.action, "failed": list(self.failed),
                "path": [s.as_json(graph) for s in self.path], "events": list(self.events)}


@dataclass(frozen=True)
class SafetyResult:
    """Every unsafe step found, and how many configurations were searched."""

    violations: tuple[Violation, ...]
    configurations: int

    @property
    def ok(self) -> bool:
        return not self.violations


def check_safety(configs: ConfigGraph) -> SafetyResult:
    """Every step of the program that some run reaches with a broken precondition."""
    seen: set[int] = set()
    violations = []
    for c in sorted(configs.failures):
        position = configs.position(c)
        if position.id in seen:
            continue
        seen.add(position.id)
        path = configs.path_to(c)
        state = configs.steps.states[position.state]
        violations.append(Violation(
            position.state, state.recording, position.describe(), configs.failures[c],
            tuple(configs.describe_path(path)), tuple(configs.events_of(path)),
        ))
    return SafetyResult(tuple(violations), len(configs))

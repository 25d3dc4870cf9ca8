"""The finite configuration graph of a program: positions paired with robot states.

A configuration is (position, robot state the position's step starts in). Robot-state values come from
the domain's initial state and from postconditions bound to the program's own arguments, so there are
finitely many; breadth-first exploration from the start configuration reaches every configuration of
every run, loops included (an exact least fixpoint, not a bounded unrolling). Parent pointers give a
shortest path to each configuration.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Sequence

from tabula.program.simulate import Position, RobotState, StepGraph, event_token, script_token, show_value, state_dict

__all__ = ["Config", "ConfigGraph", "PathStep", "explore", "path_from_parents"]


def path_from_parents(parent: Sequence[int | None], node: int) -> list[int]:
    """The path from the root of a breadth-first tree to ``node``, given each node's parent (None at the root)."""
    path = []
    current: int | None = node
    while current is not None:
        path.append(current)
        current = parent[current]
    return path[::-1]


@dataclass(frozen=True)
class Config:
    """A position and the robot state its step starts in (after the event, for a move taken on one)."""

    position: int
    robot: RobotState


@dataclass(frozen=True)
class PathStep:
    """One step of a path reported to a user: the position (with the event taken into it), the robot state
    after its step, and the preconditions the step breaks."""

    index: int
    position: Position
    robot: RobotState
    failed: tuple[str, ...] = ()

    def as_json(self, graph: StepGraph) -> dict:
        p = self.position
        return {
            "step": self.index, "kind": p.kind, "state": p.state, "location": p.location, "action": p.describe(),
            "event": event_token(p.event) if p.event is not None else None,
            "robot": state_dict(graph.domain, self.robot),
            **({"failed_preconditions": list(self.failed)} if self.failed else {}),
        }


class ConfigGraph:
    """Every reachable configuration, its successors, the state after each step and the preconditions it breaks."""

    def __init__(self, steps: StepGraph) -> None:
        self.steps = steps
        self.configs: list[Config] = []
        self.index: dict[Config, int] = {}
        self.successors: list[list[int]] = []
        self.parent: list[int | None] = []
        self.after: list[RobotState] = []
        self.failures: dict[int, tuple[str, ...]] = {}  # config -> preconditions its step breaks
        self._tokens: dict[tuple[str, int], str | None] = {}  # (state, next position) -> script token
        self._last = [steps.is_last(p.id) for p in steps.positions]  # position -> a choice follows its step
        self._steps: dict[int, PathStep] = {}  # config -> its step on the breadth-first path to it
        self._add(Config(steps.start, steps.initial_robot_state()), None)
        queue = deque([0])
        while queue:
            c = queue.popleft()
            config = self.configs[c]
            after, failed = steps.effect(config.position, config.robot)
            self.after[c] = after
            if failed:
                self.failures[c] = failed
            for q in steps.successors[config.position]:
                nxt = Config(q, steps.enter(q, after))
                n = self.index.get(nxt)
                if n is None:
                    n = self._add(nxt, c)
                    queue.append(n)
                self.successors[c].append(n)

    def _add(self, config: Config, parent: int | None) -> int:
        n = len(self.configs)
        self.configs.append(config)
        self.index[config] = n
        self.successors.append([])
        self.parent.append(parent)
        self.after.append(config.robot)
        return n

    def __len__(self) -> int:
        return len(self.configs)

    def position(self, c: int) -> Position:
        return self.steps.positions[self.configs[c].position]

    def path_to(self, c: int) -> list[int]:
        """A shortest configuration path from the start to ``c``."""
        return path_from_parents(self.parent, c)

    def describe_path(self, configs: list[int]) -> list[PathStep]:
        return [self._step(i, c) for i, c in enumerate(configs)]

    def _step(self, i: int, c: int) -> PathStep:
        """Step ``i`` of a path at configuration ``c``; on shortest paths (where ``i`` is the depth of ``c``)
        the step is made once and shared, so reporting many violations stays linear."""
        found = self._steps.get(c)
        if found is not None and found.index == i:
            return found
        step = PathStep(i, self.position(c), self.after[c], self.failures.get(c, ()))
        self._steps.setdefault(c, step)
        return step

    def events_of(self, configs: list[int]) -> list[str]:
        """The event script :func:`tabula.program.simulate.simulate` needs to follow this configuration path
        (each choice's token is worked out once per state and next position)."""
        script = []
        positions, tokens = self.steps.positions, self._tokens
        for a, b in zip(configs, configs[1:]):
            pid = self.configs[a].position
            if self._last[pid]:
                key = (positions[pid].state, self.configs[b].position)
                if key not in tokens:
                    tokens[key] = script_token(self.steps, key[0], key[1])
                token = tokens[key]
                if token is not None:
                    script.append(token)
        return script

    def robot_text(self, robot: RobotState) -> str:
        return ", ".join(f"{v.name}={show_value(value)}" for v, value in zip(self.steps.domain.state, robot))


def explore(steps: StepGraph) -> ConfigGraph:
    return ConfigGraph(steps)

"""Where a recording starts and whether the program it makes is right (docs/semantics.md, "Program
assembly" and "World changes between recordings").

A branch plans from the robot state the program leaves the robot in at the states where its trigger is
heard, and in the world as the program leaves it there. The verifier's configuration graph knows every
robot state those states are reached in; a variable on which they differ is *unknown* (it meets no
precondition until an action sets it), so a plan admissible from the merged state is admissible from each.
After folding a recording in, the program must pass the structural checks and precondition safety; a
rejoin or return that breaks them is ruled out and the recording synthesized again.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from tabula.model import Domain, World, WorldObject
from tabula.model.program import Program
from tabula.model.robot import StateValue, merge_values
from tabula.program.simulate import StepGraph
from tabula.verify.configs import ConfigGraph
from tabula.verify.safety import check_safety
from tabula.verify.structure import check_structure

__all__ = ["Start", "recording_start", "program_problem", "moved"]


@dataclass(frozen=True)
class Start:
    """The robot state a recording starts in before its trigger (by variable name), and its world."""

    state: Mapping[str, StateValue]
    world: World


def recording_start(program: Program, domain: Domain, world: World, listening: Sequence[str]) -> Start | None:
    """Where a branch heard at ``listening`` starts: the robot states after the last step of those states,
    merged, and the world as the shortest run to the first of them leaves it (None if no run gets there)."""
    configs = ConfigGraph(StepGraph(program, domain))
    wanted = set(listening)
    found = [c for c in range(len(configs))
             if configs.steps.is_last(configs.configs[c].position) and configs.position(c).state in wanted]
    if not found:
        return None
    merged = merge_values([configs.after[c] for c in found])
    state = {v.name: value for v, value in zip(domain.state, merged)}
    return Start(state, _world_along(configs, domain, world, configs.path_to(found[0])))


def _world_along(configs: ConfigGraph, domain: Domain, world: World, path: list[int]) -> World:
    """``world`` after the steps of ``path``: an action that empties the hand puts the item it held into the
    other place it names (``put(sign, shelves)`` moves the sign onto the shelves)."""
    carry = next(i for i, v in enumerate(domain.state) if v.name == domain.carry_variable)
    for c in path:
        position = configs.position(c)
        action = position.action
        if position.kind != "act" or action is None:
            continue
        held = configs.configs[c].robot[carry]
        if not isinstance(held, str) or not held or configs.after[c][carry] != "" or held not in action.args:
            continue
        places = [a for a in action.args if isinstance(a, str) and a != held and a in world]
        if places:
            world = moved(world, held, places[-1])
    return world


def moved(world: World, name: str, container: str) -> World:
    """``world`` with object ``name`` (and what it holds) moved into ``container``; unchanged when either is not
    in the world, ``name`` is a region, or the move would put it inside itself."""
    if (name not in world or container not in world or world.is_region(name) or name == container
            or world.is_inside(container, name) or world.container_of(name) == container):
        return world
    found: list[WorldObject] = []

    def without(objs: tuple[WorldObject, ...]) -> tuple[WorldObject, ...]:
        kept = []
        for o in objs:
            if o.name == name:
                found.append(o)
                continue
            kept.append(o.model_copy(update={"objects": without(o.objects)}))
        return tuple(kept)

    regions = tuple(r.model_copy(update={"objects": without(r.objects)}) for r in world.regions)

    def into(owner: str, objs: tuple[WorldObject, ...]) -> tuple[WorldObject, ...]:
        inner = tuple(o.model_copy(update={"objects": into(o.name, o.objects)}) for o in objs)
        return inner + (tuple(found) if owner == container else ())

    return World(regions=tuple(r.model_copy(update={"objects": into(r.name, r.objects)}) for r in regions))


def program_problem(program: Program, domain: Domain, waypoints: Mapping[int, Sequence[str]],
                    worlds: Mapping[int, World]) -> str | None:
    """Why ``program`` is not right — its first structural error or unsafe step, in words — or None."""
    findings = check_structure(program, waypoints, None, worlds)
    errors = [f for f in findings if f.severity == "error"]
    if errors:
        return errors[0].message
    safety = check_safety(ConfigGraph(StepGraph(program, domain)))
    if not safety.ok:
        return safety.violations[0].message
    return None

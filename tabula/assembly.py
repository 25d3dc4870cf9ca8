"""Where a recording starts and whether the program it makes is right (docs/semantics.md, "Program
assembly" and "World changes between recordings").

A branch plans from the robot state the program leaves the robot in at the states where its trigger is
heard, and in the world as the program leaves it there. The verifier's configuration graph knows every
robot state those states are reached in; a variable on which they differ is *unknown* (it meets no
precondition until an action sets it), so a plan admissible from the merged state is admissible from each.
After folding a recording in, the program must pass the structural checks, precondition safety and the
safety constraints (spoken, and the world's avoid regions); a rejoin or return that breaks them is ruled out
and the recording synthesized again. Patrol constraints are checked on the whole program (docs/semantics.md,
"Spoken constraints").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping, Sequence

from tabula.model import Constraint, Domain, World, WorldObject
from tabula.model.program import START, Program
from tabula.model.robot import StateValue, merge_values
from tabula.program.simulate import StepGraph
from tabula.synthesis.constraints import within, world_avoid_regions
from tabula.verify.configs import ConfigGraph
from tabula.verify.safety import check_safety
from tabula.verify.structure import check_structure

if TYPE_CHECKING:
    from tabula.verify.ltl import Counterexample

__all__ = ["Start", "recording_start", "program_problem", "moved", "been_at", "constraint_breach", "liveness_breach"]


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
                    worlds: Mapping[int, World], constraints: Sequence[Constraint] = (),
                    world: World | None = None) -> str | None:
    """Why ``program`` is not right — its first structural error, unsafe step or broken safety constraint
    (``constraints``, and the avoid regions of ``world``, which gives inside-ness), in words — or None."""
    findings = check_structure(program, waypoints, None, worlds)
    errors = [f for f in findings if f.severity == "error"]
    if errors:
        return errors[0].message
    configs = ConfigGraph(StepGraph(program, domain))
    safety = check_safety(configs)
    if not safety.ok:
        return safety.violations[0].message
    return constraint_breach(configs, [c for c in constraints if c.is_safety], world)


def _said(c: Constraint) -> str:
    return f"{c.text!r} ({c.property})"


def constraint_breach(configs: ConfigGraph, constraints: Sequence[Constraint], world: World | None) -> str | None:
    """The first of ``constraints`` (then the avoid regions of ``world``) some run breaks, in words, or None."""
    avoid = world_avoid_regions(world) if world is not None else ()
    if not constraints and not avoid:
        return None
    from tabula.verify.ltl import Always, Atom, Not, Property, check_property  # here: only constraints need LTL
    from tabula.verify.report import constraint_property

    checks = [(constraint_property(c), f"the spoken constraint {_said(c)}") for c in constraints]
    checks += [(Property(f"always !at({r})", Always(Not(Atom("at", r, text=f"at({r})")))),
                f"the avoid region {r} (always !at({r}))") for r in avoid]
    for prop, what in checks:
        if check_property(configs, prop, world).counterexample is not None:
            return f"a run breaks {what}"
    return None


def been_at(program: Program | None, world: World, listening: Sequence[str], firsts: Sequence[str]) -> tuple[str, ...]:
    """The places of ``firsts`` (first places of order constraints) every run of ``program`` has been at when it
    reaches a state of ``listening``: no way from ``start`` gets there without a state in the place."""
    if program is None:
        return ()
    found = []
    for first in dict.fromkeys(firsts):
        at_first = {s.id for s in program.states if within(world, s.location, first)}
        if START in at_first:
            found.append(first)
            continue
        reached, frontier = {START}, [START]
        while frontier:
            for t in program.outgoing(frontier.pop()):
                if t.target not in reached and t.target not in at_first:
                    reached.add(t.target)
                    frontier.append(t.target)
        if not reached & set(listening):
            found.append(first)
    return tuple(found)


def _stops_visiting(cx: "Counterexample", place: str) -> str:
    """How a run that breaks ``always eventually at(place)`` goes on forever, in words."""
    loop = cx.steps[cx.loop_start:]
    if any(st.position.kind == "wait" for st in loop):
        return f"a run ends waiting at {loop[0].position.location} forever"
    where = ", ".join(dict.fromkeys(st.position.location for st in loop))
    return f"a run goes round {where} forever without {place}"


def liveness_breach(program: Program, domain: Domain, constraints: Sequence[Constraint],
                    world: World | None) -> str | None:
    """Why ``program`` breaks the first patrol constraint it breaks — and what to sketch — or None."""
    if not any(c.kind == "patrol" for c in constraints):
        return None
    from tabula.verify.ltl import Always, Atom, Eventually, Property, check_property  # here: only patrols need LTL
    from tabula.verify.report import patrol_formula

    configs = None
    for c in (c for c in constraints if c.kind == "patrol"):
        for place in c.places:
            configs = configs or ConfigGraph(StepGraph(program, domain))
            keep = Always(Eventually(Atom("at", place, text=f"at({place})")))
            prop = Property(f"always eventually at({place})", patrol_formula(keep, c))
            cx = check_property(configs, prop, world).counterexample
            if cx is not None:
                return (f"the program does not keep the spoken constraint {_said(c)}: {_stops_visiting(cx, place)}; "
                        f"sketch a loop through {' and '.join(c.places)}")
    return None

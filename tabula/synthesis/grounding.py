"""Grounding one recording's trace problem (docs/semantics.md, "The trace problem"): rule 7 move targets, the
candidate actions in tie-breaking order, the trigger's effects and the initial state; then the spoken
constraints and the insert knob restrict it."""

from __future__ import annotations

from itertools import product
from typing import Iterable, Mapping

from tabula.model import (
    ActionCall,
    CommandHint,
    Constraint,
    Domain,
    GroundAction,
    Hints,
    Hole,
    ParamRef,
    Penalties,
    Speech,
    World,
)
from tabula.model.world import entities_of_category
from tabula.model.robot import StateValue, bind_conditions
from tabula.sketch import Waypoints
from tabula.synthesis.automation import check_insert, restrict
from tabula.synthesis.constraints import constrain
from tabula.synthesis.problem import Grounded, State, TraceProblem, action_key, entity_key

__all__ = ["build_problem"]


def build_problem(
    domain: Domain,
    world: World,
    waypoints: Waypoints,
    hints: Hints,
    penalties: Penalties | None = None,
    rejoin: Iterable[str] = (),
    *,
    start_state: Mapping[str, StateValue] | None = None,
    forbidden_rejoin: Iterable[str] = (),
    insert: str = "liberal",
    constraints: Iterable[Constraint] | None = None,
    been_at: Iterable[str] = (),
) -> TraceProblem:
    """Ground one recording's trace problem (rule 7 move targets, candidate actions, initial state).

    ``start_state`` is the robot state the recording starts in before its trigger (by variable name;
    default: the domain's initial state at the start point): a branch starts where the program leaves the
    robot. ``forbidden_rejoin`` are locations the trace may still visit but not rejoin (a rejoin there would
    be unsafe, docs/semantics.md "Program assembly"). ``constraints`` (default: the hints' own) and the world's
    avoid regions are compiled in by :func:`tabula.synthesis.constraints.constrain`, with ``been_at``; then
    ``insert`` (strict, default, liberal) restricts the remaining candidates to what the utterance names and needs
    (:mod:`tabula.synthesis.automation`)."""
    level = check_insert(insert)
    penalties = penalties or Penalties()
    commands = hints.commands
    _check_hints(domain, commands)
    detached = tuple(dict.fromkeys(hints.detached))
    speech = _speech_texts(commands)
    targets = _move_targets(domain, world, waypoints, commands, detached, tuple(rejoin))
    grounded = _ground_actions(domain, world, commands, speech, targets)
    effects = _trigger_effects(domain, hints.trigger)
    initial = _initial_state(domain, waypoints.start, start_state, effects)
    forbidden = set(forbidden_rejoin)
    problem = TraceProblem(
        domain=domain,
        world=world,
        penalties=penalties,
        start=waypoints.start,
        waypoints=waypoints.points,
        hints=commands,
        detached=detached,
        move_targets=targets,
        candidates=grounded,
        initial_state=initial,
        rejoin=tuple(r for r in dict.fromkeys(rejoin) if r not in forbidden),
        trigger=hints.trigger,
        loop_drawn=waypoints.loop is not None,
        tail=waypoints.tail,
        speech=speech,
        loop_effects=effects,
    )
    constrained = constrain(problem, hints.constraints if constraints is None else constraints, been_at)
    return restrict(constrained, level)


def _check_hints(domain: Domain, commands: tuple[CommandHint, ...]) -> None:
    """Every hinted action exists in the domain and has as many arguments as parameters."""
    from tabula.errors import DomainError

    for i, hint in enumerate(commands):
        for j, alt in enumerate(hint.alternatives):
            schema = domain.actions_by_name.get(alt.action)
            where = f"hints[{i}].alternatives[{j}]"
            if schema is None:
                raise DomainError(f"{where}.action", alt.action, f"domain {domain.name!r} has no such action")
            if len(alt.args) != len(schema.params):
                raise DomainError(
                    f"{where}.args", len(alt.args), f"{alt.action} takes {len(schema.params)} argument(s)"
                )


def _is_abstract_entity(domain: Domain, name: str) -> bool:
    cats = domain.categories_of(name)
    return bool(cats) and all(domain.is_abstract(c) for c in cats)


def _speech_texts(commands: tuple[CommandHint, ...]) -> tuple[str, ...]:
    texts = [a.text for h in commands for alt in h.alternatives for a in alt.args if isinstance(a, Speech)]
    return tuple(dict.fromkeys(texts))


def _named_entities(commands: tuple[CommandHint, ...]) -> list[str]:
    return [a for h in commands for alt in h.alternatives for a in alt.args if isinstance(a, str)]


def _hole_categories(commands: tuple[CommandHint, ...]) -> list[str]:
    return [a.category for h in commands for alt in h.alternatives for a in alt.args if isinstance(a, Hole)]


def _move_targets(
    domain: Domain,
    world: World,
    waypoints: Waypoints,
    commands: tuple[CommandHint, ...],
    detached: tuple[str, ...],
    rejoin: tuple[str, ...],
) -> tuple[str, ...]:
    """Rule 7: waypoints, objects inside them, entities named, entities of holes' categories."""
    found: list[str] = list(waypoints.points)
    for w in waypoints.points:
        if w in world:
            found.extend(world.objects_inside(w))
    found.extend(_named_entities(commands))
    found.extend(detached)
    for category in _hole_categories(commands):
        if not domain.is_abstract(category):
            found.extend(entities_of_category(domain, world, category))
    found.extend(rejoin)
    unique = [t for t in dict.fromkeys(found) if not _is_abstract_entity(domain, t)]
    return tuple(sorted(unique, key=lambda t: entity_key(domain, t)))


def _candidate_values(
    domain: Domain, world: World, action: str, position: int, category: str,
    commands: tuple[CommandHint, ...], speech: tuple[str, ...],
) -> list[Speech | str]:
    if category == "content":
        return [Speech(text=t) for t in speech]
    values: list[str] = list(entities_of_category(domain, world, category))
    for h in commands:
        for alt in h.alternatives:
            if alt.action == action and position < len(alt.args) and isinstance(alt.args[position], str):
                values.append(alt.args[position])  # type: ignore[arg-type]
    return list(dict.fromkeys(values))


def _ground_actions(
    domain: Domain,
    world: World,
    commands: tuple[CommandHint, ...],
    speech: tuple[str, ...],
    targets: tuple[str, ...],
) -> tuple[Grounded, ...]:
    """Every candidate grounded action, in tie-breaking order (moves last)."""
    variable = {v.name: i for i, v in enumerate(domain.state)}
    actions: list[tuple[GroundAction, object]] = []
    for schema in domain.actions:
        if not schema.is_command or schema.is_noop:
            continue
        if schema.name == domain.move_action:
            actions.extend((GroundAction(action=schema.name, args=(t,)), schema) for t in targets)
            continue
        pools = [
            _candidate_values(domain, world, schema.name, i, p.category, commands, speech)
            for i, p in enumerate(schema.params)
        ]
        for args in product(*pools):
            actions.append((GroundAction(action=schema.name, args=tuple(args)), schema))
    actions.sort(key=lambda pair: action_key(domain, pair[0]))
    grounded = []
    for index, (action, schema) in enumerate(actions):
        binding = {p.name: a for p, a in zip(schema.params, action.args)}  # type: ignore[attr-defined]

        def resolve(conds: dict) -> tuple[tuple[int, bool | str], ...]:
            out = []
            for var, value in conds.items():
                if isinstance(value, ParamRef):
                    bound = binding[value.param]
                    value = bound.text if isinstance(bound, Speech) else bound
                out.append((variable[var], value))
            return tuple(out)

        is_move = schema.name == domain.move_action  # type: ignore[attr-defined]
        params = schema.params  # type: ignore[attr-defined]
        entity_args = tuple(a for a in action.args if isinstance(a, str))
        physical = () if is_move else tuple(
            a for p, a in zip(params, action.args) if isinstance(a, str) and not domain.is_abstract(p.category)
        )
        grounded.append(
            Grounded(
                index=index, action=action, is_move=is_move,
                pre=resolve(schema.preconditions), post=resolve(schema.postconditions),  # type: ignore[attr-defined]
                physical_args=physical, entity_args=entity_args,
            )
        )
    return tuple(grounded)


def _trigger_effects(domain: Domain, trigger: ActionCall | None) -> tuple[tuple[int, StateValue], ...]:
    """The trigger's postconditions as (variable index, value); one bound to a hole is unknown."""
    if trigger is None or trigger.action not in domain.actions_by_name:
        return ()
    return tuple(bind_conditions(domain, trigger.action, trigger.args, domain.action(trigger.action).postconditions))


def _initial_state(
    domain: Domain, start: str, given: Mapping[str, StateValue] | None = None,
    effects: tuple[tuple[int, StateValue], ...] = (),
) -> State:
    """The state the recording starts in: ``given`` (the state the program leaves the robot in), or else the
    domain's initial state with the location set to the recording's start point; then its trigger's effects
    (the event happens before the first move, docs/verify.md "Runs")."""
    values: list[StateValue] = []
    for v in domain.state:
        if given is not None:
            if v.name not in given:
                from tabula.errors import DomainError

                raise DomainError("start_state", v.name, "the start state gives no value for this variable")
            values.append(given[v.name])
        else:
            values.append(start if v.name == domain.location_variable else v.initial)
    for i, value in effects:
        values[i] = value
    return tuple(values)

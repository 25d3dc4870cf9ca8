"""The trace problem of one recording (docs/semantics.md, "The trace problem"), grounded once.

A :class:`TraceProblem` holds everything a backend needs and nothing it must recompute:
the waypoints, the core-command hints, the detached entities, the candidate move targets
(rule 7), the grounded candidate actions in tie-breaking order, the robot-state variables and
the initial state, and the penalties. It also offers the primitive semantics every backend
shares (preconditions, effects, locality, matching), each a small function with one job.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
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
from tabula.model.world import entities_of_category, entity_categories
from tabula.model.robot import UNKNOWN, StateValue
from tabula.sketch import Waypoints

__all__ = ["Grounded", "TraceProblem", "build_problem", "entity_key", "action_key"]

State = tuple[StateValue, ...]
"""Robot-state values in the domain's variable order (None: undefined; ``UNKNOWN``: meets no precondition)."""


def entity_key(domain: Domain, name: str) -> tuple:
    """Tie-breaking order of entities: catalog order, then names the catalog lacks, by name."""
    index = domain.entity_order.get(name)
    return (0, index, "") if index is not None else (1, 0, name)


def _arg_key(domain: Domain, arg: Speech | str) -> tuple:
    if isinstance(arg, Speech):
        return (2, 0, arg.text)
    return entity_key(domain, arg)


def action_key(domain: Domain, action: GroundAction) -> tuple:
    """Tie-breaking order of actions: non-move first, then domain order, then arguments."""
    return (
        action.action == domain.move_action,
        domain.action_order.get(action.action, len(domain.actions)),
        tuple(_arg_key(domain, a) for a in action.args),
    )


@dataclass(frozen=True)
class Grounded:
    """A candidate action with its conditions resolved to (variable index, value) pairs."""

    index: int
    action: GroundAction
    is_move: bool
    pre: tuple[tuple[int, bool | str], ...]
    post: tuple[tuple[int, bool | str], ...]
    physical_args: tuple[str, ...]  # arguments that must be local (rule 5)
    entity_args: tuple[str, ...]  # every entity argument (rule 3)


@dataclass(frozen=True)
class TraceProblem:
    """One recording's synthesis problem; build it with :func:`build_problem`.

    ``rejoin`` lists locations of states that earlier recordings' programs already have: an
    attached recording may end by moving to one of them (the existing program goes on from there).
    ``initial_state`` is the state the recording starts in, after its trigger's effects; ``loop_effects``
    are those effects again, as ``(variable index, value)``: a lasso waits for the trigger at the top of
    every round, so the move that closes it, and each later move into the cycle's first visit, starts in
    the state after them (docs/semantics.md, "Revisits and lassos").
    ``constraints`` are the spoken constraints the problem was built under and ``been_at`` the first places of
    order constraints the recording starts having been at; they are compiled into the candidates, targets and
    state (one extra variable per order constraint, after the domain's), and the checker reads them
    (docs/semantics.md, "Spoken constraints").
    """

    domain: Domain
    world: World
    penalties: Penalties
    start: str
    waypoints: tuple[str, ...]
    hints: tuple[CommandHint, ...]
    detached: tuple[str, ...]
    move_targets: tuple[str, ...]
    candidates: tuple[Grounded, ...]
    initial_state: State
    rejoin: tuple[str, ...] = ()
    trigger: ActionCall | None = None
    loop_drawn: bool = False
    tail: tuple[str, ...] = ()
    speech: tuple[str, ...] = field(default=())
    loop_effects: tuple[tuple[int, StateValue], ...] = ()
    constraints: tuple[Constraint, ...] = ()
    been_at: tuple[str, ...] = ()

    # ------------------------------------------------------------ lookups

    @cached_property
    def moves(self) -> tuple[Grounded, ...]:
        return tuple(g for g in self.candidates if g.is_move)

    @cached_property
    def non_moves(self) -> tuple[Grounded, ...]:
        return tuple(g for g in self.candidates if not g.is_move)

    @cached_property
    def by_action(self) -> dict[GroundAction, Grounded]:
        return {g.action: g for g in self.candidates}

    @cached_property
    def variable_index(self) -> dict[str, int]:
        return {v.name: i for i, v in enumerate(self.domain.state)}

    @cached_property
    def carry_index(self) -> int:
        return self.variable_index[self.domain.carry_variable]

    @cached_property
    def location_index(self) -> int:
        return self.variable_index[self.domain.location_variable]

    @cached_property
    def hint_matches(self) -> tuple[frozenset[int], ...]:
        """For each hint, the candidate indices that match it."""
        return tuple(
            frozenset(g.index for g in self.candidates if self.matches_hint(g.action, h)) for h in self.hints
        )

    @cached_property
    def waypoint_matches(self) -> tuple[frozenset[int], ...]:
        """For each waypoint, the move candidates whose target matches it (rule 1)."""
        return tuple(
            frozenset(g.index for g in self.moves if self.matches_waypoint(g.action.args[0], w)) for w in self.waypoints
        )

    @cached_property
    def detached_matches(self) -> tuple[frozenset[int], ...]:
        """For each detached entity, the candidates that take it (or a location inside it)."""
        return tuple(
            frozenset(g.index for g in self.candidates if any(self.covers(e, a) for a in g.entity_args))
            for e in self.detached
        )

    # ------------------------------------------------------------ semantics

    def matches_waypoint(self, target: str, waypoint: str) -> bool:
        """Rule 1: ``moveTo(target)`` matches a waypoint it equals or lies (transitively) inside."""
        return target == waypoint or (target in self.world and self.world.is_inside(target, waypoint))

    def covers(self, entity: str, arg: str) -> bool:
        """Rule 3: ``arg`` names ``entity`` or a location inside it."""
        return arg == entity or (arg in self.world and self.world.is_inside(arg, entity))

    def matches_hint(self, action: GroundAction, hint: CommandHint) -> bool:
        """Rule 2: the action equals an alternative with every hole filled by an entity of its category."""
        return any(self._matches_call(action, alt) for alt in hint.alternatives)

    def _matches_call(self, action: GroundAction, call: ActionCall) -> bool:
        if action.action != call.action or len(action.args) != len(call.args):
            return False
        for value, wanted in zip(action.args, call.args):
            if isinstance(wanted, Hole):
                if isinstance(value, Speech) or wanted.category not in entity_categories(self.domain, self.world, value):
                    return False
            elif value != wanted:
                return False
        return True

    def enabled(self, g: Grounded, state: State) -> bool:
        """Rule 4: every precondition holds (one on an undefined variable holds vacuously)."""
        return all(state[i] is None or state[i] == v for i, v in g.pre)

    def apply(self, g: Grounded, state: State) -> State:
        """Rule 4: the state after the action, from its postconditions."""
        if not g.post:
            return state
        new = list(state)
        for i, v in g.post:
            new[i] = v
        return tuple(new)

    def rewait(self, state: State) -> State:
        """The state a round of the lasso starts in: ``state`` after the trigger's effects (``loop_effects``)."""
        if not self.loop_effects:
            return state
        new = list(state)
        for i, v in self.loop_effects:
            new[i] = v
        return tuple(new)

    def creations(self, g: Grounded, state: State, visit: str) -> tuple[tuple[str, str], ...]:
        """Rule 5: objects ``(name, at)`` this non-move action creates at the visit of ``visit``."""
        carried = state[self.carry_index]
        return tuple((a, visit) for a in g.physical_args if a != carried and a != visit)

    def move_creates(self, target: str) -> bool:
        """A move to a place neither in the world nor sketched creates that place."""
        return target not in self.world and target not in self.waypoints and target != self.start

    def creation_cost(self, name: str) -> int:
        p = self.penalties
        return p.creation + (p.duplicate_creation if self.world.placed_by_user(name) else 0)

    @cached_property
    def relevant(self) -> frozenset[int]:
        """Candidates that can matter: those matching a hint or taking a detached entity, moves, and
        (backward, to a fixpoint) every candidate achieving a precondition of a relevant one.

        Deleting an irrelevant action from an admissible trace keeps it admissible (no relevant
        precondition depends on its effects, it matches nothing, it only adds cost), so a search may
        skip irrelevant actions except where one would save an empty-waypoint penalty.
        """
        found = {g.index for g in self.moves}
        for matches in (*self.hint_matches, *self.detached_matches):
            found |= matches
        achievers: dict[tuple[int, object], set[int]] = {}
        for g in self.candidates:
            for fact in g.post:
                achievers.setdefault(fact, set()).add(g.index)
        frontier = list(found)
        while frontier:
            g = self.candidates[frontier.pop()]
            for fact in g.pre:
                for index in achievers.get(fact, ()):
                    if index not in found:
                        found.add(index)
                        frontier.append(index)
        return frozenset(found)

    @cached_property
    def relaxed_applicable(self) -> frozenset[int]:
        """Candidates whose preconditions can ever hold, ignoring that effects overwrite each other
        (a delete relaxation): a candidate outside this set never runs in any trace."""
        facts = {(i, v) for i, v in enumerate(self.initial_state)}
        applicable: set[int] = set()
        changed = True
        while changed:
            changed = False
            for g in self.candidates:
                if g.index in applicable:
                    continue
                if all((i, v) in facts or (i, None) in facts for i, v in g.pre):
                    applicable.add(g.index)
                    new = set(g.post) - facts
                    changed = True
                    facts |= new
        return frozenset(applicable)

    def blocked_precondition(self, g: Grounded) -> str | None:
        """A precondition of ``g`` no reachable state meets, in words, or None."""
        if g.index in self.relaxed_applicable:
            return None
        reachable = {(i, v) for i, v in enumerate(self.initial_state)}
        for other in self.candidates:
            if other.index in self.relaxed_applicable:
                reachable |= set(other.post)
        for i, v in g.pre:
            if (i, v) not in reachable and (i, None) not in reachable:
                return f"{self.domain.state[i].name} = {v!r}"
        return "its preconditions"

    def sort_key(self, g: Grounded) -> tuple:
        return action_key(self.domain, g.action)


# ---------------------------------------------------------------- building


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
    from tabula.synthesis.automation import check_insert, restrict
    from tabula.synthesis.constraints import constrain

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
    schema = domain.action(trigger.action)
    variable = {v.name: i for i, v in enumerate(domain.state)}
    binding = {p.name: a for p, a in zip(schema.params, trigger.args)}
    effects: list[tuple[int, StateValue]] = []
    for var, value in schema.postconditions.items():
        if isinstance(value, ParamRef):
            bound = binding.get(value.param)
            if bound is None:
                continue
            value = UNKNOWN if isinstance(bound, Hole) else bound.text if isinstance(bound, Speech) else bound
        effects.append((variable[var], value))
    return tuple(effects)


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

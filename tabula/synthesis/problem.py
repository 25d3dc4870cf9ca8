"""The trace problem of one recording (docs/semantics.md, "The trace problem"), grounded once.

A :class:`TraceProblem` holds everything a backend needs and nothing it must recompute:
the waypoints, the core-command hints, the detached entities, the candidate move targets
(rule 7), the grounded candidate actions in tie-breaking order, the robot-state variables and
the initial state, and the penalties. It also offers the primitive semantics every backend
shares (preconditions, effects, locality, matching), each a small function with one job.
:func:`tabula.synthesis.grounding.build_problem` builds one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from tabula.model import (
    ActionCall,
    CommandHint,
    Constraint,
    Domain,
    GroundAction,
    Hole,
    Penalties,
    Speech,
    World,
)
from tabula.model.world import entity_categories
from tabula.model.robot import StateValue

__all__ = ["Grounded", "TraceProblem", "State", "entity_key", "action_key"]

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

"""Spoken constraints in a trace problem (docs/semantics.md, "Spoken constraints").

Every safety constraint the person said, and every region the world marks ``avoid``, is compiled into the
problem's own data — the candidates, their preconditions and postconditions, one extra state variable per
order constraint, the move and rejoin targets — so every backend enforces it without knowing it exists:

* ``avoid`` (and an avoid region): no move into the place or anywhere inside it, and no other action with a
  physical argument there (grabbing the spill means being at the spill), except an item it needs in hand;
* ``forbid``: no candidate that is the forbidden action (its holes match any argument);
* ``order`` (never at ``b`` before having been at ``a``): a boolean "been at a" that moves into ``a`` set and
  moves into ``b`` (not also into ``a``) require.

The independent checker validates the same rules from the constraints themselves
(:mod:`tabula.synthesis.constraint_check`), not from the compiled problem.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Iterable, Literal

from tabula.model import Constraint, GroundAction, Hole, Speech, World

if TYPE_CHECKING:  # pragma: no cover
    from tabula.synthesis.problem import Grounded, TraceProblem

__all__ = [
    "Conflict", "within", "world_avoid_regions", "avoided_places", "speech_key", "forbids", "order_pairs",
    "constrain", "sketch_conflict",
]


def within(world: World, name: str, place: str) -> bool:
    """``name`` is ``place`` or lies (transitively) inside it in the world: where ``at(place)`` holds."""
    return name == place or (name in world and world.is_inside(name, place))


def world_avoid_regions(world: World) -> tuple[str, ...]:
    """The regions the world marks ``avoid`` (the spill), in world order."""
    return tuple(r.name for r in world.regions if r.avoid)


def avoided_places(constraints: Iterable[Constraint], world: World) -> tuple[str, ...]:
    """Places no trace may enter: those of the avoid constraints, then the world's avoid regions."""
    spoken = [p for c in constraints if c.kind == "avoid" for p in c.places]
    return tuple(dict.fromkeys([*spoken, *world_avoid_regions(world)]))


def speech_key(text: str) -> str:
    """Speech as a forbid compares it: case, spacing and double quotes ignored (the property language drops
    quotes inside speech, so this matches at least what ``tabula verify`` matches)."""
    return " ".join(text.replace('"', "").lower().split())


def forbids(constraint: Constraint, action: GroundAction) -> bool:
    """Whether a forbid constraint rules ``action`` out: same action, each argument equal or a hole
    (a forbid without arguments rules out the action with any)."""
    call = constraint.action
    if constraint.kind != "forbid" or call is None or call.action != action.action:
        return False
    if not call.args:
        return True
    if len(call.args) != len(action.args):
        return False
    for want, have in zip(call.args, action.args):
        if isinstance(want, Hole):
            continue
        if isinstance(want, Speech):
            if not isinstance(have, Speech) or speech_key(have.text) != speech_key(want.text):
                return False
        elif have != want:
            return False
    return True


def order_pairs(constraints: Iterable[Constraint]) -> tuple[tuple[str, str], ...]:
    """The distinct ``(first, then)`` pairs of the order constraints (``first == then`` constrains nothing)."""
    pairs = [(c.places[0], c.places[1]) for c in constraints if c.kind == "order" and c.places[0] != c.places[1]]
    return tuple(dict.fromkeys(pairs))


def _touched(problem: TraceProblem, g: Grounded) -> tuple[str, ...]:
    """Where a candidate is: a move's target; another action's physical arguments, except one it needs in hand
    (``put``'s item is carried, wherever the world last had it)."""
    if g.is_move:
        return tuple(a for a in g.action.args if isinstance(a, str))
    carried = {value for i, value in g.pre if i == problem.carry_index}
    return tuple(a for a in g.physical_args if a not in carried)


def _excluded(problem: TraceProblem, g: Grounded, places: tuple[str, ...], forbidden: tuple[Constraint, ...]) -> bool:
    """A candidate no trace may hold: it is at an avoided place (:func:`_touched`), or a forbidden action."""
    touched = _touched(problem, g)
    if any(within(problem.world, a, p) for a in touched for p in places):
        return True
    return any(forbids(c, g.action) for c in forbidden)


def _with_orders(problem: TraceProblem, g: Grounded, pairs: tuple[tuple[str, str], ...]) -> Grounded:
    """A move with the order variables: it sets "been at a" when it enters ``a``, else needs it to enter ``b``."""
    if not g.is_move or not pairs:
        return g
    base, target = len(problem.initial_state), g.action.args[0]
    pre, post = list(g.pre), list(g.post)
    for k, (first, then) in enumerate(pairs):
        if within(problem.world, target, first):  # type: ignore[arg-type]
            post.append((base + k, True))
        elif within(problem.world, target, then):  # type: ignore[arg-type]
            pre.append((base + k, True))
    return replace(g, pre=tuple(pre), post=tuple(post))


def constrain(problem: TraceProblem, constraints: Iterable[Constraint], been_at: Iterable[str] = ()) -> TraceProblem:
    """``problem`` with its constraints compiled in (module docstring); unchanged when none applies.

    ``been_at`` are first places of order constraints every run has already been at where the recording
    starts (a branch after a visit of the garage); the start point counts when it lies in one."""
    said = tuple(dict.fromkeys(constraints))
    been = tuple(dict.fromkeys(been_at))
    places = avoided_places(said, problem.world)
    forbidden = tuple(c for c in said if c.kind == "forbid")
    pairs = order_pairs(said)
    problem = replace(problem, constraints=said, been_at=been)
    if not (places or forbidden or pairs):
        return problem
    kept = [_with_orders(problem, g, pairs) for g in problem.candidates if not _excluded(problem, g, places, forbidden)]
    candidates = tuple(replace(g, index=i) for i, g in enumerate(kept))
    flags = tuple(first in been or within(problem.world, problem.start, first) for first, _ in pairs)

    def allowed(name: str) -> bool:
        return not any(within(problem.world, name, p) for p in places)

    return replace(
        problem,
        candidates=candidates,
        move_targets=tuple(t for t in problem.move_targets if allowed(t)),
        rejoin=tuple(t for t in problem.rejoin if allowed(t)),
        initial_state=problem.initial_state + flags,
    )


@dataclass(frozen=True)
class Conflict:
    """Where a sketch goes against a constraint: it reaches ``region`` (a sketched region, the start point
    included), inside or equal to ``place``, which ``constraint`` excludes (None: the world marks ``place``
    avoid); for an order constraint, before any region that could be in its first place."""

    region: str
    place: str
    kind: Literal["avoid", "order"]
    constraint: Constraint | None = None

    def describe(self) -> str:
        """``the sketch goes to cabinets, inside kitchen`` (the subject of the sentence the session completes)."""
        inside = "" if self.region == self.place else f", inside {self.place}"
        if self.kind == "order":
            first = self.constraint.places[0]  # type: ignore[union-attr]
            return f"the sketch goes to {self.region}{inside} before it has been to {first}"
        return f"the sketch goes to {self.region}{inside}"


def sketch_conflict(constraints: Iterable[Constraint], world: World, start: str, points: Iterable[str],
                    been_at: Iterable[str] = ()) -> Conflict | None:
    """The first place where the sketch itself (start point, then waypoints) goes against a constraint: a region
    in an avoided place, or a region in ``b`` before any region that could lie in ``a`` for ``order(a, b)``."""
    said = tuple(constraints)
    regions = (start, *points)
    for region in regions:
        for c in (c for c in said if c.kind == "avoid"):
            place = next((p for p in c.places if within(world, region, p)), None)
            if place is not None:
                return Conflict(region, place, "avoid", c)
        place = next((p for p in world_avoid_regions(world) if within(world, region, p)), None)
        if place is not None:
            return Conflict(region, place, "avoid")
    been = set(been_at)
    for c in (c for c in said if c.kind == "order" and c.places[0] != c.places[1]):
        first, then = c.places
        done = first in been or within(world, start, first)  # the robot stands at its start point
        for n, region in enumerate(regions):
            done = done or (n > 0 and (within(world, region, first) or within(world, first, region)))
            if not done and within(world, region, then):
                return Conflict(region, then, "order", c)
    return None

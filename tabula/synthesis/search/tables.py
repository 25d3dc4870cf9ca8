"""A trace problem turned into integer tables the search reads in its inner loop.

Everything here depends on the problem only and is computed once: candidates by index, move
targets by index (``visited`` is a bitmask over them), waypoint and hint matches as bitmasks,
detached coverage, creation costs, and the robot states met so far, interned to small integers
with their transitions cached (docs/semantics.md, "Admissible traces", rules 1-5 and 7).
"""

from __future__ import annotations

from tabula.synthesis.problem import State, TraceProblem

__all__ = ["Tables"]

DISABLED = -1
"""The transition of a candidate whose preconditions do not hold."""


class Tables:
    """Integer views of one problem, and the interned robot states (the only growing part)."""

    def __init__(self, problem: TraceProblem) -> None:
        p = self.p = problem
        self.m = len(p.waypoints)
        self.k = len(p.hints)
        self.full = (1 << len(p.detached)) - 1
        self.na = p.penalties.new_action
        self.ew = p.penalties.empty_waypoint
        self.n = len(p.candidates)
        self.targets = p.move_targets
        self.target_index = {t: i for i, t in enumerate(self.targets)}
        self.moves = tuple(g.index for g in p.moves)
        self.non_moves = tuple(g.index for g in p.non_moves)
        self.is_move = tuple(g.is_move for g in p.candidates)
        self.move_target = tuple(self.target_index[g.action.args[0]] if g.is_move else -1 for g in p.candidates)
        self.wmask = tuple(_mask(j for j, ms in enumerate(p.waypoint_matches) if g.index in ms) for g in p.candidates)
        self.hmask = tuple(_mask(j for j, ms in enumerate(p.hint_matches) if g.index in ms) for g in p.candidates)
        self.cover = tuple(_mask(d for d, ms in enumerate(p.detached_matches) if g.index in ms) for g in p.candidates)
        self.relevant = tuple(g.index in p.relevant for g in p.candidates)
        self.has_post = tuple(bool(g.post) for g in p.candidates)
        self.physical = tuple(g.physical_args for g in p.candidates)
        self.creation_cost = {name: p.creation_cost(name) for name in _physical_names(p)}
        self.move_creates = tuple(p.move_creates(t) for t in self.targets)
        self.rejoin = _mask(self.target_index[t] for t in p.rejoin if t in self.target_index)
        self.pre_vars = tuple(tuple(p.candidates[c].pre) for c in range(self.n))
        self.post_vars = tuple(_mask(v for v, _ in p.candidates[c].post) for c in range(self.n))
        self.effects = dict(p.loop_effects)
        """The trigger's effects (variable index -> value): each lasso round starts with them."""
        self.free_hint = tuple(any(self.is_move[c] for c in ms) for ms in p.hint_matches)
        self._states: dict[State, int] = {}
        self.states: list[State] = []
        self._next: list[list[int] | None] = []
        self.carried: list[object] = []
        self.root_state = self.intern(p.initial_state)

    # ---------------------------------------------------------- states

    def intern(self, state: State) -> int:
        sid = self._states.get(state)
        if sid is None:
            sid = self._states[state] = len(self.states)
            self.states.append(state)
            self._next.append(None)
            self.carried.append(state[self.p.carry_index])
        return sid

    def step(self, sid: int, c: int) -> int:
        """The state after candidate ``c`` from state ``sid`` (rule 4), or DISABLED."""
        row = self._next[sid]
        if row is None:
            row = self._next[sid] = [-2] * self.n
        nxt = row[c]
        if nxt == -2:
            g = self.p.candidates[c]
            state = self.states[sid]
            nxt = row[c] = self.intern(self.p.apply(g, state)) if self.p.enabled(g, state) else DISABLED
        return nxt

    def rewait(self, sid: int) -> int:
        """The state a lasso round starts in: ``sid`` after the trigger's effects (TraceProblem.rewait)."""
        return self.intern(self.p.rewait(self.states[sid])) if self.effects else sid

    # ---------------------------------------------------------- progress

    def advance_w(self, w: int, c: int) -> int:
        """Greedy in-order waypoint matching (rule 1): moves only."""
        return w + 1 if w < self.m and self.wmask[c] >> w & 1 else w

    def advance_h(self, h: int, c: int) -> int:
        """Greedy in-order core-command matching (rule 2): any action."""
        return h + 1 if h < self.k and self.hmask[c] >> h & 1 else h

    def met(self, w: int, h: int, det: int) -> bool:
        return w == self.m and h == self.k and det == self.full

    def creations(self, c: int, sid: int, loc: int, made: frozenset) -> tuple[str, ...]:
        """Rule 5: objects this non-move creates at the visit of target ``loc`` not yet made there."""
        carried = self.carried[sid]
        here = self.targets[loc]
        return tuple(dict.fromkeys(a for a in self.physical[c] if a != carried and a != here and a not in made))


def _mask(bits) -> int:
    out = 0
    for b in bits:
        out |= 1 << b
    return out


def _physical_names(p: TraceProblem) -> set[str]:
    names = {a for g in p.candidates for a in g.physical_args}
    return names | set(p.move_targets)

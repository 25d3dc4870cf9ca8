"""The search space of trace prefixes, summarised by keys that fix their future exactly.

A prefix is a sequence of first visits (docs/semantics.md, "Revisits and lassos"). Its **key** is
everything the rest of the trace depends on:

``(state, wi, hk, det, loc, visited, has, made, mark, fine)``

the interned robot state, waypoints and core commands matched, detached entities covered (a
bitmask), the current visit's target (-1 before the first move), the visited targets (a bitmask),
whether the current visit has a non-move action, the objects created at the current visit (rule 5
charges a pair once; first visits have distinct places, so no other visit can repeat a pair), and,
when the search has decided that the lasso closes at a visit of this prefix, the **mark**:

``(mloc, fW, fH, req, written, limit)``

The replay repeats the cycle (from the marked visit on) round after round. For every progress a
replay round may start from (``w >= wi``, ``h >= hk``), ``fW[w - wi]`` and ``fH[h - hk]`` are where
the greedy matchers stand after the cycle so far; ``req`` are the values the state at the end of the
first visits must have for the replay's preconditions, each with the cycle position that reads it
(a variable not yet written in the cycle is read in the replay from that end state,
docs/semantics.md rule 6 and encodings/README.md 7; every position counts, since the program repeats
the whole round forever, and a variable the trigger sets is read from the trigger, so it is settled
at once), ``written`` the variables the cycle writes, and ``limit`` the first position whose
requirement contradicts an earlier one (NEVER while none does; a key with one is dropped). ``fine`` holds the cycle's length ``ell`` and, per start, the end of the
cycle visit where each matcher completes (``OPEN``: in the current visit), so the replay's length
is known for every continuation. The first nine fields are the *cost key*; two keys with equal cost
keys in one visit differ only in how long the cycle, and so the replay, is.
"""

from __future__ import annotations

from typing import NamedTuple

from tabula.synthesis.search.tables import DISABLED, Tables

__all__ = ["Edge", "Space", "OPEN", "NEVER", "STEP", "END", "CLOSE", "REJOIN", "cost_key"]

NEVER = 1 << 60
"""No replay position is out of reach."""

OPEN = -1
"""A matcher completed in the cycle's current visit: its end is where that visit ends."""

STEP, END, CLOSE, REJOIN = range(4)
"""Edge kinds: one more action; the trace ends after the current visit; the lasso closes (the
forced replay follows); the final move enters an earlier recording's state."""

_NONE = frozenset()

AT_START = "at start"
"""Tags the note in ``made`` of an object the first move created at the start point (see ``Space._arrival``)."""


class Edge(NamedTuple):
    """A successor: ``label`` the candidate appended (-1 for END), the child key for a STEP."""

    label: int
    kind: int
    child: tuple | None
    cost: int
    length: int


def cost_key(key: tuple) -> tuple:
    """The part of a key that cost and admissibility depend on (without replay lengths)."""
    return key[:9]


class Space:
    """Successors of keys (see the module docstring)."""

    def __init__(self, tables: Tables) -> None:
        self.t = tables

    def root(self) -> tuple:
        return (self.t.root_state, 0, 0, 0, -1, 0, False, _NONE, None, None)

    def expand(self, key: tuple) -> list[Edge]:
        """Every successor edge of a (non-goal) key."""
        sid, wi, hk, det, loc, visited, has, made, mark, fine = key
        t = self.t
        edges: list[Edge] = []
        done = t.met(wi, hk, det)
        if loc >= 0:
            if done and mark is None:
                edges.append(Edge(-1, END, None, 0 if has else t.ew, 0))
            if not (done and has):
                for c in t.non_moves:
                    edge = self.act(key, c)
                    if edge is not None:
                        edges.append(edge)
        if done:
            return edges
        for c in t.moves:
            target = t.move_target[c]
            if visited >> target & 1:
                if mark is not None and target == mark[0]:
                    edge = self.close(key, c)  # its precondition is read after the trigger: in ``req``
                    if edge is not None:
                        edges.append(edge)
                continue
            nxt = t.step(sid, c)
            if nxt == DISABLED:
                continue
            if mark is None and t.rejoin >> target & 1:
                edge = self.rejoin(key, c)
                if edge is not None:
                    edges.append(edge)
            edges.extend(self.move(key, c, nxt))
        return edges

    # ---------------------------------------------------------- actions at a visit

    def act(self, key: tuple, c: int) -> Edge | None:
        sid, wi, hk, det, loc, visited, has, made, mark, fine = key
        t = self.t
        nxt = t.step(sid, c)
        if nxt == DISABLED:
            return None
        may_save_empty = not has and t.na < t.ew
        if not t.relevant[c] and not may_save_empty:
            return None  # TraceProblem.relevant: such an action can be deleted from any trace
        hk2 = t.advance_h(hk, c)
        det2 = det | t.cover[c]
        if mark is not None:
            mark2, fine2 = self._mark_act(mark, fine, hk, hk2, c)
            if mark2[5] != NEVER:
                return None  # a whole round of the cycle can never be safe
            advanced = mark2[2] != mark[2][hk2 - hk:]
        else:
            mark2, fine2, advanced = None, None, False
        if not t.has_post[c] and hk2 == hk and det2 == det and not advanced and not may_save_empty:
            return None  # it changes nothing a continuation can use: only cost and length
        new = t.creations(c, sid, loc, made)
        cost = t.na + sum(t.creation_cost[o] for o in new)
        if mark2 is not None and t.met(wi, hk2, det2):
            return None  # a marked prefix never meets rules 1-3 before closing: that trace is a path
        made2 = made | frozenset(new) if new else made
        return Edge(c, STEP, (nxt, wi, hk2, det2, loc, visited, True, made2, mark2, fine2), cost, 1)

    def _mark_act(self, mark, fine, hk: int, hk2: int, c: int):
        mloc, fW, fH, req, written, limit = mark
        t = self.t
        ell, endW, endH = fine
        req2, limit2 = _require(req, written, limit, t.pre_vars[c], ell, t.effects)
        fH2 = tuple(t.advance_h(x, c) for x in fH[hk2 - hk:])
        endH2 = tuple(e if e is not None or x < t.k else OPEN for e, x in zip(endH[hk2 - hk:], fH2))
        return (mloc, fW, fH2, req2, written | t.post_vars[c], limit2), (ell + 1, endW, endH2)

    # ---------------------------------------------------------- moves

    def move(self, key: tuple, c: int, nxt: int) -> list[Edge]:
        """A move to a new first visit: unmarked, and (from an unmarked prefix) marked there too."""
        sid, wi, hk, det, loc, visited, has, made, mark, fine = key
        t = self.t
        target = t.move_target[c]
        cost = (0 if has or loc < 0 else t.ew)
        created = t.move_creates[target] and t.targets[target] not in made
        if created:
            cost += t.creation_cost[t.targets[target]]
        wi2, hk2, det2 = t.advance_w(wi, c), t.advance_h(hk, c), det | t.cover[c]
        base = (nxt, wi2, hk2, det2, target, visited | 1 << target, False, self._arrival(loc, made, target, created))
        met = t.met(wi2, hk2, det2)
        if mark is not None:
            mark2, fine2 = self._mark_move(mark, fine, wi, wi2, hk, hk2, c)
            return [] if met or mark2[5] != NEVER else [Edge(c, STEP, base + (mark2, fine2), cost, 1)]
        edges = [Edge(c, STEP, base + (None, None), cost, 1)]
        if not met:
            mark2, fine2 = self._new_mark(wi2, hk2, target, c)
            if mark2[5] == NEVER:
                edges.append(Edge(c, STEP, base + (mark2, fine2), cost, 1))
        return edges

    def _arrival(self, loc: int, made: frozenset, target: int, created: bool) -> frozenset:
        """``made`` of a new visit: nothing is created there yet, except what the first move created. Rule 5
        places a move's creation at the visit before it — for the first move the start point, which is no
        visit, so a later first visit may be there and use the object without creating it again. That
        object is kept as a note ``(AT_START, name)`` in every later visit's ``made`` (a note never equals a
        name) and becomes a name again at a visit of the start point."""
        t = self.t
        if loc < 0:
            return frozenset({(AT_START, t.targets[target])}) if created else _NONE
        notes = frozenset(x for x in made if isinstance(x, tuple))
        if notes and t.targets[target] == t.p.start:
            return notes | {name for _, name in notes}
        return notes

    def _new_mark(self, wi: int, hk: int, target: int, c: int):
        """The lasso will close at this visit: the cycle starts with this move."""
        t = self.t
        fW = tuple(t.advance_w(w, c) for w in range(wi, t.m + 1))
        fH = tuple(t.advance_h(h, c) for h in range(hk, t.k + 1))
        req, limit = _require((), 0, NEVER, t.pre_vars[c], 0, t.effects)
        endW = tuple(OPEN if x == t.m else None for x in fW)
        endH = tuple(OPEN if x == t.k else None for x in fH)
        return (target, fW, fH, req, t.post_vars[c], limit), (1, endW, endH)

    def _mark_move(self, mark, fine, wi: int, wi2: int, hk: int, hk2: int, c: int):
        mloc, fW, fH, req, written, limit = mark
        t = self.t
        ell, endW, endH = fine
        req2, limit2 = _require(req, written, limit, t.pre_vars[c], ell, t.effects)
        fW2 = tuple(t.advance_w(x, c) for x in fW[wi2 - wi:])
        fH2 = tuple(t.advance_h(x, c) for x in fH[hk2 - hk:])
        endW2 = _ends(endW[wi2 - wi:], fW2, t.m, ell)
        endH2 = _ends(endH[hk2 - hk:], fH2, t.k, ell)
        return (mloc, fW2, fH2, req2, written | t.post_vars[c], limit2), (ell + 1, endW2, endH2)

    def rejoin(self, key: tuple, c: int) -> Edge | None:
        """The final move enters an earlier recording's state: only when it completes rules 1-3."""
        sid, wi, hk, det, loc, visited, has, made, mark, fine = key
        t = self.t
        if not t.met(t.advance_w(wi, c), t.advance_h(hk, c), det | t.cover[c]):
            return None
        return Edge(c, REJOIN, None, 0 if has or loc < 0 else t.ew, 1)

    def close(self, key: tuple, c: int) -> Edge | None:
        """The move back to the marked visit: the replay must finish (rules 1-3 at a visit end), and one
        whole round of the cycle must be safe from the end state, since the program repeats it forever
        (docs/semantics.md, "Revisits and lassos"; the trigger's effects were settled in ``req``)."""
        sid, wi, hk, det, loc, visited, has, made, mark, fine = key
        t = self.t
        mloc, fW, fH, req, written, limit = mark
        if det != t.full or limit != NEVER:
            return None  # a replay repeats actions: it covers nothing new
        state = t.states[sid]
        for v, val, at in req:
            if state[v] is not None and state[v] != val:
                return None
        replay = self.replay_length(wi, hk, fW, fH, fine)
        if replay is None:
            return None
        return Edge(c, CLOSE, None, 0 if has else t.ew, replay[1])

    def replay_length(self, wi: int, hk: int, fW: tuple, fH: tuple, fine) -> tuple[int, int] | None:
        """Rounds and actions the replay takes until rules 1-3 hold at a visit end, or None when the
        rounds stop making progress before that."""
        t = self.t
        w, h, rounds = wi, hk, 1
        while not (fW[w - wi] == t.m and fH[h - hk] == t.k):
            nw, nh = fW[w - wi], fH[h - hk]
            if (nw, nh) == (w, h):
                return None
            w, h, rounds = nw, nh, rounds + 1
        ell, endW, endH = fine
        ends = [ell if e == OPEN else e for e in (endW[w - wi], endH[h - hk])]
        return rounds, (rounds - 1) * ell + max(ends)


def _require(req: tuple, written: int, limit: int, pre, at: int, effects: dict) -> tuple[tuple, int]:
    """``req`` plus the preconditions, read at cycle position ``at``, on variables the cycle has not
    written; a requirement contradicting an earlier one lowers ``limit`` to ``at`` instead. A variable the
    trigger sets (``effects``) is read from the trigger at the top of every round: settled here."""
    if not pre:
        return req, limit
    out = {v: (val, pos) for v, val, pos in req}
    for v, val in pre:
        if written >> v & 1:
            continue
        if v in effects:
            if effects[v] is not None and effects[v] != val:
                limit = min(limit, at)
            continue
        have = out.get(v)
        if have is None:
            out[v] = (val, at)
        elif have[0] != val:
            limit = min(limit, at)
    if len(out) == len(req):
        return req, limit
    return tuple(sorted((v, val, pos) for v, (val, pos) in out.items())), limit


def _ends(ends: tuple, values: tuple, top: int, ell: int) -> tuple:
    """A visit ended at cycle length ``ell``: OPEN ends resolve to it; matchers completing at the
    new move are OPEN in the new visit."""
    return tuple(
        (ell if e == OPEN else e) if e is not None else (OPEN if x == top else None)
        for e, x in zip(ends, values)
    )

"""Admissible lower bounds on what a key's continuations still pay (cost) and do (actions).

Both read only the key (see :mod:`.space`), never the prefix, so equal keys get equal bounds.

**Cost.** Every remaining waypoint needs a move that matches it and a first visit pays an action or
the empty-waypoint penalty. For an unmarked key every future visit is new, so the distinct remaining
waypoints need pairwise different unvisited targets (a greedy packing of disjoint target sets counts
a lower bound); for a marked key a waypoint the cycle can match (``fW[j - wi] > j``) may be met by
the replay for free and is left out. Remaining core commands that no move matches and no cycle
action replays, with pairwise disjoint candidates, need an action each, and one more when they need
a precondition only an unhinted non-move establishes (a put needs a grab first). Such an action
happens at a visit: where its arguments (other than the carried item) are not the visit's place, or
its preconditions tie it to a place, it pays a creation or needs a visit no waypoint needs (rule 5).
An object outside the world that every candidate of a remaining command uses must be created. A
marked key's replay reads the end state where the cycle has not written a variable yet: a value the
state lacks there needs an action that writes it.

**Length.** Every remaining waypoint and non-move core command needs its own action; a marked key's
replay runs round after round through the cycle until its matchers complete (the unknown rest of
the cycle relaxed to moves and actions that match whatever comes next).
"""

from __future__ import annotations

from tabula.synthesis.search.space import OPEN
from tabula.synthesis.search.tables import Tables

__all__ = ["Bounds", "INF"]

INF = 1 << 60


class Bounds:
    """The bounds of one problem, with the tables they read and caches keyed by what they read."""

    def __init__(self, tables: Tables) -> None:
        self.t = t = tables
        p = t.p
        mask = {w: sum(1 << i for i, x in enumerate(t.targets) if p.matches_waypoint(x, w)) for w in set(p.waypoints)}
        self.wtargets = tuple(mask[w] for w in p.waypoints)
        self.distinct = tuple(
            tuple(j for j in range(i, t.m) if p.waypoints[j] not in p.waypoints[i:j]) for i in range(t.m + 1)
        )
        self.share = tuple(tuple(bool(a & b) for b in p.hint_matches) for a in p.hint_matches)
        self.nonfree = tuple(0 if f else 1 for f in t.free_hint)
        self.nonfree_from = tuple(sum(self.nonfree[j:]) for j in range(t.k + 1))
        self.free_from = tuple(any(t.free_hint[j:]) for j in range(t.k + 1))
        self.needs = tuple(self._needed_objects(ms) for ms in p.hint_matches)
        makers: dict[tuple, set[int]] = {}
        for g in p.candidates:
            for fact in g.post:
                makers.setdefault(fact, set()).add(g.index)
        self.makers = {fact: frozenset(found) for fact, found in makers.items()}
        self.support = tuple(self._support(ms) for ms in p.hint_matches)
        self.remote = tuple(self._remote_args(c) for c in range(t.n))
        self.remote_names = tuple(self._remote_names(c) for c in range(t.n))
        """The object names of ``remote[c]``, in its order."""
        self.places = tuple(self._place_of(c) for c in range(t.n))
        self.move_cost = tuple(t.creation_cost[x] if t.move_creates[i] else 0 for i, x in enumerate(t.targets))
        self._visits: dict[tuple, tuple[int, int]] = {}
        self._hints: dict[tuple, int] = {}
        self._support_cache: dict[tuple, frozenset[int]] = {}
        self._local: dict[tuple, tuple[int, int]] = {}
        self._anywhere: dict[tuple, int] = {}
        self._at_free: dict[tuple, int] = {}

    # ---------------------------------------------------------- tables

    def _needed_objects(self, matches: frozenset[int]) -> frozenset[str]:
        """Objects outside the world (and not sketched) every candidate of a core command uses."""
        p = self.t.p
        if not matches or any(p.candidates[i].is_move for i in matches):
            return frozenset()
        sets = [frozenset(a for a in p.candidates[i].physical_args
                          if a not in p.world and a not in p.waypoints and a != p.start) for i in matches]
        return frozenset.intersection(*sets)

    def _support(self, matches: frozenset[int]) -> tuple:
        """Preconditions every candidate of a command has that only non-moves establish, with those."""
        p = self.t.p
        pres = [frozenset(p.candidates[i].pre) for i in matches]
        common = frozenset.intersection(*pres) if pres else frozenset()
        return tuple(
            (var, value, self.makers[(var, value)])
            for var, value in sorted(common, key=repr)
            if self.makers.get((var, value)) and all(not p.candidates[i].is_move for i in self.makers[(var, value)])
        )

    def _remote_names(self, c: int) -> tuple[str, ...]:
        """The names :meth:`_remote_args` keeps, in its order."""
        t = self.t
        carry = dict(t.p.candidates[c].pre).get(t.p.carry_index, None)
        args = [a for a in dict.fromkeys(t.physical[c]) if a != carry]
        if carry is None and args:
            args.remove(max(args, key=lambda a: t.creation_cost[a]))
        return tuple(args)

    def _remote_args(self, c: int) -> tuple[tuple[int, int, int], ...]:
        """The physical arguments of candidate ``c`` that may need a creation, as (creation cost,
        target index or -1, cost of moving there): the carried one its preconditions fix is left out,
        and where they fix none the dearest one (it may be carried)."""
        t = self.t
        out = []
        for a in self._remote_names(c):
            i = t.target_index.get(a, -1)
            move = t.creation_cost[a] if i >= 0 and t.move_creates[i] else 0
            out.append((t.creation_cost[a], i, move))
        return tuple(out)

    def _place_of(self, c: int) -> int | None:
        """The target a precondition on the robot's location ties candidate ``c`` to (-1: a place no
        move goes to, so no first visit can do it), or None."""
        t = self.t
        place = dict(t.p.candidates[c].pre).get(t.p.location_index)
        if place is None:
            return None
        return t.target_index.get(place, -1)

    # ---------------------------------------------------------- both bounds

    def evaluate(self, key: tuple) -> tuple[int, int]:
        """Lower bounds on the cost and on the actions still to come from ``key`` (INF: none).

        The search orders by cost first, so the length bound need only hold for continuations that
        cost no more than the cost bound: the replay's relaxation (:meth:`replay`) may not assume
        more new visits or actions than that cost allows."""
        sid, wi, hk, det, loc, visited, has, made, mark, fine = key
        t = self.t
        visits, free = self.new_visits(wi, visited, mark)
        if visits >= INF:
            return INF, INF
        fH = mark[2] if mark is not None else None
        todo = tuple(j for j in range(hk, t.k) if fH is None or fH[j - hk] == j)
        hinted = self.hint_actions(hk, todo)
        support = self.support_makers(sid, todo)
        writes = self.replay_writes(key) if mark is not None else ()
        if writes is None:
            return INF, INF
        new = visits - (1 if t.rejoin and visits and mark is None else 0)  # a rejoin move may match the last waypoint
        current = 1 if loc >= 0 and not has else 0
        extra = (1 if support else 0)
        if writes and not support:
            candidates = frozenset().union(*(t.p.hint_matches[j] for j in todo))
            extra += any(w.isdisjoint(candidates) for w in writes)
        base = self.spread(new + current, hinted + extra)
        spare = frozenset(x[1] if isinstance(x, tuple) else x for x in made)  # created already: maybe free
        anywhere, at_free = self.located(sid, todo, visited, loc, free | (1 << loc if loc >= 0 else 0), writes, spare)
        if anywhere >= INF:
            return INF, INF
        place = min(at_free, max(anywhere, self.spread(new + current + 1, hinted + extra) - base))
        created = self.creations(sid, hk, loc, made, todo)
        cost = base + max(created, place)
        length = (t.m - wi) + self.nonfree_from[hk] + (1 if support else 0)
        if mark is not None:
            budget = (cost - created, current, extra)
            length = max(length, self.replay(key, visits, hinted, budget)[0])
            if length >= INF:
                return INF, INF
        return cost, length

    def spread(self, visits: int, actions: int) -> int:
        """The least cost of ``visits`` first visits holding ``actions`` actions in all."""
        t = self.t
        return min(t.na * actions + t.ew * max(0, visits - actions), t.na * max(actions, visits))

    # ---------------------------------------------------------- parts of the cost

    def new_visits(self, wi: int, visited: int, mark) -> tuple[int, int]:
        """Pairwise different new targets the remaining waypoints the cycle cannot replay need (INF:
        one has none left), and the unvisited targets that match those waypoints."""
        fW = mark[1] if mark is not None else None
        todo = tuple(j for j in self.distinct[wi] if fW is None or fW[j - wi] == j)
        key = (todo, visited)
        found = self._visits.get(key)
        if found is None:
            used = count = union = 0
            for j in todo:
                free = self.wtargets[j] & ~visited
                if not free:
                    count = INF
                    break
                union |= free
                if not free & used:
                    used |= free
                    count += 1
            found = self._visits[key] = (count, union)
        return found

    def hint_actions(self, hk: int, todo: tuple[int, ...]) -> int:
        """Remaining commands among ``todo`` (not replayable) that need an action of their own: no
        move matches them and they pairwise share no candidate."""
        found = self._hints.get(todo)
        if found is None:
            chosen: list[int] = []
            for j in todo:
                if not self.t.free_hint[j] and all(not self.share[j][c] for c in chosen):
                    chosen.append(j)
            found = self._hints[todo] = len(chosen)
        return found

    def support_makers(self, sid: int, todo: tuple[int, ...]) -> frozenset[int]:
        """The candidates that could establish the first precondition a command of ``todo`` needs,
        the state lacks and only a non-move matching none of them sets (empty: none such)."""
        key = (sid, todo)
        found = self._support_cache.get(key)
        if found is None:
            found = frozenset()
            state = self.t.states[sid]
            hinted = frozenset().union(*(self.t.p.hint_matches[j] for j in todo))
            for var, value, makers in (s for j in todo for s in self.support[j]):
                have = state[var]
                if have is not None and have != value and makers.isdisjoint(hinted):
                    found = makers
                    break
            self._support_cache[key] = found
        return found

    def replay_writes(self, key: tuple) -> tuple | None:
        """The writers of the values the replay surely reads that the state does not hold (None: no
        action writes one, or two reads there contradict each other)."""
        sid, mark = key[0], key[8]
        _, _, _, req, _, limit = mark
        state = self.t.states[sid]
        if limit < INF:
            return None  # a whole round of the cycle cannot be safe
        out = []
        for v, val, _ in req:  # the whole round must be safe: every position's requirement
            if state[v] is not None and state[v] != val:
                makers = self.makers.get((v, val))
                if not makers:
                    return None
                out.append(makers)
        return tuple(out)

    def local_cost(self, c: int, visited: int, loc: int, free: int = -1, spare: frozenset = frozenset()) -> int:
        """Least creation cost of doing ``c`` at a first visit still to come or at the current one
        (INF: no such visit can do it): its arguments other than the carried item are created,
        except one that is the visit's place or in ``spare``. With ``free`` (a target bitmask) only
        those places count, and moving there costs nothing."""
        args = self.remote[c]
        if spare:
            args = tuple((0 if name in spare else cost, i, move)
                         for (cost, i, move), name in zip(args, self.remote_names[c]))
        place = self.places[c]
        if place is not None:
            if place < 0 or not (free >> place & 1 if free >= 0 else place == loc or not visited >> place & 1):
                return INF
            move = 0 if free >= 0 or place == loc else self.move_cost[place]
            return move + sum(cost for cost, i, _ in args if i != place)
        if not args:
            return 0
        base = sum(cost for cost, _, _ in args)
        best = base
        for cost, i, move in args:
            if i < 0:
                continue
            if free >= 0:
                if free >> i & 1:
                    best = min(best, base - cost)
            elif i == loc or not visited >> i & 1:
                best = min(best, base - cost + (0 if i == loc else move))
        return best

    def located(self, sid: int, todo: tuple[int, ...], visited: int, loc: int, free: int,
                writes: tuple = (), spare: frozenset = frozenset()) -> tuple[int, int]:
        """What the remaining commands (``todo``), their support action and the ``writes`` a replay
        needs cost beyond their action for where they happen: (least creation cost anywhere, least
        creation cost at one of the ``free`` places, which later visits need anyway), the largest
        over those actions. Objects in ``spare`` (created already, here or at the start point) are
        counted as free wherever they are used: a relaxation, so the bound stays admissible."""
        key = (sid, todo, visited, loc, free, writes, spare)
        found = self._local.get(key)
        if found is None:
            groups = [self.t.p.hint_matches[j] for j in todo if not self.t.free_hint[j]]
            makers = self.support_makers(sid, todo)
            if makers:
                groups.append(makers)
            groups.extend(writes)
            anywhere = at_free = 0
            for group in groups:
                anywhere = max(anywhere, self._group_anywhere(group, visited, loc, spare))
                at_free = max(at_free, self._group_at_free(group, free, spare))
            found = self._local[key] = (anywhere, at_free)
        return found

    def _group_anywhere(self, group: frozenset[int], visited: int, loc: int, spare: frozenset) -> int:
        """The least :meth:`local_cost` of a candidate of ``group`` at any first visit (what it reads)."""
        key = (group, visited, loc, spare)
        found = self._anywhere.get(key)
        if found is None:
            found = self._anywhere[key] = min(self.local_cost(c, visited, loc, -1, spare) for c in group)
        return found

    def _group_at_free(self, group: frozenset[int], free: int, spare: frozenset) -> int:
        """The least :meth:`local_cost` of a candidate of ``group`` at one of the ``free`` places (which
        reads neither the visited set nor the current visit)."""
        key = (group, free, spare)
        found = self._at_free.get(key)
        if found is None:
            found = self._at_free[key] = min(self.local_cost(c, 0, -1, free, spare) for c in group)
        return found

    def creations(self, sid: int, hk: int, loc: int, made: frozenset, todo: tuple[int, ...]) -> int:
        """Objects the remaining commands (``todo``) must use that are neither carried, nor the
        visit's place, nor made at this visit: each is created."""
        t = self.t
        needed: set[str] = set()
        for j in todo:
            needed |= self.needs[j]
        if not needed:
            return 0
        needed.discard(t.carried[sid])
        if loc >= 0:
            needed.discard(t.targets[loc])  # the visit is at it: using it here creates nothing
        noted = {x[1] for x in made if isinstance(x, tuple)}  # created at the start point: maybe free there
        return sum(t.creation_cost[o] for o in needed - made - noted)

    # ---------------------------------------------------------- the replay

    def replay(self, key: tuple, least_f: int, least_a: int, budget) -> tuple[int, int]:
        """A marked key: the first-visit actions still to come plus the replay until rules 1-3 hold,
        and the replay alone, lower bounds over the continuations ``budget`` allows (INF: the
        replay cannot finish).

        Relaxation: the rest of the cycle is ``f`` moves and ``a`` actions that match whatever
        comes next, in the first visits and again in every replay round, except that a waypoint no
        unvisited target matches stops them (only the known cycle can match it). ``f`` is at least
        the new visits :meth:`new_visits` counts and ``a`` the actions :meth:`hint_actions` counts.
        Each round that does not finish costs the whole cycle; the last one until both matchers
        are done (``fW``/``endW`` give where the known cycle takes a round that starts at ``w``).
        ``budget`` (cost, current visit empty, further actions) keeps only ``f`` and ``a`` whose
        visits and actions :meth:`spread` prices within that cost; None keeps all."""
        _, wi, hk, _, _, visited, _, _, mark, fine = key
        t = self.t
        block = self._blocks(wi, visited)
        best = least = INF
        for f in range(least_f, t.m - wi + 1):
            for a in range(least_a, t.k - hk + 1):
                if budget is not None and self.spread(f + budget[1], a + budget[2]) > budget[0]:
                    break
                rest = self._rounds(wi, hk, f, a, mark, fine, block)
                best = min(best, f + a + rest)  # (f + a) first-visit actions, then the replay
                least = min(least, rest)
        return best, least

    def _blocks(self, wi: int, visited: int) -> tuple[int, ...]:
        """``block[w - wi]``: the first waypoint index from ``w`` on that no unvisited target matches."""
        out = [self.t.m] * (self.t.m - wi + 1)
        for j in range(self.t.m - 1, wi - 1, -1):
            out[j - wi] = j if not self.wtargets[j] & ~visited else out[j - wi + 1]
        return tuple(out)

    def _rounds(self, wi: int, hk: int, f: int, a: int, mark, fine, block) -> int:
        """Replay length under the relaxation of :meth:`replay` (INF: the rounds stall)."""
        m, k = self.t.m, self.t.k
        _, fW, fH, _, _, _ = mark
        ell, endW, endH = fine
        if self.free_from[hk]:
            a += f  # a move may match a command too
        w, h = min(wi + f, block[0]), min(hk + a, k)
        length = 0
        for _ in range(m + k + 2):
            w2, h2 = fW[w - wi], fH[h - hk]
            w3, h3 = min(w2 + f, block[w2 - wi]), min(h2 + a, k)
            ew, eh = endW[w - wi], endH[h - hk]
            pw = (ell if ew == OPEN else ew) if ew is not None else (ell + m - w2 if w3 == m else None)
            ph = (ell if eh == OPEN else eh) if eh is not None else (ell + k - h2 if h3 == k else None)
            if pw is not None and ph is not None:
                return length + max(pw, ph)
            if (w3, h3) == (w, h):
                return INF
            length += ell + f + a
            w, h = w3, h3
        return INF

"""The cost of the first visits (docs/semantics.md, "Cost"): actions, empty visits and creations.

Only first visits are charged (a replay repeats them). Cost literals are lower literals: they occur
nowhere but in the cost, so a model may only overstate it, and at an optimum it is exact. Creations
count once per (object, place): first visits go to distinct places, so all uses of an object at a
place fall in one visit.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from tabula.synthesis.bounded.pb import FALSE, TRUE, K

if TYPE_CHECKING:
    from tabula.synthesis.bounded.encoding import Encoding

__all__ = ["first_visit_cost"]


def first_visit_cost(enc: Encoding) -> dict[str, list[int]]:
    """Append the cost terms to ``enc.cost_terms``; return, per object, its creation literals."""
    f, p, N = enc.formula, enc.problem, enc.bound
    pen = p.penalties
    f.sink.comment("cost: actions and empty visits of first visits")
    for i in range(N):
        enc.cost_terms.append((pen.new_action, enc.actions[i]))
        empty = enc.moves[i] if i == N - 1 else enc.lower(K("empty", i), [[enc.moves[i], -enc.actions[i + 1]]])
        enc.cost_terms.append((pen.empty_waypoint, empty))
    f.sink.comment("creations (rule 5): an object used away from where it is, once per visit")
    creations: dict[str, list[int]] = {}
    made = {o: _remote_creations(enc, o, creations) for o in enc.analysis.objects}
    _move_creations(enc, made, creations)
    return creations


def _remote_creations(enc: Encoding, o: str, creations: dict[str, list[int]]) -> list[int]:
    """Charge ``o``'s creation where a non-move uses it away from where it is, once per visit; return
    ``made[i]`` (upper): ``o`` was made in the visit of position ``i`` by position ``i``."""
    p, a = enc.problem, enc.analysis
    cands = p.candidates
    carry = p.carry_index
    users = [g for g in a.nonmoves if o in cands[g].physical_args]
    row = []
    prev = FALSE
    for i in range(enc.bound):
        if carry in enc.state[i]:
            carried = enc.state[i][carry].get(o, FALSE)
        else:
            carried = TRUE if p.initial_state[carry] == o else FALSE
        here = enc.at_location[i].get(o, FALSE)
        remote = enc.lower(K("remote", i, o), [[enc.act(i, g), -carried, -here] for g in users])
        cont = enc.upper(K("made-before", i, o), [], [prev, -enc.moves[i]])
        # the first move, to o, made (o, start) already: a later visit of the start shares it
        first = enc.act(0, a.moves[o]) if o in a.moves and p.move_creates(o) else FALSE
        dup = enc.upper(K("made-by-first-move", i, o), [], [enc.at_location[i].get(p.start, FALSE), first])
        new = enc.lower(K("creates", i, o), [[remote, -cont, -dup]])
        enc.cost_terms.append((p.creation_cost(o), new))
        creations.setdefault(o, []).append(new)
        prev = enc.upper(K("made", i, o), [remote, cont])
        row.append(prev)
    return row


def _move_creations(enc: Encoding, made: dict[str, list[int]], creations: dict[str, list[int]]) -> None:
    """A move to a place neither in the world nor sketched creates it, unless the visit it leaves
    just made that object remotely (the same pair)."""
    p = enc.problem
    for t, g in enc.analysis.moves.items():
        if not p.move_creates(t):
            continue
        for i in range(enc.bound):
            if t in made and i > 0:  # the previous visit may have created it there already
                lit = enc.lower(K("move-creates", i, t), [[enc.act(i, g), -made[t][i - 1]]])
            else:
                lit = enc.act(i, g)
            enc.cost_terms.append((p.creation_cost(t), lit))
            creations.setdefault(t, []).append(lit)

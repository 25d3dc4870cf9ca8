"""The tableau of a formula in negation normal form, expanded on the fly at configurations.

A tableau state is a set of obligations (NNF formulas that must hold from here on). At a configuration,
:meth:`Tableau.expand` lists every way to meet them: the literals must hold there; a disjunction holds
by one side; ``a U b`` by ``b`` now or by ``a`` now and ``a U b`` again at the next step (*postponing*
it); ``a R b`` by ``a`` and ``b`` now or by ``b`` now and ``a R b`` next. Each way is a move: the
obligations for the next configuration and the untils it postpones. With acceptance "every until is
not postponed infinitely often", this is a transition-based generalized Büchi automaton.
"""

from __future__ import annotations

from tabula.verify.configs import ConfigGraph
from tabula.verify.ltl.ast import Atom
from tabula.verify.ltl.nnf import NAnd, NFalse, NLit, NNext, Nnf, NOr, NRelease, NTrue, NUntil
from tabula.verify.ltl.semantics import AtomEvaluator

__all__ = ["Obligations", "Move", "Tableau"]

Obligations = frozenset[Nnf]
"""A tableau state: formulas that must hold from the current position on."""

Move = tuple[Obligations, Obligations]
"""One way to meet a tableau state at a configuration: (obligations for the next step, untils postponed)."""


def _ordered(formulas: frozenset[Nnf]) -> list[str]:
    return sorted(f.key for f in formulas)


class Tableau:
    """Expansion of obligation sets at configurations of ``configs``, memoised."""

    def __init__(self, configs: ConfigGraph, evaluator: AtomEvaluator) -> None:
        self.configs = configs
        self.ev = evaluator
        self._moves: dict[tuple[int, Obligations], list[Move]] = {}
        self._lits: dict[tuple[int, Atom], bool] = {}

    def lit(self, c: int, atom: Atom) -> bool:
        """The truth of ``atom`` at configuration ``c`` (cached)."""
        key = (c, atom)
        v = self._lits.get(key)
        if v is None:
            config = self.configs.configs[c]
            v = self.ev.holds(atom, self.configs.steps.positions[config.position], config.robot)
            self._lits[key] = v
        return v

    def expand(self, c: int, obligations: Obligations) -> list[Move]:
        """Every move that meets ``obligations`` at configuration ``c``, in a fixed order."""
        key = (c, obligations)
        got = self._moves.get(key)
        if got is None:
            out: set[Move] = set()
            todo = tuple(sorted(obligations, key=lambda f: f.key))
            self._cover(c, todo, frozenset(), frozenset(), frozenset(), out)
            got = sorted(out, key=lambda move: (_ordered(move[0]), _ordered(move[1])))
            self._moves[key] = got
        return got

    def _cover(self, c: int, todo: tuple[Nnf, ...], seen: frozenset[Nnf], nxt: Obligations, post: Obligations,
               out: set[Move]) -> None:
        """Meet ``todo`` at ``c`` in every possible way, adding each move to ``out``."""
        if not todo:
            out.add((nxt, post))
            return
        f, rest = todo[0], todo[1:]
        if f in seen:
            self._cover(c, rest, seen, nxt, post, out)
            return
        seen = seen | {f}
        if isinstance(f, NTrue):
            self._cover(c, rest, seen, nxt, post, out)
        elif isinstance(f, NFalse):
            return
        elif isinstance(f, NLit):
            if self.lit(c, f.atom) == f.positive:
                self._cover(c, rest, seen, nxt, post, out)
        elif isinstance(f, NAnd):
            self._cover(c, (f.left, f.right) + rest, seen, nxt, post, out)
        elif isinstance(f, NOr):
            self._cover(c, (f.left,) + rest, seen, nxt, post, out)
            self._cover(c, (f.right,) + rest, seen, nxt, post, out)
        elif isinstance(f, NNext):
            self._cover(c, rest, seen, nxt | {f.f}, post, out)
        elif isinstance(f, NUntil):
            self._cover(c, (f.right,) + rest, seen, nxt, post, out)
            self._cover(c, (f.left,) + rest, seen, nxt | {f}, post | {f}, out)
        elif isinstance(f, NRelease):
            self._cover(c, (f.left, f.right) + rest, seen, nxt, post, out)
            self._cover(c, (f.right,) + rest, seen, nxt | {f}, post, out)

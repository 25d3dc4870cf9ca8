"""How much the synthesizer may insert: the ``insert`` knob, ``strict``, ``default`` or ``liberal``
(docs/language.md, "Adjustable automation").

The knob restricts a recording's candidate actions, the data every backend reads, so all backends agree:

* ``liberal`` — every candidate (docs/semantics.md, "The trace problem"): the original system's behaviour.
* ``default`` — the candidates that can matter (:attr:`TraceProblem.relevant`): moves, actions matching a core
  command or taking a detached entity, and every action achieving a precondition of one of those, transitively,
  read with effects never undone (a delete relaxation). An action outside that set matches nothing and enables
  nothing that matters: it can only pad a visit that would otherwise be empty.
* ``strict`` — moves and the actions the utterance names (core-command matches, actions taking a detached
  entity), plus, transitively, the actions needed to satisfy a precondition of those: an achiever of a
  precondition that can fail where the step runs, and that can run in a state where it fails
  (:func:`needed`). ``put(groceries, cabinets)`` needs ``grab(groceries)``; ``grab(groceries)`` alone needs
  nothing, since nothing else fills the robot's hand.

Moves are always allowed.
"""

from __future__ import annotations

import dataclasses
from typing import Iterable, Literal

from tabula.synthesis.problem import Grounded, TraceProblem

__all__ = ["Insert", "INSERT_LEVELS", "DEFAULT_INSERT", "check_insert", "restrict", "needed"]

Insert = Literal["strict", "default", "liberal"]
INSERT_LEVELS: tuple[str, ...] = ("strict", "default", "liberal")
DEFAULT_INSERT: Insert = "default"
"""The level a session and ``tabula synthesize`` use unless told otherwise."""

Fact = tuple[int, object]


def check_insert(insert: object, field: str = "insert") -> Insert:
    """``insert`` if it is one of :data:`INSERT_LEVELS`; an :class:`~tabula.errors.InputError` otherwise."""
    if not isinstance(insert, str) or insert not in INSERT_LEVELS:
        from tabula.errors import InputError

        raise InputError(field, insert, f"must be one of {', '.join(INSERT_LEVELS)}")
    return insert  # type: ignore[return-value]


def restrict(problem: TraceProblem, insert: Insert) -> TraceProblem:
    """``problem`` with only the candidates ``insert`` allows, re-indexed in the same (tie-breaking) order."""
    if insert == "liberal":
        return problem
    keep = problem.relevant if insert == "default" else needed(problem)
    if len(keep) == len(problem.candidates):
        return problem
    kept = [g for g in problem.candidates if g.index in keep]
    candidates = tuple(dataclasses.replace(g, index=i) for i, g in enumerate(kept))
    return dataclasses.replace(problem, candidates=candidates)


class _Closure:
    """The growing set of strict candidates, with the values each variable can take when they run."""

    def __init__(self, problem: TraceProblem) -> None:
        self.problem = problem
        self.chosen: set[int] = set()
        self.waiting: set[int] = set()  # achievers blocked on another variable: their preconditions are goals
        self.achievers: dict[Fact, list[Grounded]] = {}
        for g in problem.candidates:
            for fact in g.post:
                self.achievers.setdefault(fact, []).append(g)
        self.start: dict[int, set[object]] = {i: {v} for i, v in enumerate(problem.initial_state)}
        for i, v in problem.loop_effects:  # the trigger's effects, at the top of every round
            self.start[i].add(v)
        self.set: dict[int, set[object]] = {i: set() for i in self.start}  # what chosen actions set
        core = {g.index for g in problem.moves}
        for matches in (*problem.hint_matches, *problem.detached_matches):
            core |= matches
        for index in sorted(core):
            self.choose(problem.candidates[index])

    def choose(self, g: Grounded) -> None:
        self.chosen.add(g.index)
        self.waiting.discard(g.index)
        for i, v in g.post:
            self.set[i].add(v)

    def holds_somewhere(self, var: int, want: object) -> bool:
        """Whether ``var`` can hold ``want`` (or be undefined, which meets any precondition)."""
        values = self.start[var] | self.set[var]
        return want in values or None in values

    def failing(self, g: Grounded, var: int, want: object) -> set[object]:
        """The values of ``var`` other than ``want`` that ``g`` may meet (an undefined one holds vacuously): the
        start values, and those chosen actions set but ``g`` itself does not (meeting its own effect again only
        matters for doing ``g`` again)."""
        own = {v for i, v in g.post if i == var}
        found = self.start[var] | (self.set[var] - own)
        return {v for v in found if v is not None and v != want}

    def runs(self, a: Grounded, var: int, failing: set[object]) -> bool | None:
        """True when ``a`` can run where ``var`` fails; None when only another variable's value blocks it."""
        blocked = False
        for j, w in a.pre:
            if j == var:
                if w not in failing:
                    return False
            elif not self.holds_somewhere(j, w):
                blocked = True
        return None if blocked else True

    def grow(self) -> bool:
        """One round: add the achievers the chosen and waiting actions need; True when something was added."""
        changed = False
        for index in sorted(self.chosen | self.waiting):
            g = self.problem.candidates[index]
            for var, want in g.pre:
                failing = self.failing(g, var, want)
                if failing:
                    changed |= self._add(self.achievers.get((var, want), ()), var, failing)
        for index in sorted(self.waiting):
            g = self.problem.candidates[index]
            if all(self.holds_somewhere(j, w) for j, w in g.pre):
                self.choose(g)
                changed = True
        return changed

    def _add(self, achievers: Iterable[Grounded], var: int, failing: set[object]) -> bool:
        changed = False
        for a in achievers:
            if a.index in self.chosen:
                continue
            verdict = self.runs(a, var, failing)
            if verdict:
                self.choose(a)
                changed = True
            elif verdict is None and a.index not in self.waiting:
                self.waiting.add(a.index)
                changed = True
        return changed


def needed(problem: TraceProblem) -> frozenset[int]:
    """The strict candidates: moves, actions the utterance names, and (to a fixpoint) every achiever of a
    precondition of a chosen action that can fail — the initial state, the trigger or another chosen action gives
    the variable a value other than the one wanted and the one the action sets itself — and that can run where it
    fails (``put(toy, _)`` does not empty a hand that holds the groceries)."""
    closure = _Closure(problem)
    while closure.grow():
        pass
    return frozenset(closure.chosen)

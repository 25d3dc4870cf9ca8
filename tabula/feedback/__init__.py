"""Feedback on a synthesized program: what the synthesizer guessed, created, left open or could not do.

:func:`feedback` returns one :class:`FeedbackWarning` per finding, in recording order:

* ``guess`` — a hole (an argument the person left out) filled by a choice among several equally cheap
  candidates. Found by re-solving the recording with the hole pinned to each other entity of its
  category (the problem is otherwise unchanged: same move targets, same candidate actions); every entity
  that reaches the same optimal cost is named. The tie-breaking rule (catalog order) picked the first.
* ``created`` — every object the synthesis added to the world (``result.created``).
* ``nondeterminism`` — every state whose way out the events do not determine (a branch without an event).
* ``tail`` — waypoints sketched after a loop closed that no state of the recording visits (docs/semantics.md,
  "Waypoints and loop extension"); :func:`sketch_tails` returns these, :func:`feedback` does not.
* ``holding`` — a way the program ends with something still in hand (:func:`program_warnings`).
* ``repeats`` — a loop that waits for nothing and does nothing but speak: it says the same lines forever.
* ``opener`` — an event clause whose opener the program cannot say literally ("unless", "before"), and how
  it was read (:mod:`tabula.program.events`).
* ``ruled-out`` — a rejoin or return synthesis ruled out because the program would not have been safe.
* ``inferred`` — with ``insert="strict"``, every step the synthesizer inserted (marked ``inferred``): nothing said
  or sketched names it (:func:`inferred_steps`; docs/language.md, "Adjustable automation").
* ``conflict`` — for an infeasible recording, a minimal set of its requirements (sketched waypoints, core
  commands, detached entities) that cannot hold together: removing any one of them makes the recording
  feasible. Found by deletion with the exact A* backend (infeasibility is monotone: a trace meeting a
  set of requirements meets each subset), so the set is minimal, and among sets of at most
  :data:`EXHAUSTIVE_LIMIT` requirements also the smallest.
* ``cut`` — the re-solves above share one search budget (:class:`SearchBudget`: :data:`FEEDBACK_NODES`
  A* nodes plus :data:`FEEDBACK_FACTOR` times the nodes synthesis itself used), so feedback costs at most a
  small multiple of synthesis; when it runs out the remaining checks are skipped and this warning says so.
  The budget counts nodes, not seconds, so the feedback is the same on every run.
"""

from __future__ import annotations

from tabula.feedback.base import (
    EXHAUSTIVE_LIMIT,
    FEEDBACK_FACTOR,
    FEEDBACK_NODES,
    GUESS_NODE_LIMIT,
    FeedbackWarning,
    Requirement,
    SearchBudget,
)
from tabula.feedback.conflicts import (
    Conflict,
    _requirements,
    _restrict,
    conflict,
    minimal_conflict,
)
from tabula.feedback.guesses import creations, guesses
from tabula.feedback.program import (
    inferred_steps,
    program_warnings,
    reading_notes,
    sketch_tails,
    unused_words,
)
from tabula.session import Session

__all__ = [
    "EXHAUSTIVE_LIMIT",
    "FEEDBACK_FACTOR",
    "FEEDBACK_NODES",
    "GUESS_NODE_LIMIT",
    "Conflict",
    "FeedbackWarning",
    "Requirement",
    "SearchBudget",
    "_requirements",
    "_restrict",
    "conflict",
    "creations",
    "cut_short",
    "feedback",
    "guesses",
    "inferred_steps",
    "minimal_conflict",
    "program_warnings",
    "reading_notes",
    "sketch_tails",
    "synthesis_warnings",
    "unused_words",
]


# ---------------------------------------------------------------- all


def feedback(session: Session, time_limit: float = 10.0, budget: SearchBudget | None = None) -> tuple[FeedbackWarning, ...]:
    """Every warning about ``session``'s synthesis, recording by recording (see the module docstring);
    the re-solves share ``budget`` (default: :meth:`SearchBudget.for_session`)."""
    budget = budget if budget is not None else SearchBudget.for_session(session)
    out: list[FeedbackWarning] = []
    for outcome in session.outcomes:
        out += [FeedbackWarning("ruled-out", outcome.index, f"recording {outcome.index}: {note}")
                for note in outcome.ruled_out]
        if outcome.ok:
            out += guesses(outcome, time_limit, budget=budget)
            out += creations(outcome)
        else:
            out += conflict(outcome, time_limit, budget)
    if budget.skipped:
        out.append(cut_short(budget))
    program = session.program
    if program is not None:
        from tabula.verify.structure import (
            nondeterminism,  # on use: verify (networkx) is slow to import
        )

        for finding in nondeterminism(program):
            out.append(FeedbackWarning("nondeterminism", finding.recording, finding.message,
                                       (finding.state,) if finding.state else ()))
        out += program_warnings(session)
    return tuple(out)


def cut_short(budget: SearchBudget) -> FeedbackWarning:
    """The warning that feedback ran out of its search budget (never silent)."""
    return FeedbackWarning(
        "cut", None,
        f"feedback was cut short: its search budget ({budget.nodes} nodes) ran out and {budget.skipped} "
        f"re-solve(s) were skipped, so some guessed holes or a smaller conflict may not be reported",
        (str(budget.nodes), str(budget.skipped)),
    )


def synthesis_warnings(session: Session, *, with_feedback: bool = True, time_limit: float = 10.0,
                       budget: SearchBudget | None = None) -> tuple[FeedbackWarning, ...]:
    """Every warning ``tabula synthesize`` prints (and the studio shows), in that order: unused words, event words
    read other than literally and (``insert="strict"``) inferred steps always — nothing said is dropped silently —
    then, ``with_feedback``, sketch tails and the feedback of :func:`feedback`."""
    always = (*unused_words(session), *reading_notes(session), *inferred_steps(session))
    if not with_feedback:
        return always
    return (*always, *sketch_tails(session), *feedback(session, time_limit, budget))

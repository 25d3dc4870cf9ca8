"""Compact forms of hints for the language tests (importable: ``from language_shapes import core, shape``).

* :func:`core` — hints without what issue 10 added (opener, constraints, unused words): what the
  reference suite's oracles imply, and what synthesis read before.
* :func:`shape` — ``event <trigger> [detached] / command cmd1; alt1 | alt2 [detached]`` (the paraphrase form).
* :func:`clause_form` — one clause as a dict with only its non-empty fields (the corpus form).
"""

from __future__ import annotations

from tabula.model import Hints
from tabula.model.hints import Clause


def core(hints: Hints) -> Hints:
    """``hints`` with every clause's opener, constraints and unused words cleared."""
    return Hints(clauses=tuple(c.model_copy(update={"opener": None, "constraints": (), "unused": ()})
                               for c in hints.clauses))


def shape(hints: Hints) -> str:
    """A compact, readable form: ``event <trigger> [detached] / command cmd1; alt1 | alt2 [detached]``."""
    parts = []
    for clause in hints.clauses:
        text = clause.kind
        if clause.trigger is not None:
            text += f" <{clause.trigger.describe()}>"
        if clause.commands:
            text += " " + "; ".join(" | ".join(a.describe() for a in h.alternatives) for h in clause.commands)
        if clause.detached:
            text += f" [{', '.join(clause.detached)}]"
        parts.append(text)
    return " / ".join(parts)


def describe_unused(clause: Clause) -> list[str]:
    """``word/kind`` or ``word/kind -> s1, s2`` for each unused word."""
    out = []
    for w in clause.unused:
        text = f"{w.word}/{w.kind}"
        if w.suggestions:
            text += " -> " + ", ".join(w.suggestions)
        out.append(text)
    return out


def clause_form(clause: Clause) -> dict:
    """A clause with only its non-empty fields: kind, opener, trigger, commands, detached, constraints, unused.

    Commands are ``"alt1 | alt2"`` strings, constraints their property text, unused words ``word/kind``.
    """
    form: dict = {"kind": clause.kind}
    if clause.opener is not None:
        form["opener"] = clause.opener
    if clause.trigger is not None:
        form["trigger"] = clause.trigger.describe()
    if clause.commands:
        form["commands"] = [" | ".join(a.describe() for a in h.alternatives) for h in clause.commands]
    if clause.detached:
        form["detached"] = list(clause.detached)
    if clause.constraints:
        form["constraints"] = [c.property for c in clause.constraints]
    if clause.unused:
        form["unused"] = describe_unused(clause)
    return form


def hints_form(hints: Hints) -> list[dict]:
    """Every clause in :func:`clause_form`."""
    return [clause_form(c) for c in hints.clauses]


def clause_line(clause: Clause) -> str:
    """One clause on one line: ``kind[:opener] <trigger> cmd; alt | alt [detached] {property} ?word:kind>s1,s2``."""
    text = clause.kind + (f":{clause.opener}" if clause.opener else "")
    if clause.trigger is not None:
        text += f" <{clause.trigger.describe()}>"
    if clause.commands:
        text += " " + "; ".join(" | ".join(a.describe() for a in h.alternatives) for h in clause.commands)
    if clause.detached:
        text += f" [{', '.join(clause.detached)}]"
    for c in clause.constraints:
        text += f" {{{c.property}}}"
    for w in clause.unused:
        text += f" ?{w.word}:{w.kind}" + (f">{','.join(w.suggestions)}" if w.suggestions else "")
    return text


def line(hints: Hints) -> str:
    """Every clause in :func:`clause_line`, joined by `` / `` (the corpus form)."""
    return " / ".join(clause_line(c) for c in hints.clauses)

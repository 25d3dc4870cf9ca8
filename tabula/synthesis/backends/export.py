"""Exported encodings: one trace problem's bounded model as SMT-LIB 2 or as a CP-SAT model file.

``tabula export-encoding`` exports any case's recording; ``python tools/regen.py encodings``
regenerates ``encodings/`` from ``examples/*.json`` (``--check`` only reports stale files).

The SMT-LIB file is self-contained: declarations, assertions, ``(minimize cost)``, ``(minimize
length)`` (lexicographic: cost first), ``(check-sat)``. It is written at the bound ``N`` on
first-visit positions where a solve proves its optimum (see ``encodings/README.md``), so its optimum
is the recording's optimal cost and fewest actions. Its header records them, and which variable
names which action (names are derived from the encoding's keys: ``act[i,g:action]`` is "position
``i`` holds candidate ``g``").
"""

from __future__ import annotations

from tabula.errors import BackendError, InputError
from tabula.synthesis.backends.base import hint_text
from tabula.synthesis.backends.smtlib import SmtLibSink, comment_text
from tabula.synthesis.bounded.analysis import Analysis, analyse
from tabula.synthesis.bounded.encoding import Encoding
from tabula.synthesis.bounded.pb import Formula
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.registry import get_backend

__all__ = ["FORMATS", "SUFFIX", "Optimum", "settled_bound", "smt2_text", "cpsat_text", "export_text"]

FORMATS = ("smt2", "cpsat")
"""The export formats: SMT-LIB 2 with ``minimize``, and CP-SAT's model in protobuf text format."""

SUFFIX = {"smt2": ".smt2", "cpsat": ".cpsat.txt"}
"""The file name ending of each format."""

Optimum = tuple[int | None, int | None]
"""``(cost, length)`` of the optimum; ``(None, None)``: infeasible."""


def settled_bound(problem: TraceProblem, prefer: str = "cpsat") -> tuple[int, int | None, int | None]:
    """``(N, cost, length)``: the bound a solve settles on and its optimum (cost and length None when
    infeasible). Uses the ``prefer`` backend, the other bounded one if that solver is missing."""
    order = [prefer] + [b for b in ("cpsat", "z3") if b != prefer]
    last: Exception | None = None
    for name in order:
        try:
            backend = get_backend(name)
        except BackendError as exc:
            last = exc
            continue
        result = backend.solve(problem)
        N = result.stats.length_bound or analyse(problem).initial_bound()
        if result.trace is None:
            return N, None, None
        return N, result.cost.total, len(result.trace.actions)
    raise last  # type: ignore[misc]


def _header(problem: TraceProblem, analysis: Analysis, N: int, title: str, expected: Optimum | None,
            comment: str) -> list[str]:
    """The header lines, each behind ``comment``: the problem, the bound, the optimum, the candidates."""
    p = problem
    lines = [
        f"{title}",
        "Tabula bounded encoding (encodings/README.md); regenerate with: python tools/regen.py encodings",
        f"start {p.start!r}; waypoints {list(p.waypoints)}; detached {list(p.detached)}; rejoin {list(p.rejoin)}",
        "hints: " + "; ".join(hint_text(p, j) for j in range(len(p.hints))),
        f"penalties: new_action={p.penalties.new_action} empty_waypoint={p.penalties.empty_waypoint} "
        f"creation={p.penalties.creation} duplicate_creation={p.penalties.duplicate_creation}",
        f"first-visit bound N = {N}; replay rounds R = {analysis.rounds}; structural bound {analysis.structural_bound}",
        _expectation(expected),
        "candidates (g: action), in tie-breaking order:",
    ]
    lines += [f"  {g}: {p.candidates[g].action}" for g in analysis.reachable]
    return [f"{comment} {comment_text(line)}" if line else comment for line in lines]


def _expectation(expected: Optimum | None) -> str:
    if expected is None:
        return "expected optimum: not computed (the bound was given)"
    cost, length = expected
    return f"expected optimum: cost = {cost}, length = {length}" if cost is not None else "expected: unsat"


def smt2_text(problem: TraceProblem, N: int | None = None, *, title: str = "", expected: Optimum | None = None) -> str:
    """The SMT-LIB 2 model of ``problem`` at bound ``N`` (default: the bound a solve settles on)."""
    analysis = analyse(problem)
    if N is None:
        N, cost, length = settled_bound(problem, "z3")
        expected = (cost, length)
    sink = SmtLibSink()
    if analysis.reason:
        body = f"; infeasible before encoding: {comment_text(analysis.reason)}\n(assert false)\n(check-sat)\n"
        return "\n".join(_header(problem, analysis, N, title, (None, None), ";")) + "\n" + body
    enc = Encoding(problem, analysis, N, Formula(sink, problem))
    lines = _header(problem, analysis, N, title, expected, ";")
    lines += ["(set-option :produce-models true)", sink.text().rstrip("\n")]
    lines += [
        "; objective: cost (penalties of first visits), then length (actions of the whole trace)",
        f"(define-fun cost () Int {sink.term(enc.cost_terms)})",
        f"(define-fun length () Int {sink.term(enc.length_terms)})",
        "(minimize cost)",
        "(minimize length)",
        "(check-sat)",
        "(get-objectives)",
    ]
    return "\n".join(lines) + "\n"


def cpsat_text(problem: TraceProblem, N: int | None = None, *, title: str = "", expected: Optimum | None = None) -> str:
    """The CP-SAT model (protobuf text format, objective ``cost * M + length``) at bound ``N``."""
    from tabula.synthesis.backends.cpsat import CpSatRun  # here: OR-Tools is needed for this format only

    analysis = analyse(problem)
    if N is None:
        N, cost, length = settled_bound(problem, "cpsat")
        expected = (cost, length)
    header = _header(problem, analysis, N, title, expected if not analysis.reason else (None, None), "#")
    if analysis.reason:  # a model without solutions, so that a solver reading the file agrees
        from ortools.sat.python import cp_model

        model = cp_model.CpModel()
        x = model.new_bool_var("infeasible")
        model.add_bool_or([x])
        model.add_bool_or([~x])
        return "\n".join(header) + f"\n# infeasible before encoding: {comment_text(analysis.reason)}\n" + str(model.proto)
    run = CpSatRun(problem, analysis, N, False, workers=1, seed=0, named=True)
    M = run.encoding.max_length + 1
    header.append(f"# objective = cost * {M} + length")
    return "\n".join(header) + "\n" + run.model_text()


def export_text(problem: TraceProblem, fmt: str, N: int | None = None, *, title: str = "") -> str:
    """The model of ``problem`` in format ``fmt`` at bound ``N`` (default: the bound a solve settles on,
    whose optimum the header then records)."""
    if fmt not in FORMATS:
        raise InputError("format", fmt, f"unknown encoding format; known: {', '.join(FORMATS)}")
    expected = None
    if N is None:
        N, cost, length = settled_bound(problem, "z3" if fmt == "smt2" else "cpsat")
        expected = (cost, length)
    make = smt2_text if fmt == "smt2" else cpsat_text
    return make(problem, N, title=title, expected=expected)

"""SMT-LIB 2 text of the bounded encoding (see :mod:`tabula.synthesis.bounded`).

:class:`SmtLibSink` writes the pseudo-Boolean model as plain SMT-LIB 2: every variable a
``Bool`` constant named after its key, clauses as ``or``, cardinality and linear constraints as
sums of ``(ite x 1 0)`` terms. The optimisation commands (``minimize``) are the extension Z3 and
OptiMathSAT read; everything else is standard ``QF_LIA``.
"""

from __future__ import annotations

from typing import Sequence

from tabula.synthesis.bounded.pb import BaseSink, normalize

__all__ = ["SmtLibSink", "comment_text", "symbol"]


_SYMBOL_SAFE = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 _-.,:;()[]{}=!?<>+*/#@$%&'~^")
"""Characters a quoted symbol keeps: printable ASCII but ``|`` and ``\\`` (SMT-LIB forbids them inside bars);
every other character, NUL and line breaks included, becomes ``?``."""


def symbol(name: str) -> str:
    """A quoted SMT-LIB symbol showing ``name`` (characters outside printable ASCII, bars and backslashes
    replaced by ``?``). Distinct variables stay distinct because their names end in the variable's number."""
    return "|" + "".join(ch if ch in _SYMBOL_SAFE else "?" for ch in name) + "|"


def comment_text(text: str) -> str:
    """``text`` for an SMT-LIB (or any ``;``/``#``) comment line: every character outside printable ASCII
    becomes ``?``, so no name can end the comment line and start a command."""
    return "".join(ch if " " <= ch <= "~" else "?" for ch in text)


class SmtLibSink(BaseSink):
    """Accumulates declarations and assertions as SMT-LIB 2 text."""

    def __init__(self, *, dialect: str = "standard", named: bool = True) -> None:
        """``dialect="z3"`` writes cardinality and linear constraints with Z3's pseudo-Boolean
        operators (``(_ pbeq ...)``, ``(_ at-most ...)``), which Z3 solves faster. ``named=False``:
        variables are ``x1``, ``x2``, ... (a solver's text, a fraction of the size to build and parse)."""
        self.z3 = dialect == "z3"
        self.named = named
        self.names: list[str] = [""]
        self.negated: list[str] = [""]  # "(not name)", made once per variable
        self.symbols: list[str] = [""]  # the names inside the bars, as Z3 reports them
        self.decls: list[str] = []
        self.body: list[str] = []

    def new_var(self, var: int, name: str) -> None:
        assert var == len(self.names)
        sym = symbol(f"{name}#{var}") if self.named else f"x{var}"
        self.names.append(sym)
        self.negated.append(f"(not {sym})")
        self.symbols.append(sym[1:-1] if self.named else sym)
        self.decls.append(f"(declare-const {sym} Bool)")

    def lit(self, lit: int) -> str:
        return self.names[lit] if lit > 0 else self.negated[-lit]

    def comment(self, text: str) -> None:
        self.body.append(f"; {comment_text(text)}")

    def clause(self, lits: Sequence[int]) -> None:
        if len(lits) == 1:
            self.body.append(f"(assert {self.lit(lits[0])})")
        else:
            names, negated = self.names, self.negated
            self.body.append(f"(assert (or {' '.join([names[x] if x > 0 else negated[-x] for x in lits])}))")

    def _count(self, lits: Sequence[int]) -> str:
        return "(+ " + " ".join(f"(ite {self.lit(x)} 1 0)" for x in lits) + ")"

    def exactly_one(self, lits: Sequence[int]) -> None:
        if self.z3:
            ones = " ".join("1" for _ in lits)
            self.body.append(f"(assert ((_ pbeq 1 {ones}) {' '.join(self.lit(x) for x in lits)}))")
        else:
            self.body.append(f"(assert (= {self._count(lits)} 1))")

    def at_most_one(self, lits: Sequence[int]) -> None:
        if self.z3:
            self.body.append(f"(assert ((_ at-most 1) {' '.join(self.lit(x) for x in lits)}))")
        else:
            self.body.append(f"(assert (<= {self._count(lits)} 1))")

    def term(self, terms: Sequence[tuple[int, int]]) -> str:
        """An Int term for ``sum(c * lit)`` (literals may be negative; constants folded)."""
        offset, norm = normalize(terms)
        parts = [f"(ite {self.names[x]} {_int(c)} 0)" for c, x in norm]
        if offset or not parts:
            parts.append(_int(offset))
        return parts[0] if len(parts) == 1 else "(+ " + " ".join(parts) + ")"

    def linear(self, terms, lo, hi) -> None:
        if self.z3:
            self._pb(terms, lo, hi)
            return
        expr = "(+ " + " ".join(f"(ite {self.names[x]} {_int(c)} 0)" for c, x in terms) + ")" if len(terms) > 1 \
            else f"(ite {self.names[terms[0][1]]} {_int(terms[0][0])} 0)"
        if lo is not None and lo == hi:
            self.body.append(f"(assert (= {expr} {_int(lo)}))")
            return
        if lo is not None:
            self.body.append(f"(assert (>= {expr} {_int(lo)}))")
        if hi is not None:
            self.body.append(f"(assert (<= {expr} {_int(hi)}))")

    def _pb(self, terms, lo, hi) -> None:
        coefs = " ".join(str(c) for c, _ in terms)
        xs = " ".join(self.names[x] for _, x in terms)
        if lo is not None and lo == hi:
            self.body.append(f"(assert ((_ pbeq {lo} {coefs}) {xs}))")
            return
        if lo is not None:
            self.body.append(f"(assert ((_ pbge {lo} {coefs}) {xs}))")
        if hi is not None:
            self.body.append(f"(assert ((_ pble {hi} {coefs}) {xs}))")

    def text(self) -> str:
        return "\n".join(self.decls + self.body) + "\n"


def _int(c: int) -> str:
    return str(c) if c >= 0 else f"(- {-c})"

"""User properties: a small linear temporal logic over a program's steps, parsed and checked exactly.

Syntax and semantics are in ``docs/verify.md`` ("The property language", "How properties are checked"):
a program's runs are infinite sequences of positions (:mod:`tabula.program.simulate`), and a property
holds when it holds at position 0 of every run (standard LTL over infinite words). The modules, in the
order a property goes through them:

* :mod:`~tabula.verify.ltl.ast` — the formula nodes;
* :mod:`~tabula.verify.ltl.lexer`, :mod:`~tabula.verify.ltl.parser`, :mod:`~tabula.verify.ltl.atoms` —
  text to formula, names checked against the domain;
* :mod:`~tabula.verify.ltl.semantics` — the truth of atoms at positions;
* :mod:`~tabula.verify.ltl.nnf` — negation normal form;
* :mod:`~tabula.verify.ltl.tableau` — the on-the-fly tableau (a generalized Büchi automaton);
* :mod:`~tabula.verify.ltl.product` — the product with the configuration graph, and the counterexample lasso.
"""

from tabula.verify.ltl.ast import (
    Always, And, Atom, Const, Eventually, Formula, Iff, Implies, Next, Not, Or, Property, Until, atoms_of, children,
)
from tabula.verify.ltl.lexer import PropertyError
from tabula.verify.ltl.parser import known_names, parse_property
from tabula.verify.ltl.product import Counterexample, PropertyResult, check_property
from tabula.verify.ltl.semantics import AtomEvaluator

__all__ = [
    "PropertyError", "Atom", "Not", "And", "Or", "Implies", "Iff", "Next", "Always", "Eventually", "Until", "Const",
    "Formula", "Property", "parse_property", "known_names", "Counterexample", "PropertyResult", "check_property",
    "atoms_of", "children", "AtomEvaluator",
]

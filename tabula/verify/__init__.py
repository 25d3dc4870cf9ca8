"""Verification of program automata: structure, precondition safety, temporal properties, SPIN export.

>>> from tabula.verify import verify_program  # doctest: +SKIP
>>> report = verify_program(program, domain, ["always (put -> carrying)"])  # doctest: +SKIP
>>> report.ok, [r.holds for r in report.properties]  # doctest: +SKIP

Verification reads programs; it never synthesizes (:mod:`tabula.audit` verifies a session's program).
The semantics (steps, events, waiting, infinite runs) is described in ``docs/verify.md`` and in
:mod:`tabula.program.simulate`, which executes programs the same way.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tabula.program.simulate import StepGraph
    from tabula.verify.configs import ConfigGraph, PathStep
    from tabula.verify.ltl import Counterexample, Property, PropertyError, PropertyResult, check_property, parse_property
    from tabula.verify.report import VerificationReport, parse_properties, verify_program
    from tabula.verify.safety import SafetyResult, Violation, check_safety
    from tabula.verify.structure import Finding, check_structure

_HOMES = {
    "StepGraph": "tabula.program.simulate", "ConfigGraph": "tabula.verify.configs", "PathStep": "tabula.verify.configs",
    **dict.fromkeys(("Counterexample", "Property", "PropertyError", "PropertyResult", "check_property",
                     "parse_property"), "tabula.verify.ltl"),
    **dict.fromkeys(("VerificationReport", "parse_properties", "verify_program"), "tabula.verify.report"),
    **dict.fromkeys(("SafetyResult", "Violation", "check_safety"), "tabula.verify.safety"),
    **dict.fromkeys(("Finding", "check_structure"), "tabula.verify.structure"),
}
"""Where each name of this package lives: imported on first use, so that a synthesis, which checks structure
and safety only, does not import the temporal-logic checker."""

__all__ = [
    "VerificationReport", "verify_program", "parse_properties", "Finding", "SafetyResult", "Violation", "Property",
    "PropertyError", "PropertyResult", "Counterexample", "PathStep", "ConfigGraph", "StepGraph", "check_structure",
    "check_safety", "check_property", "parse_property",
]


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(home), name)

"""Verification of program automata: structure, precondition safety, temporal properties, SPIN export.

>>> from tabula.verify import verify_program  # doctest: +SKIP
>>> report = verify_program(program, domain, ["always (put -> carrying)"])  # doctest: +SKIP
>>> report.ok, [r.holds for r in report.properties]  # doctest: +SKIP

Verification reads programs; it never synthesizes (:mod:`tabula.audit` verifies a session's program).
The semantics (steps, events, waiting, infinite runs) is described in ``docs/verify.md`` and in
:mod:`tabula.program.simulate`, which executes programs the same way.
"""

from __future__ import annotations

from tabula.program.simulate import StepGraph
from tabula.verify.configs import ConfigGraph, PathStep
from tabula.verify.ltl import Counterexample, Property, PropertyError, PropertyResult, check_property, parse_property
from tabula.verify.report import VerificationReport, parse_properties, verify_program
from tabula.verify.safety import SafetyResult, Violation, check_safety
from tabula.verify.structure import Finding, check_structure

__all__ = [
    "VerificationReport", "verify_program", "parse_properties", "Finding", "SafetyResult", "Violation", "Property",
    "PropertyError", "PropertyResult", "Counterexample", "PathStep", "ConfigGraph", "StepGraph", "check_structure",
    "check_safety", "check_property", "parse_property",
]

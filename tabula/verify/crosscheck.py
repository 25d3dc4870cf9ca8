"""The SPIN cross-check: SPIN's verdicts on the exported model must equal Tabula's own (``docs/verify.md``,
"SPIN cross-check"); a disagreement is an error, never a verdict."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from tabula.errors import TabulaError
from tabula.verify.promela import SAFETY, PromelaModel, run_spin
from tabula.verify.report import VerificationReport

__all__ = ["SpinDisagreement", "SpinVerdicts", "compare_with_spin", "spin_cross_check"]


class SpinDisagreement(TabulaError):
    """SPIN and Tabula give different verdicts on the same program."""


@dataclass(frozen=True)
class SpinVerdicts:
    """SPIN's verdicts: precondition safety, and each property in the report's order."""

    safety: bool
    properties: tuple[bool, ...]

    def as_json(self) -> dict[str, Any]:
        return {"safety": self.safety, "properties": list(self.properties)}


def compare_with_spin(report: VerificationReport, verdicts: Mapping[str, bool]) -> SpinVerdicts:
    """SPIN's ``verdicts`` (claim -> holds, claims ``p0``... and ``safe``) checked against ``report``;
    :class:`SpinDisagreement` names both sides when they differ."""
    spin = SpinVerdicts(verdicts[SAFETY], tuple(verdicts[f"p{i}"] for i in range(len(report.properties))))
    ours = [r.holds for r in report.properties]
    if spin.safety != report.safety.ok or list(spin.properties) != ours:
        raise SpinDisagreement(f"verify: SPIN disagrees: SPIN says safety {spin.safety}, properties "
                               f"{list(spin.properties)}; Tabula says safety {report.safety.ok}, properties {ours}")
    return spin


def spin_cross_check(report: VerificationReport, model: PromelaModel) -> SpinVerdicts:
    """Run SPIN on ``model`` (exported with the report's properties, in order) and compare its verdicts."""
    return compare_with_spin(report, run_spin(model))

"""Trace synthesis: one grounded TraceProblem per recording, solved by a named backend."""

from tabula.synthesis.checker import Report, check, evaluate
from tabula.synthesis.grounding import build_problem
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.registry import BACKENDS, Backend, available_backends, get_backend
from tabula.synthesis.result import Cost, Stats, Status, SynthesisResult

__all__ = [
    "BACKENDS", "Backend", "Cost", "Report", "Stats", "Status", "SynthesisResult", "TraceProblem", "available_backends",
    "build_problem", "check", "evaluate", "get_backend", "solve",
]


def solve(problem: TraceProblem, backend: str = "astar", *, time_limit: float | None = None) -> SynthesisResult:
    """Solve ``problem`` with the backend called ``backend``."""
    return get_backend(backend).solve(problem, time_limit=time_limit)

"""Backends registered by name and imported only when used.

>>> sorted(available_backends())
['astar', 'cpsat', 'z3']
"""

from __future__ import annotations

import importlib
from types import MappingProxyType
from typing import Protocol

from tabula.errors import BackendError
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import SynthesisResult

__all__ = ["Backend", "BACKENDS", "available_backends", "get_backend"]


class Backend(Protocol):
    """The one interface: a problem in, a result out."""

    name: str

    def solve(self, problem: TraceProblem, *, time_limit: float | None = None) -> SynthesisResult: ...


BACKENDS = MappingProxyType(
    {
        "astar": ("tabula.synthesis.backends.astar", "AStarBackend", None),
        "cpsat": ("tabula.synthesis.backends.cpsat", "CpSatBackend", "ortools"),
        "z3": ("tabula.synthesis.backends.z3", "Z3Backend", "z3"),
    }
)
"""name -> (module, class, third-party package it needs)."""


def available_backends() -> tuple[str, ...]:
    return tuple(BACKENDS)


def get_backend(name: str, **options) -> Backend:
    """A backend instance by name; BackendError if unknown or its solver is not installed."""
    try:
        module_name, class_name, package = BACKENDS[name]
    except KeyError:
        raise BackendError(f"backend: unknown backend {name!r}; known: {', '.join(BACKENDS)}") from None
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if package and exc.name and exc.name.split(".")[0] == package:
            raise BackendError(
                f"backend: {name!r} needs the Python package {package!r}, which is not installed "
                f"(pip install {'ortools' if package == 'ortools' else 'z3-solver'})"
            ) from None
        raise
    return getattr(module, class_name)(**options)

"""The numbers a backend is given besides the problem: time limits and worker counts, checked once.

A time limit is a positive, finite number of seconds; anything else (NaN, 0, a negative number,
infinity, a string) is bad input for every backend alike, named by the field it came from. Limits
are kept to within a stated margin (docs/synthesis.md, "Time limits").
"""

from __future__ import annotations

import math

from tabula.errors import InputError

__all__ = ["DEFAULT_TIME_LIMIT", "MAX_WORKERS", "check_time_limit", "check_workers"]

DEFAULT_TIME_LIMIT = 10.0
"""Seconds per recording ``tabula synthesize`` allows unless told otherwise."""

MAX_WORKERS = 64
"""The most CP-SAT search workers ``--workers`` may ask for."""


def check_time_limit(value: object, field: str = "time_limit") -> float:
    """``value`` as seconds, or InputError naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(field, value, "a time limit must be a number of seconds")
    seconds = float(value)
    if math.isnan(seconds) or math.isinf(seconds) or seconds <= 0:
        raise InputError(field, value, "a time limit must be a positive, finite number of seconds")
    return seconds


def check_workers(value: object, field: str = "workers") -> int:
    """``value`` as a worker count from 1 to :data:`MAX_WORKERS`, or InputError naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_WORKERS:
        raise InputError(field, value, f"workers must be a whole number from 1 to {MAX_WORKERS}")
    return value

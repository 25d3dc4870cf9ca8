"""One exception tree for the whole library.

Every error Tabula raises on purpose derives from :class:`TabulaError`. Errors about what a user
supplied are :class:`InputError`s and name the offending field and value, so the CLI can print one
line and exit with status 2. Library code never prints and never exits.
"""

from __future__ import annotations

from typing import Any


class TabulaError(Exception):
    """Base of every error Tabula raises on purpose."""


class InputError(TabulaError):
    """Bad input: names the field (a dotted path) and the offending value.

    >>> str(InputError("penalties.creation", -1, "must be >= 0"))
    'penalties.creation: must be >= 0 (got -1)'
    """

    def __init__(self, field: str, value: Any, message: str) -> None:
        self.field = field
        self.value = value
        self.message = message
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = f"{self.field}: " if self.field else ""
        if self.value is None:
            return f"{where}{self.message}"
        return f"{where}{self.message} (got {_brief(self.value)})"


def _brief(value: Any, limit: int = 200) -> str:
    """``repr(value)``, cut to ``limit`` characters (a huge value stays one short line; a repr that fails,
    such as an integer beyond Python's digit limit, is described instead)."""
    try:
        text = repr(value)
    except ValueError:
        return f"<{type(value).__name__} too large to show>"
    return text if len(text) <= limit else text[: limit - 5] + "...." + text[-1]


class CaseFormatError(InputError):
    """A case file is not JSON or matches neither known case format."""


class DomainError(InputError):
    """A domain is unknown or inconsistent (undefined state variable, unknown category...)."""


class WorldError(InputError):
    """A world is inconsistent (duplicate names, overlapping regions...)."""


class SketchError(InputError):
    """A sketch is empty, names an unknown region, or leaves the map."""


class LanguageError(TabulaError):
    """The language front end cannot run (for example, no WordNet data is installed)."""


class BackendError(TabulaError):
    """A synthesis backend is unknown or its solver is not installed."""


class SynthesisError(TabulaError):
    """Synthesis failed for a reason other than infeasibility (which is a result, not an error)."""

"""Names and numbers at the boundary: what a name may hold, the input limits, and how text is shown safely.

A name (a region, object, entity, action, state variable, category, domain) is a non-empty string of at
most :data:`NAME_LIMIT` characters without control characters, so it cannot break a line of any output
or a token of any generated file. :func:`shown` escapes control characters in any text that is printed
(speech may hold a newline). The limits are listed in ``docs/formats.md`` ("Limits").

>>> shown("kitchen"), shown("gar\\nage")
('kitchen', 'gar\\\\nage')
>>> check_name("a\\x1b[2J")
Traceback (most recent call last):
...
ValueError: a name must not contain control characters (found '\\x1b' at position 1)
"""

from __future__ import annotations

import math
import re
from typing import Annotated

from pydantic import AfterValidator, Field, Strict, StringConstraints

__all__ = [
    "NAME_LIMIT", "TEXT_LIMIT", "UTTERANCE_LIMIT", "REGION_LIMIT", "OBJECT_LIMIT", "DEPTH_LIMIT", "RECORDING_LIMIT",
    "SKETCH_LIMIT", "POLYGON_LIMIT", "COORDINATE_LIMIT", "JSON_DEPTH_LIMIT", "CATALOG_LIMIT", "ACTION_LIMIT",
    "Name", "EntityValue", "Coordinate", "Text", "check_name", "check_path", "check_text", "shown", "unsafe_character",
]

NAME_LIMIT = 200
"""Longest name (characters)."""
TEXT_LIMIT = 10_000
"""Longest free text (a description, a doc string)."""
UTTERANCE_LIMIT = 2_000
"""Longest utterance of one recording (characters)."""
REGION_LIMIT = 500
"""Most regions in a world."""
OBJECT_LIMIT = 2_000
"""Most objects in a world, nested ones included."""
DEPTH_LIMIT = 20
"""Deepest nesting of objects inside objects."""
RECORDING_LIMIT = 100
"""Most recordings in a case."""
SKETCH_LIMIT = 1_000
"""Most points of one sketch (region names or polyline points)."""
POLYGON_LIMIT = 1_000
"""Most points of one region's polygon."""
COORDINATE_LIMIT = 1e6
"""Largest absolute map coordinate, in metres (a map spans at most 2,000 km)."""
JSON_DEPTH_LIMIT = 64
"""Deepest nesting of JSON arrays and objects in any file read."""
CATALOG_LIMIT = 5_000
"""Most entities in a domain's catalog."""
ACTION_LIMIT = 500
"""Most actions (and most state variables) in a domain."""

_UNSAFE = re.compile("[\x00-\x1f\x7f-\x9f\ud800-\udfff\u2028\u2029\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069]")
"""Every character that may change how a line reads: the control characters (Unicode category Cc), lone
surrogates (Cs), the line and paragraph separators (Zl, Zp) and the bidirectional controls, which reorder what a
terminal shows (a name could seem to say something else)."""


def unsafe_character(ch: str) -> bool:
    """Whether ``ch`` may change how a line reads (see :data:`_UNSAFE`)."""
    return _UNSAFE.match(ch) is not None


def _first_unsafe(text: str, allowed: str = "") -> int | None:
    for m in _UNSAFE.finditer(text):
        if m.group() not in allowed:
            return m.start()
    return None


def check_name(value: str) -> str:
    """``value`` when it may be a name; ValueError otherwise (pydantic reports it with the field)."""
    at = _first_unsafe(value)
    if at is not None:
        raise ValueError(f"a name must not contain control characters (found {value[at]!r} at position {at})")
    return value


def check_path(value: str) -> str:
    """``value`` when it may be a file path as written in a file: no control characters (NUL included)."""
    at = _first_unsafe(value)
    if at is not None:
        raise ValueError(f"a path must not contain control characters (found {value[at]!r} at position {at})")
    return value


def check_text(value: str) -> str:
    """``value`` when it may be free text (speech, a description): anything but a lone surrogate, which no
    UTF-8 output can hold. Control characters are allowed here and escaped wherever the text is shown."""
    for i, ch in enumerate(value):
        if "\ud800" <= ch <= "\udfff":
            raise ValueError(f"text must be valid Unicode (a lone surrogate {ch!r} at position {i})")
    return value


def _finite(value: float) -> float:
    if not math.isfinite(value) or abs(value) > COORDINATE_LIMIT:
        raise ValueError(f"a coordinate must be a finite number of metres, at most {COORDINATE_LIMIT:g} in size")
    return value


Name = Annotated[str, StringConstraints(strict=True, min_length=1, max_length=NAME_LIMIT), AfterValidator(check_name)]
"""A name: non-empty, at most :data:`NAME_LIMIT` characters, no control characters."""

EntityValue = Annotated[str, StringConstraints(strict=True, max_length=NAME_LIMIT), AfterValidator(check_name)]
"""An entity name or ``""`` (nothing), as a state value."""

Text = Annotated[str, StringConstraints(strict=True, max_length=TEXT_LIMIT), AfterValidator(check_text)]
"""Free text: at most :data:`TEXT_LIMIT` characters of valid Unicode."""

Coordinate = Annotated[float, Strict(), Field(allow_inf_nan=False), AfterValidator(_finite)]
"""A map coordinate in metres: a finite number of at most :data:`COORDINATE_LIMIT` in size."""


def shown(text: str) -> str:
    """``text`` with every character that could break or forge a line escaped (``\\n``, ``\\x1b``, ``\\u202e``);
    other text unchanged. Used wherever a name or speech is printed."""
    if _first_unsafe(text) is None:
        return text
    return "".join(ch.encode("unicode_escape").decode("ascii") if unsafe_character(ch) else ch for ch in text)

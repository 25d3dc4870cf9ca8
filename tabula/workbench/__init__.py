"""The library behind the studio: a case edited piece by piece, checked like a file, kept synthesized.

The studio (:mod:`tabula.studio`) is web glue over this package; anything the page needs that the
rest of the library lacks lives here, usable without a browser:

* :mod:`.store` — the maps and domains a case may name: those shipped with Tabula (by name only) and
  those uploaded, validated like files and kept in memory (bounded);
* :mod:`.cases` — a case (or just its world) from client JSON, resolving names through the store and
  never through the disk; a :class:`~tabula.session.Session` for it with its geometry checked;
* :mod:`.pool` — one session per page, brought up to date with a case by editing its recordings, so
  the program is re-synthesized incrementally (docs/semantics.md, "Program assembly");
* :mod:`.answers` — what synthesis, verification, simulation, pictures and exports give, as JSON;
* :mod:`.service` — each studio endpoint's work on the JSON a request carries, without HTTP.
"""

from __future__ import annotations

from tabula.workbench.answers import (
    export_program, map_picture, program_parts, simulation_answer, synthesis_answer, verification_answer,
)
from tabula.workbench.cases import open_case_file, read_case, read_world, session_for
from tabula.workbench.pool import SessionPool, sync_recordings
from tabula.workbench.store import MapInfo, Store

__all__ = [
    "MapInfo", "Store", "read_case", "read_world", "session_for", "open_case_file", "SessionPool", "sync_recordings",
    "synthesis_answer", "verification_answer", "simulation_answer", "program_parts", "map_picture",
    "export_program",
]

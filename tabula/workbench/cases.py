"""A case from a client's JSON, resolved through the store, and a session for it.

The studio receives cases as JSON bodies, not files. :func:`read_case` reads them with the same parser
as ``tabula validate`` (same checks, same one-line errors), except that names are looked up in the
:class:`~tabula.workbench.store.Store` and nothing is read from disk: a domain is a shipped or an
uploaded one, and the map image stays the name the case gives (resolved by :meth:`Store.map_for`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from tabula.errors import CaseFormatError, InputError
from tabula.model import Case, Domain, PolylineSketch, World
from tabula.model.load import NATIVE_FORMAT, parse_case
from tabula.session import Session
from tabula.sketch.geometry import polyline_regions, region_polygons
from tabula.synthesis.registry import BACKENDS
from tabula.workbench.store import Store

__all__ = ["read_case", "read_world", "session_for", "check_options", "open_case_file", "MAX_TIME_LIMIT"]

MAX_TIME_LIMIT = 120.0
"""Largest time limit per solve a client may ask for (seconds)."""


def read_case(data: Any, store: Store, name: str = "case") -> Case:
    """A case from parsed JSON in either format; its domain must be shipped or uploaded (never a path)."""
    if not isinstance(data, dict):
        raise CaseFormatError("case", type(data).__name__, "a case must be a JSON object")
    field = "domain" if data.get("format") == NATIVE_FORMAT else "domain_name"
    if field in data:
        store.check_domain_name(data[field], field)
    return parse_case(data, name=name, base_dir=None, domains=store.domains())


def read_world(data: Any, store: Store) -> tuple[Domain, World]:
    """The domain and world of a ``tabula-case/1`` case that may have no recordings yet (a case being drawn)."""
    if not isinstance(data, dict) or data.get("format") != NATIVE_FORMAT:
        raise CaseFormatError("case", None, f"the world is read from a {NATIVE_FORMAT} case")
    placeholder = {**data, "recordings": [{"sketch": {"polyline": [[0, 0]]}}]}  # parse_case needs one
    case = read_case(placeholder, store)
    return case.domain, case.world


def check_options(backend: Any, time_limit: Any) -> tuple[str, float]:
    """A known backend name and a time limit per solve in (0, :data:`MAX_TIME_LIMIT`] seconds."""
    if backend not in BACKENDS:
        raise InputError("backend", backend, f"unknown backend; known: {', '.join(BACKENDS)}")
    try:
        seconds = float(time_limit)
    except (TypeError, ValueError):
        raise InputError("time_limit", time_limit, "must be a number of seconds") from None
    if not 0 < seconds <= MAX_TIME_LIMIT:
        raise InputError("time_limit", time_limit, f"must be more than 0 and at most {MAX_TIME_LIMIT:g} seconds")
    return backend, seconds


def session_for(case: Case, store: Store, backend: str = "astar", time_limit: float | None = None) -> Session:
    """An empty session for ``case`` (recordings not added yet), its geometry checked against its map.

    As :meth:`Session.from_case`, but the map comes from the store: polygons must not overlap and lie on
    the map, polylines must stay on it and out of avoid regions (docs/maps.md).
    """
    occupancy = store.map_for(case.map) if case.map is not None else None
    session = Session(case.domain, case.world, case.penalties, backend=backend, map_ref=case.map,
                      time_limit=time_limit)
    if occupancy is not None or any(r.polygon is not None for r in case.world.regions):
        region_polygons(case.world, bounds=occupancy)
        for i, rec in enumerate(case.recordings):
            if isinstance(rec.sketch, PolylineSketch):
                polyline_regions(rec.sketch.points, case.world, field=f"recordings[{i}].sketch", bounds=occupancy)
        session.bounds = occupancy
    return session


def open_case_file(path: str | Path, store: Store) -> dict:
    """A ``tabula-case/1`` file's JSON for the page, checked as ``tabula validate`` checks it; its map and its
    domain file are registered in ``store`` under the names the file uses (so the page can send it back)."""
    from tabula.files import CASE_FILE_LIMIT, read_text
    from tabula.model.load import load_case, parse_json_text
    from tabula.sketch.maps import map_from_ref

    case = load_case(path)
    data = parse_json_text(read_text(path, "case", limit=CASE_FILE_LIMIT), str(path), "case")
    if data.get("format") != NATIVE_FORMAT:
        raise CaseFormatError("case", str(path), f"the studio opens {NATIVE_FORMAT} cases (the API reads both formats)")
    if case.map is not None:
        store.put_map(data["map"]["image"], map_from_ref(case.map))
    if data["domain"].endswith(".json"):
        store.add_domain_model(data["domain"], case.domain)
    return data

"""Reading domains and cases from files: the boundary where raw JSON becomes validated models.

Two case formats are read, detected automatically:

* the original system's test-case format (``world.regions`` as a dict, ``nl``, ``trajectories``,
  ``penalties`` with ``PENALTY_*`` keys, ``domain_name``), read exactly as the reference suite has it;
* Tabula's own format, ``"format": "tabula-case/1"`` (documented in ``docs/formats.md``).

Every failure is an :class:`~tabula.errors.InputError` naming the field and the value.
"""

from __future__ import annotations

import json
import math
import os
import re
from importlib import resources
from pathlib import Path
from typing import Any, Callable, Mapping, TypeVar

from pydantic import BaseModel, ValidationError

from tabula.errors import CaseFormatError, DomainError, InputError, SketchError, WorldError
from tabula.files import CASE_FILE_LIMIT, read_text
from tabula.model.case import PENALTY_MAX, Case, MapRef, Penalties, PolylineSketch, Recording, RegionSketch, SketchPoint
from tabula.model.domain import Domain, merged_actions, merged_catalog
from tabula.model.names import COORDINATE_LIMIT, JSON_DEPTH_LIMIT
from tabula.model.world import Region, World, WorldObject

__all__ = [
    "NATIVE_FORMAT",
    "DOMAIN_ALIASES",
    "available_domains",
    "load_domain",
    "load_case",
    "parse_case",
    "parse_domain",
    "read_json",
]

NATIVE_FORMAT = "tabula-case/1"

DOMAIN_ALIASES = {"default_domain": "home", "office_domain": "office"}
"""Domain names of the original suite and the Tabula domains they resolve to."""

LEGACY_PENALTIES = {
    "PENALTY_CREATION": "creation",
    "PENALTY_DUPLICATE_CREATION": "duplicate_creation",
    "PENALTY_NEW_ACTION": "new_action",
    "PENALTY_EMPTY_WAYPOINT": "empty_waypoint",
}

M = TypeVar("M", bound=BaseModel)


class _Object(dict):
    """A JSON object that remembers keys given more than once (json keeps only the last)."""

    duplicates: tuple[str, ...] = ()


def _object_pairs(pairs: list[tuple[str, Any]]) -> _Object:
    obj = _Object(pairs)
    keys = [k for k, _ in pairs]
    obj.duplicates = tuple(dict.fromkeys(k for k in keys if keys.count(k) > 1))
    return obj


def read_json(path: str | Path, field: str = "file") -> Any:
    """Parse a JSON file; a missing file or bad JSON is an InputError with line and column."""
    text = read_text(path, field, limit=CASE_FILE_LIMIT)
    return parse_json_text(text, str(path), field)


def parse_json_text(text: str, source: str, field: str = "file") -> Any:
    """Parse JSON strictly: no NaN or Infinity, no number too large for a float, no integer of more than
    4,300 digits, nesting at most :data:`~tabula.model.names.JSON_DEPTH_LIMIT` deep."""
    try:
        data = json.loads(text, object_pairs_hook=_object_pairs, parse_constant=_no_constant, parse_float=_float)
    except json.JSONDecodeError as exc:
        raise CaseFormatError(
            field, source, f"not JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
        ) from None
    except RecursionError:
        raise CaseFormatError(field, source, f"not usable JSON: nested more than {JSON_DEPTH_LIMIT} deep") from None
    except ValueError as exc:  # an integer beyond Python's digit limit, or a constant or float refused below
        raise CaseFormatError(field, source, f"not usable JSON: {str(exc).split(';')[0]}") from None
    _check_depth(data, field, source)
    return data


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def _float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text[:40]} is too large")
    return value


def _check_depth(data: Any, field: str, source: str) -> None:
    """Nesting of arrays and objects at most JSON_DEPTH_LIMIT deep (checked without recursion)."""
    stack = [(data, 1)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, (dict, list)):
            if depth > JSON_DEPTH_LIMIT:
                raise CaseFormatError(field, source, f"not usable JSON: nested more than {JSON_DEPTH_LIMIT} deep")
            stack.extend((v, depth + 1) for v in (value.values() if isinstance(value, dict) else value))


def _check_duplicates(value: Any, path: str) -> None:
    if isinstance(value, _Object):
        if value.duplicates:
            raise CaseFormatError(path or "(top level)", value.duplicates[0], "key given more than once")
        for k, v in value.items():
            _check_duplicates(v, f"{path}.{k}" if path else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_duplicates(v, f"{path}[{i}]")


def _build(model: Callable[..., M], field: str, error: type[InputError] = InputError, **kwargs: Any) -> M:
    """Construct a model; a validation failure becomes one InputError naming the first bad field."""
    try:
        return model(**kwargs)
    except InputError as exc:  # raised by a model validator, with a field relative to the model
        if not field or exc.field.startswith(field):
            raise
        raise type(exc)(_join(field, exc.field), exc.value, exc.message) from None
    except ValidationError as exc:
        first = exc.errors()[0]
        where = field
        for part in first["loc"]:
            where = f"{where}[{part}]" if isinstance(part, int) else _join(where, str(part))
        msg = first["msg"]
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, ") :]
        value = None if first["type"] == "missing" else first.get("input")
        raise error(where, value, "missing field" if first["type"] == "missing" else msg) from None


def _join(prefix: str, name: str) -> str:
    if not prefix:
        return name
    return f"{prefix}{name}" if name.startswith("[") else f"{prefix}.{name}"


# ---------------------------------------------------------------- domains


def available_domains() -> tuple[str, ...]:
    """Names of the domains shipped with Tabula."""
    files = resources.files("tabula.domains")
    return tuple(sorted(f.name[:-5] for f in files.iterdir() if f.name.endswith(".json") and "schema" not in f.name))


def load_domain(name: str, base_dir: Path | None = None) -> Domain:
    """A shipped domain by name (original-suite names accepted), or a domain file by path.

    >>> load_domain("default_domain").name
    'home'
    """
    return _load_domain(name, base_dir, ())


EXTENDS_LIMIT = 16
"""Longest chain of ``extends`` (a domain extending a domain extending ...)."""

_SHIPPED = re.compile(r"[A-Za-z0-9_-]{1,100}")
"""What a shipped domain's name looks like (so a name never reaches outside the shipped folder)."""


def _load_domain(name: Any, base_dir: Path | None, chain: tuple[str, ...]) -> Domain:
    """``load_domain``, with the chain of domains that extend this one (to reject a cycle)."""
    field = "domain"
    if not isinstance(name, str):
        raise DomainError("domain.extends" if chain else field, name,
                          "must be a shipped domain's name or the path of a .json domain file")
    name = DOMAIN_ALIASES.get(name, name)
    if name.endswith(".json"):
        path = Path(name) if base_dir is None or Path(name).is_absolute() else base_dir / name
        key = os.path.abspath(path)
        _check_chain(key, chain, name)
        return _domain_from_data(read_json(path, field), str(path), path.parent, chain + (key,))
    resource = resources.files("tabula.domains") / f"{name}.json"
    if not _SHIPPED.fullmatch(name) or not resource.is_file():
        raise DomainError(field, name, f"unknown domain; known: {', '.join(available_domains())}")
    _check_chain(name, chain, name)
    text = resource.read_text(encoding="utf-8")
    return _domain_from_data(parse_json_text(text, name, "domain"), name, None, chain + (name,))


def parse_domain(data: Any, source: str = "domain") -> Domain:
    """A domain from parsed JSON (an uploaded domain file). The caller checks ``extends``: a path in it
    would be read relative to the working directory."""
    return _domain_from_data(data, source, None, ())


def _resolve_domain(name: str, base_dir: Path | None, domains: Mapping[str, Domain] | None) -> Domain:
    """``domains[name]`` when the caller supplied that domain (an upload), else :func:`load_domain`."""
    if domains is not None and name in domains:
        return domains[name]
    return load_domain(name, base_dir)


def _check_chain(key: str, chain: tuple[str, ...], name: str) -> None:
    if key in chain:
        raise DomainError("domain.extends", name, "extends forms a cycle (a domain cannot extend itself)")
    if len(chain) >= EXTENDS_LIMIT:
        raise DomainError("domain.extends", name, f"more than {EXTENDS_LIMIT} domains extend one another")


def _domain_from_data(data: Any, source: str, base_dir: Path | None, chain: tuple[str, ...]) -> Domain:
    if not isinstance(data, dict):
        raise DomainError("domain", source, "a domain file must hold a JSON object")
    _check_duplicates(data, "domain")
    data = dict(data)
    parent = data.pop("extends", None)
    if parent is not None:
        base = _load_domain(parent, base_dir, chain).model_dump(mode="json")
        if isinstance(data.get("catalog"), list):
            data["catalog"] = merged_catalog(data["catalog"], base["catalog"])
        if isinstance(data.get("actions"), list):
            data["actions"] = merged_actions(data["actions"], base["actions"])
        for key, value in base.items():
            if key not in ("name", "description"):
                data.setdefault(key, value)
    data.pop("$schema", None)
    return _build(Domain, "domain", DomainError, **data)


# ---------------------------------------------------------------- cases


def load_case(path: str | Path) -> Case:
    """Read a case file in either format (detected from its fields)."""
    p = Path(path)
    data = read_json(p, "case")
    return parse_case(data, name=p.stem, base_dir=p.parent)


def parse_case(data: Any, name: str = "case", base_dir: Path | None = None,
               domains: Mapping[str, Domain] | None = None) -> Case:
    """Build a :class:`Case` from parsed JSON in either format; ``domains`` supplies domains by name
    (uploaded files) ahead of the shipped ones and the files ``base_dir`` holds."""
    if not isinstance(data, dict):
        raise CaseFormatError("case", type(data).__name__, "a case must be a JSON object")
    if data.get("format") == NATIVE_FORMAT:
        return _native_case(data, name, base_dir, domains)
    if "format" in data:
        raise CaseFormatError("format", data["format"], f"unknown case format; expected {NATIVE_FORMAT!r}")
    if "nl" in data or "trajectories" in data:
        return _legacy_case(data, name, base_dir, domains)
    raise CaseFormatError(
        "case", sorted(data)[:6], f"neither a {NATIVE_FORMAT} case nor an original-suite case (nl, trajectories)"
    )


def _require(data: dict, field: str, kind: type | tuple[type, ...], where: str = "") -> Any:
    full = f"{where}.{field}" if where else field
    if field not in data:
        raise CaseFormatError(full, None, "missing field")
    value = data[field]
    if not isinstance(value, kind):
        names = kind.__name__ if isinstance(kind, type) else " or ".join(k.__name__ for k in kind)
        raise CaseFormatError(full, value, f"must be {_json_kind(names)}")
    return value


def _json_kind(python: str) -> str:
    return {"dict": "an object", "list": "a list", "str": "a string", "int": "an integer"}.get(python, python)


def _legacy_case(data: dict, name: str, base_dir: Path | None = None,
                 domains: Mapping[str, Domain] | None = None) -> Case:
    _check_duplicates({k: v for k, v in data.items() if k != "world"}, "")
    world_data = _require(data, "world", dict)
    if isinstance(world_data, _Object) and world_data.duplicates:
        raise CaseFormatError("world", world_data.duplicates[0], "key given more than once")
    regions_data = _require(world_data, "regions", dict, "world")
    if isinstance(regions_data, _Object) and regions_data.duplicates:
        raise WorldError("world.regions", regions_data.duplicates[0], "duplicate region name")
    regions = []
    for key, region in regions_data.items():
        where = f"world.regions.{key}"
        if not isinstance(region, dict):
            raise CaseFormatError(where, region, "must be an object")
        _check_duplicates(region, where)
        objects = tuple(_legacy_object(o, f"{where}.objects[{i}]") for i, o in enumerate(_objects(region, where)))
        regions.append(_build(Region, where, WorldError, name=region.get("name", key), objects=objects))
    world = _build(World, "world", WorldError, regions=tuple(regions))

    utterances = _require(data, "nl", list)
    sketches = _require(data, "trajectories", list)
    if len(utterances) != len(sketches):
        raise CaseFormatError(
            "trajectories", len(sketches), f"{len(sketches)} sketches for {len(utterances)} utterances in 'nl'"
        )
    if not utterances:
        raise CaseFormatError("nl", [], "a case needs at least one recording")
    recordings = []
    for i, (utterance, sketch) in enumerate(zip(utterances, sketches)):
        if not isinstance(utterance, str):
            raise CaseFormatError(f"nl[{i}]", utterance, "must be a string")
        recordings.append(_build(Recording, f"nl[{i}]", InputError, utterance=utterance,
                                 sketch=_legacy_sketch(sketch, f"trajectories[{i}]")))

    penalties_data = _require(data, "penalties", dict)
    penalties = {}
    for key, value in penalties_data.items():
        if key not in LEGACY_PENALTIES:
            raise CaseFormatError(f"penalties.{key}", value, f"unknown penalty; known: {', '.join(LEGACY_PENALTIES)}")
        penalties[LEGACY_PENALTIES[key]] = _penalty(value, f"penalties.{key}")
    domain_name = _require(data, "domain_name", str)
    domain = _resolve_domain(domain_name, base_dir, domains) if domain_name else load_domain("home")
    return _build(
        Case, "", InputError, name=name, domain=domain, world=world, recordings=tuple(recordings),
        penalties=_build(Penalties, "penalties", InputError, **penalties),
    )


def _objects(container: dict, where: str) -> list:
    """The ``objects`` list of a region or object (``[]`` when absent); anything but a list is an error."""
    objects = container.get("objects", [])
    if not isinstance(objects, list):
        raise CaseFormatError(f"{where}.objects", objects, "must be a list of objects")
    return objects


def _penalty(value: Any, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise CaseFormatError(where, value, "must be a whole number")
    if value < 0:
        raise InputError(where, value, "penalty must not be negative")
    if value > PENALTY_MAX:
        raise InputError(where, value, f"penalty must be at most {PENALTY_MAX}")
    return value


def _native_penalties(data: dict) -> Penalties:
    known = Penalties.model_fields
    for key, value in data.items():
        if key not in known:
            raise CaseFormatError(f"penalties.{key}", value, f"unknown penalty; known: {', '.join(known)}")
    return _build(Penalties, "penalties", InputError, **{key: _penalty(value, f"penalties.{key}") for key, value in data.items()})


def _no_unknown_fields(data: dict, known: set[str], where: str) -> None:
    for key in data:
        if key not in known:
            raise CaseFormatError(_join(where, key), data[key], f"unknown field; known: {', '.join(sorted(known))}")


def _legacy_object(obj: Any, where: str) -> WorldObject:
    if not isinstance(obj, dict) or not isinstance(obj.get("name"), str):
        raise CaseFormatError(where, obj, "an object needs a 'name' string")
    children = tuple(_legacy_object(o, f"{where}.objects[{i}]") for i, o in enumerate(_objects(obj, where)))
    return _build(WorldObject, where, WorldError, name=obj["name"], objects=children)


def _legacy_sketch(sketch: Any, where: str) -> RegionSketch:
    if not isinstance(sketch, list):
        raise CaseFormatError(where, sketch, "must be a list of moveTo commands")
    if not sketch:
        raise SketchError(where, [], "empty sketch: a sketch needs at least a start point")
    points = []
    for j, cmd in enumerate(sketch):
        at = f"{where}[{j}]"
        if not isinstance(cmd, dict):
            raise CaseFormatError(at, cmd, "must be a moveTo command object")
        if cmd.get("cmd") != "moveTo":
            raise CaseFormatError(f"{at}.cmd", cmd.get("cmd"), "a sketch holds only moveTo commands")
        try:
            region = cmd["args"][0]["argval"]
        except (KeyError, IndexError, TypeError):
            raise CaseFormatError(f"{at}.args", cmd.get("args"), "missing args[0].argval (the region)") from None
        if not isinstance(region, str) or not region:
            raise SketchError(f"{at}.args[0].argval", region, "must be a region name")
        wid = cmd.get("_id")
        if wid is not None and (isinstance(wid, bool) or not isinstance(wid, int)):
            raise CaseFormatError(f"{at}._id", wid, "must be an integer")
        points.append(_build(SketchPoint, at, SketchError, region=region, waypoint_id=wid))
    return _build(RegionSketch, where, SketchError, points=tuple(points))


def _native_case(data: dict, name: str, base_dir: Path | None, domains: Mapping[str, Domain] | None = None) -> Case:
    _check_duplicates(data, "")
    _no_unknown_fields(data, {"$schema", "format", "name", "description", "domain", "world", "recordings",
                              "penalties", "map"}, "")
    if "description" in data:
        _require(data, "description", str)
    domain = _resolve_domain(_require(data, "domain", str), base_dir, domains)
    world_data = _require(data, "world", dict)
    regions_data = _require(world_data, "regions", list, "world")
    _no_unknown_fields(world_data, {"regions"}, "world")
    seen: set[str] = set()
    regions = []
    for i, region in enumerate(regions_data):
        where = f"world.regions[{i}]"
        if isinstance(region, str):
            region = {"name": region}
        if not isinstance(region, dict):
            raise CaseFormatError(where, region, "must be an object or a region name")
        label = region.get("name")
        if isinstance(label, str) and label in seen:
            raise WorldError(f"{where}.name", label, "duplicate region name")
        seen.add(label if isinstance(label, str) else "")
        region = dict(region)
        region["objects"] = tuple(_native_object(o, f"{where}.objects[{j}]", domain)
                                  for j, o in enumerate(_objects(region, where)))
        regions.append(_checked_categories(_build(Region, where, WorldError, **region), domain, where))
    world = _build(World, "world", WorldError, regions=tuple(regions))
    recordings_data = _require(data, "recordings", list)
    if not recordings_data:
        raise CaseFormatError("recordings", [], "a case needs at least one recording")
    recordings = tuple(_native_recording(r, f"recordings[{i}]") for i, r in enumerate(recordings_data))
    penalties = _native_penalties(_require(data, "penalties", dict)) if "penalties" in data else Penalties()
    map_ref = _build(MapRef, "map", InputError, **_require(data, "map", dict)) if "map" in data else None
    if map_ref is not None and base_dir is not None and not Path(map_ref.image).is_absolute():
        # relative to the case file; no file system access here (a loop or a long name is the reader's error)
        map_ref = map_ref.model_copy(update={"image": os.path.abspath(base_dir / map_ref.image)})
    return _build(
        Case, "", InputError, name=data.get("name", name), domain=domain, world=world, recordings=recordings,
        penalties=penalties, map=map_ref,
    )


def _native_object(obj: Any, where: str, domain: Domain) -> WorldObject:
    if isinstance(obj, str):
        return _build(WorldObject, where, WorldError, name=obj)
    if not isinstance(obj, dict):
        raise CaseFormatError(where, obj, "must be an object or an object name")
    obj = dict(obj)
    obj["objects"] = tuple(_native_object(o, f"{where}.objects[{i}]", domain) for i, o in enumerate(_objects(obj, where)))
    return _checked_categories(_build(WorldObject, where, WorldError, **obj), domain, where)


P = TypeVar("P", Region, WorldObject)


def _checked_categories(place: P, domain: Domain, where: str) -> P:
    """``place``, once each category the case gives it is a physical category of the domain (docs/formats.md,
    "Object categories"): a misspelt one gets a did-you-mean."""
    for k, category in enumerate(place.categories):
        problem = domain.category_problem(category)
        if problem is not None:
            raise WorldError(f"{where}.categories[{k}]", category, problem)
    return place


def _native_recording(rec: Any, where: str) -> Recording:
    if not isinstance(rec, dict):
        raise CaseFormatError(where, rec, "must be an object with 'utterance' and 'sketch'")
    _no_unknown_fields(rec, {"utterance", "sketch"}, where)
    utterance = rec.get("utterance", "")
    if not isinstance(utterance, str):
        raise CaseFormatError(f"{where}.utterance", utterance, "must be a string")
    sketch = _require(rec, "sketch", (list, dict), where)
    if isinstance(sketch, list):
        if not sketch:
            raise SketchError(f"{where}.sketch", [], "empty sketch: a sketch needs at least a start point")
        for j, r in enumerate(sketch):
            if not isinstance(r, str) or not r:
                raise SketchError(f"{where}.sketch[{j}]", r, "must be a region name")
        ids: dict[str, int] = {}
        points = tuple(_build(SketchPoint, f"{where}.sketch[{j}]", SketchError, region=r,
                              waypoint_id=ids.setdefault(r, len(ids))) for j, r in enumerate(sketch))
        sketch_model = _build(RegionSketch, f"{where}.sketch", SketchError, points=points)
        return _build(Recording, where, InputError, utterance=utterance, sketch=sketch_model)
    _no_unknown_fields(sketch, {"polyline"}, f"{where}.sketch")
    polyline = _require(sketch, "polyline", list, f"{where}.sketch")
    if not polyline:
        raise SketchError(f"{where}.sketch.polyline", [], "empty sketch: a polyline needs at least one point")
    points = tuple(_point(p, f"{where}.sketch.polyline[{i}]") for i, p in enumerate(polyline))
    sketch_model = _build(PolylineSketch, f"{where}.sketch.polyline", SketchError, points=points)
    return _build(Recording, where, InputError, utterance=utterance, sketch=sketch_model)


def _point(value: Any, where: str) -> tuple[float, float]:
    """A map point ``[x, y]`` in metres."""
    ok = isinstance(value, list) and len(value) == 2
    ok = ok and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in value)
    if not ok:
        raise SketchError(where, value, "a point is [x, y] in metres")
    if not all(abs(c) <= COORDINATE_LIMIT for c in value):  # compared as numbers: no float overflow
        raise SketchError(where, value, f"a coordinate must be a finite number of metres, at most {COORDINATE_LIMIT:g} in size")
    return (float(value[0]), float(value[1]))

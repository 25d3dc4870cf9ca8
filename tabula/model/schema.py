"""JSON Schemas of Tabula's two file formats, generated from the models.

* the domain file (``domains/*.json``): the :class:`~tabula.model.domain.Domain` model plus the
  file-only keys ``extends`` and ``$schema``; ``state`` and ``actions`` may be left out when the
  file extends another domain;
* the native case file (``"format": "tabula-case/1"``): the shorthand forms the loader accepts
  (an object or a region may be a bare name, a sketch is a list of region names or
  ``{"polyline": [[x, y], ...]}``), built from the :class:`~tabula.model.world.Region`,
  :class:`~tabula.model.world.WorldObject`, :class:`~tabula.model.case.Penalties` and
  :class:`~tabula.model.case.MapRef` models.

The committed copies are ``domains/domain.schema.json``, ``docs/case.schema.json`` and
``docs/program.schema.json``; regenerate them with ``python tools/regen.py schemas`` (``--check``
only compares, exit status 1 when stale).

>>> case_schema()["properties"]["format"]["const"]
'tabula-case/1'
>>> sorted(domain_schema()["required"])
['name']
"""

from __future__ import annotations

import json
from typing import Annotated, Any, Literal, Union

from pydantic import ConfigDict, Field

from tabula.model.case import MapRef, Penalties
from tabula.model.domain import Domain, Frozen
from tabula.model.load import NATIVE_FORMAT
from tabula.model.world import Point, Region, WorldObject

__all__ = ["JSON_SCHEMA_DIALECT", "SCHEMA_FILES", "domain_schema", "case_schema", "program_schema", "render"]

JSON_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"


# ------------------------------------------------------------ the native case file, as written

Name = Annotated[str, Field(min_length=1)]

ObjectName = Annotated[str, Field(min_length=1, description="An object given by its name alone.")]

RegionName = Annotated[str, Field(min_length=1, description="A region given by its name alone.")]

SketchRegions = Annotated[
    tuple[Name, ...],
    Field(
        min_length=1,
        description="Regions (or world objects, or catalog entities) in the order the finger entered them; "
        "the first is the start point; a repeated name is a revisit of the same waypoint.",
    ),
]


class ObjectEntry(WorldObject):
    """An object in the world, with the objects inside it."""

    model_config = ConfigDict(title="Object")

    objects: tuple[Union[ObjectName, "ObjectEntry"], ...] = ()


class RegionEntry(Region):
    """A labelled region of the map: its objects, an optional polygon (map metres), and whether it is a no-go zone."""

    model_config = ConfigDict(title="Region")

    objects: tuple[Union[ObjectName, ObjectEntry], ...] = ()


class WorldEntry(Frozen):
    """The world database: its regions, in order. Every region and object name is unique."""

    model_config = ConfigDict(title="World")

    regions: tuple[Union[RegionName, RegionEntry], ...]


class PolylineEntry(Frozen):
    """A sketch drawn as a polyline of map points (metres)."""

    model_config = ConfigDict(title="Polyline sketch")

    polyline: tuple[Point, ...] = Field(min_length=1)


class RecordingEntry(Frozen):
    """One recording: an utterance and a sketch (region names, or a polyline)."""

    model_config = ConfigDict(title="Recording")

    utterance: str = ""
    sketch: Union[SketchRegions, PolylineEntry]


class CaseFile(Frozen):
    """A Tabula case file (format tabula-case/1): a domain, a world and the recordings, in order."""

    model_config = ConfigDict(title="Tabula case")

    format: Literal[NATIVE_FORMAT]  # type: ignore[valid-type]
    name: str = Field(default="", description="Case name; defaults to the file name without .json.")
    description: str = ""
    domain: Name = Field(
        description="A shipped domain (home, office, store, hospital; the original suite's default_domain and "
        "office_domain are accepted) or the path of a domain file ending in .json, relative to the case file.",
    )
    world: WorldEntry
    recordings: tuple[RecordingEntry, ...] = Field(min_length=1)
    penalties: Penalties = Field(default_factory=Penalties, description="Penalty weights; each defaults to 1.")
    map: MapRef | None = None


def case_schema() -> dict[str, Any]:
    """The JSON Schema of a native case file."""
    schema = CaseFile.model_json_schema()
    # "map": null means nothing in a file: a map is an object or is left out.
    schema["properties"]["map"] = {"$ref": "#/$defs/MapRef"}
    schema["properties"]["name"].pop("default")  # the default is the file's name, not ""
    return {"$schema": JSON_SCHEMA_DIALECT, "$id": "https://tabula.invalid/case.schema.json", **schema}


# ------------------------------------------------------------ the domain file


def domain_schema() -> dict[str, Any]:
    """The JSON Schema of a domain file."""
    schema = Domain.model_json_schema()
    schema["title"] = "Tabula domain"
    props = schema["properties"]
    props["$schema"] = {"type": "string", "description": "Path or URL of this schema; ignored when loading."}
    props["extends"] = {
        "type": "string",
        "minLength": 1,
        "description": "A shipped domain name or a .json domain file (relative to this file) whose state, "
        "actions and catalog this domain inherits; each of the three given here replaces the inherited one.",
    }
    schema["required"] = ["name"]
    schema["anyOf"] = [{"required": ["extends"]}, {"required": ["state", "actions"]}]
    return {"$schema": JSON_SCHEMA_DIALECT, "$id": "https://tabula.invalid/domain.schema.json", **schema}


# ------------------------------------------------------------ files

def program_schema() -> dict[str, Any]:
    """JSON Schema of a program file (``tabula synthesize --format json``)."""
    from tabula.model.program import Program

    schema = Program.model_json_schema()
    schema["properties"] = {"format": {"const": "tabula-program/1"}, **schema["properties"]}
    schema["required"] = ["format", *schema.get("required", [])]
    return {"$schema": JSON_SCHEMA_DIALECT, "$id": "https://tabula.invalid/program.schema.json", **schema}


SCHEMA_FILES = {
    "domains/domain.schema.json": domain_schema,
    "docs/case.schema.json": case_schema,
    "docs/program.schema.json": program_schema,
}
"""Committed schema files (relative to the source tree) and the functions that generate them."""


def render(schema: dict[str, Any]) -> str:
    """The committed text of a schema: 2-space indented JSON, keys in generation order, final newline."""
    return json.dumps(schema, indent=2, ensure_ascii=False) + "\n"

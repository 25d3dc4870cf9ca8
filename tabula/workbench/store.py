"""The maps, domains and examples a studio case may name: shipped ones by name, uploaded ones in memory.

A case names its map by ``map.image`` and its domain by ``domain``. Through the store those names are
looked up, never opened as paths: the shipped examples' maps are ``maps/store.pgm`` and
``maps/map_small.pgm`` (as the example files write them), an uploaded map is its file's base name, an
uploaded domain its ``.json`` file name. Uploads are validated like files (size, format) and kept in
memory, at most :data:`MAX_MAPS` maps and :data:`MAX_DOMAINS` domains (the oldest are forgotten first).

>>> store = Store()
>>> [m.image for m in store.maps()]
['maps/map_small.pgm', 'maps/store.pgm']
>>> store.occupancy("../../etc/passwd")
Traceback (most recent call last):
...
tabula.sketch.maps.MapError: map.image: unknown map: upload it or pick a bundled one (maps/map_small.pgm, maps/store.pgm) (got '../../etc/passwd')
"""

from __future__ import annotations

import dataclasses
import re
import threading
from collections import OrderedDict
from dataclasses import dataclass
from importlib import resources
from typing import Any

from tabula.errors import DomainError, InputError
from tabula.files import MAP_YAML_LIMIT
from tabula.model import Domain
from tabula.model.case import MapRef
from tabula.model.load import DOMAIN_ALIASES, available_domains, parse_domain, parse_json_text
from tabula.sketch.maps import MapError, OccupancyMap, load_map
from tabula.sketch.uploads import map_from_bytes

__all__ = ["MapInfo", "Store", "MAX_MAPS", "MAX_DOMAINS", "MAP_UPLOAD_LIMIT",
           "example_names", "example_data"]

MAX_MAPS = 8
"""Uploaded maps kept at once."""
MAX_DOMAINS = 16
"""Uploaded domains kept at once."""
MAP_UPLOAD_LIMIT = 16 * 1024 * 1024
"""Largest uploaded PGM image (bytes)."""

_FILE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._ -]{0,99}")


@dataclass(frozen=True)
class MapInfo:
    """A map the store holds: the ``image`` name a case uses, its size and the geometry of its YAML file."""

    image: str
    width: int
    height: int
    resolution: float
    origin: tuple[float, float, float]
    bundled: bool
    known_bounds: tuple[float, float, float, float] | None

    def as_json(self) -> dict[str, Any]:
        return {"image": self.image, "width": self.width, "height": self.height, "resolution": self.resolution,
                "origin": list(self.origin), "bundled": self.bundled,
                "bounds": None if self.known_bounds is None else list(self.known_bounds)}

    @classmethod
    def of(cls, image: str, occupancy: OccupancyMap, bundled: bool) -> "MapInfo":
        return cls(image, occupancy.width, occupancy.height, occupancy.resolution, occupancy.origin, bundled,
                   occupancy.known_bounds())


def example_names() -> tuple[str, ...]:
    """The shipped example cases (``tabula.examples``), by name."""
    root = resources.files("tabula.examples")
    return tuple(sorted(f.name[:-5] for f in root.iterdir() if f.name.endswith(".json")))


def example_data(name: str) -> Any:
    """The JSON of a shipped example case, as its file holds it."""
    if name not in example_names():
        raise InputError("example", name, f"unknown example; known: {', '.join(example_names())}")
    text = (resources.files("tabula.examples") / f"{name}.json").read_text(encoding="utf-8")
    return parse_json_text(text, name, "example")


def file_name(name: Any, field: str, suffix: str) -> str:
    """An uploaded file's name: a plain base name ending in ``suffix`` (no folders, nothing hidden)."""
    if not isinstance(name, str) or not _FILE_NAME.fullmatch(name) or not name.lower().endswith(suffix):
        raise InputError(field, name, f"a file name is letters, digits, '.', '_', '-' or spaces, ending in {suffix}")
    return name


class Store:
    """Bundled maps (loaded on first use) and uploaded maps and domains, safe to share between threads."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._bundled: dict[str, OccupancyMap] | None = None
        self._maps: OrderedDict[str, OccupancyMap] = OrderedDict()
        self._domains: OrderedDict[str, Domain] = OrderedDict()

    # ------------------------------------------------------------ maps

    def _bundled_maps(self) -> dict[str, OccupancyMap]:
        if self._bundled is None:
            folder = resources.files("tabula.examples") / "maps"
            loaded = {}
            for f in sorted(folder.iterdir(), key=lambda f: f.name):
                if f.name.endswith(".yaml"):
                    with resources.as_file(f) as path:
                        occupancy = load_map(path)
                    loaded[f"maps/{occupancy.image.rsplit('/', 1)[-1]}"] = occupancy
            self._bundled = loaded
        return self._bundled

    def maps(self) -> tuple[MapInfo, ...]:
        """Every map a case may name: the bundled ones, then the uploads (oldest first)."""
        with self._lock:
            bundled = [MapInfo.of(k, m, True) for k, m in self._bundled_maps().items()]
            return tuple(bundled + [MapInfo.of(k, m, False) for k, m in self._maps.items()])

    def occupancy(self, image: str, field: str = "map.image") -> OccupancyMap:
        """The map named ``image`` as the store holds it (with its YAML file's geometry)."""
        with self._lock:
            found = self._maps.get(image) or self._bundled_maps().get(image)
            if found is None:
                known = ", ".join([*self._bundled_maps(), *self._maps])
                raise MapError(field, image, f"unknown map: upload it or pick a bundled one ({known})")
            return found

    def map_for(self, ref: MapRef) -> OccupancyMap:
        """The map of a case's ``map`` field: the store's pixels with the case's resolution and origin."""
        occupancy = self.occupancy(ref.image)
        if ref.origin[2] != 0:
            raise MapError("map.origin", list(ref.origin), "rotated maps (yaw other than 0) are not supported")
        return dataclasses.replace(occupancy, resolution=ref.resolution, origin=tuple(ref.origin), _grid=None)

    def add_map(self, name: Any, yaml_text: str, pgm: bytes) -> MapInfo:
        """Validate an uploaded map (its YAML text and PGM bytes) and keep it under its image's base name."""
        image = file_name(name, "map.name", ".pgm")
        if len(yaml_text.encode("utf-8")) > MAP_YAML_LIMIT:
            raise MapError("map.yaml", len(yaml_text), f"map YAML too large (the limit is {MAP_YAML_LIMIT} bytes)")
        if len(pgm) > MAP_UPLOAD_LIMIT:
            raise MapError("map.pgm", len(pgm), f"map image too large (the limit is {MAP_UPLOAD_LIMIT} bytes)")
        occupancy = map_from_bytes(yaml_text, pgm, "map.yaml", image)
        return self.put_map(image, occupancy, bundled=False)

    def put_map(self, image: str, occupancy: OccupancyMap, bundled: bool = False) -> MapInfo:
        """Keep an already validated map under ``image`` (``tabula serve CASE`` registers the case's map so)."""
        with self._lock:
            self._maps[image] = occupancy
            self._maps.move_to_end(image)
            while len(self._maps) > MAX_MAPS:
                self._maps.popitem(last=False)
        return MapInfo.of(image, occupancy, bundled)

    # ------------------------------------------------------------ domains

    def domain_names(self) -> tuple[str, ...]:
        """Shipped domain names, then uploaded domain file names."""
        with self._lock:
            return (*available_domains(), *self._domains)

    def domains(self) -> dict[str, Domain]:
        """The uploaded domains, by file name."""
        with self._lock:
            return dict(self._domains)

    def domain(self, name: Any, field: str = "domain") -> Domain:
        """A shipped domain (or an original-suite alias) or an uploaded one, by name: never a path."""
        from tabula.model.load import load_domain

        with self._lock:
            uploaded = self._domains.get(name) if isinstance(name, str) else None
        if uploaded is not None:
            return uploaded
        self.check_domain_name(name, field)
        return load_domain(name)

    def check_domain_name(self, name: Any, field: str = "domain") -> None:
        """Refuse a domain name that is neither shipped nor uploaded (a path would be read from disk)."""
        known = self.domain_names()
        if not isinstance(name, str) or (name not in known and name not in DOMAIN_ALIASES and name != ""):
            raise DomainError(field, name, f"unknown domain; known: {', '.join(known)} (or upload a domain file)")

    def add_domain(self, name: Any, data: Any) -> Domain:
        """Validate an uploaded domain file's JSON and keep it under its file name (``extends`` must be shipped)."""
        file = file_name(name, "domain.name", ".json")
        if isinstance(data, dict) and "extends" in data and data["extends"] not in (*available_domains(), *DOMAIN_ALIASES):
            raise DomainError("domain.extends", data["extends"],
                              f"an uploaded domain may extend only a shipped domain ({', '.join(available_domains())})")
        return self.add_domain_model(file, parse_domain(data, file))

    def add_domain_model(self, name: str, domain: Domain) -> Domain:
        """Keep an already validated domain under ``name`` (``tabula serve CASE`` registers the case's so)."""
        with self._lock:
            self._domains[name] = domain
            self._domains.move_to_end(name)
            while len(self._domains) > MAX_DOMAINS:
                self._domains.popitem(last=False)
        return domain


"""World: labelled regions of a map and the objects they hold, nested (a car holds groceries).

A region or object may carry **categories** of the domain (``{"name": "mug", "categories": ["grabbable"]}``):
a world object the catalog lacks then fills holes and takes parameters of those categories, like a catalog
entity (docs/formats.md, "Object categories").
"""

from __future__ import annotations

from functools import cached_property
from typing import Iterator, Literal

from pydantic import Field, StrictBool, model_validator

from tabula.errors import WorldError
from tabula.model.domain import Domain, Frozen
from tabula.model.names import DEPTH_LIMIT, OBJECT_LIMIT, POLYGON_LIMIT, REGION_LIMIT, Coordinate, Name

__all__ = ["WorldObject", "Region", "World", "Point", "MapPoint", "entity_categories", "entities_of_category"]

Point = tuple[float, float]
MapPoint = tuple[Coordinate, Coordinate]
"""A point as read from a file: two finite coordinates in metres."""


class WorldObject(Frozen):
    """An object in the world; ``objects`` are the objects inside it.

    ``placed_by`` says who put it there: the user (it counts for the duplicate-creation penalty)
    or an earlier synthesis run that created it. ``categories`` are domain categories the case gives it.
    """

    name: Name
    objects: tuple["WorldObject", ...] = Field(default=(), max_length=OBJECT_LIMIT)
    placed_by: Literal["user", "synthesis"] = "user"
    categories: tuple[Name, ...] = Field(default=(), max_length=100)


class Region(Frozen):
    """A labelled region of the map. ``polygon`` (map metres) is optional; ``avoid`` marks a no-go zone;
    ``categories`` are domain categories the case gives it (a counter region as a ``container``)."""

    name: Name
    objects: tuple[WorldObject, ...] = Field(default=(), max_length=OBJECT_LIMIT)
    polygon: tuple[MapPoint, ...] | None = Field(default=None, max_length=POLYGON_LIMIT)
    avoid: StrictBool = False
    categories: tuple[Name, ...] = Field(default=(), max_length=100)


class World(Frozen):
    """The world database: regions in order, each with its nested objects.

    Every name (region or object) is unique, so a name identifies one place.

    >>> w = World(regions=(Region(name="garage", objects=(WorldObject(name="car",
    ...     objects=(WorldObject(name="groceries"),)),)),))
    >>> w.is_inside("groceries", "garage"), w.container_of("groceries")
    (True, 'car')
    """

    regions: tuple[Region, ...] = Field(default=(), max_length=REGION_LIMIT)

    @model_validator(mode="after")
    def _unique_names(self) -> "World":
        self._check_limits()
        seen: set[str] = set()
        for name, _ in self._walk():
            if name in seen:
                raise WorldError("regions", name, "duplicate name in the world (regions and objects share one namespace)")
            seen.add(name)
        return self

    def _check_limits(self) -> None:
        """At most :data:`OBJECT_LIMIT` objects, nested at most :data:`DEPTH_LIMIT` deep (without recursion)."""
        stack: list[tuple[Region | WorldObject, int]] = [(r, 0) for r in self.regions]
        count = 0
        while stack:
            node, depth = stack.pop()
            if depth > DEPTH_LIMIT:
                raise WorldError("regions", node.name, f"objects nested more than {DEPTH_LIMIT} deep")
            count += len(node.objects)
            if count > OBJECT_LIMIT:
                raise WorldError("regions", count, f"more than {OBJECT_LIMIT} objects in the world")
            stack.extend((o, depth + 1) for o in node.objects)

    def _walk(self) -> Iterator[tuple[str, str | None]]:
        """(name, container) for every region and object, depth first, in document order."""

        def objects(container: str, objs: tuple[WorldObject, ...]) -> Iterator[tuple[str, str | None]]:
            for o in objs:
                yield o.name, container
                yield from objects(o.name, o.objects)

        for r in self.regions:
            yield r.name, None
            yield from objects(r.name, r.objects)

    @cached_property
    def _containers(self) -> dict[str, str | None]:
        return dict(self._walk())

    @cached_property
    def _objects(self) -> dict[str, WorldObject]:
        found: dict[str, WorldObject] = {}

        def visit(objs: tuple[WorldObject, ...]) -> None:
            for o in objs:
                found[o.name] = o
                visit(o.objects)

        for r in self.regions:
            visit(r.objects)
        return found

    @cached_property
    def _categories(self) -> dict[str, tuple[str, ...]]:
        """Categories the case gives each region and object that has some."""
        found: dict[str, tuple[str, ...]] = {}
        stack: list[Region | WorldObject] = list(self.regions)
        while stack:
            node = stack.pop()
            if node.categories:
                found[node.name] = node.categories
            stack.extend(node.objects)
        return found

    def categories_of(self, name: str) -> tuple[str, ...]:
        """The categories the case gives region or object ``name``; () when it gives none."""
        return self._categories.get(name, ())

    @cached_property
    def categorised(self) -> tuple[str, ...]:
        """Names of the regions and objects given categories, by name."""
        return tuple(sorted(self._categories))

    @cached_property
    def region_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.regions)

    @cached_property
    def names(self) -> tuple[str, ...]:
        """Every region and object name, in document order."""
        return tuple(self._containers)

    def __contains__(self, name: object) -> bool:
        return name in self._containers

    def is_region(self, name: str) -> bool:
        return name in self._containers and self._containers[name] is None

    def region(self, name: str) -> Region:
        for r in self.regions:
            if r.name == name:
                return r
        raise KeyError(name)

    def container_of(self, name: str) -> str | None:
        """The region or object directly holding ``name`` (None for a region)."""
        return self._containers[name]

    def is_inside(self, inner: str, outer: str) -> bool:
        """True when ``inner`` is (transitively) inside ``outer``; a place is not inside itself."""
        current = self._containers.get(inner)
        while current is not None:
            if current == outer:
                return True
            current = self._containers.get(current)
        return False

    def region_of(self, name: str) -> str:
        """The top-level region that holds ``name`` (itself, for a region)."""
        current = name
        while self._containers[current] is not None:
            current = self._containers[current]  # type: ignore[assignment]
        return current

    def objects_inside(self, outer: str) -> tuple[str, ...]:
        """Every object transitively inside ``outer``, in document order."""
        return tuple(n for n in self.names if self.is_inside(n, outer))

    def placed_by_user(self, name: str) -> bool:
        obj = self._objects.get(name)
        return obj is not None and obj.placed_by == "user"

    def with_objects(self, created: tuple[tuple[str, str], ...]) -> "World":
        """A new world with objects ``(name, container)`` added (names already present are skipped).

        A container that is not in the world yet (a sketched region only the catalog knows)
        becomes a new region at the end.
        """
        added: dict[str, list[str]] = {}
        seen = set(self.names)
        for name, container in created:
            if name in seen:
                continue
            seen.add(name)
            added.setdefault(container, []).append(name)
        if not added:
            return self

        def grow(container: str, objs: tuple[WorldObject, ...]) -> tuple[WorldObject, ...]:
            new = tuple(grow_object(o) for o in objs)
            extra = tuple(
                WorldObject(name=n, objects=grow(n, ()), placed_by="synthesis") for n in added.get(container, ())
            )
            return new + extra

        def grow_object(o: WorldObject) -> WorldObject:
            return o.model_copy(update={"objects": grow(o.name, o.objects)})

        regions = tuple(r.model_copy(update={"objects": grow(r.name, r.objects)}) for r in self.regions)
        created = {n for names in added.values() for n in names}
        new_regions = tuple(
            Region(name=c, objects=grow(c, ())) for c in added if c not in self._containers and c not in created
        )
        return World(regions=regions + new_regions)


def entity_categories(domain: Domain, world: World, name: str) -> tuple[str, ...]:
    """The categories of ``name``: its catalog categories, then those the case gives it in the world."""
    own = domain.categories_of(name)
    extra = world.categories_of(name)
    return tuple(dict.fromkeys(own + extra)) if extra else own


def entities_of_category(domain: Domain, world: World, category: str) -> tuple[str, ...]:
    """Entities of ``category`` in tie-breaking order (docs/semantics.md, "Tie-breaking"): catalog entities
    in catalog order, then world names the catalog lacks that the case gives the category, by name."""
    catalog = domain.entities_of(category)
    extra = [n for n in world.categorised if category in world.categories_of(n) and n not in domain.entities_by_name]
    return catalog + tuple(extra) if extra else catalog

"""Domain: action schemas, robot-state variables and the entity catalog.

A domain says what a robot can do (actions with pre- and postconditions over a small robot
state), which words name each action (WordNet synsets and plain lemmas), and which entities
exist and of what categories. Order matters: actions and catalog entities are listed in the
order that breaks ties between equally cheap traces.
"""

from __future__ import annotations

import difflib
from enum import Enum
from functools import cached_property
from typing import Literal, Union

from pydantic import BaseModel, ConfigDict, Field, StrictBool, model_validator

from tabula.errors import DomainError
from tabula.model.names import ACTION_LIMIT, CATALOG_LIMIT, EntityValue, Name, Text

__all__ = [
    "ActionType",
    "ParamRef",
    "Value",
    "Parameter",
    "ActionSchema",
    "StateVariable",
    "Entity",
    "Domain",
    "SPEECH",
    "NOTHING",
    "merged_catalog",
    "merged_actions",
]

SPEECH = "content"
"""The category of a speech argument: free text taken from the utterance, never invented."""

NOTHING = ""
"""The value of an entity-valued state variable that holds no entity (the robot carries nothing)."""


class Frozen(BaseModel):
    """Base of every model: immutable and strict about unknown fields.

    Derived lookups are ``functools.cached_property``s; a copy drops them, so that
    ``model_copy(update=...)`` never carries a lookup of the original's fields.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)

    def model_copy(self, *, update=None, deep: bool = False):  # type: ignore[override]
        copy = super().model_copy(update=update, deep=deep)
        for name in [k for k in copy.__dict__ if k not in type(self).model_fields]:
            del copy.__dict__[name]
        return copy


class ActionType(str, Enum):
    """How an action can appear in a program."""

    command = "command"  # something the robot does
    trigger = "trigger"  # an event the robot waits for
    conditional = "conditional"  # a test of the world or of a variable


class ParamRef(Frozen):
    """A condition value that refers to an argument of the action: ``{"param": "item"}``."""

    param: Name


Value = Union[StrictBool, EntityValue, ParamRef]
"""A condition value: a boolean, an entity name (``""`` for nothing), or a parameter reference."""


class Parameter(Frozen):
    """One formal argument of an action, typed by an entity category."""

    name: Name
    category: Name

    @property
    def is_speech(self) -> bool:
        """Speech arguments take text from the utterance, not entities."""
        return self.category == SPEECH


class ActionSchema(Frozen):
    """An action of the domain (ungrounded)."""

    name: Name
    types: tuple[ActionType, ...] = Field(min_length=1, max_length=3)
    params: tuple[Parameter, ...] = Field(default=(), max_length=20)
    preconditions: dict[Name, Value] = {}
    postconditions: dict[Name, Value] = {}
    synsets: tuple[Name, ...] = ()
    lemmas: tuple[Name, ...] = ()
    doc: Text = ""

    @model_validator(mode="after")
    def _check_refs(self) -> "ActionSchema":
        names = [p.name for p in self.params]
        if len(set(names)) != len(names):
            raise DomainError(f"actions[{self.name}].params", names, "duplicate parameter names")
        for kind, conds in (("preconditions", self.preconditions), ("postconditions", self.postconditions)):
            for var, value in conds.items():
                if isinstance(value, ParamRef) and value.param not in names:
                    raise DomainError(
                        f"actions[{self.name}].{kind}.{var}", value.param, f"refers to an unknown parameter of {self.name}"
                    )
        return self

    @property
    def is_command(self) -> bool:
        return ActionType.command in self.types

    @property
    def is_trigger(self) -> bool:
        return ActionType.trigger in self.types

    @property
    def is_noop(self) -> bool:
        """Argument-free and without effect: never inserted by synthesis (``idle``)."""
        return not self.params and not self.preconditions and not self.postconditions

    def param(self, name: str) -> Parameter:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)


class StateVariable(Frozen):
    """A robot-state variable. ``initial=None``: undefined at start, so preconditions on it hold vacuously."""

    name: Name
    type: Literal["bool", "entity"]
    initial: StrictBool | EntityValue | None = None

    @model_validator(mode="after")
    def _check_initial(self) -> "StateVariable":
        if self.initial is None:
            return self
        if self.type == "bool" and not isinstance(self.initial, bool):
            raise DomainError(f"state[{self.name}].initial", self.initial, "a bool variable needs true or false")
        if self.type == "entity" and not isinstance(self.initial, str):
            raise DomainError(f"state[{self.name}].initial", self.initial, "an entity variable needs an entity name")
        return self


class Entity(Frozen):
    """A catalog entry: a name and the categories it belongs to."""

    name: Name
    categories: tuple[Name, ...] = Field(min_length=1, max_length=100)


class Domain(Frozen):
    """A complete domain: state variables, actions and entity catalog.

    ``abstract_categories`` are categories whose entities are not physical objects (speech,
    stories): their arguments need no locality and are never created in the world.
    ``location_variable`` and ``carry_variable`` name the state variables that hold the robot's
    location and the item it carries (the semantics of visits and locality refer to them).
    """

    name: Name
    description: Text = ""
    move_action: Name = "moveTo"
    location_variable: Name = "currLocation"
    carry_variable: Name = "carryingItem"
    abstract_categories: tuple[Name, ...] = (SPEECH, "narrative")
    state: tuple[StateVariable, ...] = Field(max_length=ACTION_LIMIT)
    actions: tuple[ActionSchema, ...] = Field(max_length=ACTION_LIMIT)
    catalog: tuple[Entity, ...] = Field(default=(), max_length=CATALOG_LIMIT)

    @model_validator(mode="after")
    def _check(self) -> "Domain":
        _unique("state", [v.name for v in self.state])
        _unique("actions", [a.name for a in self.actions])
        _unique("catalog", [e.name for e in self.catalog])
        variables = {v.name: v for v in self.state}
        for action in self.actions:
            for kind, conds in (("preconditions", action.preconditions), ("postconditions", action.postconditions)):
                for var, value in conds.items():
                    if var not in variables:
                        raise DomainError(f"actions[{action.name}].{kind}", var, "undefined state variable")
                    _check_value_type(action, kind, variables[var], value)
        for special in (self.location_variable, self.carry_variable):
            if special not in variables:
                raise DomainError("state", special, "state variable is not declared")
        move = self.actions_by_name.get(self.move_action)
        if move is None:
            raise DomainError("move_action", self.move_action, "not among the actions")
        if len(move.params) != 1:
            raise DomainError("move_action", self.move_action, "the move action must take exactly one parameter")
        _check_categories(self)
        return self

    @cached_property
    def actions_by_name(self) -> dict[str, ActionSchema]:
        return {a.name: a for a in self.actions}

    @cached_property
    def entities_by_name(self) -> dict[str, Entity]:
        return {e.name: e for e in self.catalog}

    @cached_property
    def variables(self) -> dict[str, StateVariable]:
        return {v.name: v for v in self.state}

    @cached_property
    def action_order(self) -> dict[str, int]:
        """Position of each action in the domain file: the tie-breaking order of actions."""
        return {a.name: i for i, a in enumerate(self.actions)}

    @cached_property
    def entity_order(self) -> dict[str, int]:
        """Position of each entity in the catalog: the tie-breaking order of entities."""
        return {e.name: i for i, e in enumerate(self.catalog)}

    def action(self, name: str) -> ActionSchema:
        """The action called ``name``; :class:`~tabula.errors.DomainError` if the domain lacks it."""
        try:
            return self.actions_by_name[name]
        except KeyError:
            raise DomainError("action", name, f"domain {self.name!r} has no such action") from None

    def categories_of(self, entity: str) -> tuple[str, ...]:
        """Catalog categories of ``entity``; () for a name the catalog does not know."""
        found = self.entities_by_name.get(entity)
        return found.categories if found else ()

    def entities_of(self, category: str) -> tuple[str, ...]:
        """Catalog entities of ``category``, in catalog order."""
        return tuple(e.name for e in self.catalog if category in e.categories)

    def is_abstract(self, category: str) -> bool:
        return category in self.abstract_categories

    @cached_property
    def physical_categories(self) -> tuple[str, ...]:
        """Categories a world object may be given: those of the catalog and of parameters, less abstract ones."""
        used = {c for e in self.catalog for c in e.categories} | {p.category for a in self.actions for p in a.params}
        return tuple(sorted(c for c in used if c != SPEECH and not self.is_abstract(c)))

    def category_problem(self, category: str) -> str | None:
        """Why a world object cannot have ``category`` (unknown, with a did-you-mean, or abstract), or None."""
        if category == SPEECH or self.is_abstract(category):
            return "an abstract category (something said or told) cannot be given to a place of the world"
        if category in self.physical_categories:
            return None
        known = set(self.physical_categories)
        return f"unknown category; known: {', '.join(self.physical_categories)}{_did_you_mean(category, known)}"

    def initial_state(self) -> dict[str, bool | str]:
        """The defined part of the initial robot state."""
        return {v.name: v.initial for v in self.state if v.initial is not None}


def _unique(kind: str, names: list[str]) -> None:
    seen: set[str] = set()
    for n in names:
        if n in seen:
            raise DomainError(kind, n, "duplicate name")
        seen.add(n)


def _check_value_type(action: ActionSchema, kind: str, var: StateVariable, value: Value) -> None:
    if isinstance(value, ParamRef):
        if var.type != "entity":
            raise DomainError(f"actions[{action.name}].{kind}.{var.name}", value.param, "a bool variable cannot take a parameter")
        return
    if var.type == "bool" and not isinstance(value, bool):
        raise DomainError(f"actions[{action.name}].{kind}.{var.name}", value, "must be true or false")
    if var.type == "entity" and not isinstance(value, str):
        raise DomainError(f"actions[{action.name}].{kind}.{var.name}", value, "must be an entity name")



def _check_categories(domain: Domain) -> None:
    """A category used on one side only (by a parameter but no catalog entity, or the other way round) must
    not be a near-miss of one used on the other side: ``grabable`` beside ``grabbable`` is a misspelling."""
    held = {c for e in domain.catalog for c in e.categories} | {SPEECH, *domain.abstract_categories}
    taken = {p.category for a in domain.actions for p in a.params}
    for action in domain.actions:
        for p in action.params:
            if p.category not in held and _did_you_mean(p.category, held):
                raise DomainError(f"actions[{action.name}].params[{p.name}].category", p.category,
                                  f"unknown category: no catalog entity has it{_did_you_mean(p.category, held)}")
    for entity in domain.catalog:
        for c in entity.categories:
            if c not in taken and _did_you_mean(c, taken):
                raise DomainError(f"catalog[{entity.name}].categories", c,
                                  f"unknown category: no action takes it{_did_you_mean(c, taken)}")


def _did_you_mean(word: str, choices: set[str]) -> str:
    close = difflib.get_close_matches(word, sorted(choices), n=1, cutoff=0.8)
    return f" (did you mean {close[0]!r}?)" if close else ""


def merged_catalog(child: list, parent: list) -> list:
    """A child domain's catalog merged into its parent's (docs/formats.md, "extends"): the child's entries
    first, in its order, then the parent's entries the child does not name, in the parent's order. A child
    entry replaces the parent's entry of the same name (its categories are the child's)."""
    named = {_entry_name(e) for e in child}
    return [*child, *(e for e in parent if e["name"] not in named)]


def merged_actions(child: list, parent: list) -> list:
    """A child domain's actions merged into its parent's: a child action replaces the parent's action of that
    name where it stands (domain order, the tie-breaking order, is kept); the child's other actions follow."""
    given = {_entry_name(a): a for a in child if _entry_name(a) is not None}
    kept = [given.get(a["name"], a) for a in parent]
    parents = {a["name"] for a in parent}
    return [*kept, *(a for a in child if _entry_name(a) is None or _entry_name(a) not in parents)]


def _entry_name(entry: object) -> str | None:
    """The name of a raw catalog or action entry, when it is an entry with a string name (anything else is left
    for validation to reject, naming the field)."""
    name = entry.get("name") if isinstance(entry, dict) else None
    return name if isinstance(name, str) else None

"""Typed, frozen models of every input and output; validation happens here, at the boundary."""

from tabula.model.case import Case, MapRef, Penalties, PolylineSketch, Recording, RegionSketch, Sketch, SketchPoint
from tabula.model.domain import (
    NOTHING,
    SPEECH,
    ActionSchema,
    ActionType,
    Domain,
    Entity,
    Parameter,
    ParamRef,
    StateVariable,
    Value,
)
from tabula.model.hints import ActionCall, Argument, Clause, CommandHint, Constraint, Hints, Hole, Speech, UnusedWord
from tabula.model.trace import GroundAction, Trace
from tabula.model.world import Point, Region, World, WorldObject

__all__ = [
    "ActionCall", "ActionSchema", "ActionType", "Argument", "Case", "Clause", "CommandHint", "Constraint", "Domain", "Entity",
    "GroundAction", "Hints", "Hole", "MapRef", "NOTHING", "Parameter", "ParamRef", "Penalties", "Point", "PolylineSketch",
    "Recording", "Region", "RegionSketch", "SPEECH", "Sketch", "SketchPoint", "Speech", "StateVariable", "Trace", "UnusedWord", "Value",
    "World", "WorldObject",
]

"""What atoms mean: the truth of an atom at a position of a run, with the robot state its step starts in.

``docs/verify.md`` ("The property language") defines each atom; positions and robot states are those of
:mod:`tabula.program.simulate`.
"""

from __future__ import annotations

from tabula.model import GroundAction, Speech, World
from tabula.model.robot import is_unknown
from tabula.program.simulate import Position, RobotState, StepGraph, event_token, token_key
from tabula.verify.ltl.ast import Atom

__all__ = ["AtomEvaluator"]


def _speech_text(text: str) -> str:
    return " ".join(text.lower().split())


def _action_matches(atom: Atom, action: GroundAction) -> bool:
    """Whether ``action`` is the atom's action with arguments its patterns accept (speech: case and spacing ignored)."""
    if action.action != atom.name:
        return False
    if atom.args is None:
        return True
    for have, want in zip(action.args, atom.args):
        if want is None:
            continue
        if isinstance(want, Speech):
            if not isinstance(have, Speech) or _speech_text(have.text) != _speech_text(want.text):
                return False
        elif have != want:
            return False
    return True


class AtomEvaluator:
    """Truth of atoms at positions (with a robot state); ``world`` gives inside-ness for ``at``."""

    def __init__(self, steps: StepGraph, world: World | None = None) -> None:
        self.steps = steps
        self.world = world
        d = steps.domain
        self.var_index = {v.name: i for i, v in enumerate(d.state)}
        self.carry = self.var_index[d.carry_variable]

    def position_only(self, atom: Atom) -> bool:
        """Whether the atom depends on the position alone (not on the robot state)."""
        return atom.kind in ("action", "at", "event", "waiting", "end")

    def at_place(self, location: str, place: str) -> bool:
        """Whether ``location`` is ``place`` or lies inside it in the world."""
        return location == place or (self.world is not None and location in self.world
                                     and self.world.is_inside(location, place))

    def holds(self, atom: Atom, p: Position, robot: RobotState) -> bool:
        """The truth of ``atom`` at position ``p`` when its step starts in ``robot``."""
        k = atom.kind
        if k == "action":
            return p.kind in ("move", "act") and p.action is not None and _action_matches(atom, p.action)
        if k == "at":
            return self.at_place(p.location, atom.name)  # type: ignore[arg-type]
        if k == "event":
            return p.kind == "move" and p.event is not None and token_key(event_token(p.event)) == atom.name
        if k == "waiting":
            return p.kind == "wait"
        if k == "end":
            return p.kind == "wait" and not self.steps.outgoing[p.state]
        return self._state_holds(atom, robot)

    def _state_holds(self, atom: Atom, robot: RobotState) -> bool:
        """The truth of a robot-state atom (``carrying``, ``var``)."""
        if atom.kind == "carrying":
            have = robot[self.carry]
            return have not in (None, "") if atom.name is None else have == atom.name
        if atom.kind == "var":
            have = robot[self.var_index[atom.name]]  # type: ignore[index]
            if atom.value is None:
                return have is True or (isinstance(have, str) and have != "") or is_unknown(have)
            return have == atom.value
        raise ValueError(atom.kind)  # pragma: no cover

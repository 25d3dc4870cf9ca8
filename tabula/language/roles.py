"""Argument roles: who or what a verb takes where (docs/language.md, "Argument roles").

Decided by the categories of the domain (never by the verb alone):

* **delivery** — *take / bring / carry / move / deliver / hand / give / pass / return* X *to / into /
  onto* Y, or *give / hand* P X, with X of the pick-up action's item category: the put-down of X at Y (Y a
  place, a container or a person). The pick-up is not a command of its own: the put-down's precondition
  makes synthesis insert it where the robot does not already hold X (after "when you receive X" it does), as
  for "bring in the groceries".
* **escort** — *take / bring / escort / guide / walk / lead / accompany / show* P *to* Y with P of
  category ``person`` (and not grabbable): a move to P, then a move to Y. A person is never picked up.
* **narrative delivery** — *deliver / bring / take / give / pass / relay / read* N *to* P with N of an
  abstract, non-speech category (``narrative``): the verb is read as *tell* ("deliver the message").
* **greeting** — *greet / welcome / hail / salute / thank* with no words of their own: the domain's speech
  actions with the fixed text of :data:`~tabula.language.words.GREETINGS` ("greet them" -> say("Hello!")).

The pick-up action is the command that sets the carry variable to its parameter; the put-down action
the command that needs the carry variable to hold its first parameter and empties it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

from tabula.model.domain import ActionSchema, Domain, ParamRef
from tabula.model.hints import ActionCall, Argument, CommandHint, Hole, Speech
from tabula.language.entities import EntityMatch

__all__ = ["Carrying", "carrying", "RoleReading", "Roles", "speech_actions"]


@dataclass(frozen=True)
class Carrying:
    """The domain's pick-up and put-down actions (None when it has none)."""

    grab: ActionSchema | None
    put: ActionSchema | None


def _sets_carry(action: ActionSchema, carry: str) -> bool:
    """True for a command whose only parameter becomes the carried item."""
    value = action.postconditions.get(carry)
    return action.is_command and len(action.params) == 1 and isinstance(value, ParamRef)


def _empties_carry(action: ActionSchema, carry: str) -> bool:
    """True for a command that needs its first parameter carried and then carries nothing."""
    need = action.preconditions.get(carry)
    return (action.is_command and len(action.params) == 2 and isinstance(need, ParamRef)
            and need.param == action.params[0].name and action.postconditions.get(carry) == "")


def carrying(domain: Domain) -> Carrying:
    """The first pick-up and put-down actions of the domain, in domain order."""
    carry = domain.carry_variable
    grab = next((a for a in domain.actions if _sets_carry(a, carry)), None)
    put = next((a for a in domain.actions if _empties_carry(a, carry)), None)
    return Carrying(grab, put)


def speech_actions(domain: Domain, said: Sequence[str]) -> tuple[str, ...]:
    """Of the actions a say-verb names (``said``), those taking speech."""
    return tuple(a for a in said if any(p.is_speech for p in domain.action(a).params))


@dataclass(frozen=True)
class RoleReading:
    """The commands a role rule makes of a verb, and the entities it took."""

    hints: tuple[CommandHint, ...]
    used: tuple[EntityMatch, ...]
    rule: str


def _hint(*calls: ActionCall) -> CommandHint:
    return CommandHint(alternatives=calls)


class Roles:
    """The role rules for one domain.

    ``tell`` gives the filled alternatives of *tell* for some entities (the parser's own filling).
    """

    def __init__(self, domain: Domain, tell: Callable[[list[EntityMatch]], tuple[tuple[ActionCall, ...], tuple]]) -> None:
        self.domain = domain
        self.carry = carrying(domain)
        self._tell = tell

    def delivery(self, item: EntityMatch, to: EntityMatch, previous: tuple[ActionCall, ...]) -> RoleReading | None:
        """put(item, to): the pick-up it needs is inferred by synthesis from put's precondition, so a robot that
        already holds the item (it was handed over) does not pick it up again."""
        grab, put = self.carry.grab, self.carry.put
        if grab is None or put is None or grab.params[0].category not in item.categories:
            return None
        drop = ActionCall(action=put.name, args=(item.name, to.name))
        return RoleReading((_hint(drop),), (item, to), "delivery")

    def escort(self, person: EntityMatch, to: EntityMatch) -> RoleReading | None:
        """moveTo(person), moveTo(to) for a person that is not an item."""
        grab = self.carry.grab
        if "person" not in person.categories or (grab is not None and grab.params[0].category in person.categories):
            return None
        move = self.domain.move_action
        hints = (_hint(ActionCall(action=move, args=(person.name,))), _hint(ActionCall(action=move, args=(to.name,))))
        return RoleReading(hints, (person, to), "escort")

    def narrative(self, story: EntityMatch, to: EntityMatch) -> RoleReading | None:
        """The verb read as *tell* for a narrative delivered to someone."""
        if not any(self.domain.is_abstract(c) and c != "content" for c in story.categories):
            return None
        calls, used = self._tell([story, to])
        if not calls:
            return None
        return RoleReading((CommandHint(alternatives=calls),), used, "narrative")

    def greeting(self, actions: Sequence[str], text: str) -> RoleReading | None:
        """The speech actions with the greeting's fixed text (every other parameter a hole)."""
        calls = []
        for name in actions:
            schema = self.domain.action(name)
            args: list[Argument] = [Speech(text=text) if p.is_speech else Hole(category=p.category) for p in schema.params]
            calls.append(ActionCall(action=name, args=tuple(args)))
        return RoleReading((CommandHint(alternatives=tuple(calls)),), (), "greeting") if calls else None

"""Rule 8 of the independent checker: the trace keeps the spoken constraints and the world's avoid regions
(docs/semantics.md, "Spoken constraints").

It reads the constraints a problem was built under and the world, never the compiled candidates or the order
variables :mod:`tabula.synthesis.constraints` adds, and shares no code with it: a constraint the compilation
got wrong shows up here as a violation.
"""

from __future__ import annotations

from tabula.model import Constraint, GroundAction, Hole, ParamRef, Speech, Trace
from tabula.synthesis.problem import TraceProblem

__all__ = ["constraint_violations"]


def _at(problem: TraceProblem, name: str, place: str) -> bool:
    world = problem.world
    return name == place or (name in world and world.is_inside(name, place))


def _said(c: Constraint) -> str:
    return f"{c.text!r} ({c.property})" if c.text else f"({c.property})"


def _places_touched(problem: TraceProblem, action: GroundAction) -> list[str]:
    """Where an action is: a move's target; the physical (non-abstract) entity arguments of any other action,
    except the one its precondition says is in hand."""
    domain = problem.domain
    if action.action == domain.move_action:
        return [a for a in action.args if isinstance(a, str)]
    schema = domain.actions_by_name.get(action.action)
    if schema is None:
        return []
    held = schema.preconditions.get(domain.carry_variable)
    return [a for p, a in zip(schema.params, action.args) if isinstance(a, str) and not domain.is_abstract(p.category)
            and not (isinstance(held, ParamRef) and held.param == p.name)]


def _is_forbidden(c: Constraint, action: GroundAction) -> bool:
    """The action is the forbidden one: its holes match anything, speech compares without case, spacing, quotes."""
    call = c.action
    if call is None or call.action != action.action:
        return False
    if call.args and len(call.args) != len(action.args):
        return False
    for want, have in zip(call.args, action.args):
        if isinstance(want, Speech):
            def key(t: str) -> str:
                return " ".join(t.replace('"', "").lower().split())

            if not isinstance(have, Speech) or key(want.text) != key(have.text):
                return False
        elif not isinstance(want, Hole) and want != have:
            return False
    return True


def _avoid_violations(problem: TraceProblem, trace: Trace) -> list[str]:
    avoided = [(p, _said(c)) for c in problem.constraints if c.kind == "avoid" for p in c.places]
    avoided += [(r.name, "the world marks it avoid") for r in problem.world.regions if r.avoid]
    found = [f"rule 8: the recording starts at {problem.start}, at {place}: {why}"
             for place, why in avoided if _at(problem, problem.start, place)]
    for i, action in enumerate(trace.actions):
        for name in _places_touched(problem, action):
            for place, why in avoided:
                if _at(problem, name, place):
                    found.append(f"rule 8: action {i + 1}, {action}, is at {place}: {why}")
    return found


def _order_violations(problem: TraceProblem, trace: Trace) -> list[str]:
    found = []
    move = problem.domain.move_action
    for c in (c for c in problem.constraints if c.kind == "order"):
        first, then = c.places
        been = first in problem.been_at or _at(problem, problem.start, first)
        if not been and _at(problem, problem.start, then):
            found.append(f"rule 8: the recording starts at {problem.start}, in {then}, before {first}: {_said(c)}")
            continue
        for i, action in enumerate(trace.actions):
            if action.action != move or not action.args or not isinstance(action.args[0], str):
                continue
            if _at(problem, action.args[0], first):
                been = True
            elif _at(problem, action.args[0], then) and not been:
                found.append(f"rule 8: action {i + 1}, {action}, enters {then} before {first}: {_said(c)}")
                break
    return found


def constraint_violations(problem: TraceProblem, trace: Trace) -> list[str]:
    """Rule 8 on every action of the trace (replay and rejoin move included): no action at an avoided place, no
    forbidden action, no move into ``b`` of ``order(a, b)`` before one into ``a``."""
    found = _avoid_violations(problem, trace) + _order_violations(problem, trace)
    for c in (c for c in problem.constraints if c.kind == "forbid"):
        found += [f"rule 8: action {i + 1}, {a}, is forbidden: {_said(c)}"
                  for i, a in enumerate(trace.actions) if _is_forbidden(c, a)]
    return found

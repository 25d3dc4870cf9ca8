"""Executing a program: the step semantics shared by simulation and verification.

A program automaton runs as a sequence of **steps** (documented in ``docs/verify.md``):

* position 0 is the **start**: the robot at the main sketch's start point, in the domain's initial state;
* entering a state over a transition is one step, the **move** ``moveTo(location)``. An event on the
  transition happens first: the state the move step *starts in* is the state after the event's
  postconditions (if the domain gives the trigger any), and that one state is what the move's
  preconditions and the property atoms of the step read (the same state synthesis plans from);
* each action of a state is one step, ``start`` included (its actions, if a program file gives it any, run
  right after position 0 and again whenever a transition re-enters ``start``);
* after a state's last step the robot leaves over a transition. An **event** (a guarded transition) is
  an environment choice; when it does not happen, the robot follows the unguarded transition. A state
  with no unguarded way out **waits**: the event it waits for comes right after the last step, or never;
  never is one more position, ``wait``, that repeats forever (a finished program waits forever too).

Every run is therefore infinite. The robot state carries along every step, into branches too: before a
step its action's preconditions must hold (one on an undefined variable holds vacuously, one on an unknown
value fails), after it the postconditions define the new state. :class:`StepGraph` is this step structure
over positions; :func:`simulate` runs it on an event script.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Iterable, Literal

from tabula.errors import InputError
from tabula.model import ActionCall, Domain, GroundAction
from tabula.model.program import START, Program, ProgramState, Transition
from tabula.model.hints import event_token
from tabula.model.robot import bind_conditions, is_unknown

__all__ = [
    "RobotState", "Position", "StepGraph", "SimStep", "Simulation", "DEFAULT_STEPS", "event_token", "parse_events",
    "initial_state", "apply_action", "apply_event", "failed_preconditions", "state_dict", "show_value", "simulate",
    "check_program", "decide", "NO_EVENT", "token_key", "bind_conditions", "script_token", "json_value",
]

DEFAULT_STEPS = 50
"""Default step limit of a simulation (a looping program runs forever)."""

NO_EVENT = "-"
"""Script token: nothing happens at this decision point (follow the unguarded way out, or wait)."""

RobotState = tuple[object, ...]
"""Values of the domain's state variables, in declaration order (None: undefined; see
:mod:`tabula.model.robot` for the unknown value)."""


# ---------------------------------------------------------------- robot state


def initial_state(domain: Domain, start: str) -> RobotState:
    """The domain's initial state with the location set to the start point."""
    return tuple(start if v.name == domain.location_variable else v.initial for v in domain.state)


def failed_preconditions(domain: Domain, action: GroundAction, state: RobotState) -> tuple[str, ...]:
    """The preconditions of ``action`` that ``state`` breaks, in words (empty when it may run)."""
    schema = domain.action(action.action)
    failed = []
    for i, value in bind_conditions(domain, action.action, action.args, schema.preconditions):
        have = state[i]
        if have is not None and have != value:
            failed.append(f"{domain.state[i].name} = {show_value(value)} (it is {show_value(have)})")
    return tuple(failed)


def apply_action(domain: Domain, action: GroundAction, state: RobotState) -> RobotState:
    """The state after ``action``: its postconditions overwrite the variables they name."""
    schema = domain.action(action.action)
    return _overwrite(state, bind_conditions(domain, action.action, action.args, schema.postconditions))


def _overwrite(state: RobotState, post) -> RobotState:
    """``state`` with the bound postconditions ``(variable index, value)`` written over it."""
    if not post:
        return state
    new = list(state)
    for i, value in post:
        new[i] = value
    return tuple(new)


def apply_event(domain: Domain, event: ActionCall, state: RobotState) -> RobotState:
    """The state after an event: the trigger's postconditions, if the domain gives it any."""
    if event.action not in domain.actions_by_name:
        return state
    post = domain.action(event.action).postconditions
    return _overwrite(state, bind_conditions(domain, event.action, event.args, post))


def show_value(value: object) -> str:
    """How a state value prints: ``true``, ``groceries``, ``""`` (nothing), ``undefined``, ``unknown``."""
    if value is None:
        return "undefined"
    if is_unknown(value):
        return "unknown"
    if isinstance(value, bool):
        return "true" if value else "false"
    return value if value else '""'


def json_value(value: object) -> bool | str | None:
    """A state value in JSON: as it is, and the unknown value as the string ``"?unknown"``."""
    return "?unknown" if is_unknown(value) else value  # type: ignore[return-value]


def state_dict(domain: Domain, state: RobotState) -> dict[str, bool | str | None]:
    """The state by variable name, as JSON values (:func:`json_value`)."""
    return {v.name: json_value(value) for v, value in zip(domain.state, state)}


# ---------------------------------------------------------------- events


def _norm(text: str) -> str:
    return " ".join(text.strip().lower().split())


def token_key(token: str) -> str:
    """The normal form two event tokens match by: lower case, blanks collapsed, ``hear "yes"`` = ``hear:yes``,
    ``when_approach`` = ``approach``. Script tokens, the events of transitions (through :func:`event_token`)
    and ``event(...)`` atoms of properties are all compared in this form."""
    text = token.strip()
    m = re.fullmatch(r"(?is)\s*(hear|say)\s*(?::|\s)\s*(.*)", text)
    if m:
        speech = m.group(2).strip()
        if len(speech) >= 2 and speech[0] == speech[-1] and speech[0] in "\"'":
            speech = speech[1:-1]
        return "hear:" + _norm(speech)
    text = _norm(text)
    return text.removeprefix("when_")


def parse_events(specs: Iterable[str]) -> tuple[str, ...]:
    """Split ``--events`` values at commas (not inside double quotes) into tokens; empty tokens are dropped."""
    tokens: list[str] = []
    for spec in specs:
        current, quoted = [], False
        for ch in spec:
            if ch == '"':
                quoted = not quoted
            if ch == "," and not quoted:
                tokens.append("".join(current))
                current = []
            else:
                current.append(ch)
        tokens.append("".join(current))
    return tuple(t.strip() for t in tokens if t.strip())


# ---------------------------------------------------------------- steps


@dataclass(frozen=True)
class Position:
    """A position of a run. ``kind``: start, move (over ``transition``), act (the ``index``-th action), wait."""

    id: int
    kind: Literal["start", "move", "act", "wait"]
    state: str
    location: str
    action: GroundAction | None = None
    event: ActionCall | None = None
    transition: int | None = None
    index: int = 0

    def describe(self) -> str:
        from tabula.program.render import describe_action

        if self.kind == "start":
            return "start"
        if self.kind == "wait":
            return "wait"
        return describe_action(self.action)  # type: ignore[arg-type]


def check_program(program: Program, domain: Domain) -> None:
    """Every action of the program exists in the domain with the right number of arguments, and every
    transition joins two states of the program (:class:`InputError` otherwise)."""
    ids = {s.id for s in program.states}
    if START not in ids:
        raise InputError("states", None, f"the program has no {START!r} state")
    if len(ids) != len(program.states):
        raise InputError("states", None, "two states share an id")
    for i, s in enumerate(program.states):
        for j, a in enumerate(s.actions):
            schema = domain.actions_by_name.get(a.action)
            if schema is None:
                raise InputError(f"states[{i}].actions[{j}].action", a.action, f"domain {domain.name!r} has no such action")
            if len(a.args) != len(schema.params):
                raise InputError(f"states[{i}].actions[{j}].args", len(a.args),
                                 f"{a.action} takes {len(schema.params)} argument(s)")
    for i, t in enumerate(program.transitions):
        for end in ("source", "target"):
            if getattr(t, end) not in ids:
                raise InputError(f"transitions[{i}].{end}", getattr(t, end), "no state of the program has this id")


class StepGraph:
    """The positions of a program's runs and which position can follow which (see the module docstring)."""

    def __init__(self, program: Program, domain: Domain) -> None:
        check_program(program, domain)
        self.program = program
        self.domain = domain
        self.states: dict[str, ProgramState] = {s.id: s for s in program.states}
        self.outgoing: dict[str, list[int]] = {s.id: [] for s in program.states}
        for i, t in enumerate(program.transitions):
            self.outgoing[t.source].append(i)
        self.positions: list[Position] = []
        start = self.states[program.initial]
        self.start = self._add("start", start.id, start.location)
        self._move: dict[int, int] = {}
        self._act: dict[tuple[str, int], int] = {}
        self._wait: dict[str, int] = {}
        for i, t in enumerate(program.transitions):
            target = self.states[t.target]
            move = GroundAction(action=domain.move_action, args=(target.location,))
            self._move[i] = self._add("move", target.id, target.location, move, t.event, i)
        for s in program.states:
            for k, a in enumerate(s.actions, 1):
                self._act[(s.id, k)] = self._add("act", s.id, s.location, a, index=k)
            if not self.unguarded(s.id):
                self._wait[s.id] = self._add("wait", s.id, s.location)
        self.successors: list[tuple[int, ...]] = [self._successors(p) for p in self.positions]

    def _add(self, kind, state, location, action=None, event=None, transition=None, index=0) -> int:
        pid = len(self.positions)
        self.positions.append(Position(pid, kind, state, location, action, event, transition, index))
        return pid

    def transition(self, index: int) -> Transition:
        return self.program.transitions[index]

    def unguarded(self, state_id: str) -> list[int]:
        return [i for i in self.outgoing[state_id] if self.program.transitions[i].event is None]

    def guarded(self, state_id: str) -> list[int]:
        return [i for i in self.outgoing[state_id] if self.program.transitions[i].event is not None]

    def move_position(self, transition: int) -> int:
        return self._move[transition]

    def wait_position(self, state_id: str) -> int | None:
        return self._wait.get(state_id)

    def exits(self, state_id: str) -> tuple[int, ...]:
        """Positions that can follow the last step of a state: a move per transition, and ``wait`` when
        there is no unguarded way out."""
        out = [self._move[i] for i in self.outgoing[state_id]]
        if state_id in self._wait:
            out.append(self._wait[state_id])
        return tuple(out)

    def is_last(self, pid: int) -> bool:
        """Whether the position is the last step of its state (a decision point follows)."""
        p = self.positions[pid]
        if p.kind == "wait":
            return False
        n = len(self.states[p.state].actions)
        return (p.kind in ("start", "move") and n == 0) or (p.kind == "act" and p.index == n)

    def _successors(self, p: Position) -> tuple[int, ...]:
        if p.kind == "wait":
            return (p.id,)
        n = len(self.states[p.state].actions)
        if p.kind in ("start", "move") and n:
            return (self._act[(p.state, 1)],)
        if p.kind == "act" and p.index < n:
            return (self._act[(p.state, p.index + 1)],)
        return self.exits(p.state)

    def initial_robot_state(self) -> RobotState:
        return initial_state(self.domain, self.states[self.program.initial].location)

    def enter(self, pid: int, before: RobotState) -> RobotState:
        """The robot state the step of position ``pid`` starts in, when the previous step left ``before``: for
        a move taken on an event, the state after the event's postconditions (docs/verify.md, "Runs")."""
        q = self.positions[pid]
        if q.kind == "move" and q.event is not None:
            return apply_event(self.domain, q.event, before)
        return before

    def effect(self, pid: int, state: RobotState) -> tuple[RobotState, tuple[str, ...]]:
        """The robot state after the step of position ``pid`` that starts in ``state`` (see :meth:`enter`), and
        the preconditions the step breaks."""
        q = self.positions[pid]
        if q.kind in ("wait", "start"):
            return state, ()
        assert q.action is not None
        failed = failed_preconditions(self.domain, q.action, state)
        return apply_action(self.domain, q.action, state), failed


# ---------------------------------------------------------------- deciding


def decide(graph: StepGraph, state_id: str, script: list[str]) -> tuple[int, list[str]]:
    """The position after the last step of ``state_id`` under an event script (tokens are consumed from
    the front of ``script``); returns it with notes about ignored events.

    A token is consumed only where there is a choice (a guarded way out, or several unguarded ones):
    an event token takes the first transition on that event; ``to:STATE`` takes the first transition to
    that state; ``#N`` the N-th way out of the state (program order); ``-`` (or an exhausted script)
    means no event: the first unguarded way out, or wait.
    A token that fits no way out here is ignored (the robot is not listening for it) and the next one is read.
    """
    outs = graph.outgoing[state_id]
    unguarded = graph.unguarded(state_id)
    guarded = graph.guarded(state_id)
    notes: list[str] = []
    if not guarded and len(unguarded) <= 1:
        return (graph.move_position(unguarded[0]) if unguarded else graph.wait_position(state_id)), notes  # type: ignore[return-value]
    while True:
        token = script.pop(0) if script else NO_EVENT
        if token.strip() == NO_EVENT:
            return (graph.move_position(unguarded[0]) if unguarded else graph.wait_position(state_id)), notes  # type: ignore[return-value]
        if token.strip().lower().startswith("to:"):
            wanted = token.strip()[3:].strip()
            match = [i for i in outs if graph.transition(i).target == wanted]
        elif re.fullmatch(r"#\d+", token.strip()):
            n = int(token.strip()[1:])
            match = [outs[n - 1]] if 1 <= n <= len(outs) else []
        else:
            key = token_key(token)
            match = [i for i in guarded if token_key(event_token(graph.transition(i).event)) == key]  # type: ignore[arg-type]
        if match:
            return graph.move_position(match[0]), notes
        notes.append(f"ignored event {token!r}: not awaited at {graph.states[state_id].location} ({state_id})")


def script_token(graph: StepGraph, state_id: str, chosen: int) -> str | None:
    """The script token :func:`decide` needs to reach position ``chosen`` after ``state_id``; None where
    there is no choice to make."""
    unguarded = graph.unguarded(state_id)
    guarded = graph.guarded(state_id)
    if not guarded and len(unguarded) <= 1:
        return None
    p = graph.positions[chosen]
    if p.kind == "wait" or (unguarded and p.transition == unguarded[0]):
        return NO_EVENT
    t = graph.transition(p.transition)  # type: ignore[arg-type]
    if t.event is not None:
        key = token_key(event_token(t.event))
        first = next(i for i in guarded if token_key(event_token(graph.transition(i).event)) == key)  # type: ignore[arg-type]
        if first == p.transition:
            return event_token(t.event)
    first_to = next(i for i in graph.outgoing[state_id] if graph.transition(i).target == t.target)
    if first_to == p.transition:
        return f"to:{t.target}"
    return f"#{graph.outgoing[state_id].index(p.transition) + 1}"


# ---------------------------------------------------------------- simulating


@dataclass(frozen=True)
class SimStep:
    """One step of a simulated run: where, what, on which event, and the robot state after it."""

    index: int
    position: int
    kind: str
    state: str
    location: str
    action: str
    event: str | None
    robot: dict[str, bool | str | None]
    failed: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    def as_json(self) -> dict:
        return {
            "step": self.index, "kind": self.kind, "state": self.state, "location": self.location,
            "action": self.action, "event": self.event, "robot": self.robot,
            "failed_preconditions": list(self.failed), "notes": list(self.notes),
        }


@dataclass(frozen=True)
class Simulation:
    """A simulated run: its steps and why it stopped (``done``, ``waiting``, ``limit``)."""

    steps: tuple[SimStep, ...]
    end: Literal["done", "waiting", "limit"]
    message: str
    unused: tuple[str, ...] = field(default=())

    @property
    def actions(self) -> tuple[str, ...]:
        """The action stream the robot receives (moves included)."""
        return tuple(s.action for s in self.steps if s.kind in ("move", "act"))

    @property
    def failed(self) -> bool:
        """Whether some simulated step broke a precondition."""
        return any(s.failed for s in self.steps)

    def as_json(self) -> dict[str, Any]:
        """The run as ``tabula simulate --format json`` prints it."""
        return {"steps": [s.as_json() for s in self.steps], "end": self.end, "message": self.message,
                "actions": list(self.actions), "unused_events": list(self.unused)}

    def as_text(self) -> str:
        """The run as ``tabula simulate`` prints it: one line per step, with the robot state after it."""
        lines = [f"{'step':>4}  {'action':<36} {'event':<14} {'at':<20} robot state after the step"]
        for s in self.steps:
            state = " ".join(f"{k}={show_value(v)}" for k, v in s.robot.items())
            lines.append(f"{s.index:>4}  {s.action:<36} {s.event or '':<14} {s.location:<20} {state}".rstrip())
            lines += [f"      !! precondition fails: {f}" for f in s.failed]
            lines += [f"      note: {note}" for note in s.notes]
        lines.append(f"end: {self.message}")
        if self.unused:
            lines.append(f"unused events: {', '.join(self.unused)}")
        return "\n".join(lines) + "\n"


def _sim_step(graph: StepGraph, index: int, pid: int, robot: RobotState, failed=(), notes=()) -> SimStep:
    p = graph.positions[pid]
    event = event_token(p.event) if p.event is not None else None
    return SimStep(index, pid, p.kind, p.state, p.location, p.describe(), event, state_dict(graph.domain, robot),
                   tuple(failed), tuple(notes))


def simulate(program: Program, domain: Domain, events: Iterable[str] = (), steps: int = DEFAULT_STEPS) -> Simulation:
    """Run ``program`` on an event script for at most ``steps`` steps after the start (see :func:`decide`)."""
    if steps < 0:
        raise InputError("steps", steps, "the step limit must not be negative")
    graph = StepGraph(program, domain)
    script = list(events)
    pid = graph.start
    robot, _ = graph.effect(pid, graph.initial_robot_state())
    out = [_sim_step(graph, 0, pid, robot)]
    while True:
        p = graph.positions[pid]
        notes: list[str] = []
        if graph.is_last(pid):
            nxt, notes = decide(graph, p.state, script)
        else:
            nxt = graph.successors[pid][0]
        q = graph.positions[nxt]
        if q.kind == "wait":
            if notes:
                out[-1] = SimStep(**{**out[-1].__dict__, "notes": out[-1].notes + tuple(notes)})
            if graph.outgoing[p.state]:
                waiting = ", ".join(event_token(graph.transition(i).event) for i in graph.guarded(p.state))  # type: ignore[arg-type]
                return Simulation(tuple(out), "waiting", f"waiting at {p.location} for {waiting}", tuple(script))
            return Simulation(tuple(out), "done", f"done at {p.location}: the program has no step left", tuple(script))
        if len(out) > steps:
            return Simulation(tuple(out), "limit", f"stopped after {steps} steps (the step limit)", tuple(script))
        robot, failed = graph.effect(nxt, graph.enter(nxt, robot))
        out.append(_sim_step(graph, len(out), nxt, robot, failed, notes))
        pid = nxt

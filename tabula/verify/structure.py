"""Structural checks of a program automaton.

* **reachability** — every state can be reached from ``start`` (error);
* **dead ends** — a state with no way out that is not a declared end (error); the declared ends are the
  last visits of recordings that neither loop nor rejoin (or return to) another recording's state, and the
  stops an ending event leads to ("until I say stop");
* **nondeterminism** — a state with two ways out on the same event, two ways out without an event, or a
  branch attached without an event beside another way out (a *warning*: the program can still run, but
  which way it goes is not determined by what happens). An unguarded way out beside guarded ones is
  deterministic — an event, when it happens, takes its branch; otherwise the robot goes on — unless the
  unguarded one is itself an attached branch;
* **regions** — each sketched region (waypoint) of every recording is matched by the location of one of
  that recording's states (or the state it rejoins or returns to): the location is the region or lies inside it in the
  world that recording saw (``worlds``; else ``world``) (error). Needs the recordings' waypoints, so it runs only
  when verifying a case.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Mapping, Sequence

from tabula.model import World
from tabula.model.program import START, Program, Transition
from tabula.program.render import describe_event

__all__ = ["Finding", "check_structure", "declared_ends", "nondeterminism"]


@dataclass(frozen=True)
class Finding:
    """One structural finding: ``check`` names the check, ``severity`` is error or warning."""

    check: Literal["reachability", "dead-end", "nondeterminism", "regions"]
    severity: Literal["error", "warning"]
    message: str
    state: str | None = None
    recording: int | None = None

    def as_json(self) -> dict:
        return {"check": self.check, "severity": self.severity, "message": self.message, "state": self.state,
                "recording": self.recording}


def _name(program: Program, state_id: str) -> str:
    return f"{state_id} ({program.state(state_id).location})"


def _continues_at(part) -> str | None:
    """The state a recording goes on at after its last visit: its loop, rejoin or return, if any."""
    return part.loop_to or part.rejoins or getattr(part, "returns_to", None)


def declared_ends(program: Program) -> set[str]:
    """Last visits of recordings that neither loop nor rejoin nor return to an earlier state, and stops."""
    ends = {p.visits[-1] for p in program.recordings if p.visits and _continues_at(p) is None}
    return ends | {s for p in program.recordings for s in getattr(p, "stops", ())}


def _outgoing(program: Program) -> dict[str, list[tuple[int, Transition]]]:
    """State id -> its ways out ``(transition index, transition)``, in program order: the transitions are
    indexed once, so the checks take time linear in the program's size."""
    out: dict[str, list[tuple[int, Transition]]] = {}
    for i, t in enumerate(program.transitions):
        out.setdefault(t.source, []).append((i, t))
    return out


def _reachable(initial: str, outgoing: Mapping[str, Sequence[tuple[int, Transition]]]) -> set[str]:
    """The states reachable from ``initial`` (itself included): a depth-first walk over the ways out (a
    plain walk rather than networkx, whose import would double the cold start of every synthesis)."""
    seen = {initial}
    todo = [initial]
    while todo:
        for _, t in outgoing.get(todo.pop(), ()):
            if t.target not in seen:
                seen.add(t.target)
                todo.append(t.target)
    return seen


def _branch_starts(program: Program, outgoing: dict[str, list[tuple[int, Transition]]]) -> dict[int, int]:
    """Transition index -> recording index, for the transitions that attach a branch."""
    out = {}
    for part in program.recordings:
        if part.kind != "branch":
            continue
        first = part.visits[0] if part.visits else part.rejoins
        for i, t in outgoing.get(part.source, ()):
            if t.target == first and t.event == part.trigger and i not in out:
                out[i] = part.index
                break
    return out


def nondeterminism(program: Program) -> list[Finding]:
    """States whose way out is not determined by the events (see the module docstring)."""
    outgoing = _outgoing(program)
    branches = _branch_starts(program, outgoing)
    findings = []
    for state in program.states:
        outs = outgoing.get(state.id, [])
        reasons = []
        by_event: dict[object, list[int]] = {}
        for i, t in outs:
            by_event.setdefault(t.event, []).append(i)
        for event, idx in by_event.items():
            if len(idx) < 2:
                continue
            targets = ", ".join(_name(program, program.transitions[i].target) for i in idx)
            if event is None:
                reasons.append(f"{len(idx)} ways out without an event (to {targets})")
            else:
                reasons.append(f"{len(idx)} ways out on the same event {describe_event(event)} (to {targets})")
        if len(outs) > 1:
            for i, t in outs:
                if t.event is None and i in branches and len(by_event.get(None, ())) < 2:
                    reasons.append(f"the branch of recording {branches[i]} (to {_name(program, t.target)}) has no "
                                   f"event, beside {len(outs) - 1} other way(s) out")
        if reasons:
            rec = next((branches[i] for i, t in outs if i in branches and t.event is None), None)
            hint = " (give the branch an event, e.g. 'if they say yes ...')" if rec is not None else ""
            findings.append(Finding(
                "nondeterminism", "warning",
                f"state {_name(program, state.id)} is nondeterministic: {'; '.join(reasons)}; "
                f"which way the robot goes is not determined{hint}",
                state.id, rec,
            ))
    return findings


def check_structure(
    program: Program,
    waypoints: Mapping[int, Sequence[str]] | None = None,
    world: World | None = None,
    worlds: Mapping[int, World] | None = None,
) -> list[Finding]:
    """Every structural finding of ``program``; ``waypoints`` (recording index -> sketched regions) and
    ``world`` enable the regions check; ``worlds`` gives, by recording, the world it saw (a branch sees where
    the program left the objects it moved) when that differs from ``world``."""
    findings: list[Finding] = []
    outgoing = _outgoing(program)
    reachable = _reachable(program.initial, outgoing)
    for s in program.states:
        if s.id not in reachable:
            findings.append(Finding("reachability", "error",
                                    f"state {_name(program, s.id)} cannot be reached from {START}", s.id,
                                    s.recording if s.recording >= 0 else None))
    ends = declared_ends(program)
    for s in program.states:
        if not outgoing.get(s.id) and s.id not in ends and s.id != program.initial:
            findings.append(Finding("dead-end", "error",
                                    f"state {_name(program, s.id)} has no way out and is not the end of a recording",
                                    s.id, s.recording))
    if not outgoing.get(program.initial):
        findings.append(Finding("dead-end", "error", f"the {START} state has no way out: the program does nothing",
                                program.initial))
    findings.extend(nondeterminism(program))
    if waypoints is not None:
        findings.extend(_regions(program, waypoints, world, worlds or {}))
    return findings


def _regions(program: Program, waypoints: Mapping[int, Sequence[str]], default: World | None,
             worlds: Mapping[int, World]) -> list[Finding]:
    findings = []
    for part in program.recordings:
        world = worlds.get(part.index, default)
        states = [*part.visits, *([part.rejoins] if part.rejoins else [])]
        if getattr(part, "returns_to", None):
            states.append(part.returns_to)
        locations = [program.state(s).location for s in states]
        for n, region in enumerate(dict.fromkeys(waypoints.get(part.index, ())), 1):
            hit = any(loc == region or (world is not None and loc in world and world.is_inside(loc, region))
                      for loc in locations)
            if not hit:
                findings.append(Finding("regions", "error",
                                        f"recording {part.index}: the sketched region {region!r} is not visited by any "
                                        f"of its states ({', '.join(locations) or 'none'})", None, part.index))
    return findings

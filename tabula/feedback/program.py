"""Warnings about the assembled program and what the utterance left unused or the synthesizer inferred."""

from __future__ import annotations

from tabula.feedback.base import FeedbackWarning
from tabula.model import Speech
from tabula.session import Outcome, Session

# ---------------------------------------------------------------- sketch tails


def sketch_tails(session: Session) -> tuple[FeedbackWarning, ...]:
    """Waypoints sketched after a recording's loop closed that none of the recording's states visits: they are
    not synthesized, so the person is told to record them as a branch (docs/semantics.md, "Waypoints and loop
    extension"). A tail the loop goes through anyway (it repeats the loop) is not reported."""
    out = []
    program = session.program
    for o in session.outcomes:
        if not o.waypoints.tail:
            continue
        missed = tuple(dict.fromkeys(r for r in o.waypoints.tail if not _visited(session, program, o, r)))
        if missed:
            out.append(FeedbackWarning(
                "tail", o.index,
                f"recording {o.index}: the sketch goes on after its loop closes; "
                f"{', '.join(missed)} not synthesized (record them as a branch)",
                missed,
            ))
    return tuple(out)


def _visited(session: Session, program, outcome: Outcome, region: str) -> bool:
    """Whether a state of the outcome's recording (or the one it joins) is at ``region`` or inside it."""
    if program is None or not outcome.ok or outcome.index >= len(program.recordings):
        return False
    part = program.recordings[outcome.index]
    world = outcome.problem.world
    for state_id in (*part.visits, *(s for s in (part.rejoins, part.returns_to) if s)):
        location = program.state(state_id).location
        if location == region or (location in world and world.is_inside(location, region)):
            return True
    return False


# ---------------------------------------------------------------- what the program does


def program_warnings(session: Session) -> list[FeedbackWarning]:
    """Ways the program ends holding something, and loops that say the same lines forever."""
    program = session.program
    if program is None:
        return []
    return _holding(session, program) + _repeats(program)


def _holding(session: Session, program) -> list[FeedbackWarning]:
    """Each end of the program (a state with no way out) some run reaches with something in hand."""
    from tabula.program.simulate import StepGraph, show_value
    from tabula.verify.configs import ConfigGraph

    configs = ConfigGraph(StepGraph(program, session.domain))
    carry = next(i for i, v in enumerate(session.domain.state) if v.name == session.domain.carry_variable)
    held: dict[str, list[str]] = {}
    for c, config in enumerate(configs.configs):
        position = configs.position(c)
        value = config.robot[carry]
        if position.kind == "wait" and not program.outgoing(position.state) and value not in (None, ""):
            held.setdefault(position.state, [])
            if show_value(value) not in held[position.state]:
                held[position.state].append(show_value(value))
    out = []
    for state_id, items in held.items():
        state = program.state(state_id)
        things = "something it cannot name" if items == ["unknown"] else ", ".join(items)
        out.append(FeedbackWarning(
            "holding", state.recording if state.recording >= 0 else None,
            f"recording {state.recording}: the program can end at {state.location} still holding {things} "
            f"(say where to put it)", (state_id, *items),
        ))
    return out


def _repeats(program) -> list[FeedbackWarning]:
    """Loops that wait for no event and whose only actions are speech: the robot says them forever."""
    out = []
    for part in program.recordings:
        if part.loop_to is None:
            continue
        cycle = part.visits[part.visits.index(part.loop_to):]
        back = [t for t in program.transitions if t.source == part.visits[-1] and t.target == part.loop_to]
        actions = [a for v in cycle for a in program.state(v).actions]
        spoken = all(a.args and all(isinstance(x, Speech) for x in a.args) for a in actions)
        if not actions or any(t.event is not None for t in back) or not spoken:
            continue
        lines = tuple(dict.fromkeys(x.text for a in actions for x in a.args))  # type: ignore[union-attr]
        said = ", ".join(repr(line) for line in lines)
        out.append(FeedbackWarning(
            "repeats", part.index,
            f"recording {part.index}: the program says {said} over and over, forever, waiting for nothing "
            f"(say it once without a loop, or start it on an event)", lines,
        ))
    return out


def unused_words(session: Session) -> tuple[FeedbackWarning, ...]:
    """One ``unused`` warning per recording whose utterance has words nothing used, each word named with
    why and what it may have meant (docs/language.md, "Unused words"): nothing said is dropped silently."""
    warnings = []
    for outcome in session.outcomes:
        details = tuple(w.describe() for w in outcome.hints.unused)
        if details:
            warnings.append(FeedbackWarning("unused", outcome.index, f"recording {outcome.index}: " + "; ".join(details),
                                            details))
    return tuple(warnings)


def reading_notes(session: Session) -> tuple[FeedbackWarning, ...]:
    """How event words were read other than literally (``unless`` as ``until``...): never silent."""
    return tuple(FeedbackWarning("opener", o.index, f"recording {o.index}: {note}")
                 for o in session.outcomes for note in o.plan.notes)


def inferred_steps(session: Session) -> tuple[FeedbackWarning, ...]:
    """With ``insert="strict"``, one ``inferred`` warning per program step the synthesizer inserted, in program
    order: the move into a state, or one of its actions (docs/program.md, "Marks")."""
    program = session.program
    if session.insert != "strict" or program is None:
        return ()
    from tabula.program.render import describe_action

    warnings = []
    for part in program.recordings:
        for n, state_id in enumerate(part.visits, 1):
            state = program.state(state_id)
            where = f"recording {part.index}: step {n}"
            if state.move_mark == "inferred":
                warnings.append(FeedbackWarning("inferred", part.index, f"{where}: the move to {state.location} was "
                                                f"inferred (neither said nor sketched)", (state.location,)))
            for action, mark in zip(state.actions, state.marks):
                if mark == "inferred":
                    warnings.append(FeedbackWarning("inferred", part.index, f"{where}: {describe_action(action)} at "
                                                    f"{state.location} was inferred (nothing said names it)",
                                                    (describe_action(action), state.location)))
    return tuple(warnings)

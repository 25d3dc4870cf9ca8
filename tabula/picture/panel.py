"""The panel under the map that reads the program out, recording by recording.

For each recording: what was said, the sketch's regions, the event its part waits for, its numbered
steps (the same numbers as on the map; a step not said is marked "(inferred)" or "(created)") and how it ends
("then repeat from step 1", "then stop").
"""

from __future__ import annotations

from tabula.model.case import Case, Recording
from tabula.model.program import Program, RecordingPart
from tabula.model.world import World
from tabula.picture.layout import AVOID_COLOUR, INK, MARGIN, MUTED, RECORDING_COLOURS, ROW, WHITE
from tabula.picture.results import CaseResults
from tabula.picture.scene import Circle, Colour, Poly, Scene, Text
from tabula.picture.steps import Step, event_phrase, marked_actions_text, steps
from tabula.picture.text import wrap
from tabula.program.render import marked

__all__ = ["panel"]

INDENT = MARGIN + 34
LEGEND = ("Sketches start at a dot and follow the arrows. Numbered circles are the program's steps, "
          "at the region where the robot does them. Steps nobody said are marked (inferred), those that add "
          "something to the world (created).")


class _Rows:
    """Writes wrapped rows of text into the scene from ``y`` down."""

    def __init__(self, scene: Scene, y: float) -> None:
        self.scene, self.y = scene, y

    def row(self, text: str, *, colour: Colour = INK, bold: bool = False, x: float = INDENT,
            cls: str = "panel") -> None:
        for line in wrap(text, self.scene.width - x - MARGIN, 2, bold):
            self.scene.add(Text(x, self.y + 15, line, size=2, fill=colour, bold=bold, cls=cls))
            self.y += ROW

    def badge(self, step: Step, x: float) -> None:
        colour = RECORDING_COLOURS[step.recording % len(RECORDING_COLOURS)]
        attrs = (("data-step", str(step.number)),)
        self.scene.add(Circle(x, self.y + 10, 11, fill=colour, stroke=None, cls="step panel-step", attrs=attrs))
        self.scene.add(Text(x, self.y + 17, str(step.number), size=2, bold=True, fill=WHITE, anchor="middle",
                            cls="step-label panel-step-label", attrs=attrs))

    def swatch(self, colour: Colour) -> None:
        self.scene.add(Poly(((MARGIN, self.y + 10), (MARGIN + 24, self.y + 10)), closed=False, stroke=colour,
                            stroke_width=5, cls="panel-swatch"))


class _Reader:
    """Names states the way the panel does: "step 3 (beverages_section)", "the start (home base)"."""

    def __init__(self, program: Program | None) -> None:
        self.program = program
        self.by_state = {s.state: s for s in steps(program)}

    def at(self, state_id: str) -> str:
        step = self.by_state.get(state_id)
        if step is None:
            return f"the start ({self.program.state(state_id).location})" if self.program is not None else state_id
        return f"step {step.number} ({step.location})"

    def head(self, i: int, part: RecordingPart | None) -> str:
        if part is None:
            return f"Recording {i + 1}"
        if part.kind == "main":
            return f"Recording {i + 1}: the main program"
        if part.scope == "main":
            return f"Recording {i + 1}: a branch heard at every step of the main program"
        return f"Recording {i + 1}: a branch at {self.at(part.source)}"

    def opening(self, part: RecordingPart) -> str:
        event = event_phrase(part.trigger)
        if part.kind == "main":
            return f"waits until {event}, then:" if event else "starts right away:"
        if event and part.scope == "main":
            return f"whenever {event}, at any step of the main program:"
        if event:
            return f"when {event} at {self.at(part.source)}:"
        return f"no event: may be taken at any time at {self.at(part.source)} (nondeterministic)"

    def ending(self, part: RecordingPart) -> str:
        if part.loop_to:
            again = event_phrase(part.trigger) if part.trigger is not None else None
            return f"then, when {again} again, repeat from {self.at(part.loop_to)}" if again else \
                f"then repeat from {self.at(part.loop_to)}"
        if part.rejoins or part.returns_to:
            return f"then continue at {self.at(part.rejoins or part.returns_to)}"  # type: ignore[arg-type]
        transitions = self.program.transitions if self.program is not None else ()
        stops = set(part.stops)
        if part.visits and any(t.source == part.visits[-1] and t.target not in stops for t in transitions):
            return "then wait for a branch below"
        return "then stop"


def _part(rows: _Rows, reader: _Reader, part: RecordingPart, world: World) -> None:
    """The part's opening event, its steps with a badge each, and how it ends."""
    rows.row(reader.opening(part))
    for state_id in part.visits:
        step = reader.by_state[state_id]
        rows.badge(step, INDENT + 11)
        where = step.location
        if where in world and world.region_of(where) != where:
            where = f"{where} (in {world.region_of(where)})"
        doing = marked_actions_text(step) or "nothing to do (passes through)"
        rows.row(f"at {marked(where, step.move_mark)}: {doing}", x=INDENT + 30)
    rows.row(reader.ending(part), bold=True)


def _recording(rows: _Rows, reader: _Reader, i: int, rec: Recording, sequence: tuple[str, ...],
               results: CaseResults | None, world: World) -> None:
    colour = RECORDING_COLOURS[i % len(RECORDING_COLOURS)]
    part = next((p for p in reader.program.recordings if p.index == i), None) if reader.program else None
    rows.y += 6
    rows.swatch(colour)
    rows.row(reader.head(i, part), bold=True, colour=colour, x=MARGIN + 34, cls="panel-head")
    rows.row(f"said: “{rec.utterance}”" if rec.utterance else "said nothing (a sketch only)", colour=MUTED)
    rows.row("sketch: " + " → ".join(sequence), colour=MUTED)
    done = results.recording(i) if results is not None else None
    if part is not None:
        _part(rows, reader, part, world)
    elif done is not None and not done.result.ok:
        rows.row(f"no program: {done.result.reason}", colour=AVOID_COLOUR)
    elif done is not None:
        rows.row(f"trace: {done.result.trace}", colour=MUTED)
    elif results is not None:
        rows.row("not synthesized", colour=AVOID_COLOUR)


def panel(scene: Scene, case: Case, world: World, results: CaseResults | None,
          sequences: list[tuple[str, ...]], top: float) -> float:
    """Write the read-out into ``scene`` from ``top`` down; the y where it ends."""
    rows = _Rows(scene, top)
    reader = _Reader(results.program if results is not None else None)
    for i, rec in enumerate(case.recordings):
        _recording(rows, reader, i, rec, sequences[i], results, world)
    if results is not None and results.note:
        rows.y += 6
        rows.row(results.note, colour=AVOID_COLOUR, x=MARGIN)
    rows.y += 8
    rows.row(LEGEND, colour=MUTED, x=MARGIN, cls="legend")
    return rows.y

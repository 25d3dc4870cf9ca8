"""Programs: folding traces into automata, branches and rejoins, and every rendering."""

from __future__ import annotations

import json

import networkx as nx
import pytest
from problems import REFERENCE_CASES, reference_hints
from reference_hints import HELLO, PUT_AWAY, command

from tabula.model import Clause, Hints, Penalties, RegionSketch, Recording, Region, SketchPoint, World, WorldObject
from tabula.model.load import load_case, load_domain
from tabula.model.program import START
from tabula.program.render import program_from_json, render_dot, render_json, render_text, to_networkx
from tabula.session import Session

CASES = {p.stem: p for p in REFERENCE_CASES}


def session_of(name: str) -> Session:
    return Session.from_case(load_case(CASES[name]), hints=reference_hints)


def test_lasso_folds_into_a_cycle():
    program = session_of("T1_groceries").program
    graph = to_networkx(program)
    cycles = list(nx.simple_cycles(nx.DiGraph(graph)))
    assert [sorted(graph.nodes[n]["location"] for n in c) for c in cycles] == [["cabinets", "groceries"]]
    assert [t.target for t in program.outgoing(START)] == ["r0v0"]


def test_trigger_guards_the_first_step_of_the_main_recording():
    program = session_of("T8_groceries_conditional").program
    (first,) = program.outgoing(START)
    assert first.event is not None and first.event.action == "when_approach"


def test_attached_recording_is_a_branch_from_its_start_state():
    program = session_of("T10_groceries_extra_exit_condition").program
    branch = program.recordings[1]
    assert branch.kind == "branch" and program.state(branch.source).location == "groceries"
    (edge,) = [t for t in program.outgoing(branch.source) if t.event is not None]
    assert edge.event.args[0].text == "exit" and program.state(edge.target).location == "home base"


def test_branch_rejoins_an_existing_state():
    domain = load_domain("home")
    world = World(regions=(Region(name="entry", objects=(WorldObject(name="person"),)), Region(name="bar"), Region(name="front desk")))

    def sketch(*regions):
        return RegionSketch(points=tuple(SketchPoint(region=r) for r in regions))

    hints = {
        "greet": Hints(clauses=(Clause(text="greet", kind="command", commands=(HELLO,)),)),
        "back": Hints(),
    }
    session = Session(domain, world, hints=lambda u, d, w: hints[u])
    session.add_recording(Recording(utterance="greet", sketch=sketch("front desk", "person")))
    session.add_recording(Recording(utterance="back", sketch=sketch("person", "bar", "person")))
    program = session.program
    part = program.recordings[1]
    assert part.rejoins == "r0v0"
    assert [program.state(s).location for s in part.visits] == ["bar"]
    assert any(t.source == part.visits[-1] and t.target == "r0v0" for t in program.transitions)


def test_json_round_trips_and_is_deterministic():
    program = session_of("social_interaction_approach_error").program
    text = render_json(program)
    assert program_from_json(text) == program
    assert render_json(session_of("social_interaction_approach_error").program) == text
    assert json.loads(text)["format"] == "tabula-program/1"


def test_program_json_errors_name_the_field():
    from tabula.errors import InputError

    with pytest.raises(InputError, match="not a tabula-program/1 file"):
        program_from_json('{"format": "other"}')
    with pytest.raises(InputError) as info:
        program_from_json('{"format": "tabula-program/1", "domain": "home", "states": [], "transitions": [], "recordings": [{}]}')
    assert info.value.field.startswith("recordings")


def test_dot_has_a_node_per_state_and_an_edge_per_transition():
    program = session_of("T10_groceries_extra_exit_condition").program
    dot = render_dot(program)
    assert dot.startswith("digraph program {") and dot.rstrip().endswith("}")
    assert dot.count(" -> ") == len(program.transitions)
    assert 'label="hear \\"exit\\""' in dot
    assert "1. grab(groceries)" in dot


def test_text_form_reads_as_steps():
    text = render_text(session_of("T8_groceries_conditional").program)
    assert text.splitlines() == [
        'main program (recording 0: "when I arrive bring in the groceries")',
        "  on approach: go to groceries",
        "  1. at groceries: grab(groceries) (inferred)",
        "  2. at cabinets: put(groceries, cabinets)",
        "  then, on approach: repeat from groceries",
    ]


def test_unknown_attachment_point_is_bad_input():
    from tabula.errors import InputError

    domain = load_domain("home")
    world = World(regions=(Region(name="a"), Region(name="b"), Region(name="c")))
    session = Session(domain, world, hints=lambda u, d, w: Hints())
    session.add_recording(Recording(sketch=RegionSketch(points=(SketchPoint(region="a"), SketchPoint(region="b")))))
    program = session.program
    with pytest.raises(InputError) as info:
        session.add_recording(Recording(sketch=RegionSketch(points=(SketchPoint(region="c"), SketchPoint(region="a")))))
    assert info.value.field == "recordings[1].sketch[0]" and info.value.value == "c"
    assert len(session.recordings) == 1 and session.program == program, "a refused edit leaves the session as it was"


# ---------------------------------------------------------------- sessions


def _groceries_session() -> Session:
    return session_of("T10_groceries_extra_exit_condition")


def test_world_changes_carry_into_later_recordings():
    session = session_of("T25_tidy_one_room")
    world = session.world
    assert world.container_of("toy") == "bedroom" and world.container_of("chest") == "living room"
    assert not world.placed_by_user("toy")


def test_replace_recording_resynthesizes_it_and_later_ones():
    session = _groceries_session()
    before = session.outcomes[0]
    session.replace_recording(1, session.recordings[1])
    assert session.outcomes[0] is before  # earlier results are kept
    hello = {"say hello": Hints(clauses=(Clause(text="say hello", kind="command", commands=(HELLO,)),))}
    session.hint_source = lambda u, d, w: hello.get(u) or reference_hints(u, d, w)
    # the branch starts at groceries, which a main program saying hello in the garage would not visit
    from tabula.errors import InputError

    with pytest.raises(InputError):
        session.replace_recording(0, Recording(utterance="say hello", sketch=session.recordings[0].sketch))
    assert session.outcomes[0] is before, "the refused replacement left the session as it was"
    session.replace_recording(1, Recording(utterance="", sketch=RegionSketch(
        points=(SketchPoint(region="groceries"), SketchPoint(region="home base")))))
    assert session.outcomes[0] is before and session.outcomes[1].recording.utterance == ""


def test_remove_recording():
    session = _groceries_session()
    session.remove_recording(1)
    assert len(session.outcomes) == 1 and len(session.program.recordings) == 1
    from tabula.errors import InputError

    with pytest.raises(InputError, match="no such recording"):
        session.remove_recording(5)


def test_synthesis_stops_at_an_infeasible_recording():
    domain = load_domain("home")
    world = World(regions=(Region(name="a"), Region(name="b")))
    bad = Hints(clauses=(Clause(text="tell", kind="command", commands=(command("tell", "Hamlet"),)),))
    session = Session(domain, world, Penalties(), hints=lambda u, d, w: bad if u == "tell" else Hints())
    points = RegionSketch(points=(SketchPoint(region="a"), SketchPoint(region="b")))
    session.add_recording(Recording(utterance="tell", sketch=points))
    assert session.add_recording(Recording(utterance="", sketch=points)) is None
    assert session.failed.index == 0 and session.program is None
    assert len(session.outcomes) == 1


def test_put_away_hint_through_a_session_matches_the_problem():
    session = session_of("T1_groceries")
    assert session.outcomes[0].problem.hints == (PUT_AWAY,)


# ---------------------------------------------------------------- issue 11: where branches start, what they join


def test_merged_start_states_keep_what_they_agree_on():
    from tabula.model.robot import UNKNOWN, merge_values

    assert merge_values([(True, "kitchen", ""), (True, "kitchen", "toy")]) == (True, "kitchen", UNKNOWN)
    assert merge_values([(None, "a", "")]) == (None, "a", "")
    assert merge_values([(None, "a"), ("", "a")]) == (UNKNOWN, "a"), "undefined and nothing differ"
    assert repr(UNKNOWN) == "unknown" and UNKNOWN != "unknown" and UNKNOWN is not None


def test_an_object_put_down_moves_in_the_branch_world():
    from tabula.assembly import moved

    world = World(regions=(Region(name="stockroom", objects=(WorldObject(name="sign", objects=(WorldObject(name="tag"),)),)),
                           Region(name="aisle", objects=(WorldObject(name="shelves"),))))
    after = moved(world, "sign", "shelves")
    assert after.container_of("sign") == "shelves" and after.container_of("tag") == "sign"
    assert after.is_inside("sign", "aisle") and not after.is_inside("sign", "stockroom")
    assert moved(world, "sign", "tag") == world, "not into itself"
    assert moved(world, "aisle", "stockroom") == world and moved(world, "sign", "nowhere") == world


def test_forbidden_states_are_neither_rejoined_nor_returned_to():
    from tabula.errors import InputError
    from tabula.model import GroundAction, Trace
    from tabula.program.fold import attach

    def move(x):
        return GroundAction(action="moveTo", args=(x,))

    main = attach(None, "home", 0, "home base", Trace(actions=(move("kitchen"), move("garage")), first_visits=2),
                  None, "moveTo")
    rejoin = Trace(actions=(move("bedroom"), move("kitchen")), first_visits=1, rejoins=True)
    assert attach(main, "home", 1, "garage", rejoin, None, "moveTo").recordings[1].rejoins == "r0v0"
    with pytest.raises(InputError, match="no admissible earlier state"):
        attach(main, "home", 1, "garage", rejoin, None, "moveTo", forbidden=frozenset({"r0v0"}))
    back = Trace(actions=(move("bedroom"), move("kitchen")), first_visits=2)
    assert attach(main, "home", 1, "garage", back, None, "moveTo").recordings[1].returns_to == "r0v0"
    alone = attach(main, "home", 1, "garage", back, None, "moveTo", forbidden=frozenset({"r0v0"}))
    assert alone.recordings[1].returns_to is None and alone.outgoing("r1v1") == ()


def test_until_adds_a_stop_per_visit_and_they_are_declared_ends():
    from tabula.model import ActionCall, GroundAction, Speech, Trace
    from tabula.program.fold import attach
    from tabula.verify.structure import check_structure, declared_ends

    stop = ActionCall(action="say", args=(Speech(text="stop"),))
    trace = Trace(actions=tuple(GroundAction(action="moveTo", args=(x,)) for x in ("a", "b", "a")), first_visits=2,
                  loop_start=0)
    program = attach(None, "home", 0, "home base", trace, None, "moveTo", until=(stop,))
    part = program.recordings[0]
    assert part.stops == ("r0s0", "r0s1") and [program.state(s).location for s in part.stops] == ["a", "b"]
    assert [(t.source, t.target) for t in program.transitions if t.event == stop] == [("r0v0", "r0s0"), ("r0v1", "r0s1")]
    assert declared_ends(program) == {"r0s0", "r0s1"} and check_structure(program) == []

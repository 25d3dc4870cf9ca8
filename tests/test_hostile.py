"""Hostile input (issue 15): every signature the fuzzer found, special files, output paths, strict types,
input limits, feedback's budget, property name checks, and reproduce lines that replay.

Each bad input must give exit status 2 and exactly one line on stderr naming the field, never a traceback.
"""

from __future__ import annotations

import copy
import json
import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import EXAMPLES_DIR, REFERENCE, read_source
from tabula.errors import InputError
from tabula.model import Recording, RegionSketch, SketchPoint
from tabula.model.load import load_case, parse_case
from tabula.model.names import (
    DEPTH_LIMIT, JSON_DEPTH_LIMIT, NAME_LIMIT, OBJECT_LIMIT, POLYGON_LIMIT, RECORDING_LIMIT, REGION_LIMIT,
    SKETCH_LIMIT, UTTERANCE_LIMIT, shown,
)

GROCERIES = EXAMPLES_DIR / "groceries.json"


def plain_groceries() -> dict:
    """The groceries example without its map and polygons (region-name sketches): quick to synthesize."""
    data = read_source("example:groceries")
    data.pop("map")
    for region in data["world"]["regions"]:
        region.pop("polygon", None)
    data["recordings"] = [{"utterance": "When I arrive, bring in the groceries.",
                           "sketch": ["home base", "garage", "kitchen", "garage"]}]
    return data


def legacy_groceries() -> dict:
    return copy.deepcopy(read_source("T1_groceries"))


def one_error_line(result, *needles: str) -> str:
    assert result.code == 2, (result.code, result.out[-3:], result.err)
    assert len(result.err) == 1, result.err
    line = result.err[0]
    assert "Traceback" not in line and line.startswith("tabula ")
    for needle in needles:
        assert needle in line, line
    return line


# ---------------------------------------------------------------- the fuzzer's fifteen signatures


def _set(path: list, value):
    def mutate(data):
        target = data
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return mutate


def _legacy_region_key(data):
    data["world"]["regions"]["garage"]["name"] = 5


SIGNATURES = [
    # an integer (or a float) where an object or region name belongs, in both formats, nested too
    ("native-object-int", plain_groceries, _set(["world", "regions", 1, "objects", 0], 5), "world.regions[1].objects[0]"),
    ("native-region-int", plain_groceries, _set(["world", "regions", 0], 7), "world.regions[0]"),
    ("native-nested-int", plain_groceries, _set(["world", "regions", 1, "objects", 0, "objects", 0], 3),
     "world.regions[1].objects[0].objects[0]"),
    ("native-object-float", plain_groceries, _set(["world", "regions", 2, "objects", 0], 1.5), "world.regions[2].objects[0]"),
    ("native-name-int", plain_groceries, _set(["world", "regions", 1, "objects", 0, "name"], 12),
     "world.regions[1].objects[0].name"),
    ("legacy-region-name-int", legacy_groceries, _legacy_region_key, "world.regions.garage"),
    ("legacy-object-name-int", legacy_groceries, _set(["world", "regions", "garage", "objects", 0, "name"], 4),
     "world.regions.garage.objects[0]"),
    ("unhashable-region-name", plain_groceries, _set(["world", "regions", 0], {"name": ["home", "base"]}),
     "world.regions[0].name"),
    ("point-too-large", plain_groceries, _set(["recordings", 0, "sketch"], {"polyline": [[10 ** 400, 0]]}),
     "recordings[0].sketch.polyline[0]"),
]


@pytest.mark.parametrize("make, mutate, field", [s[1:] for s in SIGNATURES], ids=[s[0] for s in SIGNATURES])
def test_fuzzing_signatures_are_one_line(make, mutate, field, write_case, run_cli):
    data = make()
    mutate(data)
    one_error_line(run_cli("validate", write_case(data)), f"error: {field}")


@pytest.mark.parametrize("text, needle", [
    ("[" * 5000 + "]" * 5000, f"nested more than {JSON_DEPTH_LIMIT} deep"),
    ('{"a": ' * 3000 + "1" + "}" * 3000, f"nested more than {JSON_DEPTH_LIMIT} deep"),
    ('{"format": "tabula-case/1", "penalties": {"creation": ' + "9" * 5000 + "}}", "4300 digits"),
    ('{"format": "tabula-case/1", "x": 1e999}', "too large"),
    ('{"format": "tabula-case/1", "x": NaN}', "NaN"),
    ('{"format": "tabula-case/1", "x": -Infinity}', "Infinity"),
], ids=["deep-arrays", "deep-objects", "huge-integer", "huge-float", "nan", "infinity"])
def test_unusable_json_is_one_line(text, needle, write_case, run_cli):
    one_error_line(run_cli("validate", write_case(text)), "case: not usable JSON", needle)


def test_nesting_within_the_limit_is_read(write_case, run_cli):
    data = plain_groceries()
    data["description"] = json.loads("[" * (JSON_DEPTH_LIMIT - 2) + "]" * (JSON_DEPTH_LIMIT - 2))
    one_error_line(run_cli("validate", write_case(data)), "error: description: must be a string")  # not "nested"


@pytest.mark.parametrize("domains, needle", [
    ({"a.json": {"name": "a", "extends": "b.json"}, "b.json": {"name": "b", "extends": "a.json"}}, "cycle"),
    ({"a.json": {"name": "a", "extends": "a.json"}}, "cycle"),
    ({f"d{i}.json": {"name": f"d{i}", "extends": f"d{i + 1}.json"} for i in range(20)} | {"d20.json": {"name": "x", "extends": "home"}},
     "extend one another"),
    ({"a.json": {"name": "a", "extends": 5}}, "domain.extends"),
    ({"a.json": {"name": "a", "extends": "../../tabula/domains/home"}}, "unknown domain"),
    ({"a.json": {"name": "a", "extends": "home", "catalog": [{"name": ["x"], "categories": ["grabbable"]}]}},
     "domain.catalog[0].name"),
    ({"a.json": {"name": "a", "extends": "home", "actions": [{"name": {"a": 1}}]}}, ".name: Input should be a valid string"),
], ids=["two-cycle", "self", "too-long-chain", "not-a-string", "shipped-name-with-a-path", "catalog-name-a-list",
        "action-name-an-object"])
def test_extends_cycles_and_chains(domains, needle, tmp_path, write_case, run_cli):
    for name, content in domains.items():
        (tmp_path / name).write_text(json.dumps(content))
    data = plain_groceries()
    data["domain"] = "a.json" if "a.json" in domains else "d0.json"
    one_error_line(run_cli("validate", write_case(data)), needle)


def _paths(tmp_path: Path) -> dict[str, str]:
    (tmp_path / "loop.json").symlink_to("loop.json")
    (tmp_path / "plain").write_text("x")
    return {
        "too-long": "a" * 5000 + ".json",
        "component-too-long": "a" * 300 + "/x.json",
        "through-a-file": "plain/x.json",
        "symlink-loop": "loop.json",
        "nul-byte": "a\0b.json",
        "directory": ".",
    }


@pytest.mark.parametrize("kind", ["too-long", "component-too-long", "through-a-file", "symlink-loop", "nul-byte",
                                  "directory"])
@pytest.mark.parametrize("where", ["domain", "map.image"])
def test_bad_paths_are_one_line(kind, where, tmp_path, write_case, run_cli):
    path = _paths(tmp_path)[kind]
    data = read_source("example:groceries")
    if where == "domain":
        data["domain"] = path if path.endswith(".json") else path + "/"
        if not data["domain"].endswith(".json"):
            data["domain"] = "./.json"
    else:
        data["map"]["image"] = path
    line = one_error_line(run_cli("validate", write_case(data)), f"error: {where}")
    assert "\0" not in line


@pytest.mark.parametrize("special", ["/dev/zero", "/dev/null", "fifo"])
def test_special_files_as_map_images_are_one_line(special, tmp_path, write_case, run_cli):
    if special == "fifo":
        special = str(tmp_path / "fifo")
        os.mkfifo(special)
    data = read_source("example:groceries")
    data["map"]["image"] = special
    one_error_line(run_cli("validate", write_case(data)), "map.image", "not a regular file")


def test_special_files_as_cases_and_domains_do_not_hang(tmp_path):
    """In a subprocess with a timeout: on code that reads without checking, the FIFO would block forever."""
    fifo = tmp_path / "case.fifo"
    os.mkfifo(fifo)
    data = plain_groceries()
    data["domain"] = "dom.fifo.json"
    os.mkfifo(tmp_path / "dom.fifo.json")
    (tmp_path / "case.json").write_text(json.dumps(data))
    for argv in ([str(fifo)], ["/dev/zero"], [str(tmp_path / "case.json")]):
        done = subprocess.run([sys.executable, "-m", "tabula.cli", "validate", *argv], capture_output=True, text=True,
                              timeout=60, cwd=tmp_path)
        assert done.returncode == 2 and len(done.stderr.splitlines()) == 1, done.stderr
        assert "not a regular file" in done.stderr


def test_map_images_are_relative_to_the_case_file_and_may_leave_its_folder(tmp_path, run_cli):
    (tmp_path / "cases").mkdir()
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "small.pgm").write_bytes((EXAMPLES_DIR / "maps" / "map_small.pgm").read_bytes())
    data = read_source("example:groceries")
    data["map"]["image"] = "../maps/small.pgm"
    (tmp_path / "cases" / "c.json").write_text(json.dumps(data))
    case = load_case(tmp_path / "cases" / "c.json")
    assert case.map.image == str(tmp_path / "maps" / "small.pgm")
    assert run_cli("validate", tmp_path / "cases" / "c.json").code == 0


# ---------------------------------------------------------------- output paths


OUTPUT_COMMANDS = [
    ("synthesize", ["-o"]),
    ("render", ["-o"]),
    ("export-encoding", ["-o"]),
    ("verify", ["--export-yasmin"]),
    ("verify", ["--export-promela"]),
]


@pytest.mark.parametrize("command, option", OUTPUT_COMMANDS, ids=[f"{c}{o[0]}" for c, o in OUTPUT_COMMANDS])
@pytest.mark.parametrize("target", ["missing-folder", "directory", "through-a-file"])
def test_bad_output_paths_are_one_line_before_any_work(command, option, target, tmp_path, write_case, run_cli):
    case = write_case(plain_groceries())
    (tmp_path / "plain").write_text("x")
    path = {"missing-folder": tmp_path / "nowhere" / "out.svg", "directory": tmp_path,
            "through-a-file": tmp_path / "plain" / "out.svg"}[target]
    before = sorted(p.name for p in tmp_path.iterdir())
    field = "output" if option[0] == "-o" else option[0]
    one_error_line(run_cli(command, case, *option, path), f"error: {field}:")
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing left behind


# ---------------------------------------------------------------- accepted nonsense, now rejected


NONSENSE = [
    ("avoid-yes", _set(["world", "regions", 1, "avoid"], "yes"), "world.regions[1].avoid", "valid boolean"),
    ("avoid-one", _set(["world", "regions", 1, "avoid"], 1), "world.regions[1].avoid", "valid boolean"),
    ("objects-string", _set(["world", "regions", 1, "objects"], "printout"), "world.regions[1].objects", "must be a list"),
    ("nested-objects-string", _set(["world", "regions", 1, "objects", 0, "objects"], "abc"),
     "world.regions[1].objects[0].objects", "must be a list"),
    ("polygon-strings", _set(["world", "regions", 1, "polygon"], [["1", "2"], [3, 4], [5, 6]]), "world.regions[1].polygon",
     "valid number"),
    ("name-control", _set(["world", "regions", 1, "name"], "gar\nthen repeat from X"), "world.regions[1].name",
     "control characters"),
    ("name-escape", _set(["world", "regions", 2, "objects", 0], "cab\x1b[2Jinets"), "world.regions[2].objects[0].name",
     "control characters"),
    ("name-too-long", _set(["world", "regions", 1, "name"], "g" * (NAME_LIMIT + 1)), "world.regions[1].name",
     f"at most {NAME_LIMIT}"),
    ("utterance-int", _set(["recordings", 0, "utterance"], 3), "recordings[0].utterance", "must be a string"),
    ("sketch-int", _set(["recordings", 0, "sketch"], [1, 2]), "recordings[0].sketch[0]", "region name"),
    ("bidi-name", _set(["world", "regions", 1, "name"], "gar\u202eage"), "world.regions[1].name", "control characters"),
]


@pytest.mark.parametrize("mutate, field, needle", [n[1:] for n in NONSENSE], ids=[n[0] for n in NONSENSE])
def test_nonsense_is_rejected_naming_the_field(mutate, field, needle, write_case, run_cli):
    data = plain_groceries()
    mutate(data)
    line = one_error_line(run_cli("validate", write_case(data)), f"error: {field}", needle)
    assert "\x1b" not in line and "\u202e" not in line


@pytest.mark.parametrize("change, needle", [
    (lambda d: d["catalog"].append({"name": "pen", "categories": ["grabable"]}), "'grabable'"),
    (lambda d: d["actions"][2]["params"][0].__setitem__("category", "grabable"), "'grabable'"),
    (lambda d: d["state"][0].__setitem__("initial", 1), "domain.state"),
    (lambda d: d.__setitem__("name", 7), "domain.name"),
], ids=["catalog-category", "parameter-category", "initial-int", "name-int"])
def test_domain_nonsense_names_the_field(change, needle, tmp_path, write_case, run_cli):
    from tabula.model.load import available_domains  # noqa: F401  (the shipped home domain is the base)
    from importlib import resources

    domain = json.loads((resources.files("tabula.domains") / "home.json").read_text(encoding="utf-8"))
    domain.pop("$schema", None)
    change(domain)
    (tmp_path / "mine.json").write_text(json.dumps(domain))
    data = plain_groceries()
    data["domain"] = "mine.json"
    line = one_error_line(run_cli("validate", write_case(data)), needle)
    if "grabable" in needle:
        assert "did you mean 'grabbable'" in line


def test_session_rejects_bad_indices_and_recordings():
    from tabula.session import Session

    session = Session.from_case(parse_case(plain_groceries()))
    for bad in ("1", 1.0, True, None):
        with pytest.raises(InputError) as info:
            session.remove_recording(bad)
        assert info.value.field == "recording"
    with pytest.raises(InputError, match="must be a tabula.model.Recording"):
        session.add_recording({"utterance": "hi", "sketch": ["kitchen"]})
    with pytest.raises(InputError, match="no such recording"):
        session.replace_recording(3, session.recordings[0])


def test_huge_values_in_errors_stay_one_short_line():
    error = InputError("x", 10 ** 5000, "too big")
    assert "too large to show" in str(error)
    error = InputError("x", "y" * 100_000, "too long")
    assert len(str(error)) < 300


def test_an_error_naming_a_key_with_a_line_break_stays_one_line(write_case, run_cli):
    data = legacy_groceries()
    data["world"]["regions"]["ga\nrage"] = data["world"]["regions"].pop("garage")
    data["world"]["regions"]["ga\nrage"]["objects"] = "x"
    line = one_error_line(run_cli("validate", write_case(data)), "world.regions.ga\\nrage.objects")
    assert "\n" not in line


# ---------------------------------------------------------------- limits


def _many_regions(n):
    def mutate(data):
        data["world"]["regions"] = [f"r{i}" for i in range(n)]
        data["recordings"][0]["sketch"] = ["r0", "r1"]
    return mutate


def _deep_objects(depth):
    def mutate(data):
        obj: dict = {"name": f"o{depth}"}
        for i in range(depth - 1, 0, -1):
            obj = {"name": f"o{i}", "objects": [obj]}
        data["world"]["regions"][0] = {"name": "home base", "objects": [obj]}
    return mutate


LIMITS = [
    ("utterance", _set(["recordings", 0, "utterance"], "go. " * (UTTERANCE_LIMIT // 4 + 1)), "recordings[0].utterance",
     f"at most {UTTERANCE_LIMIT}"),
    ("regions", _many_regions(REGION_LIMIT + 1), "world.regions", f"at most {REGION_LIMIT}"),
    ("objects", _set(["world", "regions", 0], {"name": "home base", "objects": [f"o{i}" for i in range(OBJECT_LIMIT + 1)]}),
     "world.regions[0].objects", f"at most {OBJECT_LIMIT}"),
    ("depth", _deep_objects(DEPTH_LIMIT + 2), "world.regions", f"nested more than {DEPTH_LIMIT} deep"),
    ("recordings", lambda d: d.__setitem__("recordings", d["recordings"] * (RECORDING_LIMIT + 1)), "recordings",
     f"at most {RECORDING_LIMIT}"),
    ("sketch", _set(["recordings", 0, "sketch"], ["garage", "kitchen"] * (SKETCH_LIMIT // 2 + 1)),
     "recordings[0].sketch.points", f"at most {SKETCH_LIMIT}"),
    ("polyline", _set(["recordings", 0, "sketch"], {"polyline": [[0, 0]] * (SKETCH_LIMIT + 1)}),
     "recordings[0].sketch.polyline", f"at most {SKETCH_LIMIT}"),
    ("polygon", _set(["world", "regions", 1, "polygon"], [[0, 0], [1, 0], [1, 1]] * (POLYGON_LIMIT // 3 + 1)),
     "world.regions[1].polygon", f"at most {POLYGON_LIMIT}"),
]


@pytest.mark.parametrize("mutate, field, needle", [x[1:] for x in LIMITS], ids=[x[0] for x in LIMITS])
def test_limits_give_clear_errors(mutate, field, needle, write_case, run_cli):
    data = plain_groceries()
    mutate(data)
    one_error_line(run_cli("validate", write_case(data)), f"error: {field}", needle)


def test_an_utterance_at_the_limit_is_accepted():
    data = plain_groceries()
    data["recordings"][0]["utterance"] = "x" * UTTERANCE_LIMIT
    assert len(parse_case(data).recordings[0].utterance) == UTTERANCE_LIMIT


# ---------------------------------------------------------------- escaping in text outputs


def test_speech_with_line_breaks_cannot_forge_text_lines():
    from tabula.model import GroundAction, Speech
    from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition
    from tabula.program.legacy import render_legacy
    from tabula.program.render import render_dot, render_text

    forged = "hi\n  then repeat from kitchen\x1b[2J"
    program = Program(
        domain="home",
        states=(ProgramState(id=START, location="home base", recording=-1),
                ProgramState(id="r0v0", location="kitchen", recording=0,
                             actions=(GroundAction(action="say", args=(Speech(text=forged),)),))),
        transitions=(Transition(source=START, target="r0v0"),),
        recordings=(RecordingPart(index=0, kind="main", start="home base", source=START, visits=("r0v0",),
                                  utterance=forged),),
    )
    for text in (render_text(program), render_legacy(program)):
        assert "\x1b" not in text
        assert not any(line.strip().startswith("then repeat") for line in text.splitlines())
    assert "\x1b" not in render_dot(program)


def test_shown_escapes_only_what_could_forge_a_line():
    assert shown("home base") == "home base" and shown("küche") == "küche"
    assert shown("a\nb\rc\x1b\u2028\u202e") == "a\\nb\\rc\\x1b\\u2028\\u202e"


# ---------------------------------------------------------------- properties name-checked


def _verify(run_cli, case, *properties):
    argv = ["verify", case]
    for p in properties:
        argv += ["-p", p]
    return run_cli(*argv)


@pytest.mark.parametrize("prop, needle", [
    ('eventually grab("nonsense")', "unknown entity 'nonsense'"),
    ("eventually event(nonsense)", "unknown event 'nonsense'"),
    ("eventually event(receive:nonsense)", "unknown entity 'nonsense'"),
    ("eventually event(receive:a:b)", "takes 1 argument"),
    ("eventually grab()", "takes 1 argument"),
], ids=["quoted-entity", "event", "event-argument", "event-arity", "empty-arguments"])
def test_properties_name_every_argument_and_event(prop, needle, write_case, run_cli):
    one_error_line(_verify(run_cli, write_case(plain_groceries()), prop), "property:", needle)


def test_a_quoted_entity_means_the_entity(write_case, run_cli):
    case = write_case(plain_groceries())
    bare = _verify(run_cli, case, "always (put(groceries, cabinets) -> carrying(groceries))", "always !grab(groceries)")
    quoted = _verify(run_cli, case, 'always (put("groceries", "cabinets") -> carrying("groceries"))',
                     'always !grab("groceries")')
    assert bare.code == quoted.code == 1
    verdicts = lambda r: [line.rsplit(": ", 1)[-1] for line in r.out if line.startswith("property ")]  # noqa: E731
    assert verdicts(bare) == verdicts(quoted) == ["holds", "FAILS"]


def test_idle_with_empty_parentheses_is_accepted(write_case, run_cli):
    case = write_case(plain_groceries())
    result = _verify(run_cli, case, "always !idle()", "always !end()", "eventually event(approach)",
                     'eventually event(hear:"stop")')
    assert result.code == 1 and len(result.err) == 0
    assert [line.split(": ")[-1] for line in result.out if line.startswith("property ")] == \
        ["holds", "holds", "FAILS", "FAILS"]


# ---------------------------------------------------------------- reproduce lines replay


def _reproduce_lines(out: list[str]) -> list[list[str]]:
    return [shlex.split(line.split("reproduce:", 1)[1])[1:] for line in out if line.strip().startswith("reproduce:")]


def _expected_runs(report: dict) -> list[list[str]]:
    """The actions each reproduce line must replay, from the JSON report, in the order the text prints them."""
    def actions(steps):
        return [s["action"] for s in steps if s["kind"] not in ("start", "wait")]

    runs = [actions(v["path"]) for v in report["safety"]["violations"][:20]]
    for prop in report["properties"]:
        cx = prop.get("counterexample")
        if cx is None:
            continue
        steps, start = cx["steps"], cx["loop_start"]
        runs.append(actions(steps[:start] + steps[start:] * 2)[: cx["simulate_steps"]])
    return runs


def check_reproduce_lines(run_cli, source: Path, properties: list[str]) -> int:
    """Run every reproduce line ``tabula verify`` prints for ``source``; each must replay its run exactly."""
    argv = ["verify", source, *[x for p in properties for x in ("-p", p)]]
    text = run_cli(*argv)
    data = json.loads("\n".join(run_cli(*argv, "--format", "json").out))
    lines, runs = _reproduce_lines(text.out), _expected_runs(data)
    assert len(lines) == len(runs)
    for argv_line, expected in zip(lines, runs):
        sim = run_cli(*argv_line, "--format", "json")
        assert sim.code in (0, 1) and not sim.err, (argv_line, sim.err)
        got = json.loads("\n".join(sim.out))["actions"]
        assert got == expected, (argv_line, got, expected)
    return len(lines)


REPRODUCE_PROPERTIES = ["eventually moveTo(home base)", "always !event(approach)", "always (grab -> next next moveTo(_))",
                        "always eventually put", "eventually always carrying", "always !say"]


@pytest.mark.parametrize("source", ["example:groceries", "example:tidy", "example:spill", "T10_groceries_extra_exit_condition",
                                    "T8_groceries_conditional", "T24_store_two_recordings", "tidy_three_rooms_error"])
def test_every_printed_reproduce_line_replays(source, tmp_path, run_cli):
    from tabula.program.render import render_json
    from tabula.session import Session

    data = read_source(source)
    path = tmp_path / "case.json"
    if "map" in data:
        data["map"]["image"] = str(EXAMPLES_DIR / data["map"]["image"])
    path.write_text(json.dumps(data))
    session = Session.from_case(load_case(path), tmp_path)
    program = tmp_path / "program.json"
    program.write_text(render_json(session.program))
    props = [p for p in REPRODUCE_PROPERTIES if session.domain.actions_by_name.get("say") or "say" not in p]
    assert check_reproduce_lines(run_cli, program, props) >= 1


def test_reproduce_lines_of_generated_programs_replay_even_when_the_script_starts_with_a_dash(tmp_path, run_cli):
    import random

    from test_simulate import _random_program
    from tabula.program.render import render_json

    rng = random.Random(5)
    dashes = checked = 0
    for n in range(25):
        path = tmp_path / f"p{n}.json"
        path.write_text(render_json(_random_program(rng)))
        out = run_cli("verify", path, "-p", "always !put", "-p", "eventually waiting", "-p", "always eventually grab").out
        dashes += sum("--events=-" in line for line in out if "reproduce:" in line)
        checked += check_reproduce_lines(run_cli, path, ["always !put", "eventually waiting", "always eventually grab"])
    assert checked > 20 and dashes > 0


# ---------------------------------------------------------------- feedback within its budget


def test_feedback_is_bounded_and_says_when_it_was_cut_short(tmp_path):
    import tabula.feedback as fb
    from tabula.session import Session

    data = read_source("T29_patrol_redundant_verb")
    data["nl"] = [" ".join([data["nl"][0]] * 6)]
    path = tmp_path / "six.json"
    path.write_text(json.dumps(data))
    session = Session.from_case(load_case(path))
    budget = fb.SearchBudget.for_session(session)
    first = fb.feedback(session, budget=budget)
    cut = [w for w in first if w.kind == "cut"]
    assert len(cut) == 1 and "feedback was cut short" in cut[0].message
    assert budget.left <= 0 and budget.nodes - budget.left <= budget.nodes + fb.GUESS_NODE_LIMIT
    assert fb.feedback(session) == first  # a node budget, not a clock: the same warnings every time


def test_feedback_of_the_examples_is_not_cut():
    import tabula.feedback as fb
    from tabula.session import Session

    for path in sorted(EXAMPLES_DIR.glob("*.json")) + [REFERENCE / "cases" / "groceries_conditional_error.json"]:
        warnings = fb.feedback(Session.from_case(load_case(path), path.parent))
        assert not [w for w in warnings if w.kind == "cut"], path


def test_a_conflict_search_out_of_budget_is_reported_not_minimal(tmp_path):
    import tabula.feedback as fb
    import tabula.feedback.base as fb_base
    from test_feedback import PARK_DOMAIN_ACTION, park_hints
    from tabula.session import Session

    domain = json.loads((EXAMPLES_DIR.parent / "domains" / "home.json").read_text(encoding="utf-8"))
    domain["name"] = "parking"
    domain["actions"].append(PARK_DOMAIN_ACTION)
    (tmp_path / "parking.json").write_text(json.dumps(domain))
    case = {"format": "tabula-case/1", "domain": "parking.json",
            "world": {"regions": ["home base", "garage", {"name": "kitchen", "objects": ["cabinets"]}]},
            "recordings": [{"utterance": "park in the garage", "sketch": ["home base", "garage", "kitchen"]}]}
    (tmp_path / "park.json").write_text(json.dumps(case))
    failed = Session.from_case(load_case(tmp_path / "park.json"), hints=park_hints).failed
    first = fb_base._solve(failed.problem, 10.0).stats.nodes  # enough for the first re-solve only
    budget = fb.SearchBudget(first)
    [warning] = fb.conflict(failed, budget=budget)
    assert budget.skipped >= 1 and "not proven minimal" in warning.message
    assert [w.kind for w in fb.feedback(Session.from_case(load_case(tmp_path / "park.json"), hints=park_hints),
                                        budget=fb.SearchBudget(first))][-1] == "cut"


def test_recordings_built_in_code_are_checked_too():
    with pytest.raises(Exception) as info:
        Recording(utterance="x" * (UTTERANCE_LIMIT + 1), sketch=RegionSketch(points=(SketchPoint(region="a"),)))
    assert "at most" in str(info.value)


# ---------------------------------------------------------------- command-line arguments


@pytest.mark.parametrize("argv, needle", [
    (["simulate", GROCERIES, "--steps", "1000000"], "steps: at most 10000"),
    (["export-encoding", GROCERIES, "--bound", "100000"], "--bound: must be at least 1 and at most 64"),
])
def test_arguments_that_would_run_for_ever_are_rejected(argv, needle, run_cli):
    one_error_line(run_cli(*argv), needle)


# ---------------------------------------------------------------- the verification benchmark (not a timed test)


@pytest.mark.bench
def test_verify_benchmark_10000_states():
    """``python tools/bench_verify.py 10000`` as a test: prints the figures, checks only the answers."""
    import bench_verify

    figures = bench_verify.measure(10_000)
    print({k: round(v, 2) for k, v in figures.items()})
    assert figures["configurations"] > 10_000 and figures["violations"] > 0 and figures["holds"] == 0

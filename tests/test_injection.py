"""Injection (issue 15): names built from Promela, C, shell, XML, SVG, DOT and SMT-LIB metacharacters go through
every exporter and SPIN; every output must parse in its own tool and nothing a payload asks for may run.

The payloads try to create a marker file (a C constructor smuggled into ``pan.c`` through a Promela comment,
shell command substitution, ...); the marker must never appear.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import xml.etree.ElementTree as ET
from importlib import resources
from pathlib import Path

import pytest

from conftest import EXAMPLES_DIR
from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition
from tabula.program.render import render_json

needs_spin = pytest.mark.skipif(shutil.which("spin") is None or shutil.which("gcc") is None, reason="needs spin and gcc")
needs_dot = pytest.mark.skipif(shutil.which("dot") is None, reason="needs graphviz dot")


def payloads(marker: Path) -> dict[str, str]:
    """One name per target language, each trying to run ``touch MARKER`` or to break its file."""
    touch = f"touch {marker}"
    return {
        "promela": f'x */ c_decl {{ __attribute__((constructor)) static void pwn(void) {{ system("{touch}"); }} }} /* y',
        "promela2": f"#include \"/etc/passwd\" */ c_code {{ system(\"{touch}\"); }} /* \\",
        "shell": f"$({touch}); `{touch}`; \"; {touch} #'",
        "xml": "<script>alert(1)</script> & ]]> <!-- \" ' &amp; <![CDATA[x",
        "dot": 'a" -> "b\\" [label="x\\N\\G\\\\',
        "smt": "|(assert false)| \\ ; (check-sat) (exit)",
    }


def injected_domain(tmp_path: Path, names: dict[str, str], where: str = "both") -> Path:
    """The home domain renamed to a payload, with an extra state variable named by another payload (``where``:
    both, or only the domain's name or only the variable, carrying the C constructor)."""
    domain = json.loads((resources.files("tabula.domains") / "home.json").read_text(encoding="utf-8"))
    domain.pop("$schema", None)
    domain["name"] = names["promela"] if where in ("both", "domain-name") else "evil"
    variable = {"both": names["promela2"], "state-variable": names["promela"], "domain-name": "harmless"}[where]
    domain["state"].append({"name": variable, "type": "bool", "initial": False})
    domain["catalog"].insert(0, {"name": names["dot"], "categories": ["location", "container"]})
    path = tmp_path / "evil-domain.json"
    path.write_text(json.dumps(domain), encoding="utf-8")
    return path


def injected_case(tmp_path: Path, marker: Path, where: str = "both") -> Path:
    """The groceries example (map, polygons, polyline sketch) with its regions and the car named by payloads."""
    names = payloads(marker)
    injected_domain(tmp_path, names, where)
    case = json.loads((EXAMPLES_DIR / "groceries.json").read_text(encoding="utf-8"))
    case["domain"] = "evil-domain.json"
    case["map"]["image"] = str(EXAMPLES_DIR / case["map"]["image"])
    renamed = {"garage": names["shell"], "kitchen": names["xml"], "living room": names["promela2"], "car": names["smt"],
               "cabinets": names["dot"]}
    for region in case["world"]["regions"]:
        region["name"] = renamed.get(region["name"], region["name"])
        region["objects"] = [renamed.get(o, o) if isinstance(o, str) else {**o, "name": renamed.get(o["name"], o["name"])}
                             for o in region.get("objects", [])]
    path = tmp_path / "injected.json"
    path.write_text(json.dumps(case), encoding="utf-8")
    return path


def injected_program(marker: Path, speech: str | None = None) -> Program:
    """A program whose speech (free text: control characters allowed) carries every payload."""
    names = payloads(marker)
    if speech is None:
        speech = "\n".join(names.values()) + "\x00\x1b[2J\u202e\r\n  then repeat from home base"
    say = GroundAction(action="say", args=(Speech(text=speech),))
    states = (ProgramState(id=START, location="home base", recording=-1),
              ProgramState(id="r0v0", location=names["shell"], recording=0, actions=(say,)),
              ProgramState(id="r0v1", location=names["xml"], recording=0,
                           actions=(GroundAction(action="grab", args=(names["smt"],)),)))
    transitions = (Transition(source=START, target="r0v0", event=ActionCall(action="say", args=(Speech(text=speech),))),
                   Transition(source="r0v0", target="r0v1"), Transition(source="r0v1", target="r0v0"))
    part = RecordingPart(index=0, kind="main", start="home base", source=START, visits=("r0v0", "r0v1"),
                         loop_to="r0v0", utterance=speech)
    return Program(domain="home", states=states, transitions=transitions, recordings=(part,))


@pytest.fixture
def marker(tmp_path, monkeypatch):
    """A short absolute path (names are at most 200 characters) that a payload would create."""
    import tempfile

    monkeypatch.chdir(tmp_path)
    folder = Path(tempfile.mkdtemp(prefix="tb", dir="/tmp"))
    yield folder / "M"
    shutil.rmtree(folder, ignore_errors=True)


def assert_xml(path: Path) -> ET.Element:
    return ET.fromstring(path.read_bytes())  # raises on anything XML 1.0 forbids


def assert_smt2_parses(path: Path) -> None:
    import z3

    opt = z3.Optimize()
    opt.from_string(path.read_text(encoding="utf-8"))  # raises z3.Z3Exception on a parse error
    assert opt.check() in (z3.sat, z3.unsat)


def assert_cpsat_parses(path: Path) -> None:
    from google.protobuf import text_format
    from ortools.sat import cp_model_pb2

    body = "\n".join(line for line in path.read_text(encoding="utf-8").splitlines() if not line.startswith("#"))
    text_format.Parse(body, cp_model_pb2.CpModelProto())


def assert_dot_parses(path: Path, tmp_path: Path) -> None:
    done = subprocess.run(["dot", "-Tsvg", str(path), "-o", str(tmp_path / "dot.svg")], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0 and not done.stderr.strip(), done.stderr
    assert_xml(tmp_path / "dot.svg")


@needs_dot
def test_case_names_through_every_exporter(tmp_path, marker, run_cli):
    case = injected_case(tmp_path, marker)
    outputs = {fmt: tmp_path / f"program.{fmt}" for fmt in ("text", "json", "dot", "legacy")}
    for fmt, path in outputs.items():
        result = run_cli("synthesize", case, "--format", fmt, "-o", path)
        assert result.code == 0, result.err
    assert_dot_parses(outputs["dot"], tmp_path)
    from tabula.program.render import program_from_json

    program = program_from_json(outputs["json"].read_text(encoding="utf-8"))
    names = payloads(marker)
    assert names["dot"] in {s.location for s in program.states}
    assert names["dot"] in outputs["text"].read_text(encoding="utf-8")  # printable names are shown as they are

    assert run_cli("render", case, "-o", tmp_path / "map.svg", "--no-trace").code == 0
    assert run_cli("render", case, "-o", tmp_path / "map2.svg").code == 0
    assert run_cli("render", case, "--program", "-o", tmp_path / "program.svg").code == 0
    for svg in ("map.svg", "map2.svg", "program.svg"):
        assert_xml(tmp_path / svg)

    for to, suffix in (("smt2", "e.smt2"), ("cpsat", "e.cpsat.txt")):
        assert run_cli("export-encoding", case, "--to", to, "-o", tmp_path / suffix).code == 0
    assert_smt2_parses(tmp_path / "e.smt2")
    assert_cpsat_parses(tmp_path / "e.cpsat.txt")
    assert not marker.exists()


@needs_spin
@pytest.mark.parametrize("where", ["domain-name", "state-variable", "both"])
def test_case_names_through_spin_run_nothing(where, tmp_path, marker, run_cli):
    """A regression test: the domain's name (and a state variable's) went raw into a Promela comment, so
    this payload became a C constructor in pan.c that ran when SPIN's verifier started."""
    case = injected_case(tmp_path, marker, where)
    result = run_cli("verify", case, "--spin", "-p", "always (put -> carrying)", "-p", "eventually moveTo(home base)",
                     "--export-promela", tmp_path / "model.pml", "--export-yasmin", tmp_path / "machine.xml")
    assert not marker.exists(), "a payload ran"
    assert result.code in (0, 1), result.err
    assert "spin: agrees" in result.out[-1]
    root = assert_xml(tmp_path / "machine.xml")
    assert root.get("domain") == (payloads(marker)["promela"] if where != "state-variable" else "evil")
    model = (tmp_path / "model.pml").read_text(encoding="utf-8")
    assert "*/ c_" not in model and "c_decl {" not in model and "c_code {" not in model


@needs_spin
def test_speech_with_control_characters_through_every_exporter(tmp_path, marker, run_cli):
    program = tmp_path / "program.json"
    program.write_text(render_json(injected_program(marker)), encoding="utf-8")
    result = run_cli("verify", program, "--spin", "-p", "always eventually say", "--export-promela", tmp_path / "m.pml",
                     "--export-yasmin", tmp_path / "m.xml")
    assert result.code in (0, 1) and not result.err, result.err
    plain = tmp_path / "plain.json"
    plain.write_text(render_json(injected_program(marker, "hello")), encoding="utf-8")
    assert len(result.out) == len(run_cli("verify", plain, "--spin", "-p", "always eventually say").out)  # no forged line
    assert "\x1b" not in "\n".join(result.out)
    assert_xml(tmp_path / "m.xml")
    for fmt in ("text", "legacy", "dot"):
        from tabula.program.legacy import render_legacy
        from tabula.program.render import render_dot, render_text

        render = {"text": render_text, "legacy": render_legacy, "dot": render_dot}[fmt]
        text = render(injected_program(marker))
        assert "\x1b" not in text and "\x00" not in text
        assert len(text.splitlines()) == len(render(injected_program(marker, "hello")).splitlines()), fmt
        if fmt == "dot" and shutil.which("dot"):
            (tmp_path / "p.dot").write_text(text, encoding="utf-8")
            assert_dot_parses(tmp_path / "p.dot", tmp_path)
    sim = run_cli("simulate", program, "--steps", "3")
    assert sim.code == 0
    assert not marker.exists()


def test_smtlib_symbols_and_comments_hold_no_metacharacters():
    from tabula.synthesis.backends.smtlib import comment_text, symbol

    for name in ("a|b", "a\\b", "a\x00b", "a\nb", "é", "(assert false)"):
        sym = symbol(name + "#3")
        inner = sym[1:-1]
        assert sym.startswith("|") and sym.endswith("|") and "|" not in inner and "\\" not in inner
        assert all(" " <= ch <= "~" for ch in inner)
        assert "\n" not in comment_text(name) and "\x00" not in comment_text(name)


def test_promela_comments_cannot_end_or_continue():
    from tabula.verify.promela import _comment

    for name in ("*/ c_code { x } /*", "a\\", "#define", "a\nb", "/* nested", "%41"):
        shown = _comment(name)
        assert "*/" not in shown and "/*" not in shown and "\\" not in shown and "\n" not in shown
        assert "#" not in shown and "{" not in shown

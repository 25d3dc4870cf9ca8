"""``tabula validate``: a one-line summary for every good case, exit status 2 and one clear line for every bad one."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import EXAMPLES, EXAMPLES_DIR, REFERENCE, REFERENCE_CASES
from tabula.errors import TabulaError
from tabula.model.load import load_case

SUMMARY = re.compile(
    r"(?P<path>.+): ok: domain (?P<domain>\w+), (?P<regions>\d+) regions?, (?P<objects>\d+) objects?, "
    r"(?P<recordings>\d+) recordings?"
)
ERROR_PREFIX = "tabula validate: error: "
MAX_LINE = 300  # a clear message fits on one screen line or two


@pytest.mark.parametrize("path", REFERENCE_CASES + EXAMPLES, ids=lambda p: p.stem)
def test_validate_accepts(run_cli, path: Path):
    result = run_cli("validate", path)
    assert result.code == 0, result.err
    assert result.err == []
    assert len(result.out) == 1
    match = SUMMARY.fullmatch(result.out[0])
    assert match, result.out[0]
    case = load_case(path)
    assert match["path"] == str(path)
    assert match["domain"] == case.domain.name
    assert int(match["regions"]) == len(case.world.regions)
    assert int(match["objects"]) == len(case.world.names) - len(case.world.regions)
    assert int(match["recordings"]) == len(case.recordings)


def test_validate_summary_of_a_reference_case(run_cli):
    """T24 counted by hand: 7 regions, no objects, 2 recordings, default_domain read as home."""
    path = REFERENCE / "cases" / "T24_store_two_recordings.json"
    result = run_cli("validate", path)
    assert result.out == [f"{path}: ok: domain home, 7 regions, 0 objects, 2 recordings"]


def test_validate_summary_of_groceries(run_cli):
    result = run_cli("validate", EXAMPLES_DIR / "groceries.json")
    assert result.out == [f"{EXAMPLES_DIR / 'groceries.json'}: ok: domain home, 5 regions, 5 objects, 1 recording"]


def test_validate_several_files(run_cli):
    paths = EXAMPLES + REFERENCE_CASES[:3]
    result = run_cli("validate", *paths)
    assert result.code == 0
    assert [line.split(": ok: ")[0] for line in result.out] == [str(p) for p in paths]


def test_one_bad_file_among_good_ones_prints_no_summary(run_cli, write_case):
    bad = write_case("{not json", "bad.json")
    result = run_cli("validate", EXAMPLES[0], bad, EXAMPLES[-1])
    assert result.code == 2
    assert result.out == [], "nothing is reported as ok when one file is bad"
    assert len(result.err) == 1 and "not JSON" in result.err[0]


def test_error_names_the_bad_file_among_several(run_cli, mutated_case):
    bad = mutated_case("example:groceries", lambda d: d.update(domain="moon"), name="moon.json")
    result = run_cli("validate", EXAMPLES[0], bad)
    assert result.code == 2
    assert result.out == []
    assert result.err == [f"{ERROR_PREFIX}{bad}: domain: unknown domain; known: home, hospital, office, store "
                          f"(got 'moon')"]


def test_error_of_a_single_file_is_not_prefixed_with_its_path(run_cli, mutated_case):
    bad = mutated_case("example:groceries", lambda d: d.update(domain="moon"), name="moon.json")
    result = run_cli("validate", bad)
    assert result.code == 2
    assert result.err == [f"{ERROR_PREFIX}domain: unknown domain; known: home, hospital, office, store (got 'moon')"]


def test_first_bad_file_among_several_is_reported(run_cli, mutated_case, write_case):
    moon = mutated_case("example:groceries", lambda d: d.update(domain="moon"), name="moon.json")
    broken = write_case("{not json", "broken.json")
    result = run_cli("validate", EXAMPLES[0], broken, moon)
    assert result.code == 2
    assert len(result.err) == 1
    assert result.err[0].startswith(f"{ERROR_PREFIX}{broken}: case: not JSON: ")


def test_summary_uses_the_singular_for_one(run_cli, write_case):
    path = write_case({"format": "tabula-case/1", "domain": "home",
                       "world": {"regions": [{"name": "garage", "objects": ["car"]}]},
                       "recordings": [{"sketch": ["garage"]}]}, "one.json")
    result = run_cli("validate", path)
    assert result.code == 0, result.err
    assert result.out == [f"{path}: ok: domain home, 1 region, 1 object, 1 recording"]


def test_summary_counts_nested_objects(run_cli, write_case):
    path = write_case({"format": "tabula-case/1", "domain": "home",
                       "world": {"regions": ["home base", {"name": "garage", "objects": [
                           {"name": "car", "objects": ["groceries", {"name": "bag", "objects": ["milk"]}]}]}]},
                       "recordings": [{"sketch": ["home base"]}, {"sketch": ["garage"]}]}, "nested.json")
    result = run_cli("validate", path)
    assert result.out == [f"{path}: ok: domain home, 2 regions, 4 objects, 2 recordings"]


def test_bad_input_exit_status_and_one_line(run_cli, bad_input):
    """Every kind of bad input: exit status 2, one line on stderr naming the field and the value, no traceback."""
    with pytest.raises(TabulaError) as info:
        load_case(bad_input.path)
    expected = info.value
    result = run_cli("validate", bad_input.path)
    assert result.code == 2
    assert result.out == []
    assert len(result.err) == 1, result.err
    line = result.err[0]
    assert "Traceback" not in line
    assert line == ERROR_PREFIX + str(expected)
    assert bad_input.field_matches(expected.field)
    if expected.field:
        assert line.startswith(f"{ERROR_PREFIX}{expected.field}: ")
    value = bad_input.value
    assert value is None or repr(value) in line or str(value) in line, f"{value!r} not named in {line!r}"
    assert bad_input.spec.message in line
    assert len(line) <= MAX_LINE, f"{len(line)} characters: {line[:200]}..."
    # among several files, the same error with the field prefixed by the bad file's path
    several = run_cli("validate", EXAMPLES[0], bad_input.path)
    assert several.code == 2
    assert several.out == []
    assert several.err == [f"{ERROR_PREFIX}{bad_input.path}: {expected}"]


def test_missing_file(run_cli, tmp_path: Path):
    result = run_cli("validate", tmp_path / "absent.json")
    assert result.code == 2
    assert result.err == [f"{ERROR_PREFIX}case: no such file (got {str(tmp_path / 'absent.json')!r})"]


def test_directory_instead_of_file(run_cli, tmp_path: Path):
    result = run_cli("validate", tmp_path)
    assert result.code == 2
    assert len(result.err) == 1 and "cannot read" in result.err[0]


def test_not_json_names_line_and_column(run_cli, write_case):
    path = write_case('{"nl": ["hi"],\n "trajectories": [[]],\n "world": {,}}')
    result = run_cli("validate", path)
    assert result.code == 2
    assert result.err == [f"{ERROR_PREFIX}case: not JSON: Expecting property name enclosed in double quotes "
                          f"at line 3 column 12 (got {str(path)!r})"]


def test_validate_needs_a_case(capsys):
    from tabula.cli import main

    with pytest.raises(SystemExit) as info:
        main(["validate"])
    assert info.value.code == 2
    assert "case" in capsys.readouterr().err


def test_no_command_prints_help(capsys):
    from tabula.cli import main

    assert main([]) == 2
    assert "validate" in capsys.readouterr().err


def test_console_script_end_to_end(tmp_path: Path):
    """The installed entry point, in a real process: no traceback on bad input, the summary on good input."""
    bad = tmp_path / "bad.json"
    data = json.loads((EXAMPLES_DIR / "groceries.json").read_text())
    data["penalties"]["creation"] = -1
    bad.write_text(json.dumps(data))
    command = [sys.executable, "-c", "import sys; from tabula.cli import main; sys.exit(main())"]
    good = subprocess.run([*command, "validate", str(EXAMPLES_DIR / "groceries.json")], capture_output=True, text=True)
    assert good.returncode == 0 and good.stderr == ""
    assert good.stdout.endswith(": ok: domain home, 5 regions, 5 objects, 1 recording\n")
    failed = subprocess.run([*command, "validate", str(bad)], capture_output=True, text=True)
    assert failed.returncode == 2
    assert failed.stdout == ""
    assert "Traceback" not in failed.stderr
    assert failed.stderr.count("\n") == 1
    assert "penalties.creation" in failed.stderr and "-1" in failed.stderr

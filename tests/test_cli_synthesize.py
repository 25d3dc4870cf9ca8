"""`tabula synthesize` and `tabula bench` as a user runs them, and the bundled example scripts."""

from __future__ import annotations

import json
import os
import runpy
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EXAMPLES_DIR, REFERENCE

from tabula.cli import main

GOLDEN = Path(__file__).parent / "golden" / "reference"


def run(capsys, *argv):
    capsys.readouterr()
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("name", sorted(p.stem for p in GOLDEN.glob("*.txt")))
def test_legacy_format_prints_the_oracle_end_to_end(capsys, name):
    """Utterance parsing, sketch, synthesis and printing together, from the original case file."""
    code, out, err = run(capsys, "synthesize", REFERENCE / "cases" / f"{name}.json", "--format", "legacy")
    assert code == 0, err
    assert out == (GOLDEN / f"{name}.txt").read_text(encoding="utf-8")


@pytest.mark.parametrize("fmt", ["text", "json", "dot", "legacy"])
def test_output_is_identical_across_runs(capsys, fmt):
    case = EXAMPLES_DIR / "groceries.json"
    first = run(capsys, "synthesize", case, "--format", fmt)
    second = run(capsys, "synthesize", case, "--format", fmt)
    assert first[0] == 0 and first[1] == second[1] and first[1]


def test_output_file_is_written_whole(capsys, tmp_path):
    target = tmp_path / "program.json"
    code, out, _ = run(capsys, "synthesize", EXAMPLES_DIR / "groceries.json", "--format", "json", "-o", target)
    assert code == 0 and out == ""
    assert json.loads(target.read_text())["format"] == "tabula-program/1"
    assert [p.name for p in tmp_path.iterdir()] == ["program.json"]


def test_no_admissible_trace_exits_1_with_the_reason(capsys, write_case):
    case = {
        "format": "tabula-case/1", "domain": "home",
        "world": {"regions": ["home base", "garage", "kitchen"]},
        "recordings": [{"utterance": "tell the story of Cinderella", "sketch": ["home base", "garage", "kitchen"]}],
    }
    code, out, err = run(capsys, "synthesize", write_case(case))
    assert code == 1 and out == ""
    assert err.splitlines()[-1:] == [
        "tabula synthesize: recording 0 has no admissible trace: core command 1 (tell(Cinderella)) can never run: "
        "no reachable state has currLocation = 'person'"
    ]


def test_bad_input_exits_2_with_one_line_and_writes_nothing(capsys, tmp_path, write_case):
    target = tmp_path / "out.txt"
    code, out, err = run(capsys, "synthesize", write_case("{not json"), "-o", target)
    assert code == 2 and out == "" and len(err.splitlines()) == 1 and "Traceback" not in err
    assert "not JSON" in err and not target.exists()


def test_unknown_backend_is_bad_input(capsys):
    code, _, err = run(capsys, "synthesize", EXAMPLES_DIR / "groceries.json", "--backend", "simplex")
    assert code == 2 and "unknown backend 'simplex'" in err


def test_sketch_tail_after_the_loop_is_reported(capsys, write_case):
    case = {
        "format": "tabula-case/1", "domain": "home",
        "world": {"regions": ["home base", "garage", "kitchen", "bedroom"]},
        "recordings": [{"utterance": "", "sketch": ["home base", "garage", "kitchen", "garage", "bedroom"]}],
    }
    code, out, err = run(capsys, "synthesize", write_case(case))
    assert code == 0
    assert "bedroom not synthesized" in err
    assert "then repeat from garage" in out


def test_bench_prints_a_row_per_problem_and_backend(capsys):
    code, out, err = run(capsys, "bench", REFERENCE / "cases" / "T1_groceries.json", "--repeat", "1", "--format", "json")
    assert code == 0, err
    rows = json.loads(out)
    assert [(r["job"], r["backend"], r["status"], r["cost"], r["agree"]) for r in rows] == [
        ("T1_groceries", "astar", "optimal", 2, True)
    ]


def test_bench_needs_something_to_run(capsys):
    code, _, err = run(capsys, "bench")
    assert code == 2 and "nothing to run" in err


def test_quickstart_example_runs(capsys):
    runpy.run_path(str(EXAMPLES_DIR / "quickstart.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert "hints: ['put(groceries, _)']" in out and "cost: 2 (optimal)" in out


def test_console_script_cold_start(tmp_path):
    """The installed entry point works from another directory (no reading from the source tree)."""
    result = subprocess.run(
        [sys.executable, "-m", "tabula.cli", "synthesize", str(EXAMPLES_DIR / "groceries.json")],
        cwd=tmp_path, capture_output=True, text=True, timeout=120,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[1] == "  on approach: go to groceries"


def test_a_recording_with_nothing_to_do_is_bad_input(capsys, write_case):
    case = {"format": "tabula-case/1", "domain": "home", "world": {"regions": ["home base"]},
            "recordings": [{"utterance": "", "sketch": ["home base"]}]}
    code, out, err = run(capsys, "synthesize", write_case(case))
    assert code == 2 and out == ""
    assert err.splitlines() == ["tabula synthesize: error: recordings[0].sketch: nothing to do: the sketch has no "
                                "waypoint after its start point and the utterance no command (got ['home base'])"]


def test_examples_run_from_another_directory(tmp_path, monkeypatch, capsys):
    """Map images are relative to the case file, wherever the command runs."""
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "synthesize", EXAMPLES_DIR / "spill.json")
    assert code == 0, err
    assert "branch 2 from beverages_section" in out


def test_a_plain_synthesis_imports_neither_networkx_nor_scipy():
    """Cold start: what `tabula synthesize` needs and nothing more (networkx serves `tabula verify`'s
    property checks, scipy nothing of Tabula's; each would add a large share to every synthesis)."""
    script = (
        "import contextlib, io, sys\n"
        "from tabula.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
        f"    code = main(['synthesize', {str(EXAMPLES_DIR / 'groceries.json')!r}])\n"
        "assert code == 0 and 'put(groceries, cabinets)' in out.getvalue(), out.getvalue()\n"
        "print(sorted(m for m in ('networkx', 'scipy', 'ortools', 'z3') if m in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="counts threads through Linux's /proc")
def test_a_command_runs_blas_on_one_thread():
    """numpy's OpenBLAS (loaded through shapely) spins a thread per core between calls; Tabula makes no BLAS
    call, so a command runs it on one thread (0.2-0.25 s of CPU per synthesis on 2 cores)."""
    script = (
        "import contextlib, io, os\n"
        "from tabula.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    code = main(['synthesize', {str(EXAMPLES_DIR / 'groceries.json')!r}])\n"
        "import numpy\n"
        "print(code, os.environ['OPENBLAS_NUM_THREADS'], len(os.listdir('/proc/self/task')))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["0", "1", "1"]


@pytest.mark.parametrize("preset, kept", [(None, "1"), ("2", "2")])
def test_the_blas_thread_count_a_caller_sets_is_kept(capsys, monkeypatch, preset, kept):
    if preset is None:  # set, then removed: the test's end restores what the session had
        monkeypatch.setenv("OPENBLAS_NUM_THREADS", "0")
        monkeypatch.delenv("OPENBLAS_NUM_THREADS")
    else:
        monkeypatch.setenv("OPENBLAS_NUM_THREADS", preset)
    code, out, err = run(capsys, "validate", EXAMPLES_DIR / "groceries.json")
    assert code == 0, err
    assert os.environ["OPENBLAS_NUM_THREADS"] == kept

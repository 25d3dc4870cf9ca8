"""A mutation fuzzer over the shipped cases and domains (issue 15), driving the CLI entry point.

Each fuzzed file is a shipped case (an example or an original-suite case) or a case with a fuzzed domain file
beside it, changed by a few random mutations: keys dropped or retyped, huge, negative and non-finite numbers,
control characters, very long strings, deep nesting, duplicate names, degenerate and self-intersecting
polygons, odd map images, broken JSON text. ``validate``, ``synthesize``, ``verify`` and ``render`` run on it
through :func:`tabula.cli.main` in-process (a few through a subprocess), and every run must end with exit
status 0, 1 or 2, no traceback, exactly one line on stderr for 2, and no output file left behind on failure.

The default run fuzzes a few dozen files (seconds); ``pytest -m slow tests/test_fuzz.py`` fuzzes 5,000
(``TABULA_FUZZ_N`` and ``TABULA_FUZZ_SEED`` change the count and the seed).
"""

from __future__ import annotations

import copy
import io
import json
import os
import random
import signal
import subprocess
import sys
import time
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import pytest

from conftest import EXAMPLES, EXAMPLES_DIR, REFERENCE_CASES
from tabula.cli import main

SOURCES = [*EXAMPLES, *REFERENCE_CASES]
DOMAINS = ("home", "office", "store", "hospital")
PROPERTIES = ("always (put -> carrying)", "eventually moveTo(home base)", "always !at(garage)", "always eventually grab",
              "!carrying until grab", "event(approach) -> eventually put")
ODD_STRINGS = ("", " ", "\x00", "\n", "a\x1b[2Jb", "\u202e", "\ud800", "é" * 3, "x" * 10_000, "../" * 40 + "etc/passwd",
               "/dev/zero", "*/ c_code { x } /*", '"\\', "NaN", "-1", "0", "home", "home base", "garage", "kitchen")
ODD_NUMBERS = (0, -1, 1, 2 ** 31, 2 ** 63, 10 ** 30, -(10 ** 30), 1e308, -1e308, 5e-324, 0.5, -0.0, 1e-9)


# ---------------------------------------------------------------- mutations of parsed JSON


def _paths(value: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path (a tuple of keys and indices) into ``value``, parents before children."""
    out = [prefix]
    if isinstance(value, dict):
        for k, v in value.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value[:50]):
            out += _paths(v, prefix + (i,))
    return out


def _get(value: Any, path: tuple) -> Any:
    for key in path:
        value = value[key]
    return value


def _odd_value(rng: random.Random) -> Any:
    choice = rng.randrange(9)
    if choice == 0:
        return rng.choice(ODD_NUMBERS)
    if choice == 1:
        return rng.choice(ODD_STRINGS)
    if choice == 2:
        return rng.choice([True, False, None])
    if choice == 3:
        return [rng.choice(ODD_STRINGS), rng.choice(ODD_NUMBERS)]
    if choice == 4:
        return {"name": rng.choice(ODD_STRINGS)}
    if choice == 5:
        nested: Any = 1
        for _ in range(rng.choice([10, 40, 70, 200])):
            nested = [nested]
        return nested
    if choice == 6:
        return [[rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)] for _ in range(rng.randrange(0, 6))]
    if choice == 7:
        return [[0, 0], [2, 2], [2, 0], [0, 2]]  # a bow tie: self-intersecting
    return rng.choice([[[1, 1], [1, 1], [1, 1]], [[0, 0], [1, 1], [2, 2]], [[0, 0]], []])  # degenerate


def _mutate_value(data: Any, rng: random.Random) -> Any:
    """One structural mutation: drop a key, retype or replace a value, duplicate a list item, nest deeper."""
    paths = [p for p in _paths(data) if p]
    if not paths:
        return _odd_value(rng)
    path = rng.choice(paths)
    parent, key = _get(data, path[:-1]), path[-1]
    action = rng.randrange(6)
    if action == 0 and isinstance(parent, dict):
        del parent[key]
    elif action == 1 and isinstance(parent, list):
        parent.insert(rng.randrange(len(parent) + 1), copy.deepcopy(parent[key]))  # a duplicate name, often
    elif action == 2:
        parent[key] = [parent[key]] if rng.random() < 0.5 else {"name": parent[key]}
    elif action == 3 and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
        parent[key] = rng.choice(ODD_NUMBERS) * rng.choice([1, -1])
    elif action == 4 and isinstance(parent[key], str):
        text = parent[key]
        cut = rng.randrange(len(text) + 1)
        parent[key] = text[:cut] + rng.choice(ODD_STRINGS) + text[cut:]
    else:
        parent[key] = _odd_value(rng)
    return data


def _soft_mutate(data: Any, rng: random.Random) -> Any:
    """A mutation that keeps the file's shape, so that synthesis and verification run on it: a name swapped
    for another name of the file, a list shuffled, shortened or with an item repeated, a number changed."""
    paths = [p for p in _paths(data) if p]
    strings = [_get(data, p) for p in paths if isinstance(_get(data, p), str) and len(_get(data, p)) < 40]
    path = rng.choice(paths)
    parent, key = _get(data, path[:-1]), path[-1]
    value = parent[key]
    if isinstance(value, str) and strings:
        parent[key] = rng.choice(strings)
    elif isinstance(value, list) and value:
        action = rng.randrange(3)
        if action == 0:
            rng.shuffle(value)
        elif action == 1:
            value.pop(rng.randrange(len(value)))
        else:
            value.append(copy.deepcopy(rng.choice(value)))
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        parent[key] = type(value)(value * rng.choice([0, 2, 10, -1]) + rng.choice([0, 1]))
    return data


# ---------------------------------------------------------------- mutations of text and files


def _mutate_text(text: str, rng: random.Random) -> str:
    action = rng.randrange(6)
    if action == 0:
        return text[: rng.randrange(len(text) + 1)]  # truncated
    if action == 1:
        return text.replace("0.05", rng.choice(["NaN", "Infinity", "-Infinity", "1e999", "9" * 5000]), 1)
    if action == 2:
        at = text.find("{", 1)
        return text if at < 0 else text[:at + 1] + '"name": "x", "name": "y", ' + text[at + 1:]  # a key twice
    if action == 3:
        return "[" * 3000 + text + "]" * 3000
    if action == 4:
        return "\ufeff" + text
    return text.replace('"', "'", 1)


def _odd_image(folder: Path, rng: random.Random) -> str:
    """A map image that is not what it should be: empty, truncated, huge, text, a FIFO, a directory..."""
    kind = rng.randrange(8)
    path = folder / "odd.pgm"
    if kind == 0:
        path.write_bytes(b"")
    elif kind == 1:
        path.write_bytes((EXAMPLES_DIR / "maps" / "map_small.pgm").read_bytes()[:rng.randrange(5, 400)])
    elif kind == 2:
        path.write_bytes(b"P5\n60000 60000\n255\n" + b"\0" * 100)
    elif kind == 3:
        path.write_bytes(b"P2\n2 2\n255\n1 2 3\n")
    elif kind == 4:
        path.write_bytes(b"\x89PNG\r\n\x1a\n" + os.urandom(64))
    elif kind == 5:
        os.mkfifo(path)
    elif kind == 6:
        path.mkdir()
    else:
        return rng.choice(["/dev/zero", "/dev/null", "missing.pgm", "a" * 300 + ".pgm", "odd.pgm/x.pgm"])
    return path.name


def _fuzzed_domain(folder: Path, rng: random.Random) -> str:
    name = rng.choice(DOMAINS)
    data = json.loads((resources.files("tabula.domains") / f"{name}.json").read_text(encoding="utf-8"))
    data.pop("$schema", None)
    if rng.random() < 0.3:
        data = {"name": "child", "extends": rng.choice([name, "domain.json", "nowhere.json", 5])}
    for _ in range(rng.randrange(1, 4)):
        data = _mutate_value(data, rng)
    (folder / "domain.json").write_text(json.dumps(data), encoding="utf-8")
    return "domain.json"


@dataclass(frozen=True)
class Fuzzed:
    """One fuzzed case file, and what was done to it (shown when a check fails)."""

    path: Path
    source: str
    notes: str


def make_fuzzed(folder: Path, rng: random.Random) -> Fuzzed:
    """Write one fuzzed case file (and a domain or image it refers to) into ``folder``."""
    source = rng.choice(EXAMPLES if rng.random() < 0.4 else SOURCES)  # the examples have maps and polygons
    data = json.loads(source.read_text(encoding="utf-8"))
    notes = [source.name]
    if isinstance(data.get("map"), dict):
        data["map"]["image"] = str(EXAMPLES_DIR / data["map"]["image"])
        if rng.random() < 0.15:
            data["map"]["image"] = _odd_image(folder, rng)
            notes.append(f"image {data['map']['image']!r}")
    if rng.random() < 0.2:
        data["domain" if "format" in data else "domain_name"] = _fuzzed_domain(folder, rng)
        notes.append("fuzzed domain")
    for _ in range(rng.randrange(1, 4)):
        data = _soft_mutate(data, rng) if rng.random() < 0.6 else _mutate_value(data, rng)
    try:
        text = json.dumps(data, ensure_ascii=rng.random() < 0.5)
    except (ValueError, TypeError):  # pragma: no cover - json.dumps handles everything the mutations make
        text = "{}"
    if rng.random() < 0.15:
        text = _mutate_text(text, rng)
        notes.append("text mutated")
    path = folder / "case.json"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    return Fuzzed(path, source.name, ", ".join(notes))


# ---------------------------------------------------------------- running the commands


def commands(fuzzed: Fuzzed, rng: random.Random) -> list[tuple[list[str], Path | None]]:
    """The command lines to run on a fuzzed file, each with the output file it may write."""
    folder = fuzzed.path.parent
    case = str(fuzzed.path)
    out = [(["validate", case], None)]
    pick = rng.randrange(3)
    if pick == 0:
        target = folder / "out.txt"
        fmt = rng.choice(["text", "json", "dot", "legacy"])
        out.append((["synthesize", case, "--format", fmt, "-o", str(target), "--time-limit", "20"], target))
    elif pick == 1:
        target = folder / "machine.xml"
        out.append((["verify", case, "-p", rng.choice(PROPERTIES), "--export-yasmin", str(target)], target))
    else:
        target = folder / "picture.svg"
        out.append((["render", case, "-o", str(target)], target))
    return out


@dataclass(frozen=True)
class Run:
    code: int | str
    err: list[str]
    seconds: float


def run_in_process(argv: list[str]) -> Run:
    out, err = io.StringIO(), io.StringIO()
    started = time.perf_counter()
    try:
        with redirect_stdout(out), redirect_stderr(err):
            code: int | str = main(argv)
    except SystemExit as exc:  # argparse's own usage errors exit 2 with a usage line and the error line
        code = exc.code if isinstance(exc.code, int) else 2
        return Run(code, ["usage"], time.perf_counter() - started)
    except BaseException as exc:  # noqa: BLE001 - exactly what the fuzzer looks for
        import traceback

        code = f"{type(exc).__name__}: {exc}\n" + "".join(traceback.format_exc().splitlines(True)[-6:])
    return Run(code, err.getvalue().splitlines(), time.perf_counter() - started)


def check_run(argv: list[str], target: Path | None, run: Run, fuzzed: Fuzzed) -> str | None:
    """What is wrong with one run, or None."""
    where = f"{' '.join(a[:60] for a in argv[:1])} on {fuzzed.notes}"
    if not isinstance(run.code, int) or run.code not in (0, 1, 2):
        return f"{where}: exit {run.code!r}"
    if any("Traceback" in line for line in run.err):
        return f"{where}: a traceback on stderr"
    if run.code == 2 and len(run.err) != 1:
        return f"{where}: {len(run.err)} lines on stderr for exit 2: {run.err[:3]}"
    leftovers = [p.name for p in fuzzed.path.parent.iterdir() if p.name.endswith(".tmp")]
    if leftovers:
        return f"{where}: temporary files left behind: {leftovers}"
    failed = run.code == 2 or (run.code == 1 and argv[0] == "synthesize")  # verify and render still export on 1
    if target is not None and failed and target.exists():
        return f"{where}: output {target.name} left behind after exit {run.code}"
    return None


def fuzz(n: int, seed: int, root: Path, hang_limit: float | None = None) -> tuple[int, list[str], tuple]:
    """Fuzz ``n`` files; (files, problems found, the longest run: seconds, file number, command, notes)."""
    rng = random.Random(seed)
    problems: list[str] = []
    longest: tuple = (0.0,)
    for i in range(n):
        folder = root / f"f{i}"
        folder.mkdir()
        fuzzed = make_fuzzed(folder, rng)
        for argv, target in commands(fuzzed, rng):
            if target is not None and target.exists():
                target.unlink()
            run = _guarded(argv, hang_limit)
            if run.seconds > longest[0]:
                longest = (run.seconds, i, argv[0], fuzzed.notes)
            problem = check_run(argv, target, run, fuzzed)
            if problem:
                problems.append(f"file {i} (seed {seed}): {problem}")
        _clean(folder)
    return n, problems, longest


def _guarded(argv: list[str], hang_limit: float | None) -> Run:
    """Run in-process; with ``hang_limit``, a run still going after that many seconds is reported as a hang."""
    if hang_limit is None:
        return run_in_process(argv)

    def hang(signum, frame):  # noqa: ARG001
        raise TimeoutError(f"still running after {hang_limit} s")

    previous = signal.signal(signal.SIGALRM, hang)
    signal.setitimer(signal.ITIMER_REAL, hang_limit)
    try:
        return run_in_process(argv)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _clean(folder: Path) -> None:
    import shutil

    shutil.rmtree(folder, ignore_errors=True)


def _settings(default_n: int) -> tuple[int, int]:
    return int(os.environ.get("TABULA_FUZZ_N", default_n)), int(os.environ.get("TABULA_FUZZ_SEED", 15))


# ---------------------------------------------------------------- the tests


def test_fuzzed_files_give_no_traceback(tmp_path):
    n, seed = _settings(30)
    files, problems, _ = fuzz(n, seed, tmp_path)
    assert not problems, "\n".join(problems[:20])
    assert files == n


def test_the_fuzzer_makes_files_that_pass_and_fail():
    """The mutations must reach past the first check: some fuzzed files are valid cases, most are not."""
    rng = random.Random(3)
    codes = []
    root = Path(os.environ.get("TMPDIR", "/tmp")) / f"tabula-fuzz-{os.getpid()}"
    root.mkdir(exist_ok=True)
    try:
        for i in range(40):
            folder = root / f"g{i}"
            folder.mkdir()
            codes.append(run_in_process(["validate", str(make_fuzzed(folder, rng).path)]).code)
    finally:
        _clean(root)
    assert 0 in codes and 2 in codes


def test_fuzzed_files_through_a_subprocess(tmp_path):
    rng = random.Random(21)
    for i in range(4):
        folder = tmp_path / f"s{i}"
        folder.mkdir()
        fuzzed = make_fuzzed(folder, rng)
        for argv, target in commands(fuzzed, rng):
            done = subprocess.run([sys.executable, "-m", "tabula.cli", *argv], capture_output=True, text=True,
                                  timeout=300, cwd=folder, errors="replace")
            run = Run(done.returncode, done.stderr.splitlines(), 0.0)
            assert check_run(argv, target, run, fuzzed) is None, (argv, done.stderr[-500:])


@pytest.mark.slow
def test_five_thousand_fuzzed_files(tmp_path):
    n, seed = _settings(5000)
    files, problems, longest = fuzz(n, seed, tmp_path, hang_limit=300.0)
    print(f"fuzzed {files} files (seed {seed}): {len(problems)} problems; longest run {longest[0]:.1f} s "
          f"(file {longest[1:]})")
    assert not problems, "\n".join(problems[:50])

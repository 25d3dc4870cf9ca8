"""Shared test fixtures and constants.

Constants (importable as ``from conftest import REFERENCE`` because tests/ is not a package):

* ``REPO`` — the source tree; ``EXAMPLES`` — the bundled example cases;
* ``REFERENCE`` — the original suite's cases, copied into tests/reference; ``REFERENCE_CASES`` — its case files.

Fixtures:

* ``reference_dir`` — ``REFERENCE`` (skips when the reference suite is not next to the clone);
* ``home_domain`` — the shipped ``home`` domain, loaded once per session;
* ``write_case`` — write a case (dict or raw text) into ``tmp_path``;
* ``mutated_case`` — copy a reference case or an example into ``tmp_path`` after changing it;
* ``run_cli`` — run ``tabula`` in-process and capture exit status, stdout lines and stderr lines;
* ``bad_input`` — parametrized over ``BAD_INPUTS``: every kind of bad input, written to ``tmp_path``,
  with the exception class, field and value the library must report.
"""

from __future__ import annotations

import copy
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import pytest

from tabula.errors import CaseFormatError, DomainError, InputError, SketchError, WorldError

REPO = Path(__file__).resolve().parent.parent
EXAMPLES_DIR = REPO / "examples"
EXAMPLES = sorted(EXAMPLES_DIR.glob("*.json"))
REFERENCE = Path(__file__).resolve().parent / "reference"
REFERENCE_CASES = sorted((REFERENCE / "cases").glob("*.json"))
SHIPPED_DOMAINS = ("home", "office", "store", "hospital")


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    if not (REFERENCE / "cases").is_dir():
        pytest.skip(f"reference suite not found at {REFERENCE}")
    return REFERENCE


@pytest.fixture(scope="session")
def home_domain():
    from tabula.model.load import load_domain

    return load_domain("home")


def read_source(source: str) -> dict:
    """The JSON of a reference case (``"T1_groceries"``) or an example (``"example:groceries"``)."""
    if source.startswith("example:"):
        path = EXAMPLES_DIR / f"{source[len('example:'):]}.json"
    else:
        path = REFERENCE / "cases" / f"{source}.json"
        if not path.is_file():
            pytest.skip(f"reference case {source} not found at {path}")
    return json.loads(path.read_text(encoding="utf-8"))


@pytest.fixture
def write_case(tmp_path: Path) -> Callable[..., Path]:
    """``write_case(dict_or_text, name="case.json") -> Path`` in ``tmp_path``."""

    def write(content: dict | str, name: str = "case.json") -> Path:
        path = tmp_path / name
        text = content if isinstance(content, str) else json.dumps(content, indent=2)
        path.write_text(text, encoding="utf-8")
        return path

    return write


@pytest.fixture
def mutated_case(write_case) -> Callable[..., Path]:
    """``mutated_case(source, mutate, name="case.json") -> Path``: ``mutate`` gets a deep copy of the source's JSON
    and returns the new content (a dict, or raw text for inputs JSON cannot express); returning None keeps the
    mutated dict."""

    def make(source: str, mutate: Callable[[dict], Any] | None = None, name: str = "case.json") -> Path:
        data = copy.deepcopy(read_source(source))
        result = mutate(data) if mutate else None
        return write_case(data if result is None else result, name)

    return make


@dataclass(frozen=True)
class CliResult:
    code: int
    out: list[str]
    err: list[str]


@pytest.fixture
def run_cli(capsys) -> Callable[..., CliResult]:
    """``run_cli("validate", path, ...) -> CliResult`` (in-process ``tabula.cli.main``)."""
    from tabula.cli import main

    def run(*argv: Any) -> CliResult:
        capsys.readouterr()
        code = main([str(a) for a in argv])
        captured = capsys.readouterr()
        return CliResult(code, captured.out.splitlines(), captured.err.splitlines())

    return run


# ---------------------------------------------------------------- bad inputs


@dataclass(frozen=True)
class BadInput:
    """One kind of bad input: how to make it, and what the library must say about it.

    ``field`` is the exact field, or a compiled regex the field must fully match; ``value`` the exact
    offending value (a :class:`FromPath` computes it from the case file's path); ``message`` a substring of
    the message; ``files`` other files to write next to the case (name -> content maker).
    """

    id: str
    source: str
    mutate: Callable[[dict], Any]
    error: type[InputError]
    field: str | re.Pattern
    value: Any
    message: str = ""
    files: dict[str, Callable[[], Any]] = field(default_factory=dict)


@dataclass(frozen=True)
class FromPath:
    """An expected value computed from the bad case file's path."""

    compute: Callable[[Path], Any]

    def __call__(self, path: Path) -> Any:
        return self.compute(path)


PATH = FromPath(str)  # the bad case file's own path


def _set(path: str, value: Any) -> Callable[[dict], None]:
    """A mutation setting a dotted path (integers index lists) to ``value``; ``DELETE`` removes the key."""

    def mutate(data: dict) -> None:
        *parents, last = path.split(".")
        target: Any = data
        for key in parents:
            target = target[int(key)] if isinstance(target, list) else target[key]
        key: Any = int(last) if isinstance(target, list) else last
        if value is DELETE:
            del target[key]
        else:
            target[key] = copy.deepcopy(value)

    return mutate


DELETE = object()


def _do(*mutations: Callable[[dict], Any]) -> Callable[[dict], None]:
    def mutate(data: dict) -> None:
        for m in mutations:
            m(data)

    return mutate


def _duplicate_legacy_region(data: dict) -> str:
    """The same key twice in ``world.regions`` (JSON allows it; json.loads would silently keep the last)."""
    regions = data["world"]["regions"]
    regions["DUPLICATE-KEY"] = {"name": "kitchen", "objects": []}
    return json.dumps(data, indent=2).replace('"DUPLICATE-KEY"', '"kitchen"')


def _bad_domain(mutate: Callable[[dict], None]) -> Callable[[], dict]:
    def make() -> dict:
        domain = json.loads((REPO / "domains" / "home.json").read_text(encoding="utf-8"))
        domain["name"] = "broken"
        mutate(domain)
        return domain

    return make


def _action(name: str, data: dict) -> dict:
    return next(a for a in data["actions"] if a["name"] == name)


def _native_with_domain(data: dict) -> None:
    data["domain"] = "broken.json"


def _duplicate_legacy_world_key(data: dict) -> str:
    """``regions`` twice in the legacy ``world`` object (json.loads would silently keep the last)."""
    data["world"]["DUPLICATE-KEY"] = {"attic": {"name": "attic", "objects": []}}
    return json.dumps(data, indent=2).replace('"DUPLICATE-KEY"', '"regions"')


BAD_INPUTS: list = [
    # -- not JSON
    BadInput("not-json", "T1_groceries", lambda d: '{\n  "nl": ["hi"],\n  "trajectories": ]\n}',
             CaseFormatError, "case", PATH, "line 3 column 19"),
    BadInput("not-json-native", "example:groceries", lambda d: json.dumps(d)[:-2],
             CaseFormatError, "case", PATH, "not JSON"),
    BadInput("not-an-object", "T1_groceries", lambda d: "[1, 2]", CaseFormatError, "case", "list"),
    # -- missing fields (original suite)
    *(BadInput(f"legacy-missing-{f}", "T1_groceries", _set(f, DELETE), CaseFormatError, f, None, "missing field")
      for f in ("nl", "trajectories", "penalties", "domain_name", "world")),
    BadInput("legacy-missing-world.regions", "T1_groceries", _set("world.regions", DELETE),
             CaseFormatError, "world.regions", None, "missing field"),
    BadInput("legacy-missing-argval", "T1_groceries", _set("trajectories.0.1.args", []),
             CaseFormatError, "trajectories[0][1].args", [], "argval"),
    # -- missing fields (native)
    *(BadInput(f"native-missing-{f}", "example:groceries", _set(f, DELETE), CaseFormatError, f, None, "missing field")
      for f in ("domain", "world", "recordings")),
    BadInput("native-missing-world.regions", "example:groceries", _set("world.regions", DELETE),
             CaseFormatError, "world.regions", None, "missing field"),
    BadInput("native-missing-sketch", "example:groceries", _set("recordings.0.sketch", DELETE),
             CaseFormatError, "recordings[0].sketch", None, "missing field"),
    # -- wrong types
    BadInput("legacy-nl-not-list", "T1_groceries", _set("nl", "Put the groceries away."),
             CaseFormatError, "nl", "Put the groceries away.", "must be a list"),
    BadInput("legacy-utterance-not-string", "T1_groceries", _set("nl.0", 7), CaseFormatError, "nl[0]", 7),
    BadInput("native-recordings-not-list", "example:groceries", _set("recordings", {}),
             CaseFormatError, "recordings", {}, "must be a list"),
    # -- unknown region or entity in a sketch
    BadInput("legacy-unknown-region", "T1_groceries", _set("trajectories.0.1.args.0.argval", "attic"),
             SketchError, re.compile(r"(recordings\[0\]\.sketch|trajectories\[0\])\[1\].*"), "attic", "unknown region"),
    BadInput("legacy-unknown-attach-point", "T10_groceries_extra_exit_condition",
             _set("trajectories.1.0.args.0.argval", "nowhere"),
             SketchError, re.compile(r"(recordings\[1\]\.sketch|trajectories\[1\])\[0\].*"), "nowhere",
             "unknown region"),
    BadInput("native-unknown-region", "example:groceries", _set("recordings.0.sketch", ["home base", "attic"]),
             SketchError, "recordings[0].sketch[1]", "attic", "unknown region"),
    BadInput("native-unknown-entity", "example:groceries",
             _set("recordings.0.sketch", ["home base", "garage", "unicorn"]),
             SketchError, "recordings[0].sketch[2]", "unicorn", "unknown region"),
    # -- unknown domain
    BadInput("legacy-unknown-domain", "T1_groceries", _set("domain_name", "moon_domain"),
             DomainError, re.compile(r"domain(_name)?"), "moon_domain", "unknown domain"),
    BadInput("native-unknown-domain", "example:groceries", _set("domain", "moon"),
             DomainError, "domain", "moon", "unknown domain"),
    BadInput("native-missing-domain-file", "example:groceries", _set("domain", "nowhere.json"),
             InputError, "domain", FromPath(lambda p: str(p.parent / "nowhere.json")), "no such file"),
    # -- negative penalties
    BadInput("legacy-negative-penalty", "T1_groceries", _set("penalties.PENALTY_CREATION", -1),
             InputError, "penalties.PENALTY_CREATION", -1, "negative"),
    BadInput("legacy-negative-penalty-last", "T1_groceries", _set("penalties.PENALTY_EMPTY_WAYPOINT", -3),
             InputError, "penalties.PENALTY_EMPTY_WAYPOINT", -3),
    BadInput("native-negative-penalty", "example:groceries", _set("penalties.new_action", -2),
             InputError, "penalties.new_action", -2, "penalty must not be negative"),
    BadInput("legacy-unknown-penalty", "T1_groceries", _set("penalties.PENALTY_SPEED", 1),
             CaseFormatError, "penalties.PENALTY_SPEED", 1, "unknown penalty"),
    # -- utterances and sketches of different counts
    BadInput("legacy-more-utterances", "T1_groceries", _set("nl", ["Put the groceries away.", "Then rest."]),
             CaseFormatError, "trajectories", 1, "2 utterances"),
    BadInput("legacy-more-sketches", "T10_groceries_extra_exit_condition", _set("nl", ["Put the groceries away."]),
             CaseFormatError, "trajectories", 2, "1 utterances"),
    BadInput("legacy-no-recordings", "T1_groceries", _do(_set("nl", []), _set("trajectories", [])),
             CaseFormatError, "nl", [], "at least one recording"),
    BadInput("native-no-recordings", "example:groceries", _set("recordings", []),
             CaseFormatError, "recordings", [], "at least one recording"),
    # -- empty sketches
    BadInput("legacy-empty-sketch", "T1_groceries", _set("trajectories.0", []),
             SketchError, "trajectories[0]", [], "empty sketch"),
    BadInput("native-empty-sketch", "example:groceries", _set("recordings.0.sketch", []),
             SketchError, "recordings[0].sketch", [], "empty sketch"),
    BadInput("native-empty-polyline", "example:groceries", _set("recordings.0.sketch", {"polyline": []}),
             SketchError, "recordings[0].sketch.polyline", [], "empty sketch"),
    # -- duplicate names
    BadInput("legacy-duplicate-region-key", "T1_groceries", _duplicate_legacy_region,
             WorldError, "world.regions", "kitchen", "duplicate region"),
    BadInput("native-duplicate-region", "example:groceries",
             lambda d: d["world"]["regions"].append({"name": "garage"}),
             WorldError, "world.regions[5].name", "garage", "duplicate region"),
    BadInput("native-duplicate-region-shorthand", "example:groceries",
             lambda d: d["world"]["regions"].append("kitchen"),
             WorldError, "world.regions[5].name", "kitchen", "duplicate region"),
    BadInput("legacy-duplicate-object", "T1_groceries",
             lambda d: d["world"]["regions"]["kitchen"]["objects"].append({"name": "car", "objects": []}),
             WorldError, "world.regions", "car", "duplicate name in the world"),
    BadInput("native-duplicate-object", "example:groceries",
             lambda d: d["world"]["regions"][2]["objects"].append("groceries"),
             WorldError, "world.regions", "groceries", "duplicate name in the world"),
    BadInput("native-region-named-like-object", "example:groceries",
             lambda d: d["world"]["regions"].append("car"),
             WorldError, "world.regions", "car", "duplicate name in the world"),
    BadInput("native-nested-duplicate-object", "example:groceries",
             lambda d: d["world"]["regions"][2]["objects"].append({"name": "box", "objects": ["box"]}),
             WorldError, "world.regions", "box", "duplicate name in the world"),
    BadInput("legacy-duplicate-world-key", "T1_groceries", _duplicate_legacy_world_key,
                 CaseFormatError, "world", "regions", "key given more than once"),
    # -- inconsistent domain files (a native case names a domain file written next to it)
    BadInput("domain-undefined-state-variable", "example:groceries", _native_with_domain,
             DomainError, "domain.actions[grab].preconditions", "holding", "undefined state variable",
             files={"broken.json": _bad_domain(lambda d: _action("grab", d)["preconditions"].update(holding=True))}),
    BadInput("domain-paramref-to-missing-parameter", "example:groceries", _native_with_domain,
             DomainError, "domain.actions[put].preconditions.carryingItem", "thing",
             "refers to an unknown parameter of put",
             files={"broken.json": _bad_domain(
                 lambda d: _action("put", d)["preconditions"].update(carryingItem={"param": "thing"}))}),
    BadInput("domain-duplicate-catalog-entry", "example:groceries", _native_with_domain,
             DomainError, "domain.catalog", "kitchen", "duplicate name",
             files={"broken.json": _bad_domain(
                 lambda d: d["catalog"].append({"name": "kitchen", "categories": ["room"]}))}),
    BadInput("domain-missing-state", "example:groceries", _native_with_domain,
             DomainError, "domain.state", None, "missing field",
             files={"broken.json": _bad_domain(lambda d: d.pop("state"))}),
    BadInput("domain-unknown-parent", "example:groceries", _native_with_domain,
             DomainError, "domain", "atlantis", "unknown domain",
             files={"broken.json": lambda: {"name": "broken", "extends": "atlantis"}}),
    BadInput("domain-unknown-field", "example:groceries", _native_with_domain,
             DomainError, "domain.colour", "blue", "Extra inputs",
             files={"broken.json": lambda: {"name": "broken", "extends": "home", "colour": "blue"}}),
    BadInput("domain-bad-state-type", "example:groceries", _native_with_domain,
             DomainError, "domain.state[0].type", "int", "Input should be 'bool' or 'entity'",
             files={"broken.json": _bad_domain(lambda d: d["state"][0].update(type="int"))}),
    # -- unknown fields and formats (native)
    BadInput("native-unknown-field", "example:groceries", _set("colour", "red"),
             CaseFormatError, "colour", "red", "unknown field"),
    BadInput("native-unknown-region-field", "example:groceries", _set("world.regions.1.colour", "red"),
             WorldError, "world.regions[1].colour", "red", "Extra inputs"),
    BadInput("native-unknown-object-field", "example:groceries", _set("world.regions.1.objects.0.colour", "red"),
             WorldError, "world.regions[1].objects[0].colour", "red", "Extra inputs"),
    BadInput("native-unknown-penalty", "example:groceries", _set("penalties.speed", 3),
             CaseFormatError, "penalties.speed", 3,
             "unknown penalty; known: creation, duplicate_creation, new_action, empty_waypoint"),
    BadInput("native-unknown-map-field", "example:groceries",
             _set("map", {"image": "map.pgm", "resolution": 0.05, "colour": "red"}),
             InputError, "map.colour", "red", "Extra inputs"),
    BadInput("native-unknown-recording-field", "example:groceries", _set("recordings.0.speaker", "me"),
             CaseFormatError, "recordings[0].speaker", "me", "unknown field; known: sketch, utterance"),
    BadInput("native-unknown-world-field", "example:groceries", _set("world.doors", []),
             CaseFormatError, "world.doors", [], "unknown field; known: regions"),
    BadInput("native-unknown-polyline-field", "example:groceries",
                 _set("recordings.0.sketch", {"polyline": [[0, 0]], "kind": "regions"}),
                 CaseFormatError, "recordings[0].sketch.kind", "regions", "unknown field"),
    BadInput("unknown-format", "example:groceries", _set("format", "tabula-case/9"),
             CaseFormatError, "format", "tabula-case/9", "unknown case format"),
    BadInput("neither-format", "example:groceries", lambda d: {"regions": [], "utterances": []},
             CaseFormatError, "case", ["regions", "utterances"], "neither"),
    BadInput("native-bad-polyline-point", "example:groceries",
                 _set("recordings.0.sketch", {"polyline": [[0, 0], [1]]}),
                 SketchError, "recordings[0].sketch.polyline[1]", [1], "a point is [x, y] in metres"),
    BadInput("native-polyline-point-not-a-number", "example:groceries",
                 _set("recordings.0.sketch", {"polyline": [[0, 0], ["a", 1]]}),
                 SketchError, "recordings[0].sketch.polyline[1]", ["a", 1], "a point is [x, y] in metres"),
]


@dataclass(frozen=True)
class WrittenBadInput:
    path: Path
    spec: BadInput

    @property
    def value(self) -> Any:
        """The offending value the error must carry."""
        return self.spec.value(self.path) if isinstance(self.spec.value, FromPath) else self.spec.value

    def field_matches(self, actual: str) -> bool:
        if isinstance(self.spec.field, re.Pattern):
            return self.spec.field.fullmatch(actual) is not None
        return actual == self.spec.field


@pytest.fixture(params=[p if not isinstance(p, BadInput) else pytest.param(p, id=p.id) for p in BAD_INPUTS])
def bad_input(request, mutated_case, tmp_path: Path) -> WrittenBadInput:
    spec: BadInput = request.param
    for name, make in spec.files.items():
        (tmp_path / name).write_text(json.dumps(make(), indent=2), encoding="utf-8")
    return WrittenBadInput(mutated_case(spec.source, spec.mutate, name=f"{spec.id}.json"), spec)

"""The language corpus (tests/language/corpus.json): utterances of four domains scored against their expected hints.

Each case is parsed with the world of ``tests/language/worlds/<domain>.json`` and compared exactly, in the
one-line form of :func:`language_shapes.line`. At least 90% must match; the cases that do not are exactly
the ones marked ``fails`` (known failures, each listed in docs/language.md with its reason).
"""

from __future__ import annotations

import functools
import json

import pytest
from language_shapes import line

from conftest import REPO
from tabula.language import Parser
from tabula.model.load import load_case
from tabula.verify import parse_property

CORPUS = REPO / "tests" / "language" / "corpus.json"
WORLDS = REPO / "tests" / "language" / "worlds"
CASES = json.loads(CORPUS.read_text(encoding="utf-8"))["cases"]
DOMAINS = ("home", "store", "office", "hospital")


@functools.cache
def parser(domain: str) -> Parser:
    case = load_case(WORLDS / f"{domain}.json")
    return Parser(case.domain, case.world)


def outcome(case: dict) -> str:
    return line(parser(case["domain"]).parse(case["say"]))


def test_the_corpus_has_at_least_150_utterances_over_the_four_domains():
    assert len(CASES) >= 150
    assert len({(c["domain"], c["say"]) for c in CASES}) == len(CASES)
    for domain in DOMAINS:
        assert sum(c["domain"] == domain for c in CASES) >= 30, domain


def test_at_least_90_percent_of_the_corpus_is_exact_and_the_rest_are_the_known_failures():
    failures = [(c, outcome(c)) for c in CASES if outcome(c) != c["expect"]]
    listing = "\n".join(f"{c['domain']}: {c['say']!r}\n  want {c['expect']}\n  got  {got}" for c, got in failures)
    exact = len(CASES) - len(failures)
    assert exact / len(CASES) >= 0.9, f"{exact}/{len(CASES)} exact\n{listing}"
    assert {c["say"] for c, _ in failures} == {c["say"] for c in CASES if "fails" in c}, listing


@pytest.mark.parametrize("case", [c for c in CASES if "fails" not in c], ids=lambda c: f"{c['domain']}:{c['say'][:40]}")
def test_corpus_case(case):
    assert outcome(case) == case["expect"]


def test_every_constraint_of_the_corpus_is_a_property_the_verifier_parses():
    checked = 0
    for case in CASES:
        world = load_case(WORLDS / f"{case['domain']}.json").world
        domain = parser(case["domain"]).domain
        names = {e.name for e in domain.catalog} | set(world.names)
        for constraint in parser(case["domain"]).parse(case["say"]).constraints:
            parse_property(constraint.property, domain, names)
            checked += 1
    assert checked >= 40


def test_the_known_failures_are_listed_in_the_language_docs():
    docs = (REPO / "docs" / "language.md").read_text(encoding="utf-8")
    section = docs.split("## Remaining failures", 1)[1].split("\n## ", 1)[0]
    for case in CASES:
        if "fails" in case:
            assert case["say"] in section, case["say"]

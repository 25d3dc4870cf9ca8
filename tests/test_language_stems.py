"""Entity words meet names on Porter stems, only as inflections: never where nltk's Porter stemmer would not."""

from __future__ import annotations

import glob
import re
import threading
from pathlib import Path

import pytest

from tabula.language import Parser
from tabula.language.entities import inflected_alike, name_words
from tabula.language.parser import _stem, keep_y_after_vowel
from tabula.language.verbtable import load_verb_table
from tabula.model.load import load_case, load_domain

REPO = Path(__file__).resolve().parent.parent
WORLDS = REPO / "tests" / "language" / "worlds"


@pytest.mark.parametrize("a, b", [("toys", "toy"), ("cabinet", "cabinets"), ("groceries", "grocery"),
                                  ("boxes", "box"), ("visiting", "visit"), ("running", "run"), ("1", "1")])
def test_inflections_of_one_word_are_alike(a, b):
    assert inflected_alike(a, b) and inflected_alike(b, a) and _stem(a) == _stem(b)


@pytest.mark.parametrize("a, b", [("directly", "directions"), ("coldly", "cold"), ("radiologie", "radiology"),
                                  ("manage", "manager"), ("officer", "office"), ("elevated", "elevator")])
def test_words_that_only_share_a_stem_are_not_alike(a, b):
    assert not inflected_alike(a, b)


@pytest.mark.parametrize("word, stem", [("toy", "toy"), ("toys", "toy"), ("toi", "toi"), ("day", "day"),
                                        ("keys", "key"), ("employ", "employ"), ("city", "citi"), ("cities", "citi")])
def test_a_final_y_after_a_vowel_stays(word, stem):
    assert _stem(word) == stem


def test_the_y_rule_changes_only_an_i_made_of_a_y_after_a_vowel():
    assert keep_y_after_vowel("toy", "toi") == "toy"
    assert keep_y_after_vowel("toi", "toi") == "toi"  # the word had no y there
    assert keep_y_after_vowel("happy", "happi") == "happi"  # after a consonant: Porter's i stays
    assert keep_y_after_vowel("y", "y") == "y" and keep_y_after_vowel("", "") == ""


@pytest.mark.parametrize("world, text, commands, unused", [
    ("hospital", "go directly to the elevator", ["moveTo(elevator)"], ["directly"]),
    ("home", "bring the groceries coldly to the kitchen", ["put(groceries, kitchen)"], ["coldly"]),
    ("home", "pick up the toys", ["grab(toy)"], []),
    ("home", "pick up the toi", [], ["toi"]),
])
def test_a_word_sharing_only_a_stem_with_a_name_is_reported_not_taken(world, text, commands, unused):
    case = load_case(WORLDS / f"{world}.json")
    hints = Parser(case.domain, case.world).parse(text)
    assert [h.alternatives[0].describe() for h in hints.commands] == commands
    assert [u.word for clause in hints.clauses for u in clause.unused] == unused


def _names() -> set[str]:
    """The words of every name the shipped domains, the corpus worlds, the examples and the reference cases use."""
    names: set[str] = set()
    for domain in ("home", "office", "store", "hospital"):
        names.update(w for e in load_domain(domain).catalog for w in name_words(e.name))
    files = glob.glob(str(WORLDS / "*.json")) + glob.glob(str(REPO / "examples" / "*.json"))
    files += glob.glob(str(REPO / "tests" / "reference" / "cases" / "*.json"))
    for path in files:
        text = Path(path).read_text(encoding="utf-8")
        names.update(w for m in re.findall(r'"name":\s*"([^"]+)"', text) for w in name_words(m))
        for listed in re.findall(r'"objects":\s*\[([^\]]*)\]', text):
            names.update(w for o in re.findall(r'"([^"]+)"', listed) for w in name_words(o))
    return names


def _vocabulary(step: int) -> list[str]:
    """Every ``step``-th of WordNet's verb lemmas and irregular forms, every word of the names, each with its
    inflections and common derivations, and every word of the language corpus."""
    table = load_verb_table()
    words = {w for w in sorted(set(table.lemmas) | set(table.exceptions))[::step] if w.isalpha()}
    words |= _names()
    words |= {w + suffix for w in list(words) if len(w) > 2 for suffix in ("s", "es", "ed", "ing", "ly", "er", "ness")}
    corpus = (REPO / "tests" / "language" / "corpus.json").read_text(encoding="utf-8")
    words |= {w.lower() for w in re.findall(r"[A-Za-z]+", corpus)}
    return sorted(words)


@pytest.mark.parametrize("step", [pytest.param(1, marks=pytest.mark.slow), 4])
def test_no_name_is_met_where_nltks_porter_stemmer_would_not_meet_it(step):
    """Tabula's stems (PyStemmer's Porter, the y kept after a vowel) with the inflection check never meet a name
    that nltk's Porter stemmer, which Tabula used before, would not meet (a quarter of WordNet's verbs by
    default, all of them in the slow run)."""
    from nltk.stem.porter import PorterStemmer

    nltk_stem = PorterStemmer().stem
    names = sorted(_names())
    theirs: dict[str, set[str]] = {}
    ours: dict[str, set[str]] = {}
    for n in names:
        theirs.setdefault(nltk_stem(n), set()).add(n)
        ours.setdefault(_stem(n), set()).add(n)
    words = _vocabulary(step)
    assert len(words) > 80_000 // step
    for w in words:
        mine = {n for n in ours.get(_stem(w), ()) if inflected_alike(w, n)}
        assert mine <= theirs.get(nltk_stem(w), set()), (w, mine)


def test_the_stemmer_is_shared_safely_between_threads():
    words = [f"toys{i % 7}" if i % 2 else f"cabinets{i % 5}" for i in range(400)]
    expected = {w: _stem(w) for w in words}
    _stem.cache_clear()
    seen: list[tuple[str, str]] = []

    def work(chunk):
        seen.extend((w, _stem(w)) for w in chunk)

    threads = [threading.Thread(target=work, args=(words[i::4],)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(seen) == len(words) and all(stem == expected[w] for w, stem in seen)

"""The table of WordNet's verbs answers as nltk's reader does, and is kept, reused and renewed as it should be."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tabula.errors import LanguageError
from tabula.language import verbtable, wordnet
from tabula.language.verbtable import VerbTable

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def reader():
    """nltk's reader of the WordNet this machine has (the one tables are derived from)."""
    wordnet.import_nltk()
    return wordnet.open_wordnet(wordnet.locate_wordnet())


@pytest.fixture(scope="module")
def table():
    """The table this machine keeps (derived through nltk by the first process that needed it; a fresh machine
    derives it with this code)."""
    return verbtable.load_verb_table()


def inflections(lemma: str) -> list[str]:
    """Forms a user may type, regular or not: what the detachment rules are there to undo, and more."""
    out = [lemma + "s", lemma + "es", lemma + "ed", lemma + "ing", lemma.upper(), lemma.capitalize()]
    if lemma.endswith("e"):
        out += [lemma + "d", lemma[:-1] + "ing"]
    if lemma.endswith("y"):
        out += [lemma[:-1] + "ies", lemma[:-1] + "ied"]
    return out


def vocabulary(table: VerbTable, step: int = 1) -> list[str]:
    """Every ``step``-th verb lemma with its inflections, every exceptional form, and words WordNet lacks."""
    lemmas = sorted(table.lemmas)[::step]
    words = [w for lemma in lemmas for w in (lemma, *inflections(lemma))]
    words += sorted(table.exceptions) + ["", "s", "ing", "xyzzy", "toi", "pick_up", "bring_in", "put_away"]
    return words


def assert_same_answers(table: VerbTable, reader, words: list[str]) -> None:
    for word in words:
        assert table.senses(word) == tuple(s.offset() for s in reader.synsets(word, "v")), word
        assert table.base_form(word) == reader.morphy(word, "v"), word


@pytest.mark.parametrize("step", [pytest.param(1, marks=pytest.mark.slow), 3])
def test_the_table_answers_as_nltk_for_verbs_and_their_forms(table, reader, step):
    """A third of WordNet's verb lemmas by default, every one in the slow run, each with its forms."""
    words = vocabulary(table, step)
    assert len(words) > 80_000 // step
    assert_same_answers(table, reader, words)


def test_every_sense_has_nltks_hypernyms(table, reader):
    offsets = {int(o) for senses in table.lemmas.values() for o in senses.split()}
    assert len(offsets) == 13_767 and set(table.hypernyms) == {str(o) for o in offsets}  # WordNet 3.0's verbs
    for offset in sorted(offsets)[::7]:
        expected = tuple(sorted(h.offset() for h in reader.synset_from_pos_and_offset("v", offset).hypernyms()))
        assert table.hypernyms_of(offset) == expected


@pytest.mark.parametrize("name", ["travel.v.01", "put.v.01", "say.v.01", "pick_up.v.01", "grab.v.02", "Move.V.02"])
def test_a_synset_name_is_nltks(table, reader, name):
    assert table.offset(name) == reader.synset(name).offset()


@pytest.mark.parametrize("name", ["dog.n.01", "travel.v.00", "travel.v.999", "travel.v", "travel", "xyzzy.v.01",
                                  "travel.v.x1", ""])
def test_a_name_that_is_no_verb_synset_has_no_offset(table, name):
    assert table.offset(name) is None


# ---------------------------------------------------------------- keeping the table


@pytest.fixture
def data_dir(tmp_path, monkeypatch):
    """A fresh data folder, and a loader that derives from a small fake WordNet in it (counting derivations)."""
    monkeypatch.setenv("TABULA_DATA_DIR", str(tmp_path / "data"))
    source = tmp_path / "wn"
    source.mkdir()
    for name in verbtable.SOURCE_FILES:
        (source / name).write_text(f"{name}\n", encoding="utf-8")
    calls = []

    def derive_fake():
        calls.append(1)
        table = VerbTable(lemmas={"go": "1 2"}, hypernyms={"1": "", "2": "1"}, exceptions={"went": "go"})
        return table, verbtable._stamps(verbtable._source_paths(source))

    monkeypatch.setattr(verbtable, "_derive_from_wordnet", derive_fake)
    verbtable.load_verb_table.cache_clear()
    yield source, calls
    verbtable.load_verb_table.cache_clear()


def fresh_load() -> VerbTable:
    verbtable.load_verb_table.cache_clear()
    return verbtable.load_verb_table()


def test_a_table_is_derived_once_then_read(data_dir):
    source, calls = data_dir
    first = fresh_load()
    path = verbtable.table_path()
    assert path.is_file() and calls == [1]
    second = fresh_load()
    assert calls == [1] and second == first and second.base_form("went") == "go" and second.senses("going") == (1, 2)
    assert json.loads(path.read_text(encoding="utf-8"))["format"] == verbtable.FORMAT
    assert [p.name for p in path.parent.iterdir()] == [verbtable.FILE_NAME]  # nothing half-written left beside


def test_a_changed_source_file_derives_the_table_again(data_dir):
    source, calls = data_dir
    fresh_load()
    (source / "data.verb").write_text("a longer data.verb than before\n", encoding="utf-8")
    fresh_load()
    assert calls == [1, 1]


def test_a_removed_source_derives_the_table_again(data_dir):
    source, calls = data_dir
    fresh_load()
    os.remove(source / "verb.exc")
    (source / "verb.exc").write_text("verb.exc\n", encoding="utf-8")
    os.utime(source / "verb.exc", ns=(1, 1))
    fresh_load()
    assert calls == [1, 1]


@pytest.mark.parametrize("content", ["{ not json", "[]", '{"format": "tabula-wordnet-verbs/1"}', "",
                                     '{"format": "tabula-wordnet-verbs/2", "stamps": []}',
                                     '{"format": "tabula-wordnet-verbs/2", "stamps": [[0, 1, 2]]}',
                                     '{"format": "tabula-wordnet-verbs/2", "stamps": [["/", true, 2]]}'])
def test_a_damaged_or_foreign_table_is_derived_again(data_dir, content):
    source, calls = data_dir
    fresh_load()
    verbtable.table_path().write_text(content, encoding="utf-8")
    assert fresh_load().base_form("went") == "go" and calls == [1, 1]
    assert verbtable.read_table(verbtable.table_path()) is not None  # and written back whole


def test_a_table_with_the_wrong_shape_is_derived_again(data_dir):
    source, calls = data_dir
    fresh_load()
    data = json.loads(verbtable.table_path().read_text(encoding="utf-8"))
    data["lemmas"] = ["go"]
    verbtable.table_path().write_text(json.dumps(data), encoding="utf-8")
    assert fresh_load().senses("go") == (1, 2) and calls == [1, 1]
    data["lemmas"] = {"go": [1, 2]}  # the values of an older format
    verbtable.table_path().write_text(json.dumps(data), encoding="utf-8")
    assert fresh_load().senses("go") == (1, 2) and calls == [1, 1, 1]


def test_an_unwritable_data_folder_still_gives_the_table(data_dir, tmp_path, monkeypatch):
    source, calls = data_dir
    (tmp_path / "file").write_text("a file, not a folder", encoding="utf-8")
    monkeypatch.setenv("TABULA_DATA_DIR", str(tmp_path / "file" / "data"))
    assert fresh_load().base_form("went") == "go" and fresh_load().base_form("went") == "go"
    assert calls == [1, 1]  # nothing could be kept: derived each time, never an error


def test_no_wordnet_at_all_is_the_install_message(tmp_path, monkeypatch):
    monkeypatch.setenv("TABULA_DATA_DIR", str(tmp_path / "data"))
    monkeypatch.setenv("TABULA_WORDNET_SOURCE", str(tmp_path / "none"))
    monkeypatch.setattr(wordnet, "nltk_wordnet_root", lambda: None)
    verbtable.load_verb_table.cache_clear()
    try:
        with pytest.raises(LanguageError, match="wordnet-base"):
            verbtable.load_verb_table()
    finally:
        verbtable.load_verb_table.cache_clear()
    assert not (tmp_path / "data" / verbtable.FILE_NAME).exists()


@pytest.mark.slow
def test_the_table_kept_on_this_machine_is_what_nltk_derives(table, reader):
    assert verbtable.read_table(verbtable.table_path()) == table == verbtable.derive(reader)


def test_synthesize_starts_without_nltk():
    """The CLI's main job reads the kept table: nltk is not imported (it costs 0.2-0.4 s of every start)."""
    code = ("import sys\nfrom tabula.cli import main\n"
            "status = main(['synthesize', 'examples/groceries.json'])\n"
            "print(status, sorted(m for m in sys.modules if m == 'nltk' or m.startswith('nltk.')))")
    verbtable.load_verb_table()  # the table exists, as after the first run on any machine
    done = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1] == "0 []"
    assert "grab(groceries)" in done.stdout

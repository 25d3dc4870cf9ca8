"""Finding and provisioning WordNet, and how the parser degrades without it."""

from __future__ import annotations

import warnings
from importlib import resources
from pathlib import Path

import nltk
import pytest

from tabula.errors import LanguageError
from tabula.language import Parser, verbtable, wordnet
from tabula.model import ActionCall, Hole, Speech
from tabula.model.load import load_domain

DEBIAN = wordnet.DEBIAN_SOURCE
needs_debian = pytest.mark.skipif(
    not all((DEBIAN / f).is_file() for f in wordnet.REQUIRED_FILES),
    reason="Debian's wordnet-base and wordnet-sense-index are not installed",
)


@pytest.fixture
def nltk_path(monkeypatch):
    """A private copy of nltk.data.path, restored after the test."""
    path = list(nltk.data.path)
    monkeypatch.setattr(nltk.data, "path", path)
    return path


@pytest.fixture
def no_nltk_wordnet(monkeypatch):
    """Pretend nltk has no WordNet data of its own."""
    monkeypatch.setattr(wordnet, "nltk_wordnet_root", lambda: None)


@pytest.fixture
def no_wordnet(monkeypatch):
    """Pretend no WordNet can be found at all: the process-wide loader fails as it would."""

    def missing():
        raise LanguageError(wordnet.INSTALL_HINT)

    monkeypatch.setattr(verbtable, "load_verb_table", missing)


def fake_source(folder: Path, content: str = "x") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for name in wordnet.REQUIRED_FILES:
        (folder / name).write_text(f"{name} {content}\n", encoding="utf-8")
    return folder


# ---------------------------------------------------------------- the shipped lexnames table


def test_shipped_lexnames_has_the_45_wordnet_3_files():
    text = (resources.files("tabula.language") / "data" / "lexnames").read_text(encoding="utf-8")
    rows = [line.split("\t") for line in text.splitlines()]
    assert [r[0] for r in rows] == [f"{i:02d}" for i in range(45)]
    assert rows[3][1:] == ["noun.Tops", "1"] and rows[29][1:] == ["verb.body", "2"] and rows[44][1:] == ["adj.ppl", "3"]
    assert all(r[2] == {"noun": "1", "verb": "2", "adj": "3", "adv": "4"}[r[1].split(".")[0]] for r in rows)


# ---------------------------------------------------------------- provisioning


def test_provision_copies_the_source_and_the_shipped_lexnames(tmp_path, nltk_path):
    source = fake_source(tmp_path / "src")
    target = wordnet.provision(source, tmp_path / "data")
    assert target == tmp_path / "data" / "nltk_data" / "corpora" / "wordnet"
    assert (target / "index.verb").read_text(encoding="utf-8") == "index.verb x\n"
    assert (target / "lexnames").read_text(encoding="utf-8").startswith("00\tadj.all\t3\n")
    assert str((tmp_path / "data" / "nltk_data").resolve()) in nltk_path


def test_provision_reuses_a_complete_copy(tmp_path, nltk_path):
    source = fake_source(tmp_path / "src")
    target = wordnet.provision(source, tmp_path / "data")
    (target / "marker").write_text("kept", encoding="utf-8")
    assert wordnet.provision(source, tmp_path / "data") == target
    assert (target / "marker").is_file()


def test_provision_refreshes_a_copy_when_the_source_changes(tmp_path, nltk_path):
    source = fake_source(tmp_path / "src")
    target = wordnet.provision(source, tmp_path / "data")
    (source / "data.verb").write_text("a newer and longer data.verb\n", encoding="utf-8")
    wordnet.provision(source, tmp_path / "data")
    assert (target / "data.verb").read_text(encoding="utf-8") == "a newer and longer data.verb\n"


def test_provision_names_the_missing_files(tmp_path):
    source = fake_source(tmp_path / "src")
    (source / "index.sense").unlink()
    with pytest.raises(LanguageError, match="lacks index.sense") as error:
        wordnet.provision(source, tmp_path / "data")
    assert "wordnet-sense-index" in str(error.value)
    assert not (tmp_path / "data" / "nltk_data" / "corpora" / "wordnet").exists()


def test_locate_prefers_nltks_own_data(tmp_path, monkeypatch):
    monkeypatch.setattr(wordnet, "nltk_wordnet_root", lambda: "nltk's own")
    assert wordnet.locate_wordnet(tmp_path / "none", tmp_path / "data") == "nltk's own"
    assert not (tmp_path / "data").exists()


def test_locate_provisions_when_nltk_has_none(tmp_path, no_nltk_wordnet, nltk_path):
    source = fake_source(tmp_path / "src")
    found = wordnet.locate_wordnet(source, tmp_path / "data")
    assert found == tmp_path / "data" / "nltk_data" / "corpora" / "wordnet" and (found / wordnet.STAMP).is_file()


def test_locate_keeps_a_provisioned_copy_when_the_source_is_gone(tmp_path, no_nltk_wordnet, nltk_path):
    source = fake_source(tmp_path / "src")
    found = wordnet.locate_wordnet(source, tmp_path / "data")
    assert wordnet.locate_wordnet(tmp_path / "removed", tmp_path / "data") == found


def test_locate_without_any_wordnet_says_how_to_install_it(tmp_path, no_nltk_wordnet):
    with pytest.raises(LanguageError) as error:
        wordnet.locate_wordnet(tmp_path / "no-such-source", tmp_path / "data")
    message = str(error.value)
    assert "nltk.downloader wordnet" in message and "wordnet-base" in message and "\n" not in message


def test_data_dir_and_source_follow_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("TABULA_DATA_DIR", str(tmp_path / "mine"))
    monkeypatch.setenv("TABULA_WORDNET_SOURCE", str(tmp_path / "wn"))
    assert wordnet.data_dir() == tmp_path / "mine" and wordnet.source_dir() == tmp_path / "wn"
    monkeypatch.delenv("TABULA_DATA_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert wordnet.data_dir() == tmp_path / "cache" / "tabula"


@needs_debian
def test_a_copy_provisioned_from_debian_reads_through_nltk(tmp_path, no_nltk_wordnet, nltk_path):
    root = wordnet.locate_wordnet(DEBIAN, tmp_path / "data")
    reader = wordnet.open_wordnet(root)
    assert type(reader).__name__ == "VerbWordNet"  # the fast, verbs-only reader, not the fallback
    assert reader.get_version() == "3.0"
    assert [s.name() for s in reader.synsets("approaches", "v")][:1] == ["approach.v.01"]
    assert reader.morphy("brought", "v") == "bring"
    assert reader.synset("say.v.01").lexname() == "verb.communication"
    assert [s.name() for s in reader.synsets("pick_up", "v")][:1] == ["pick_up.v.01"]


def test_an_unreadable_root_is_a_language_error(tmp_path, nltk_path):
    nltk_path.append(str(tmp_path))
    with pytest.raises(LanguageError, match="cannot read WordNet"):
        wordnet.open_wordnet(tmp_path / "empty")


def test_the_process_wide_reader_is_loaded_once():
    assert wordnet.load_wordnet() is wordnet.load_wordnet()


# ---------------------------------------------------------------- without WordNet


def test_without_wordnet_the_parser_raises_the_install_message(no_wordnet):
    parser = Parser(load_domain("home"))
    with pytest.raises(LanguageError, match="wordnet-base"):
        parser.parse("say hello")


def test_without_wordnet_an_empty_utterance_still_parses(no_wordnet):
    assert Parser(load_domain("home")).parse("").clauses == ()


LEMMA_ONLY = [
    ("put the toys in the chest", [ActionCall(action="put", args=("toy", "chest"))]),
    ("say hello", [ActionCall(action="say", args=(Speech(text="hello"),))]),
    ("Put them in the cabinets.", [ActionCall(action="put", args=(Hole(category="grabbable"), "cabinets"))]),
    ("Pick up the toys and bring them in",  # "them" resolves to the toys (issue 10)
     [ActionCall(action="grab", args=("toy",)), ActionCall(action="put", args=("toy", Hole(category="container")))]),
    ("tell the story of Cinderella", [ActionCall(action="tell", args=("Cinderella",))]),
    ("Get groceries.", []),
]


@pytest.mark.parametrize("utterance, calls", LEMMA_ONLY, ids=[u for u, _ in LEMMA_ONLY])
def test_lemma_lists_work_without_wordnet(no_wordnet, utterance, calls):
    hints = Parser(load_domain("home"), use_wordnet=False).parse(utterance)
    assert [h.alternatives[0] for h in hints.commands] == calls
    assert all(len(h.alternatives) == 1 for h in hints.commands)


def test_reference_hints_are_the_same_without_wordnet(no_wordnet):
    from language_shapes import core
    from reference_hints import REFERENCE_HINTS

    parser = Parser(load_domain("home"), use_wordnet=False)
    assert {text: core(parser.parse(text)) for text in REFERENCE_HINTS} == REFERENCE_HINTS


def test_lemma_only_triggers_and_inflections(no_wordnet):
    hints = Parser(load_domain("home"), use_wordnet=False).parse("when someone approaches the entry say hello")
    assert hints.trigger == ActionCall(action="when_approach", args=()) and hints.detached == ("entry",)


def test_lemma_only_mode_drops_what_only_wordnet_knows(no_wordnet):
    parser = Parser(load_domain("home"), use_wordnet=False)
    assert parser.parse("Ride to the garage").commands == ()
    assert parser.parse("Ride to the garage").detached == ("garage",)


def test_the_fast_verb_index_is_the_one_nltk_reads():
    """The verbs-only reader parses index.verb itself (plain reads); nltk's own parser gives the same map."""
    from nltk.corpus.reader.wordnet import VERB, WordNetCorpusReader

    class NltkVerbs(WordNetCorpusReader):
        def _load_lemma_pos_offset_map(self):
            self._FILEMAP = {VERB: "verb"}
            try:
                super()._load_lemma_pos_offset_map()
            finally:
                del self._FILEMAP

        def _scan_satellites(self):
            self.satellite_offsets = set()

    root = str(wordnet.locate_wordnet())
    ours = wordnet.open_wordnet(root)._lemma_pos_offset_map
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "multilingual functions are not available": none are used
        theirs = NltkVerbs(root, None)._lemma_pos_offset_map
    assert len(ours) > 10_000 and {k: dict(v) for k, v in ours.items()} == {k: dict(v) for k, v in theirs.items()}


@pytest.mark.parametrize("line, message", [
    ("bring v 2 0 2 0 2003\n", "synset and sense counts disagree"),
    ("bring v two 0 2 0 1 2\n", "invalid literal"),
    ("bring\n", "list index out of range"),
])
def test_a_malformed_verb_index_line_is_named(line, message):
    from nltk.corpus.reader.wordnet import WordNetError

    with pytest.raises(WordNetError, match=f"file index.verb, line 7: .*{message}"):
        wordnet._index_entry(line, 7)
    assert wordnet._index_entry("bring v 2 1 @ 2 1 02 03\n", 1) == ("bring", "v", [2, 3])

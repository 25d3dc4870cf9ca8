"""The verb part of WordNet 3.0 as a table the parser reads without starting nltk (docs/language.md,
"Where WordNet comes from").

The parser asks WordNet four things: the verb senses of a word (``synsets(word, "v")``), a verb's
base form (``morphy(word, "v")``), a sense's direct hypernyms and the sense a domain names
(``synset("travel.v.01")``). Starting nltk's reader for that costs about 0.3 s of every process
(importing nltk alone compiles some 250 regular expressions). :func:`derive` reads the verb index,
every verb sense's hypernyms and the verb exception list once through nltk's reader;
:func:`load_verb_table` keeps them as JSON in Tabula's data folder, stamped with the size and
modification time of the files they came from, and reads the table while those are unchanged. A
missing, stale or unreadable table is derived again. The answers are nltk's, word for word
(tests/test_language_verbtable.py compares them).
"""

from __future__ import annotations

import functools
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from tabula.errors import InputError
from tabula.files import read_text, write_text_atomic

__all__ = ["FORMAT", "FILE_NAME", "SOURCE_FILES", "VerbTable", "derive", "load_verb_table", "table_path"]

FORMAT = "tabula-wordnet-verbs/2"
"""The table's format; a table of another format is derived again."""

FILE_NAME = "wordnet-verbs.json"
"""The table's file in Tabula's data folder (:func:`tabula.language.wordnet.data_dir`)."""

SOURCE_FILES = ("index.verb", "data.verb", "verb.exc")
"""The WordNet files a table is derived from: a change to any of them derives it again."""

MAX_TABLE_BYTES = 32 << 20
"""A larger file in the table's place is not read (the table of WordNet 3.0 is under 1 MiB)."""

SUBSTITUTIONS = (("s", ""), ("ies", "y"), ("es", "e"), ("es", ""), ("ed", "e"), ("ed", ""), ("ing", "e"), ("ing", ""))
"""WordNet's detachment rules for verbs, in the order nltk's ``morphy`` applies them."""


@dataclass(frozen=True)
class VerbTable:
    """WordNet's verbs: what the parser asks of them, answered as nltk's reader answers.

    ``lemmas`` maps a lemma (collocations with ``_``) to its synset offsets, most frequent sense
    first; ``hypernyms`` an offset (as a string, as JSON keys are) to its direct hypernyms' offsets;
    ``exceptions`` an irregular form to its base forms (``verb.exc``). Each value is one string of
    space-separated items, split when looked up: reading the table then makes one string per entry
    instead of a list of numbers (half the time). Hypernyms are kept in offset order (nltk's own order
    varies between processes; the parser uses them as a set).
    """

    lemmas: Mapping[str, str]
    hypernyms: Mapping[str, str]
    exceptions: Mapping[str, str]

    def forms(self, word: str) -> list[str]:
        """The lemmas ``word`` may be a form of, as nltk's ``_morphy(word, "v")`` finds them: the word
        itself, then its exceptional base forms if it has any, else the detachment rules applied once."""
        if word in self.exceptions:
            found = self.exceptions[word].split()
        else:
            found = [word[: -len(old)] + new for old, new in SUBSTITUTIONS if word.endswith(old)]
        return [f for f in dict.fromkeys([word, *found]) if f in self.lemmas]

    def senses(self, word: str) -> tuple[int, ...]:
        """The synset offsets of ``synsets(word, "v")``: every sense of every form, in order."""
        return tuple(int(offset) for form in self.forms(word.lower()) for offset in self.lemmas[form].split())

    def base_form(self, word: str) -> str | None:
        """``morphy(word, "v")``: the first lemma ``word`` may be a form of, or None."""
        found = self.forms(word)
        return found[0] if found else None

    def hypernyms_of(self, offset: int) -> tuple[int, ...]:
        """The direct hypernyms of the verb sense at ``offset``, in offset order."""
        return tuple(int(h) for h in self.hypernyms.get(str(offset), "").split())

    def offset(self, name: str) -> int | None:
        """The offset of the verb synset ``name`` (``travel.v.01``), or None when there is none."""
        parts = name.lower().rsplit(".", 2)
        if len(parts) != 3 or parts[1] != "v" or not parts[2].isdigit():
            return None
        offsets = self.lemmas.get(parts[0], "").split()
        number = int(parts[2])
        return int(offsets[number - 1]) if 1 <= number <= len(offsets) else None


def derive(reader: Any) -> VerbTable:
    """The table of an nltk WordNet reader: its verb index, each verb sense's hypernyms, its verb
    exceptions."""
    senses = {lemma: list(poses["v"]) for lemma, poses in reader._lemma_pos_offset_map.items() if poses.get("v")}
    hypernyms: dict[str, str] = {}
    for offsets in senses.values():
        for offset in offsets:
            if str(offset) not in hypernyms:
                synset = reader.synset_from_pos_and_offset("v", offset)
                hypernyms[str(offset)] = _items(sorted(h.offset() for h in synset.hypernyms()))  # nltk's order varies
    lemmas = {lemma: _items(offsets) for lemma, offsets in senses.items()}
    exceptions = {form: _items(bases) for form, bases in reader._exception_map["v"].items()}
    return VerbTable(lemmas=lemmas, hypernyms=hypernyms, exceptions=exceptions)


def _items(values) -> str:
    """Items as the table keeps them: one string, separated by spaces."""
    return " ".join(str(v) for v in values)


def table_path() -> Path:
    """Where the process-wide table is kept: ``wordnet-verbs.json`` in Tabula's data folder."""
    from tabula.language.wordnet import data_dir

    return data_dir() / FILE_NAME


@functools.cache
def load_verb_table() -> VerbTable:
    """The process-wide table: read from Tabula's data folder while its sources are unchanged,
    else derived through nltk's reader (LanguageError when no WordNet is found) and written there."""
    path = table_path()
    table = read_table(path)
    if table is None:
        table, stamps = _derive_from_wordnet()
        if stamps:
            write_table(path, table, stamps)
    return table


def read_table(path: Path) -> VerbTable | None:
    """The table in ``path`` if it is one of this format whose sources are unchanged, else None (read as
    every file is, :mod:`tabula.files`: a regular file, at most :data:`MAX_TABLE_BYTES`)."""
    try:
        if not path.exists():
            return None
        data = json.loads(read_text(path, "WordNet verb table", limit=MAX_TABLE_BYTES))
        stamps = data["stamps"]
        if data.get("format") != FORMAT or not stamps or not all(_is_stamp(row) for row in stamps):
            return None
        if _stamps(stamps) != stamps:  # a source file changed (or is gone: OSError)
            return None
        parts = (data["lemmas"], data["hypernyms"], data["exceptions"])
        if not all(isinstance(part, dict) and all(isinstance(v, str) for v in part.values()) for part in parts):
            return None
        return VerbTable(*parts)
    except (InputError, OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def write_table(path: Path, table: VerbTable, stamps: list[list]) -> bool:
    """Write ``table`` to ``path`` whole or not at all (:func:`tabula.files.write_text_atomic`: a sibling
    file renamed into place); False when the folder cannot be written (the table is only a way to start
    faster)."""
    data = {"format": FORMAT, "stamps": stamps, "lemmas": table.lemmas, "hypernyms": table.hypernyms,
            "exceptions": table.exceptions}
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(json.dumps(data, separators=(",", ":"), sort_keys=True), path, "WordNet verb table")
        return True
    except (OSError, InputError):
        return False


def _derive_from_wordnet() -> tuple[VerbTable, list[list]]:
    """The table derived through nltk's reader from the WordNet it finds, with its sources' stamps."""
    from tabula.language import wordnet

    wordnet.import_nltk()
    root = wordnet.locate_wordnet()
    table = derive(wordnet.open_wordnet(root))
    return table, _stamps(_source_paths(root))


def _source_paths(root: Any) -> list[list]:
    """The files a table from ``root`` is derived from, as ``[path]`` rows to stamp: the three verb
    files of a folder, or the zip file nltk reads (none when ``root`` is neither)."""
    folder = root if isinstance(root, Path) else getattr(root, "path", None)
    if folder is not None and Path(folder).is_dir():
        return [[str(Path(folder, name).resolve())] for name in SOURCE_FILES]
    archive = getattr(getattr(root, "zipfile", None), "filename", None)
    return [[str(Path(archive).resolve())]] if archive else []


def _is_stamp(row: Any) -> bool:
    """``[path, size, modification time]`` as a table records them (a path string, two integers)."""
    return (isinstance(row, list) and len(row) == 3 and isinstance(row[0], str)
            and all(isinstance(x, int) and not isinstance(x, bool) for x in row[1:]))


def _stamps(rows: list) -> list[list]:
    """``[path, size, modification time in ns]`` of each row's path, as a table records them."""
    out = []
    for row in rows:
        st = os.stat(row[0])
        out.append([row[0], st.st_size, st.st_mtime_ns])
    return out


"""Finding, provisioning and opening Princeton WordNet 3.0 through nltk.

WordNet is looked for in this order:

1. nltk's own data (``nltk.data.find("corpora/wordnet")``: ``python -m nltk.downloader wordnet``);
2. a copy Tabula made earlier in its data folder (``$TABULA_DATA_DIR``, default
   ``$XDG_CACHE_HOME/tabula`` or ``~/.cache/tabula``), under ``nltk_data/corpora/wordnet``;
3. Debian's ``wordnet-base`` + ``wordnet-sense-index`` files (``$TABULA_WORDNET_SOURCE``, default
   ``/usr/share/wordnet``), copied into that folder together with the ``lexnames`` table that
   Debian lacks (shipped in ``tabula/language/data``).

nltk only opens corpora below a directory on ``nltk.data.path``, so Tabula's data folder is added
there. The reader is built once per process (:func:`load_wordnet`) and reads only the verb part of
WordNet, which is all the parser needs.
"""

from __future__ import annotations

import contextlib
import functools
import os
import shutil
import sys
import threading
import warnings
from importlib import resources
from pathlib import Path
from typing import Any, Iterator

from tabula.errors import LanguageError

__all__ = [
    "DEBIAN_SOURCE",
    "REQUIRED_FILES",
    "INSTALL_HINT",
    "data_dir",
    "source_dir",
    "nltk_wordnet_root",
    "provision",
    "locate_wordnet",
    "open_wordnet",
    "load_wordnet",
]

DEBIAN_SOURCE = Path("/usr/share/wordnet")
"""Where Debian's wordnet-base and wordnet-sense-index put the WordNet 3.0 database."""

REQUIRED_FILES = (
    "cntlist.rev",
    "index.sense",
    "index.adj",
    "index.adv",
    "index.noun",
    "index.verb",
    "data.adj",
    "data.adv",
    "data.noun",
    "data.verb",
    "adj.exc",
    "adv.exc",
    "noun.exc",
    "verb.exc",
)
"""The database files nltk's WordNet reader opens, besides ``lexnames``."""

STAMP = "tabula-provisioned"
"""File written last into a provisioned copy: its presence means the copy is complete."""

INSTALL_HINT = (
    "WordNet 3.0 not found: run 'python -m nltk.downloader wordnet', or install Debian's "
    "wordnet-base and wordnet-sense-index (apt-get install wordnet-base wordnet-sense-index), "
    "or parse with the domain's lemma lists only (tabula parse --no-wordnet)"
)


def data_dir() -> Path:
    """Tabula's own data folder: ``$TABULA_DATA_DIR``, else ``$XDG_CACHE_HOME/tabula`` or ``~/.cache/tabula``."""
    explicit = os.environ.get("TABULA_DATA_DIR")
    if explicit:
        return Path(explicit).expanduser()
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache).expanduser() / "tabula"


def source_dir() -> Path:
    """Where to provision WordNet from: ``$TABULA_WORDNET_SOURCE`` or Debian's ``/usr/share/wordnet``."""
    return Path(os.environ.get("TABULA_WORDNET_SOURCE") or DEBIAN_SOURCE).expanduser()


def nltk_wordnet_root() -> Any | None:
    """nltk's own WordNet corpus (a path pointer), or None when nltk has none installed."""
    import nltk

    try:
        return nltk.data.find("corpora/wordnet")
    except LookupError:
        return None


def _corpus_dir(base: Path) -> Path:
    """Where a provisioned copy lives under Tabula's data folder."""
    return base / "nltk_data" / "corpora" / "wordnet"


def _register(base: Path) -> None:
    """Put ``base/nltk_data`` on ``nltk.data.path`` so nltk agrees to open the copy below it."""
    import nltk

    root = str((base / "nltk_data").resolve())
    if root not in nltk.data.path:
        nltk.data.path.append(root)


def _signature(source: Path) -> str:
    """Size and modification time of every source file: a changed source is provisioned again."""
    parts = []
    for name in REQUIRED_FILES:
        st = (source / name).stat()
        parts.append(f"{name} {st.st_size} {int(st.st_mtime)}")
    return f"source {source.resolve()}\n" + "\n".join(parts) + "\n"


def _missing(source: Path) -> list[str]:
    """The required database files ``source`` lacks."""
    return [name for name in REQUIRED_FILES if not (source / name).is_file()]


def _copy_database(source: Path, target: Path) -> None:
    """Copy the database files and the lexnames table (the source's own, else the shipped one)."""
    target.mkdir(parents=True)
    for name in REQUIRED_FILES:
        shutil.copyfile(source / name, target / name)
    lexnames = source / "lexnames"
    if lexnames.is_file():
        shutil.copyfile(lexnames, target / "lexnames")
    else:
        shipped = resources.files("tabula.language") / "data" / "lexnames"
        (target / "lexnames").write_bytes(shipped.read_bytes())


def provision(source: Path, base: Path) -> Path:
    """Copy WordNet from ``source`` into ``base/nltk_data/corpora/wordnet`` (once) and return that folder.

    A complete copy of the same source is reused. The copy is built in a sibling folder and renamed
    into place, so an interrupted run leaves nothing half-written.
    """
    target = _corpus_dir(base)
    missing = _missing(source)
    if missing:
        if (target / STAMP).is_file():
            _register(base)
            return target
        raise LanguageError(f"{INSTALL_HINT} ({source} lacks {', '.join(missing)})")
    signature = _signature(source)
    if not _is_current(target, signature):
        _replace_copy(source, target, signature)
    _register(base)
    return target


def _replace_copy(source: Path, target: Path, signature: str) -> None:
    """Build a fresh copy beside ``target`` and rename it into place."""
    building = target.with_name(f"{target.name}.building-{os.getpid()}")
    try:
        shutil.rmtree(building, ignore_errors=True)
        _copy_database(source, building)
        (building / STAMP).write_text(signature, encoding="utf-8")
        _install(building, target, signature)
    except OSError as exc:
        raise LanguageError(f"cannot provision WordNet into {target}: {exc}") from None
    finally:
        shutil.rmtree(building, ignore_errors=True)


def _install(building: Path, target: Path, signature: str) -> None:
    """Rename ``building`` to ``target``; a current copy another process installed meanwhile is kept."""
    for _ in range(2):
        try:
            os.replace(building, target)
            return
        except OSError:
            if _is_current(target, signature):
                return
            shutil.rmtree(target, ignore_errors=True)  # a stale or partial copy
    os.replace(building, target)


def _is_current(target: Path, signature: str) -> bool:
    """True when ``target`` is a complete copy of the source with ``signature``."""
    stamp = target / STAMP
    return stamp.is_file() and stamp.read_text(encoding="utf-8") == signature


def locate_wordnet(source: Path | None = None, base: Path | None = None) -> Any:
    """The WordNet corpus root to read: nltk's own, else Tabula's (provisioned copy); LanguageError if none."""
    found = nltk_wordnet_root()
    if found is not None:
        return found
    base = data_dir() if base is None else base
    source = source_dir() if source is None else source
    if (_corpus_dir(base) / STAMP).is_file() and not source.is_dir():
        _register(base)
        return _corpus_dir(base)
    if not source.is_dir():
        raise LanguageError(INSTALL_HINT)
    return provision(source, base)


def _verb_reader_class() -> type:
    """A WordNetCorpusReader that indexes only verbs (the parser looks up no other part of speech)."""
    from nltk.corpus.reader.wordnet import WordNetCorpusReader

    class VerbWordNet(WordNetCorpusReader):
        """WordNet 3.0 with only the verb index loaded: a fraction of the full reader's start-up time."""

        def _load_lemma_pos_offset_map(self) -> None:
            """The verb index, read with plain file reads (nltk's seekable reader takes 10x as long) and
            parsed as nltk parses it: lemma, pos, synset count, pointers, sense count, ranked count, offsets."""
            with open(self.abspath("index.verb").path, encoding="utf-8") as lines:
                for number, line in enumerate(lines, 1):
                    if not line.startswith(" "):
                        lemma, pos, offsets = _index_entry(line, number)
                        self._lemma_pos_offset_map[lemma][pos] = offsets

        def _scan_satellites(self) -> None:
            self.satellite_offsets = set()  # adjective satellites: no adjective index is loaded

        def map_wn(self, version: str = "wordnet") -> None:
            return None  # the data is WordNet 3.0 itself: nothing to map

    return VerbWordNet


def _index_entry(line: str, number: int) -> tuple[str, str, list[int]]:
    """One line of a WordNet index file: its lemma, part of speech and synset offsets."""
    from nltk.corpus.reader.wordnet import WordNetError

    fields = line.split()
    try:
        count, pointers = int(fields[2]), int(fields[3])
        senses = 4 + pointers
        offsets = [int(x) for x in fields[senses + 2:senses + 2 + count]]
        if count <= 0 or int(fields[senses]) != count or len(offsets) != count:
            raise ValueError("synset and sense counts disagree")
    except (IndexError, ValueError) as exc:
        raise WordNetError(f"file index.verb, line {number}: {exc}") from exc
    return fields[0], fields[1], offsets


def open_wordnet(root: Any) -> Any:
    """An nltk WordNet reader over ``root`` (verbs only, or the full reader if this nltk differs)."""
    from nltk.corpus.reader.wordnet import WordNetCorpusReader, WordNetError

    if isinstance(root, Path):
        root = str(root)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "multilingual functions are not available": we use none
        try:
            try:
                return _verb_reader_class()(root, None)
            except (AttributeError, KeyError, TypeError):
                return WordNetCorpusReader(root, None)
        except (OSError, ValueError, LookupError, WordNetError) as exc:
            raise LanguageError(f"cannot read WordNet at {root}: {exc}") from None


def import_nltk() -> Any:
    """``import nltk``, without the ``scipy.stats`` it would import for statistics Tabula never uses.

    When scipy is installed and not yet imported, ``import nltk`` spends about 0.6 s importing
    ``scipy.stats`` (for nltk's Fisher exact association measure). :func:`_scipy_hidden` hides scipy
    for that one import only and restores ``sys.modules`` exactly; scipy stays importable afterwards.
    What lasts: nltk's optional scipy features (``BigramAssocMeasures.fisher``, the transition parser's
    scikit-learn training) stay off in this process; import nltk before Tabula to have them.
    """
    if "nltk" in sys.modules:
        return sys.modules["nltk"]
    with _scipy_hidden():
        try:
            import nltk
        except ImportError:
            raise LanguageError("nltk is not installed: pip install nltk") from None
    return nltk


@contextlib.contextmanager
def _scipy_hidden() -> Iterator[None]:
    """Make ``import scipy`` fail inside the block, when that is invisible to everything else.

    Nothing is hidden when scipy is already imported (its users keep it) or when another thread
    runs (it could import scipy meanwhile). The ``None`` entry put into ``sys.modules`` is removed
    on the way out, so ``sys.modules`` is as before apart from the modules the block imported.
    """
    hide = "scipy" not in sys.modules and threading.active_count() == 1
    if hide:
        sys.modules["scipy"] = None  # type: ignore[assignment]  # makes "import scipy" raise ImportError
    try:
        yield
    finally:
        if hide and "scipy" in sys.modules and sys.modules["scipy"] is None:
            del sys.modules["scipy"]


@functools.cache
def load_wordnet() -> Any:
    """The process-wide WordNet reader, found or provisioned on first use (LanguageError if none)."""
    import_nltk()
    return open_wordnet(locate_wordnet())

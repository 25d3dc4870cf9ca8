"""Benchmark of the language front end (not part of the test run): ``python benchmarks/bench_language.py``.

Prints how long reading the WordNet verb table takes (and, for comparison, importing nltk and starting its
reader, which only deriving the table needs); the median time to parse each
reference utterance with a reused :class:`~tabula.language.Parser` and with
:func:`~tabula.language.parse_utterance` (a new parser every call, as a session does); the median over
the language corpus (tests/language/corpus.json, each domain with its world); and the time of long
inputs ("if " repeated, up to and past the utterance limits). Target: median parse < 2 ms per utterance.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
REFERENCE_CASES = REPO / "tests" / "reference" / "cases"
CORPUS = REPO / "tests" / "language" / "corpus.json"
WORLDS = REPO / "tests" / "language" / "worlds"
FALLBACK = [
    "Put the groceries away.", "Stop when I say exit.", "say hello", "when someone approaches the entry say hello",
    "put the toys in the chest", "tell the story of Cinderella", "when I arrive bring them in",
]
ROUNDS = 200
LONG = (800, 2000, 10_000)


def utterances() -> list[str]:
    """The distinct utterances of the reference suite (or a built-in sample when it is absent)."""
    if not REFERENCE_CASES.is_dir():
        return FALLBACK
    found: dict[str, None] = {}
    for path in sorted(REFERENCE_CASES.glob("*.json")):
        for text in json.loads(path.read_text(encoding="utf-8"))["nl"]:
            found.setdefault(text, None)
    return list(found)


def timed(call) -> float:
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def median_ms(call, rounds: int = ROUNDS) -> float:
    return statistics.median(timed(call) for _ in range(rounds)) * 1000


def reference(parser, domain) -> None:
    from tabula.language import parse_utterance

    texts = utterances()
    for text in texts:  # first parse of each: fills the parser's verb cache
        parser.parse(text)
    print(f"{'utterance':60s} {'Parser.parse':>13s} {'parse_utterance':>16s}")
    warm, cold = [], []
    for text in texts:
        w = median_ms(lambda: parser.parse(text))
        c = median_ms(lambda: parse_utterance(text, domain), rounds=50)
        warm.append(w)
        cold.append(c)
        print(f"{text[:58]!r:60s} {w:10.3f} ms {c:13.3f} ms")
    print(f"median over {len(texts)} reference utterances: Parser.parse {statistics.median(warm):.3f} ms, "
          f"parse_utterance {statistics.median(cold):.3f} ms (target < 2 ms)")


def corpus() -> None:
    from tabula.language import Parser
    from tabula.model.load import load_case

    cases = json.loads(CORPUS.read_text(encoding="utf-8"))["cases"]
    worlds = {d: load_case(WORLDS / f"{d}.json") for d in {c["domain"] for c in cases}}
    parsers = {d: Parser(c.domain, c.world) for d, c in worlds.items()}
    warm = []
    cold = []
    for case in cases:
        parser, world = parsers[case["domain"]], worlds[case["domain"]]
        parser.parse(case["say"])
        warm.append(median_ms(lambda: parser.parse(case["say"]), rounds=20))
        cold.append(median_ms(lambda: Parser(world.domain, world.world).parse(case["say"]), rounds=5))
    print(f"median over {len(cases)} corpus utterances: Parser.parse {statistics.median(warm):.3f} ms, "
          f"new Parser each time {statistics.median(cold):.3f} ms (target < 2 ms)")


def long_inputs(parser) -> None:
    from tabula.errors import InputError

    for n in LONG:
        text = "if " * n
        start = time.perf_counter()
        try:
            parser.parse(text)
            outcome = "parsed"
        except InputError as exc:
            outcome = f"refused: {exc}"
        print(f'"if " x {n:>6}: {(time.perf_counter() - start) * 1000:9.1f} ms  {outcome}')


def main() -> int:
    from tabula.language import Parser, verbtable
    from tabula.model.load import load_domain

    kept = verbtable.read_table(verbtable.table_path()) is not None
    load_s = timed(verbtable.load_verb_table)
    print(f"WordNet verb table: {load_s * 1000:8.1f} ms   ({'read' if kept else 'derived through nltk and kept'})")
    read_s = statistics.median(timed(lambda: verbtable.read_table(verbtable.table_path())) for _ in range(9))
    print(f"read it again:      {read_s * 1000:8.1f} ms   (median of 9; what every later process pays)")
    from tabula.language.wordnet import import_nltk, load_wordnet

    import_s = timed(import_nltk)
    reader_s = timed(load_wordnet)
    print(f"import nltk:        {import_s * 1000:8.1f} ms   (only to derive the table)")
    print(f"nltk's reader:      {reader_s * 1000:8.1f} ms   (verbs only)")
    domain = load_domain("home")
    parser = Parser(domain)
    reference(parser, domain)
    if CORPUS.is_file():
        corpus()
    long_inputs(parser)
    return 0


if __name__ == "__main__":
    sys.exit(main())

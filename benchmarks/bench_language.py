"""Benchmark of the language front end (not part of the test run): ``python benchmarks/bench_language.py``.

Prints how long importing nltk and loading WordNet take in this process, then the median time to
parse each reference utterance, with a reused :class:`~tabula.language.Parser` and with
:func:`~tabula.language.parse_utterance` (which builds a new parser every call).
Targets (issue 3): WordNet load < 1.5 s; parse < 5 ms after load.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

REFERENCE_CASES = Path(__file__).resolve().parent.parent.parent / "shared" / "reference" / "cases"
FALLBACK = [
    "Put the groceries away.", "Stop when I say exit.", "say hello", "when someone approaches the entry say hello",
    "put the toys in the chest", "tell the story of Cinderella", "when I arrive bring them in",
]
ROUNDS = 200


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


def main() -> int:
    import_s = timed(lambda: __import__("nltk"))
    from tabula.language import Parser, parse_utterance
    from tabula.language.wordnet import load_wordnet
    from tabula.model.load import load_domain

    load_s = timed(load_wordnet)
    domain = load_domain("home")
    parser = Parser(domain)
    texts = utterances()
    for text in texts:  # first parse of each: fills the parser's verb cache
        parser.parse(text)
    print(f"import nltk:        {import_s * 1000:8.1f} ms")
    print(f"load WordNet:       {load_s * 1000:8.1f} ms   (target < 1500 ms; reader construction only)")
    print(f"import + load:      {(import_s + load_s) * 1000:8.1f} ms")
    print(f"{'utterance':60s} {'Parser.parse':>13s} {'parse_utterance':>16s}")
    warm, cold = [], []
    for text in texts:
        w = median_ms(lambda: parser.parse(text))
        c = median_ms(lambda: parse_utterance(text, domain), rounds=50)
        warm.append(w)
        cold.append(c)
        print(f"{text[:58]!r:60s} {w:10.3f} ms {c:13.3f} ms")
    print(f"median over {len(texts)} utterances: Parser.parse {statistics.median(warm):.3f} ms, "
          f"parse_utterance {statistics.median(cold):.3f} ms (target < 5 ms)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

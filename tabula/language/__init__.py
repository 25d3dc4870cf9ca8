"""The language front end: an utterance -> clauses -> hints (commands, detached entities, triggers).

>>> from tabula.model.load import load_domain
>>> parse_utterance("put the toys in the chest", load_domain("home")).commands[0].alternatives[0].describe()
'put(toy, chest)'

See ``docs/language.md`` for how clauses, verbs, entities, speech and triggers are recognised, and how
negation, spoken constraints, argument roles, coordination, counts, pronouns and unused words are read.
"""

from tabula.language.lexicon import HYPERNYM_DEPTH, HYPERNYM_SENSES
from tabula.language.parser import Parser, parse_utterance

__all__ = ["Parser", "parse_utterance", "HYPERNYM_DEPTH", "HYPERNYM_SENSES"]

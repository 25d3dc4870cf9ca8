"""The language front end: reference utterances, paraphrases, alternatives, entities and speech."""

from __future__ import annotations

import json
import re

import pytest
from language_shapes import core, shape
from reference_hints import REFERENCE_HINTS

from conftest import REFERENCE_CASES, REPO
from tabula.errors import DomainError
from tabula.language import HYPERNYM_DEPTH, Parser, parse_utterance
from tabula.language.entities import name_words
from tabula.language.lexicon import suffix_candidates
from tabula.language.tokens import sentences, tokenize
from tabula.model import ActionCall, CommandHint, Hints, Hole, Speech
from tabula.model.domain import Domain
from tabula.model.load import load_case, load_domain


@pytest.fixture(scope="module")
def home() -> Domain:
    return load_domain("home")


@pytest.fixture(scope="module")
def parser(home) -> Parser:
    return Parser(home)


@pytest.fixture(scope="module")
def office_parser() -> Parser:
    return Parser(load_domain("office"))


# ---------------------------------------------------------------- the reference suite


@pytest.mark.parametrize("utterance", list(REFERENCE_HINTS), ids=lambda u: u[:40] or "empty")
def test_reference_utterance_gives_the_hints_the_oracles_imply(parser, utterance):
    assert core(parser.parse(utterance)) == REFERENCE_HINTS[utterance]


# What issue 10 added to the reference utterances: openers, and words nothing uses (no constraints).
REFERENCE_ADDITIONS = {
    "Stop when I say exit.": ([None, "when"], ["stop/verb"]),
    "when someone approaches the entry say hello": (["when", None], []),
    "when someone approaches the aisle please say please be careful not to step in the spill": (
        ["when", None], ["aisle/object -> aisle_1, aisle_2, aisle_3"]),
    "Get groceries.": ([None], ["get/verb"]),
    "when I arrive bring in the groceries": (["when", None], []),
    "when I arrive bring them in": (["when", None], []),
    "If they say yes": (["if"], []),
}


@pytest.mark.parametrize("utterance", list(REFERENCE_HINTS), ids=lambda u: u[:40] or "empty")
def test_reference_utterance_openers_and_unused_words(parser, utterance):
    from language_shapes import describe_unused

    hints = parser.parse(utterance)
    openers, unused = REFERENCE_ADDITIONS.get(utterance, ([None] * len(hints.clauses), []))
    assert [c.opener for c in hints.clauses] == openers
    assert [w for c in hints.clauses for w in describe_unused(c)] == unused
    assert hints.constraints == ()


def test_every_utterance_of_the_reference_cases_is_covered(reference_dir):
    said = {text for path in REFERENCE_CASES for text in json.loads(path.read_text(encoding="utf-8"))["nl"]}
    assert said == set(REFERENCE_HINTS)


@pytest.mark.parametrize("path", REFERENCE_CASES, ids=lambda p: p.stem)
def test_reference_case_parses_with_its_own_world(reference_dir, path):
    case = load_case(path)
    parser = Parser(case.domain, case.world)
    for recording in case.recordings:
        assert core(parser.parse(recording.utterance)) == REFERENCE_HINTS[recording.utterance]


def test_parse_utterance_equals_a_reused_parser(home, parser):
    for utterance in REFERENCE_HINTS:
        assert parse_utterance(utterance, home) == parser.parse(utterance)


def test_trigger_of_the_hints_is_the_first_event_trigger(parser):
    hints = parser.parse("when someone approaches the entry say hello")
    assert hints.trigger == ActionCall(action="when_approach", args=())
    assert hints.commands == (CommandHint(alternatives=(ActionCall(action="say", args=(Speech(text="hello"),)),)),)


# ---------------------------------------------------------------- paraphrases

PARAPHRASES = [
    # synonyms: lemma lists and WordNet synsets
    ("Place the toys in the chest", "command put(toy, chest)"),
    ("Deposit the groceries in the cabinets", "command put(groceries, cabinets)"),
    ("Stash the toy in the chest", "command put(toy, chest)"),
    ("Fetch the toy", "command grab(toy)"),
    ("Grab the groceries", "command grab(groceries)"),
    ("Travel to the garage", "command moveTo(garage)"),
    ("Hurry to the kitchen", "command moveTo(kitchen)"),
    ("Shout watch out", "command say('watch out')"),
    ("Reply hello there", "command say('hello there')"),
    ("Narrate the Lord of the Rings", "command tell(Lord of the Rings)"),
    ("Read Paddington", "command tell(Paddington)"),
    ("Recite Great Expectations to the person", "command tell(Great Expectations) [person]"),
    # WordNet hypernyms, one step up (HYPERNYM_DEPTH) and no further
    ("Ride to the garage", "command moveTo(garage)"),
    ("Fly to the bedroom", "command moveTo(bedroom)"),
    ("Insert the toy in the chest", "command put(toy, chest)"),
    ("March to the garage", "command [garage]"),
    # phrasal verbs, particle next to the verb or after the object
    ("Pick up the toy", "command grab(toy)"),
    ("Pick the toy up", "command grab(toy)"),
    ("Bring the groceries in", "command put(groceries, _)"),
    ("Put away the groceries", "command put(groceries, _)"),
    ("Put the toys back in the chest", "command put(toy, chest)"),
    ("Please put the toys away in the chest.", "command put(toy, chest)"),
    ("Turn off the lights", "command"),
    # pronouns leave holes
    ("Put it on the countertop", "command put(_, countertop)"),
    ("Grab them", "command grab(_)"),
    ("Tell them a story", "command tell(_)"),
    ("Tell them dinner is ready", "command say('dinner is ready')"),
    # issue 10 (on purpose): an indirect question is asked directly (was say('if they need help'))
    ("Ask them if they need help", "command say('Do you need help?')"),
    ("Ask would you like some water", "command say('would you like some water')"),
    ("say when you are ready", "command say('when you are ready')"),
    # clause orders and openers
    ("Bring in the groceries when I arrive.", "command put(groceries, _) / event <when_approach()>"),
    ("When I arrive, bring in the groceries.", "event <when_approach()> / command put(groceries, _)"),
    ("Say hello when someone approaches the entry", "command say('hello') / event <when_approach()> [entry]"),
    ("As soon as the guests arrive say welcome", "event <when_approach()> / command say('welcome')"),
    ("Whenever someone comes in, say hi.", "event <when_approach()> / command say('hi')"),
    ("If they say no, go back to home base", "event <say('no')> / command moveTo(home base)"),
    ("Once someone is approaching say welcome", "event <when_approach()> / command say('welcome')"),
    ("When you hear yes, say thank you", "event <say('yes')> / command say('thank you')"),
    ("when you hear someone say stop go to the garage", "event <say('stop')> / command moveTo(garage)"),
    # issue 10 (on purpose): "them" resolves to the groceries (was put(_, countertop))
    ("When you receive the groceries put them on the countertop",
     "event <when_receive(groceries)> / command put(groceries, countertop)"),
    ("Until someone arrives, wait in the lobby", "event <when_approach()> / command [lobby]"),
    ("Go to the elevator before you go to the ballroom", "command moveTo(elevator) / event [ballroom]"),
    ("When the person is in the kitchen say hello", "event [kitchen] / command say('hello')"),
    ("Unless they say stop, keep going", "event <say('stop')> / command moveTo(_)"),
    # two commands joined by "and" (one clause); issue 10 (on purpose): it / them resolve (was put(_, ...))
    ("Pick up the toy and put it in the chest", "command grab(toy); put(toy, chest)"),
    ("Go to the kitchen, grab the groceries, and put them in the cabinets.",
     "command moveTo(kitchen); grab(groceries); put(groceries, cabinets)"),
    ("Say hello and go to the kitchen", "command say('hello'); moveTo(kitchen)"),
    ("Grab the toy, then put it in the chest", "command grab(toy); put(toy, chest)"),
    ("go grab the toy", "command grab(toy)"),  # "go" before a verb adds no move of its own
    # punctuation and quotes
    ('Say "when you are ready, come in" and go to the lobby',
     "command say('when you are ready, come in'); moveTo(lobby)"),
    ("Say 'good night' to the person", "command say('good night') [person]"),
    ("Say hello!!!", "command say('hello')"),
    ("groceries; kitchen", "command [groceries] / command [kitchen]"),
    ("Move to the bar. Say welcome to the bar celebration!",
     "command moveTo(bar) / command say('welcome to the bar celebration')"),
    # capitals
    ("PUT THE TOYS IN THE CHEST!", "command put(toy, chest)"),
    ("say HELLO", "command say('HELLO')"),
    ("Tell The Story Of Cinderella", "command tell(Cinderella)"),
    # contractions
    ("I'd like you to put the groceries away", "command put(groceries, _)"),
    ("Don't forget to say goodbye", "command say('goodbye')"),
    ("Let's go to the hallway", "command moveTo(hallway)"),
    ("when you're in the kitchen, say hi", "event [kitchen] / command say('hi')"),
    # filler words
    ("Could you tell the person the story of Three Little Pigs?", "command tell(Three Little Pigs) [person]"),
    ("OK robot, now go to the garage", "command moveTo(garage)"),
    ("After that go to the garage", "command moveTo(garage)"),
    ("Please, kindly, just grab the toy", "command grab(toy)"),
    # words no action takes
    ("Sing a song in the bedroom", "command [bedroom]"),
    ("Clean the kitchen", "command [kitchen]"),
    ("Wash the dishes", "command"),
    ("Stop.", "command"),
    # issue 10 (on purpose): "water" is unknown, so nothing is put (was put(_, _), filled with any item)
    ("bring water to the kitchen", "command [kitchen]"),
    # multi-word names, plurals and numbers
    ("Go to the visitor center then tell the person the directions to the visitor center",
     "command moveTo(visitor center); tell(directions to the visitor center) [person]"),
    ("Put the groceries in aisle one", "command put(groceries, _) [aisle_1]"),
    ("Head to aisle 3", "command moveTo(aisle_3)"),
    ("Go to the living room", "command moveTo(living room)"),
    ("tell the story of the three little pigs", "command tell(Three Little Pigs)"),
    ("put the toy in the cabinet", "command put(toy, cabinets)"),
    ("Bring the cold groceries in", "command put(groceries, _)"),
    ("Bring the groceries_cold in", "command put(groceries_cold, _)"),
]


@pytest.mark.parametrize("utterance, expected", PARAPHRASES, ids=[p[0][:40] for p in PARAPHRASES])
def test_paraphrase(parser, utterance, expected):
    assert shape(parser.parse(utterance)) == expected


def test_there_are_at_least_forty_paraphrases():
    assert len({u for u, _ in PARAPHRASES} - set(REFERENCE_HINTS)) >= 40


# ---------------------------------------------------------------- holes, speech and texts


def test_holes_carry_the_category_of_their_parameter(parser):
    (hint,) = parser.parse("when I arrive bring them in").commands
    assert hint.alternatives[0].args == (Hole(category="grabbable"), Hole(category="container"))


def test_a_missing_location_is_a_location_hole(parser):
    (hint,) = parser.parse("Come here").commands
    assert hint.alternatives == (ActionCall(action="moveTo", args=(Hole(category="location"),)),)


def test_speech_is_verbatim_with_punctuation_trimmed(parser):
    (hint,) = parser.parse('  say:  "Hello, how are   you?"  ').commands
    assert hint.alternatives[0].args == (Speech(text="Hello, how are you"),)


def test_unquoted_speech_keeps_inner_commas_and_case(parser):
    (hint,) = parser.parse("Say Hello, Sir, welcome!").commands
    assert hint.alternatives[0].args == (Speech(text="Hello, Sir, welcome"),)


def test_speech_is_never_invented(parser):
    hints = parser.parse("Say.")
    assert hints.commands == () and len(hints.clauses) == 1


def test_entities_inside_speech_are_not_detached(parser):
    hints = parser.parse("say the kitchen is clean")
    assert hints.detached == ()
    assert hints.commands[0].alternatives[0].args == (Speech(text="the kitchen is clean"),)


def test_the_subject_of_an_event_is_not_detached(parser):
    hints = parser.parse("when the person approaches the entry say hello")
    assert hints.clauses[0].detached == ("entry",)


def test_clause_texts_are_cut_from_the_utterance(parser):
    hints = parser.parse("Go to the kitchen and, when someone approaches, say hi.")
    assert [c.text for c in hints.clauses] == ["Go to the kitchen", "when someone approaches", "say hi"]
    assert [c.kind for c in hints.clauses] == ["command", "event", "command"]


def test_detached_entities_are_unique_and_in_order(parser):
    hints = parser.parse("Kitchen, garage, kitchen.")
    assert hints.detached == ("kitchen", "garage")


def test_whitespace_and_punctuation_only_give_no_clauses(parser):
    assert parser.parse("  ...  !? \n") == Hints()


def test_parsing_is_deterministic(parser, home):
    text = "when I arrive bring them in. Say hello and tell the story of Hamlet"
    first = parser.parse(text)
    assert all(Parser(home).parse(text) == first for _ in range(3))


# ---------------------------------------------------------------- alternatives


def _domain_with(home: Domain, action: dict) -> Domain:
    data = home.model_dump(mode="json")
    data["actions"].append(action)
    return Domain.model_validate(data)


def test_actions_no_argument_tells_apart_are_all_kept_in_domain_order(home):
    carry_off = {"name": "carry_off", "types": ["command"], "params": [{"name": "item", "category": "grabbable"}],
                 "lemmas": ["grab"]}
    (hint,) = Parser(_domain_with(home, carry_off)).parse("grab the toy").commands
    assert [a.describe() for a in hint.alternatives] == ["grab(toy)", "carry_off(toy)"]


def test_the_alternative_that_uses_what_was_said_wins(parser):
    (hint,) = parser.parse("tell them hello").commands  # say and tell share synsets; only say takes speech
    assert hint.alternatives == (ActionCall(action="say", args=(Speech(text="hello"),)),)


def test_an_unknown_synset_in_a_domain_is_a_domain_error(home):
    broken = {"name": "broken", "types": ["command"], "synsets": ["nosuchverb.v.01"], "lemmas": []}
    with pytest.raises(DomainError, match=re.escape("nosuchverb.v.01")):
        Parser(_domain_with(home, broken)).parse("dance")


def test_hypernym_depth_is_one():
    assert HYPERNYM_DEPTH == 1


# ---------------------------------------------------------------- other domains and worlds


def test_office_tell_takes_a_person_and_a_narrative(office_parser):
    hints = office_parser.parse("tell the person the directions to the visitor center")
    assert shape(hints) == "command tell(person, directions to the visitor center)"


def test_office_tell_without_a_person_leaves_a_person_hole(office_parser):
    (hint,) = office_parser.parse("tell the story of Hamlet").commands
    assert hint.alternatives[0].args == (Hole(category="person"), "Hamlet")


def test_office_has_no_trigger_for_approach(office_parser):
    hints = office_parser.parse("when someone approaches go to the lobby")
    assert hints.trigger is None and shape(hints) == "event / command moveTo(lobby)"


def test_world_names_missing_from_the_catalog_are_locations(reference_dir):
    case = load_case(reference_dir / "cases" / "T8_groceries_conditional.json")
    parser = Parser(case.domain, case.world)
    assert shape(parser.parse("go to the car")) == "command moveTo(car)"
    assert shape(parser.parse("bring the groceries from the car")) == "command put(groceries, _) [car]"


def test_world_names_are_unknown_without_the_world(parser):
    assert shape(parser.parse("go to the car")) == "command moveTo(_)"


# ---------------------------------------------------------------- pieces


def test_tokens_keep_contractions_and_quotes():
    tokens = tokenize("Don't say \"hi there\", it's late.")
    assert [t.text for t in tokens] == ["Don't", "say", '"hi there"', ",", "it's", "late", "."]
    assert [t.norm for t in tokens if t.is_word] == ["do", "say", "it", "late"]


def test_sentences_split_at_end_marks_outside_quotes():
    groups = sentences(tokenize('Say "stop. now". Go! Then; rest'))
    assert [[t.text for t in g] for g in groups] == [["Say", '"stop. now"'], ["Go"], ["Then"], ["rest"]]


def test_name_words_split_underscores_and_spaces():
    assert name_words("aisle_1") == ["aisle", "1"] and name_words("Three Little Pigs") == ["three", "little", "pigs"]


def test_suffix_candidates_cover_regular_and_irregular_forms():
    assert "approach" in suffix_candidates("approaches")
    assert "stop" in suffix_candidates("stopped")
    assert "bring" in suffix_candidates("brought")


def test_shipped_domain_lemmas_do_not_let_get_mean_grab():
    for name in ("home", "office"):
        data = json.loads((REPO / "domains" / f"{name}.json").read_text(encoding="utf-8"))
        for action in data["actions"]:
            if "command" in action["types"]:
                assert "get" not in action["lemmas"], (name, action["name"])

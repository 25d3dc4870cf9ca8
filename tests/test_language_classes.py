"""Each class of issue 10 through the command line: ``tabula parse`` (JSON) and ``tabula synthesize``.

Negation, spoken constraints, argument roles, coordination, counts, pronouns, event words, speech verbs
without quotes, unknown words, the JSON form, and the utterance length limits. Synthesis is tested where
it needs no later pipeline work (constraints are not yet enforced by synthesis): the program is right,
or a warning names the word.
"""

from __future__ import annotations

import json

import pytest

from conftest import REPO
from tabula.language import Parser
from tabula.language.parser import MAX_UTTERANCE_CHARS, MAX_UTTERANCE_WORDS
from tabula.model.load import load_case, load_domain
from tabula.model import Hole
from tabula.verify import parse_property

WORLDS = REPO / "tests" / "language" / "worlds"


def parsed(run_cli, domain: str, utterance: str) -> list[dict]:
    """The clauses ``tabula parse --case <world> --format json`` prints."""
    result = run_cli("parse", utterance, "--case", WORLDS / f"{domain}.json", "--format", "json")
    assert result.code == 0 and result.err == [], result.err
    return json.loads("\n".join(result.out))["clauses"]


def calls(clause: dict) -> list[str]:
    """``action(arg, ...)`` of the first alternative of each command (null: ``_``)."""
    return [f"{h['alternatives'][0]['action']}({', '.join('_' if v is None else v for v in h['alternatives'][0]['args'].values())})"
            for h in clause["commands"]]


@pytest.fixture
def synthesize(run_cli, tmp_path):
    """``synthesize(domain, utterance, sketch) -> CliResult`` on the corpus world of ``domain``."""

    def run(domain: str, utterance: str, sketch: list[str]):
        case = json.loads((WORLDS / f"{domain}.json").read_text(encoding="utf-8"))
        case["recordings"] = [{"utterance": utterance, "sketch": sketch}]
        path = tmp_path / "case.json"
        path.write_text(json.dumps(case), encoding="utf-8")
        return run_cli("synthesize", path)

    return run


# ---------------------------------------------------------------- negation


def test_a_negated_move_is_an_avoid_constraint_and_no_command(run_cli):
    (clause,) = parsed(run_cli, "home", "Don't go into the kitchen")
    assert clause["commands"] == [] and clause["detached"] == []
    assert clause["constraints"] == [{"kind": "avoid", "places": ["kitchen"], "text": "Don't go into the kitchen",
                                      "property": "always !at(kitchen)"}]


@pytest.mark.parametrize("utterance", ["Stay away from the spill", "Avoid the spill", "Keep out of the spill",
                                       "Never go to the spill", "Do not enter the spill"])
def test_avoid_phrases_never_detach_the_place(run_cli, utterance):
    (clause,) = parsed(run_cli, "store", utterance)
    assert clause["commands"] == [] and clause["detached"] == []
    assert [c["property"] for c in clause["constraints"]] == ["always !at(spill)"]


def test_without_going_through_keeps_the_move_and_avoids_the_place(run_cli):
    (clause,) = parsed(run_cli, "home", "Go to the bedroom without going through the hallway")
    assert calls(clause) == ["moveTo(bedroom)"]
    assert [c["property"] for c in clause["constraints"]] == ["always !at(hallway)"]


def test_a_negated_action_is_a_forbid_constraint_the_verifier_parses(run_cli):
    (clause,) = parsed(run_cli, "home", "don't pick up the toy")
    assert clause["commands"] == []
    (constraint,) = clause["constraints"]
    assert constraint["kind"] == "forbid" and constraint["property"] == "always !grab(toy)"
    assert constraint["action"] == {"action": "grab", "args": {"item": "toy"}}
    parse_property(constraint["property"], load_domain("home"))


def test_not_before_an_entity_excludes_it(run_cli):
    (clause,) = parsed(run_cli, "home", "Go to the kitchen but not the garage")
    assert calls(clause) == ["moveTo(kitchen)"] and clause["detached"] == []
    assert [c["property"] for c in clause["constraints"]] == ["always !at(garage)"]


def test_a_negated_verb_naming_nothing_is_reported_never_done(run_cli):
    (clause,) = parsed(run_cli, "home", "Don't touch the toy")
    assert clause["commands"] == [] and clause["detached"] == [] and clause["constraints"] == []
    assert [(w["word"], w["kind"]) for w in clause["unused"]] == [("touch", "verb"), ("toy", "object")]


def test_synthesis_never_goes_to_a_place_said_to_avoid(synthesize):
    result = synthesize("home", "Don't go into the kitchen", ["home base", "hallway", "bedroom"])
    assert result.code == 0 and not any("kitchen" in line for line in result.out[1:] if line.startswith("  ")), result.out  # [0]: the title


@pytest.mark.parametrize("utterance, command", [
    ("Take the toy to the chest but not through the hallway", "put(toy, chest)"),
    ("Go to the kitchen, never via the hallway", "moveTo(kitchen)"),
    ("Bring the groceries to the cabinets, not past the hallway", "put(groceries, cabinets)"),
])
def test_a_negated_path_without_a_verb_is_avoided_not_visited(run_cli, synthesize, utterance, command):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == [command] and not clause.get("detached")
    assert [c["property"] for c in clause["constraints"]] == ["always !at(hallway)"]
    result = synthesize("home", utterance, ["home base", "living room", "kitchen"])
    steps = [line for line in result.out if line.startswith("  ")]
    assert result.code == 0 and steps and not any("hallway" in line for line in steps), result.out
    through = synthesize("home", utterance, ["home base", "hallway", "kitchen"])
    assert through.code == 2 and "the spoken and the sketched intent disagree" in through.err[0], through.err


def test_synthesis_of_stay_away_from_the_spill_does_not_visit_it(synthesize):
    result = synthesize("store", "Stay away from the spill", ["charging station", "entrance", "aisle_1"])
    assert result.code == 0 and not any("spill" in line or "aisle_3" in line for line in result.out[1:] if line.startswith("  ")), result.out


# ---------------------------------------------------------------- spoken constraints


@pytest.mark.parametrize("utterance, expected", [
    ("do not go to the garage until you have been to the kitchen", "(!at(garage) until at(kitchen)) | always !at(garage)"),
    ("Go to the kitchen before the garage", "(!at(garage) until at(kitchen)) | always !at(garage)"),
    ("Go to the garage only after you have been to the kitchen", "(!at(garage) until at(kitchen)) | always !at(garage)"),
    ("Keep checking the hallway", "always eventually at(hallway)"),
    ("Patrol the hallway and the bedroom", "always eventually at(hallway) & always eventually at(bedroom)"),
])
def test_spoken_constraints_are_properties_of_the_verifier(run_cli, utterance, expected):
    clauses = parsed(run_cli, "home", utterance)
    (constraint,) = [c for clause in clauses for c in clause["constraints"]]
    assert constraint["property"] == expected
    case = load_case(WORLDS / "home.json")
    parse_property(constraint["property"], case.domain, {e.name for e in case.domain.catalog} | set(case.world.names))


def test_a_plain_sequence_of_moves_is_commands_not_a_constraint(run_cli):
    (clause,) = parsed(run_cli, "home", "First go to the kitchen, then go to the garage")
    assert calls(clause) == ["moveTo(kitchen)", "moveTo(garage)"] and clause["constraints"] == []


def test_an_order_without_a_move_names_its_place_not_detached(run_cli):
    command, event = parsed(run_cli, "home", "do not go to the garage until you have been to the kitchen")
    assert command["commands"] == [] and command["detached"] == [] and event["detached"] == []
    assert event["opener"] == "until" and "trigger" not in event


def test_synthesis_of_a_patrol_visits_its_place(synthesize):
    result = synthesize("home", "Keep checking the hallway", ["home base", "hallway"])
    assert result.code == 0 and "  1. at hallway: (nothing)" in result.out and result.err == [], result


# ---------------------------------------------------------------- argument roles


@pytest.mark.parametrize("domain, utterance, expected", [
    ("home", "Take the toy to the chest", ["put(toy, chest)"]),
    ("home", "Bring the groceries to the kitchen", ["put(groceries, kitchen)"]),
    ("home", "Carry the toy into the bedroom", ["put(toy, bedroom)"]),
    ("home", "Move the groceries to the cabinets", ["put(groceries, cabinets)"]),
    ("hospital", "Take the visitor to the elevator", ["moveTo(visitor)", "moveTo(elevator)"]),
    ("hospital", "Escort the visitor to the pharmacy", ["moveTo(visitor)", "moveTo(pharmacy)"]),
    ("hospital", "Walk the visitor to the waiting room", ["moveTo(visitor)", "moveTo(waiting room)"]),
    ("home", "Deliver the message to the person", ["tell(message)"]),
    ("office", "Deliver the message to the person", ["tell(person, message)"]),
    ("hospital", "Hand the brochure to the visitor", ["put(brochure, visitor)"]),
    ("hospital", "Give the visitor a brochure", ["put(brochure, visitor)"]),
])
def test_roles_follow_the_categories_of_the_domain(run_cli, domain, utterance, expected):
    (clause,) = parsed(run_cli, domain, utterance)
    assert calls(clause) == expected


def test_synthesis_delivers_the_item_where_it_was_said(synthesize):
    result = synthesize("home", "Take the toy to the chest", ["home base", "living room"])
    assert result.code == 0 and "  2. at chest (inferred): put(toy, chest)" in result.out, result.out


def test_synthesis_escorts_a_person_and_never_grabs_them(synthesize):
    result = synthesize("hospital", "Take the visitor to the elevator", ["charging station", "entrance", "elevator"])
    assert result.code == 0 and not any("grab" in line for line in result.out)
    assert "  1. at visitor: (nothing)" in result.out and "  2. at elevator: (nothing)" in result.out


# ---------------------------------------------------------------- coordination, counts, pronouns


@pytest.mark.parametrize("domain, utterance, expected", [
    ("home", "pick up the toy and the groceries", ["grab(toy)", "grab(groceries)"]),
    ("store", "go to the entrance, then to the produce section, then back to the cashiers",
     ["moveTo(entrance)", "moveTo(produce_section)", "moveTo(cashiers)"]),
    ("office", "visit the mail room, the printer room and the kitchen",
     ["moveTo(mail room)", "moveTo(printer room)", "moveTo(kitchen)"]),
    ("home", "say 'dinner is ready' three times", ["say(dinner is ready)"] * 3),
    ("home", "say hello twice", ["say(hello)"] * 2),
    ("home", "grab the groceries and put them in the cabinets", ["grab(groceries)", "put(groceries, cabinets)"]),
    ("home", "pick up the toy and put it in the chest", ["grab(toy)", "put(toy, chest)"]),
    ("home", "pick up the toy and the groceries and put them in the chest", ["grab(toy)", "grab(groceries)", "put(_, chest)"]),
])
def test_coordination_counts_and_pronouns(run_cli, domain, utterance, expected):
    (clause,) = parsed(run_cli, domain, utterance)
    assert calls(clause) == expected


@pytest.mark.parametrize("utterance, expected, sketch", [
    ("put the groceries in the cabinets and the toy in the chest", ["put(groceries, cabinets)", "put(toy, chest)"],
     ["home base", "garage", "kitchen", "living room"]),
    ("take the groceries to the cabinets and the toy to the chest", ["put(groceries, cabinets)", "put(toy, chest)"],
     ["home base", "garage", "kitchen", "living room"]),
    # the sketch of this one skips the kitchen, where nothing is to be done (through it A* takes seconds: the
    # kitchen visit needs a created chest: docs/synthesis.md, "Known slow cases")
    ("take the groceries and the toy to the chest", ["put(groceries, chest)", "put(toy, chest)"],
     ["home base", "garage", "living room"]),
])
def test_each_coordinated_item_goes_to_its_own_place(run_cli, synthesize, utterance, expected, sketch):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected and not clause.get("detached")
    result = synthesize("home", utterance, sketch)
    text = "\n".join(result.out)
    assert result.code == 0 and all(c in text for c in expected), result.out


@pytest.mark.parametrize("utterance, expected, detached, dropped", [
    # the fridge is no place of the world: the groceries are never put in the toy's place instead
    ("put the groceries in the fridge and the toy in the chest", ["put(toy, chest)"], ["groceries"], "groceries"),
    ("put the groceries in the fridge and the toy in the cabinets", ["put(toy, cabinets)"], ["groceries"], "groceries"),
    ("put the groceries and the toy in the fridge", [], ["groceries", "toy"], None),
    # take X to an unknown place: take is read as grab (as it is alone), the toy still goes to its own chest
    ("take the groceries to the fridge and the toy to the chest", ["grab(groceries)", "put(toy, chest)"], [], None),
    ("take the groceries to the fridge", ["grab(groceries)"], [], None),
])
def test_an_unknown_place_of_one_coordinated_item_is_never_filled_with_anothers(run_cli, utterance, expected, detached,
                                                                                 dropped):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected and clause.get("detached", []) == detached
    (report,) = clause["unused"]
    assert (report["word"], report["kind"]) == ("fridge", "place")
    if dropped:
        assert report["reason"].endswith(f"'put' was not done for {dropped}")


def test_the_program_never_puts_an_item_in_another_items_place(synthesize):
    result = synthesize("home", "put the groceries in the fridge and the toy in the chest",
                        ["home base", "garage", "kitchen", "living room"])
    text = "\n".join(result.out)
    assert result.code == 0 and "put(toy, chest)" in text and "put(groceries, chest)" not in text, result.out
    assert any("'fridge' is no place of the world or the catalog: 'put' was not done for groceries" in line
               for line in result.err), result.err


def test_a_later_item_is_delivered_to_its_own_place_when_the_first_items_is_unknown(synthesize):
    result = synthesize("home", "take the groceries to the fridge and the toy to the chest",
                        ["home base", "garage", "kitchen", "living room"])
    text = "\n".join(result.out)
    assert result.code == 0 and "grab(groceries)" in text and "put(toy, chest)" in text, result.out
    assert "put(groceries, chest)" not in text, result.out  # (the robot may set the groceries down to free its hands)
    assert any("'fridge' is no place of the world or the catalog" in line for line in result.err), result.err


def test_or_makes_alternatives_of_one_command(run_cli):
    (clause,) = parsed(run_cli, "home", "go to the kitchen or the garage")
    (hint,) = clause["commands"]
    assert [a["args"]["destination"] for a in hint["alternatives"]] == ["kitchen", "garage"]


@pytest.mark.parametrize("utterance, command, schedule", [
    ("check on the person every 10 minutes", "moveTo(person)", "every 10 minutes"),
    ("say hello every 5 minutes", "say(hello)", "every 5 minutes"),  # the speech stops before it
    ("visit the kitchen each morning", "moveTo(kitchen)", "each morning"),
    ("go to the garage every hour", "moveTo(garage)", "every hour"),
    ("check on the person twice a day", "moveTo(person)", "twice a day"),  # was two moves and 'day' an object
    ("say hello 3 times per week", "say(hello)", "3 times per week"),  # the speech stops before it
])
def test_a_schedule_is_reported_never_dropped(run_cli, synthesize, utterance, command, schedule):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == [command]
    assert [(w["word"], w["reason"].startswith("is a schedule")) for w in clause["unused"]] == [(schedule, True)]
    result = synthesize("home", utterance, ["home base", "hallway"])
    assert result.code == 0 and any(f"'{schedule}' is a schedule" in line for line in result.err), result.err


@pytest.mark.parametrize("utterance, command, word, reason", [
    ("bring the groceries to the kitchen quickly", "put(groceries, kitchen)", "quickly", "says how"),
    ("carefully put the toy in the chest", "put(toy, chest)", "carefully", "says how"),
    ("go fast to the kitchen", "moveTo(kitchen)", "fast", "says how"),
    ("gently bring the toy to the chest", "put(toy, chest)", "gently", "says how"),
    ("maybe go to the kitchen", "moveTo(kitchen)", "maybe", "makes it uncertain"),
    ("go to the kitchen promptly", "moveTo(kitchen)", "promptly", "says how"),  # any lone -ly word (was an object)
    ("say hello politely", "say(hello)", "politely", "says how"),  # the speech stops before it
    ("say hello politely twice", "say(hello)", "politely", "says how"),
    ("bring quickly the groceries to the kitchen", "put(groceries, kitchen)", "quickly", "says how"),  # was kitchen
])
def test_a_manner_or_a_hedge_is_reported_never_dropped(run_cli, synthesize, utterance, command, word, reason):
    """Never silent: the program cannot honour how a thing is done, or that it may not be wanted; each such
    word is a warning (it was a filler the parser passed over without a word: "walk slowly")."""
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == [command] * (2 if "twice" in utterance else 1)
    assert [(w["word"], w["kind"], w["reason"].split(",")[0]) for w in clause["unused"]] == [(word, "word", reason)]
    result = synthesize("home", utterance, ["home base", "garage", "kitchen"])
    assert result.code == 0 and any(f"'{word}' {reason}" in line for line in result.err), result.err


@pytest.mark.parametrize("utterance, command, forbidden", [
    ("bring the groceries and the toy to the kitchen, except the toy", "put(groceries, kitchen)", "put(toy, kitchen)"),
    ("bring the groceries and the toy to the kitchen but not the toy", "put(groceries, kitchen)", "put(toy, kitchen)"),
])
def test_an_item_said_and_then_excluded_is_not_delivered(run_cli, synthesize, utterance, command, forbidden):
    """The exclusion wins over the list it corrects: the toy is neither delivered nor reported as taken by
    nothing (after a comma, "except" was read as a verb: the toy went to the kitchen with a false warning)."""
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == [command]
    assert [c["kind"] for c in clause["constraints"]] == ["forbid"] and clause["unused"] == []
    result = synthesize("home", utterance, ["home base", "garage", "bedroom", "kitchen"])
    text = "\n".join(result.out)
    assert result.code == 0 and command in text and "put(toy" not in text.split("keeps:")[0], result.out
    assert f"keeps: always !{forbidden}" in text, result.out


def test_excluding_the_only_item_is_a_contradiction_with_a_reason(run_cli, synthesize):
    (clause,) = parsed(run_cli, "home", "bring the toy to the kitchen but not the toy")
    assert calls(clause) == ["put(toy, kitchen)"]  # kept: dropping it would say nothing
    result = synthesize("home", "bring the toy to the kitchen but not the toy", ["home base", "bedroom", "kitchen"])
    assert result.code == 1 and result.err, (result.out, result.err)


@pytest.mark.parametrize("utterance, time", [
    ("at 5 pm, go to the kitchen", "at 5 pm"),
    ("go to the kitchen at 5:30", "at 5:30"),  # was silent: the digits and the colon are no words
    ("go to the kitchen at 7 o'clock", "at 7 o'clock"),
    ("go to the kitchen at noon", "at noon"),  # was "'noon' is no place"
    ("go to the kitchen tomorrow", "tomorrow"),
    ("go to the kitchen in the morning", "in the morning"),
    ("go to the kitchen on monday", "on monday"),
    ("go to the kitchen in 10 minutes", "in 10 minutes"),  # was silent
    ("in a few minutes go to the kitchen", "in a few minutes"),
    ("go to the kitchen later", "later"),  # was silent: a grammar word
    ("go to the kitchen before noon", "before noon"),  # was an unknown object
    ("go to the kitchen after 5 pm", "after 5 pm"),
    ("go to the kitchen until midnight", "until midnight"),
])
def test_a_time_is_reported_never_dropped(run_cli, synthesize, utterance, time):
    """Never silent: a program runs when it is started or on its event, so a time said for a command is a
    warning, shown as typed."""
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == ["moveTo(kitchen)"]
    assert [(w["word"], w["reason"].startswith("is a time")) for w in clause["unused"]] == [(time, True)]
    result = synthesize("home", utterance, ["home base", "kitchen"])
    assert result.code == 0 and any(f"'{time}' is a time" in line or f'"{time}" is a time' in line
                                    for line in result.err), result.err


EVERY = ("stands for all of them, which is not supported: one is left open (synthesis picks it along the sketch; "
         "name each one, or sketch each one)")


@pytest.mark.parametrize("utterance, said", [("Go to every room", "every room"), ("Visit all the rooms", "all the rooms"),
                                             ("Check each of the rooms", "each of the rooms"), ("Go everywhere", "everywhere")])
def test_all_of_a_category_is_reported_never_one_silently(run_cli, synthesize, utterance, said):
    """Was silent: the category noun stood for one hole, so 'every' was lost and one room was visited."""
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == ["moveTo(_)"]
    assert clause["unused"] == [{"word": said, "kind": "word", "suggestions": [], "reason": EVERY}]
    result = synthesize("home", utterance, ["home base", "kitchen"])
    assert result.code == 0 and f"tabula synthesize: warning: recording 0: '{said}' {EVERY}" in result.err


def test_all_of_the_named_items_is_no_report(run_cli):
    (clause,) = parsed(run_cli, "home", "Put all the toys in the chest")
    assert calls(clause) == ["put(toy, chest)"] and clause["unused"] == []


@pytest.mark.parametrize("utterance", ["Every time the person arrives, go to the kitchen",
                                       "Go to the kitchen every time the person arrives",
                                       "Each time the person arrives, go to the kitchen"])
def test_every_time_opens_an_event(run_cli, utterance):
    clauses = parsed(run_cli, "home", utterance)
    event = next(c for c in clauses if c["kind"] == "event")
    assert event["opener"] in ("every time", "each time") and event["trigger"] is not None
    assert [calls(c) for c in clauses if c["kind"] == "command"] == [["moveTo(kitchen)"]]
    assert all(c["unused"] == [] for c in clauses)


def test_every_time_with_no_event_is_a_schedule_and_never_speech(run_cli):
    (clause,) = parsed(run_cli, "home", "Say hello every time")
    assert calls(clause) == ["say(hello)"]
    assert [w["word"] for w in clause["unused"]] == ["every time"]
    assert clause["unused"][0]["reason"].startswith("is a schedule")


def test_before_and_after_a_place_stay_an_order(run_cli):
    (clause,) = parsed(run_cli, "home", "go to the garage before the kitchen")
    assert calls(clause) == ["moveTo(garage)"] and clause["unused"] == []
    assert [c["kind"] for c in clause["constraints"]] == ["order"]


def test_a_noun_ending_in_ly_is_still_an_unknown_object(run_cli):
    (clause,) = parsed(run_cli, "home", "bring the family to the kitchen")
    assert [(w["word"], w["kind"]) for w in clause["unused"]] == [("family", "object")]


@pytest.mark.parametrize("utterance, expected", [
    ("go home", ["moveTo(home base)"]),
    ("please come back home", ["moveTo(home base)"]),
    ("go to the kitchen and then head home", ["moveTo(kitchen)", "moveTo(home base)"]),
])
def test_home_after_a_move_is_the_robots_start_place(run_cli, utterance, expected):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected and clause["unused"] == []


def test_home_where_someone_else_goes_is_no_place_of_the_robot(run_cli):
    event, command = parsed(run_cli, "home", "when I get home, bring in the groceries")
    assert event["detached"] == [] and calls(command) == ["put(groceries, _)"]


@pytest.mark.parametrize("domain, utterance, verb", [
    ("hospital", "stay out of radiology unless I tell you otherwise", "tell"),  # was a trigger say('otherwise')
    ("home", "if they say so, go to the kitchen", "say"),  # was a trigger say('so')
    ("home", "say something", "say"),  # the robot said "something"
])
def test_words_standing_for_speech_are_no_speech(run_cli, domain, utterance, verb):
    clauses = parsed(run_cli, domain, utterance)
    assert all(c.get("trigger") is None for c in clauses)
    assert not any(call.startswith("say(") for c in clauses for call in calls(c))
    assert verb in [w["word"] for c in clauses for w in c["unused"] if w["kind"] == "verb"]


def test_a_time_is_shown_from_its_tokens_never_from_dropped_characters():
    from tabula.language import parse_utterance
    from tabula.model.load import load_domain

    hints = parse_utterance("go to the kitchen at 5<>\x1b:30 pm", load_domain("home"))
    assert [w.word for c in hints.clauses for w in c.unused] == ["at 5:30 pm"]


def test_a_time_inside_quoted_speech_is_said():
    from tabula.language import parse_utterance
    from tabula.model.load import load_domain

    hints = parse_utterance("say 'see you at 5 pm tomorrow'", load_domain("home"))
    assert [w.word for c in hints.clauses for w in c.unused] == []


def test_a_count_past_the_limit_is_reported(run_cli):
    (clause,) = parsed(run_cli, "home", "say hello 50 times")
    assert calls(clause) == ["say(hello)"] and [w["word"] for w in clause["unused"]] == ["50 times"]


def test_synthesis_of_visits_in_a_list(synthesize):
    result = synthesize("office", "visit the mail room, the printer room and the kitchen", ["home base", "lobby"])
    assert result.code == 0, result.err
    text = "\n".join(result.out)
    assert text.index("at mail room") < text.index("at printer room") < text.index("at kitchen")


def test_synthesis_resolves_the_pronoun(synthesize):
    result = synthesize("home", "grab the groceries and put them in the cabinets", ["home base", "garage", "kitchen"])
    assert result.code == 0 and "  2. at cabinets: put(groceries, cabinets)" in result.out, result.out


# ---------------------------------------------------------------- event words


@pytest.mark.parametrize("utterance, opener", [
    ("when I arrive say hello", "when"), ("whenever someone comes in say hi", "whenever"),
    ("if they say yes go to the kitchen", "if"), ("once someone arrives say hi", "once"),
    ("as soon as I arrive say hi", "as soon as"), ("after you visit the kitchen go to the garage", "after"),
    ("before you go to the garage say bye", "before"), ("until I say stop patrol the hallway", "until"),
    ("unless they say stop keep going", "unless"),
])
def test_every_event_clause_names_its_opener(run_cli, utterance, opener):
    clauses = parsed(run_cli, "home", utterance)
    assert [c["opener"] for c in clauses if c["kind"] == "event"] == [opener]
    assert all("opener" not in c for c in clauses if c["kind"] == "command")


def test_a_greeting_before_an_escort_is_said_where_the_person_is(run_cli, synthesize):
    utterance = "When a customer comes in, greet them and walk them to the bakery"
    (_, clause) = parsed(run_cli, "store", utterance)
    assert calls(clause) == ["moveTo(customer)", "say(Hello!)", "moveTo(bakery)"]
    result = synthesize("store", utterance, ["charging station", "entrance", "bakery"])
    assert result.code == 0, result.err
    assert result.out[1:4] == ["  on approach: go to customer", '  1. at customer: say("Hello!")',
                               "  2. at bakery: (nothing)"], result.out


def test_an_unless_condition_with_no_event_is_reported_and_never_visited(run_cli, synthesize):
    clauses = parsed(run_cli, "home", "Go to the kitchen unless someone is in the garage")
    assert clauses[1]["opener"] == "unless" and not clauses[1].get("detached")
    assert [w["word"] for w in clauses[1]["unused"]] == ["unless", "garage"]
    result = synthesize("home", "Go to the kitchen unless someone is in the garage", ["home base", "kitchen"])
    steps = [line for line in result.out if line.startswith("  ")]
    assert result.code == 0 and steps and not any("garage" in line for line in steps), result.out
    assert any("'garage' is in an 'unless' condition" in line for line in result.err), result.err


def test_until_and_unless_are_never_the_branch_condition():
    parser = Parser(load_domain("home"))
    hints = parser.parse("patrol the hallway until I say stop")
    assert hints.clauses[1].trigger is not None and hints.trigger is None
    assert [o for o, _ in hints.events] == ["until"]
    assert parser.parse("unless they say stop, keep going").trigger is None
    assert parser.parse("when I arrive, patrol the hallway until I say stop").trigger.action == "when_approach"


# ---------------------------------------------------------------- speech verbs without quotes


@pytest.mark.parametrize("domain, utterance, expected", [
    ("hospital", "greet them", ["say(Hello!)"]),
    ("hospital", "welcome the visitor", ["say(Welcome!)"]),
    ("home", "thank the person", ["say(Thank you!)"]),
    ("home", "go to the kitchen, thank you", ["moveTo(kitchen)"]),  # politeness, not a command
    ("hospital", "ask them if they need a wheelchair", ["say(Do you need a wheelchair?)"]),
    ("hospital", "ask the visitor whether they would like a brochure", ["say(Would you like a brochure?)"]),
    ("store", "ask the customer where they want to go", ["say(Where do you want to go?)"]),
    ("home", "tell them to wait in the hallway", ["say(Please wait in the hallway.)"]),
    # someone the world does not know, spoken to: was say('the nurse') and a condition "if she needs help"
    ("hospital", "ask the nurse if she needs help", ["say(Do you need help?)"]),
    ("hospital", "ask the customer what they need", ["say(What do you need?)"]),  # was say('the customer what ...')
    ("hospital", "tell the new porter to wait here", ["say(Please wait here.)"]),
    ("hospital", "tell the story to the visitor", ["tell(visitor, _)"]),  # no request: "to" and no verb
])
def test_speech_verbs_without_quotes_say_what_is_meant(run_cli, domain, utterance, expected):
    (clause,) = parsed(run_cli, domain, utterance)
    assert calls(clause) == expected


def test_synthesis_says_the_greeting_and_the_direct_question(synthesize):
    result = synthesize("hospital", "Greet the visitor and ask them if they need a wheelchair", ["charging station", "entrance"])
    assert result.code == 0 and '  1. at visitor: say("Hello!"); say("Do you need a wheelchair?")' in result.out, result.out


# ---------------------------------------------------------------- unknown words


def test_unknown_verbs_are_reported(run_cli):
    (clause,) = parsed(run_cli, "office", "Photocopy the printout and staple it")
    assert clause["commands"] == [] and clause["detached"] == ["printout"]
    assert [(w["word"], w["kind"]) for w in clause["unused"]] == [("photocopy", "verb"), ("staple", "verb")]


def test_an_unknown_object_is_never_replaced_by_another(run_cli):
    (clause,) = parsed(run_cli, "home", "pick up the stapler")
    assert clause["commands"] == []
    assert clause["unused"] == [{"word": "stapler", "kind": "object", "suggestions": [],
                                 "reason": "is no object of the world or the catalog: 'pick up' was not done"}]


SPEAKER_PLACE = ("is the speaker, whom the robot cannot locate: the place is left open "
                 "(synthesis fills it from the world along the sketch)")


@pytest.mark.parametrize("utterance, expected", [
    ("Bring me the groceries", ["put(groceries, _)"]),
    ("Bring the groceries to me", ["put(groceries, _)"]),
    ("Bring us the toy", ["put(toy, _)"]),
    ("Come to me", ["moveTo(_)"]),
])
def test_the_speaker_as_a_place_is_reported_and_the_place_left_open(run_cli, utterance, expected):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected
    speaker = [w for w in clause["unused"] if w["word"] in ("me", "us")]
    assert speaker == [{"word": speaker[0]["word"], "kind": "place", "suggestions": [], "reason": SPEAKER_PLACE}]


@pytest.mark.parametrize("utterance, verb", [("Take me home", "take home"), ("Bring me to the kitchen", "bring"),
                                             ("Take us to the garage", "take")])
def test_the_speaker_as_what_is_taken_drops_the_command(run_cli, utterance, verb):
    (clause,) = parsed(run_cli, "home", utterance)
    assert clause["commands"] == []
    assert {"word": utterance.split()[1], "kind": "object", "suggestions": [],
            "reason": f"is the speaker, whom the robot cannot locate: {verb!r} was not done"} in clause["unused"]


def test_the_person_given_something_is_no_place_left_open(run_cli):
    (clause,) = parsed(run_cli, "home", "Give the person the groceries")
    assert calls(clause) == ["put(groceries, person)"] and clause["unused"] == []
    (clause,) = parsed(run_cli, "home", "Follow me to the kitchen")  # a place said: 'me' is no place left open
    assert calls(clause) == ["moveTo(kitchen)"] and [w["word"] for w in clause["unused"]] == ["follow"]


@pytest.mark.parametrize("utterance", ["Bring me a glass of water", "Bring the person a glass of water"])
def test_an_unknown_object_after_the_recipient_drops_the_command(run_cli, synthesize, utterance):
    (clause,) = parsed(run_cli, "home", utterance)
    assert clause["commands"] == []
    assert [(w["word"], w.get("reason", "")) for w in clause["unused"]] == [
        ("glass", "is no object of the world or the catalog: 'bring' was not done"),
        ("water", "is no object of the world or the catalog: 'bring' was not done")]
    result = synthesize("home", utterance, ["home base", "garage", "kitchen"])
    assert result.code == 0 and not any("put(" in line or "grab(" in line for line in result.out), result.out
    assert ("tabula synthesize: warning: recording 0: 'glass' is no object of the world or the catalog: "
            "'bring' was not done; 'water' is no object of the world or the catalog: 'bring' was not done") in result.err


def test_a_person_named_by_a_pronoun_is_not_grabbed(run_cli):
    (clause,) = parsed(run_cli, "hospital", "Tell the visitor the directions to the elevator and offer to take them there")
    assert calls(clause) == ["tell(visitor, directions to the elevator)"]
    assert {"word": "visitor", "kind": "object", "suggestions": [],
            "reason": "is not grabbable: 'take' was not done"} in clause["unused"]
    (clause,) = parsed(run_cli, "home", "Greet the person and pick them up")
    assert not any(c.startswith("grab") for c in calls(clause))
    (clause,) = parsed(run_cli, "home", "Find the groceries and take them to the kitchen")
    assert "put(groceries, kitchen)" in calls(clause)


def test_a_verb_read_through_a_broader_sense_says_so(run_cli, synthesize):
    (clause,) = parsed(run_cli, "office", "Don't disturb the people in the conference room")
    assert [c["property"] for c in clause["constraints"]] == ["always !at(conference room)"]
    assert clause["unused"] == [{"word": "disturb", "kind": "verb", "suggestions": [], "reason":
                                 "names no action itself: it is read as moveTo, through a broader sense of it (WordNet)"}]
    (clause,) = parsed(run_cli, "home", "Stroll to the kitchen")  # a lemma of the domain: no guess, no report
    assert calls(clause) == ["moveTo(kitchen)"] and clause["unused"] == []
    (clause,) = parsed(run_cli, "home", "Return the toy to the chest")  # a delivery verb: the move is not used
    assert calls(clause) == ["put(toy, chest)"] and clause["unused"] == []
    result = synthesize("office", "Don't disturb the people in the conference room", ["home base", "mail room"])
    assert result.code == 0
    assert "'disturb' names no action itself: it is read as moveTo, through a broader sense of it (WordNet)" in \
        "\n".join(result.err)


def test_a_broader_sense_is_no_guess_without_wordnet():
    from tabula.language.lexicon import Lexicon
    domain = load_domain("office")
    assert not Lexicon(domain, None).broadened("disturb")
    assert Lexicon(domain, None).actions("disturb") == ()


def test_a_typo_gets_a_suggestion(run_cli):
    (clause,) = parsed(run_cli, "office", "go to the mailroom")
    assert clause["unused"][0]["word"] == "mailroom" and clause["unused"][0]["suggestions"] == ["mail room"]
    (clause,) = parsed(run_cli, "home", "pick up the toi")
    assert clause["commands"] == [] and clause["unused"][0]["suggestions"] == ["toy"]


def test_names_match_whatever_their_case(run_cli, write_case):
    (clause,) = parsed(run_cli, "hospital", "Go to the Waiting Room")
    assert calls(clause) == ["moveTo(waiting room)"]
    world = {"format": "tabula-case/1", "domain": "home", "world": {"regions": ["home base", "Kitchen"]},
             "recordings": [{"utterance": "", "sketch": ["home base", "Kitchen"]}]}
    result = run_cli("parse", "go to the kitchen", "--case", write_case(world), "--format", "json")
    assert json.loads("\n".join(result.out))["clauses"][0]["commands"][0]["alternatives"][0]["args"] == {
        "destination": "Kitchen"}


def test_synthesize_warns_of_every_unused_word(synthesize):
    result = synthesize("office", "Photocopy the printout and staple it", ["home base", "mail room"])
    assert result.code == 0
    assert "tabula synthesize: warning: recording 0: 'photocopy' matched no action; 'staple' matched no action" in result.err


def test_synthesize_warns_of_an_unknown_object_with_a_suggestion(synthesize):
    result = synthesize("home", "Pick up the toi", ["home base", "living room"])
    assert result.code == 0 and not any("grab" in line for line in result.out)
    assert ("tabula synthesize: warning: recording 0: 'toi' is no object of the world or the catalog: "
            "'pick up' was not done (did you mean toy?)") in result.err


# ---------------------------------------------------------------- text output and limits


def test_text_output_shows_opener_constraints_and_unused_words(run_cli):
    result = run_cli("parse", "Don't go into the kitchen until I say ok. Photocopy it", "--case", WORLDS / "home.json")
    assert result.out == [
        "clause 1 (command): Don't go into the kitchen",
        "  constraint (avoid): always !at(kitchen)",
        "clause 2 (event): until I say ok",
        "  opener: until",
        "  trigger: say('ok')",
        "clause 3 (command): Photocopy it",
        "  unused verb: 'photocopy' matched no action",
    ]


def test_a_long_utterance_parses_in_one_pass():
    hints = Parser(load_domain("home")).parse("if " * 800)
    assert len(hints.clauses) == 1 and hints.commands == ()


@pytest.mark.parametrize("text, message", [
    ("if " * 10_000, f"longer than {MAX_UTTERANCE_CHARS} characters"),
    ("a " * 10_000, f"more than {MAX_UTTERANCE_WORDS} words"),
])
def test_an_utterance_past_the_limits_is_refused_with_one_line(run_cli, text, message):
    result = run_cli("parse", text)
    assert result.code == 2 and result.out == [] and len(result.err) == 1
    assert result.err[0].startswith("tabula parse: error: utterance: ") and message in result.err[0]


def test_the_longest_utterance_allowed_still_parses():
    text = ("go to the kitchen and " * (MAX_UTTERANCE_WORDS // 5))[:MAX_UTTERANCE_CHARS]
    assert len(Parser(load_domain("home")).parse(text).commands) == MAX_UTTERANCE_WORDS // 5


# ---------------------------------------------------------------- pronouns into the previous recording


@pytest.mark.parametrize("utterance, previous, expected", [
    ("put them in the cabinets", "when I arrive, grab the groceries", ["put(groceries, cabinets)"]),
    ("put them in the cabinets", None, ["put(_, cabinets)"]),
    ("put them in the cabinets", "pick up the toy and the groceries", ["put(_, cabinets)"]),  # two agree: a hole
    ("put it in the chest", "pick up the toy and the groceries", ["put(toy, chest)"]),  # "it" is singular
    # the utterance's own candidates come first, even when they are ambiguous
    ("pick up the toy and the groceries and put them in the chest", "grab the groceries",
     ["grab(toy)", "grab(groceries)", "put(_, chest)"]),
])
def test_a_pronoun_may_point_into_the_previous_recording(run_cli, utterance, previous, expected):
    extra = ("--after", previous) if previous else ()
    result = run_cli("parse", utterance, "--case", WORLDS / "home.json", "--format", "json", *extra)
    assert result.code == 0, result.err
    (clause,) = json.loads("\n".join(result.out))["clauses"]
    assert calls(clause) == expected


def test_a_session_reads_the_previous_recording_for_pronouns(tmp_path):
    from tabula.model.load import load_case
    from tabula.session import Session

    case = json.loads((WORLDS / "home.json").read_text(encoding="utf-8"))
    case["recordings"] = [{"utterance": "Put the groceries in the cabinets.", "sketch": ["home base", "garage", "kitchen"]},
                          {"utterance": "When I arrive, bring them to the chest.", "sketch": ["home base", "living room"]}]
    (tmp_path / "case.json").write_text(json.dumps(case), encoding="utf-8")
    session = Session.from_case(load_case(tmp_path / "case.json"))
    assert session.outcomes[1].hints.commands[0].alternatives[0].args == ("groceries", "chest")
    assert "put(groceries, chest)" in str(session.outcomes[1].result.trace)
    session.remove_recording(0)  # now nothing before it names what "them" is: a hole again
    assert session.outcomes[0].hints.commands[0].alternatives[0].args[0] == Hole(category="grabbable")


# ---------------------------------------------------------------- self-corrections


@pytest.mark.parametrize("utterance, taken_back, marker", [
    ("Go to the bedroom, no wait, go to the kitchen", "Go to the bedroom", "no wait"),
    ("Go to the bedroom no wait go to the kitchen", "Go to the bedroom", "no wait"),  # a transcript: no commas
    ("Go to the bedroom, actually, go to the kitchen", "Go to the bedroom", "actually"),
    ("Go to the bedroom, I mean, go to the kitchen", "Go to the bedroom", "I mean"),
])
def test_a_corrected_command_is_taken_back_and_reported(run_cli, synthesize, utterance, taken_back, marker):
    """Was: both moves, and 'wait' an unknown object. The robot must not go where the speaker took back."""
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == ["moveTo(kitchen)"] and clause["detached"] == []
    assert clause["unused"] == [{"word": taken_back, "kind": "word", "suggestions": [],
                                 "reason": f"is taken back ({marker!r}): not done"}]
    result = synthesize("home", utterance, ["home base", "kitchen"])
    assert result.code == 0 and not any("bedroom" in line for line in result.out[1:]), result.out
    assert any("at kitchen" in line for line in result.out)
    assert f"tabula synthesize: warning: recording 0: '{taken_back}' is taken back ({marker!r}): not done" in result.err


def test_a_correction_takes_back_the_last_command_of_the_sentence_before(run_cli):
    first, second = parsed(run_cli, "home", "Say hello, then go to the bedroom. No wait, go to the kitchen")
    assert calls(first) == ["say(hello)"] and calls(second) == ["moveTo(kitchen)"]
    assert [w["word"] for w in first["unused"]] == ["go to the bedroom"] and second["unused"] == []


def test_a_corrected_phrase_takes_back_the_command_and_says_to_say_it_again(run_cli):
    (clause,) = parsed(run_cli, "home", "Bring the toy to the bedroom, I mean the kitchen")
    assert clause["commands"] == [] and clause["detached"] == ["kitchen"]
    assert clause["unused"][0]["reason"] == ("is taken back ('I mean'): not done (a corrected phrase is not put in "
                                             "its place: say the whole command again)")


def test_a_correction_word_of_a_domain_is_no_command(run_cli):
    (clause,) = parsed(run_cli, "office", "Go to the lobby, no wait, go to the kitchen")
    assert calls(clause) == ["moveTo(kitchen)"], "'wait' is a command of the office domain"


@pytest.mark.parametrize("utterance, expected", [
    ("Say 'no wait' and go to the kitchen", ["say(no wait)", "moveTo(kitchen)"]),
    ("No, go to the kitchen", ["moveTo(kitchen)"]),
    ("There is no one in the kitchen, go there", ["moveTo(_)"]),
    ("Say sorry and go to the kitchen", ["say(sorry)", "moveTo(kitchen)"]),
])
def test_no_correction_where_the_words_mean_something_else(run_cli, utterance, expected):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected
    assert not any("taken back" in w.get("reason", "") for w in clause["unused"])


# ---------------------------------------------------------------- speech and the person spoken to


@pytest.mark.parametrize("utterance, said", [("Say hello to the person", "hello"),
                                             ("Say good morning to the person", "good morning"),
                                             ("Say hello to everyone", "hello")])
def test_say_to_someone_says_the_words_not_the_addressee(run_cli, utterance, said):
    """Was: say('hello to the person'), the robot saying its own instructions."""
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == [f"say({said})"]
    assert clause["detached"] == (["person"] if "person" in utterance else [])


@pytest.mark.parametrize("utterance, said", [("Say welcome to the kitchen", "welcome to the kitchen"),
                                             ("Say 'hello to the person'", "hello to the person")])
def test_say_keeps_a_place_and_quoted_words(run_cli, utterance, said):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == [f"say({said})"]


@pytest.mark.parametrize("utterance, word, reason", [
    ("Tell customers about the sale", "sale", "is no object of the world or the catalog: 'tell' was not done"),
    ("Tell the customer the story of Pinocchio", "pinocchio", "is no object of the world or the catalog: 'tell' was not done"),
    ("Tell the customer about the spill", "spill", "is not narrative: 'tell' was not done"),
])
def test_an_unknown_or_wrong_topic_is_never_replaced_by_a_story(run_cli, utterance, word, reason):
    """Was: tell(customer, _), a hole synthesis fills with some story of the catalog."""
    (clause,) = parsed(run_cli, "store", utterance)
    assert clause["commands"] == [] and "customer" in clause["detached"]
    assert {"word": word, "kind": "object", "suggestions": [], "reason": reason} in clause["unused"]


def test_asking_for_something_is_heard_as_that_thing(run_cli):
    event, command = parsed(run_cli, "store", "If a customer asks for help, take them to the cashiers")
    assert event["trigger"] == {"action": "say", "args": {"speech": "help"}}, "was say('for help')"
    assert "moveTo(cashiers)" in calls(command)


@pytest.mark.parametrize("utterance, said, detached", [
    ("Tell the visitor that the elevator is broken", "the elevator is broken", ["visitor"]),  # was tell(visitor, _)
    ("Tell the nurse that the patient is awake", "the patient is awake", []),  # no nurse in the world: was not done
])
def test_tell_someone_that_a_clause_says_the_clause(run_cli, utterance, said, detached):
    (clause,) = parsed(run_cli, "hospital", utterance)
    assert calls(clause) == [f"say({said})"] and clause["detached"] == detached


# ---------------------------------------------------------------- "do the same", "do it again"


@pytest.mark.parametrize("utterance, expected", [
    # was grab(toy), put(groceries, chest): the toy never put away, and the groceries not picked up
    ("Pick up the toy and put it in the chest, then do the same with the groceries",
     ["grab(toy)", "put(toy, chest)", "grab(groceries)", "put(groceries, chest)"]),
    ("Put the toy in the chest and do the same for the groceries", ["put(toy, chest)", "put(groceries, chest)"]),
    ("Go to the kitchen and do the same with the bedroom", ["moveTo(kitchen)", "moveTo(bedroom)"]),
    ("Say hello, then do the same", ["say(hello)", "say(hello)"]),  # was say('hello, then do the same')
])
def test_do_the_same_repeats_the_commands_said_before(run_cli, utterance, expected):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected and clause["unused"] == [] and clause["detached"] == []


def test_do_it_again_repeats_the_sentence_before():
    from tabula.language import parse_utterance

    hints = parse_utterance("Go to the kitchen. Do it again.", load_domain("home"))
    assert [[c.alternatives[0].action for c in clause.commands] for clause in hints.clauses] == [["moveTo"], ["moveTo"]]


@pytest.mark.parametrize("utterance, word, reason", [
    ("Do it again", "Do it again", "repeats nothing said before it: not done"),
    ("Put the toy in the chest, then do the same with the kitchen", "kitchen",
     "fits no argument of the commands said before: 'do the same' was not done"),
])
def test_a_repeat_that_cannot_be_done_is_reported(run_cli, utterance, word, reason):
    (clause,) = parsed(run_cli, "home", utterance)
    assert {"word": word, "reason": reason} in [{"word": w["word"], "reason": w.get("reason")} for w in clause["unused"]]
    assert calls(clause) == ([] if utterance == "Do it again" else ["put(toy, chest)"])


def test_do_not_is_still_a_negation(run_cli):
    (clause,) = parsed(run_cli, "home", "Do not go to the kitchen")
    assert clause["commands"] == [] and [c["kind"] for c in clause["constraints"]] == ["avoid"]


@pytest.mark.parametrize("utterance, expected", [("Put away everything", ["put(_, _)"]),
                                                 ("Put everything in the chest", ["put(_, chest)"])])
def test_everything_is_reported_never_one_thing_silently(run_cli, utterance, expected):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected
    assert [(w["word"], w["reason"]) for w in clause["unused"]] == [("everything", EVERY)]


# ---------------------------------------------------------------- numbers of things, order, relative places


QUANTITY = "is a number of things, which is not supported: the command is done once, for the one named"


@pytest.mark.parametrize("utterance, expected, number", [
    ("Bring 3 groceries to the kitchen", ["put(groceries, kitchen)"], "3"),  # was put(groceries, _): kitchen lost
    ("Put two toys in the chest", ["put(toy, chest)"], "two"),  # was "was not used (did you mean aisle_2, toy?)"
])
def test_a_number_of_things_is_reported_and_keeps_the_object_direct(run_cli, utterance, expected, number):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected
    assert clause["unused"] == [{"word": number, "kind": "word", "suggestions": [], "reason": QUANTITY}]


def test_one_thing_and_counts_of_times_are_no_number_of_things(run_cli):
    (clause,) = parsed(run_cli, "home", "Put one toy in the chest")
    assert calls(clause) == ["put(toy, chest)"] and clause["unused"] == []
    (clause,) = parsed(run_cli, "home", "Say hello three times to the person")  # the count, then the person
    assert calls(clause) == ["say(hello)"] * 3 and clause["detached"] == ["person"]


@pytest.mark.parametrize("utterance, said", [("Go to the second room", "second room"),
                                             ("Go to the next room", "next room")])
def test_one_picked_by_its_order_is_reported(run_cli, utterance, said):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == ["moveTo(_)"]
    assert [(w["word"], w["reason"].startswith("picks one by its order")) for w in clause["unused"]] == [(said, True)]


@pytest.mark.parametrize("utterance, expected, said, reason", [
    # was moveTo(kitchen): the room next to the kitchen is not the kitchen
    ("Go to the room next to the kitchen", ["moveTo(_)"], "room next to the kitchen",
     "the place is left open (synthesis picks it along the sketch)"),
    ("Go next to the kitchen", ["moveTo(kitchen)"], "next to the kitchen", "the robot goes to kitchen itself"),
    ("Put the toy behind the chest", [], "behind the chest", "'put' was not done"),  # was put(toy, chest)
    ("Put the toy in front of the chest", [], "in front of the chest", "'put' was not done"),
])
def test_a_place_said_by_another_place_is_never_that_place_silently(run_cli, utterance, expected, said, reason):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected
    assert {"word": said, "kind": "word", "suggestions": [],
            "reason": f"says where by another place, which is not supported: {reason}"} in clause["unused"]


def test_or_else_is_an_alternative(run_cli):
    (clause,) = parsed(run_cli, "home", "Go to the kitchen or else the bedroom")
    assert [len(h["alternatives"]) for h in clause["commands"]] == [2] and clause["detached"] == []


def test_a_noun_that_is_also_a_verb_does_not_split_a_command(run_cli):
    """Was two moves and "'station' names no action itself": a guessed verb inside a noun phrase heads nothing."""
    (clause,) = parsed(run_cli, "home", "Go to the charging station")  # no charging station in this world
    assert calls(clause) == ["moveTo(_)"]
    assert [w["word"] for w in clause["unused"]] == ["charging", "station"]
    (clause,) = parsed(run_cli, "store", "Go to the charging station")
    assert calls(clause) == ["moveTo(charging station)"]


@pytest.mark.parametrize("utterance, expected, remark", [
    # was always !at(bedroom) & always !at(person), and 'sleeping' not used
    ("Please don't go into the bedroom, the person is sleeping", [], "the person is sleeping"),
    ("Go to the kitchen, the groceries are there", ["moveTo(kitchen)"], "the groceries are there"),
])
def test_a_remark_after_a_comma_is_no_item(run_cli, utterance, expected, remark):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected and clause["detached"] == []
    assert all("person" not in c["property"] for c in clause["constraints"])
    assert clause["unused"] == [{"word": remark, "kind": "word", "suggestions": [],
                                 "reason": "is a remark, which is not supported: nothing is done for it"}]


def test_a_list_after_a_comma_is_still_a_list(run_cli):
    (clause,) = parsed(run_cli, "home", "Go to the kitchen, the bedroom and the garage")
    assert calls(clause) == ["moveTo(kitchen)", "moveTo(bedroom)", "moveTo(garage)"]


@pytest.mark.parametrize("utterance, expected, unused", [
    ("Go pick up the toy", ["grab(toy)"], []),  # was moveTo(_), grab(toy): a move to a place never said
    ("Go say hello to the person", ["say(hello)"], []),
    ("Go get the groceries", [], [("get", "verb")]),  # was moveTo(groceries) and 'get' "no place of the world"
])
def test_go_before_a_verb_only_says_the_robot_goes_to_do_it(run_cli, utterance, expected, unused):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected
    assert [(w["word"], w["kind"]) for w in clause["unused"]] == unused


@pytest.mark.parametrize("utterance", ["Go back and forth between the kitchen and the bedroom",  # 'forth' was an object
                                       "Loop through the kitchen and the bedroom"])  # 'loop' named no action
def test_back_and_forth_and_loop_are_patrols(run_cli, utterance):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == ["moveTo(kitchen)", "moveTo(bedroom)"] and clause["unused"] == []
    assert [c["property"] for c in clause["constraints"]] == ["always eventually at(kitchen) & always eventually at(bedroom)"]


@pytest.mark.parametrize("utterance, speech", [("Say hello", "hello"), ("Ask them if they want coffee", "Do you want coffee?")])
def test_words_to_say_with_no_action_that_says_words_are_not_a_story(run_cli, synthesize, utterance, speech):
    """The office domain's tell takes a person and a story: was tell(_, _), some story told to someone."""
    (clause,) = parsed(run_cli, "office", utterance)
    assert clause["commands"] == []
    verb = utterance.split()[0].lower()
    assert clause["unused"] == [{"word": verb, "kind": "verb", "suggestions": [], "reason":
                                 f"would say {speech!r}, and no action of the domain says words: not done"}]
    result = synthesize("office", utterance, ["home base", "mail room"])
    assert result.code == 0 and not any("tell(" in line for line in result.out)


def test_unquoted_speech_stops_before_a_giving_verb(run_cli):
    """Was say('welcome and give them a basket'): the robot saying its instructions."""
    event, command = parsed(run_cli, "store", "When a customer arrives, say welcome and give them a basket")
    assert calls(command)[0] == "say(welcome)"


@pytest.mark.parametrize("utterance, expected, constraint", [
    ("Put the toy anywhere but the chest", ["put(toy, _)"], "always !put(toy, chest)"),  # was put(toy, chest)
    ("Go anywhere but the bedroom", ["moveTo(_)"], "always !at(bedroom)"),
    ("Bring the groceries without the toy", ["put(groceries, _)"], "always !put(toy, _)"),  # the toy was detached
])
def test_but_after_anywhere_and_without_exclude(run_cli, utterance, expected, constraint):
    (clause,) = parsed(run_cli, "home", utterance)
    assert calls(clause) == expected and clause["detached"] == []
    assert [c["property"] for c in clause["constraints"]] == [constraint]


WHERE = ("describes a place, which is not supported: the place is left open (synthesis fills it from the world along "
         "the sketch)")


@pytest.mark.parametrize("utterance, said", [("Put the toys where they go", "where they go"),  # 'go' was a move
                                             ("Put the groceries where they belong", "where they belong")])
def test_a_place_said_by_what_happens_there_is_left_open_and_reported(run_cli, utterance, said):
    (clause,) = parsed(run_cli, "home", utterance)
    assert len(calls(clause)) == 1 and calls(clause)[0].endswith(", _)")
    assert clause["unused"] == [{"word": said, "kind": "word", "suggestions": [], "reason": WHERE}]


def test_do_it_again_in_a_later_recording_repeats_the_previous_one(run_cli):
    result = run_cli("parse", "Do the same with the toy", "--case", WORLDS / "home.json", "--format", "json",
                     "--after", "Put the groceries in the cabinets")
    (clause,) = json.loads("\n".join(result.out))["clauses"]
    assert calls(clause) == ["put(toy, cabinets)"] and clause["unused"] == []


@pytest.mark.parametrize("domain, utterance", [
    ("home", "Go to the bedroom, no wait, go to the kitchen, then do it again"),
    ("home", "Go to the bedroom. No wait, go to the kitchen. Do it again."),
    ("office", "Go to the lobby, no wait, go to the kitchen, then do it again"),  # 'wait' is a command there
])
def test_do_it_again_never_repeats_what_was_taken_back(run_cli, domain, utterance):
    clauses = parsed(run_cli, domain, utterance)
    assert [c for clause in clauses for c in calls(clause)] == ["moveTo(kitchen)", "moveTo(kitchen)"]

"""``tabula parse``: text and JSON output, --domain, --case, --no-wordnet, and bad input."""

from __future__ import annotations

import json

import pytest

from tabula.errors import LanguageError
from tabula.language import verbtable, wordnet


def test_text_output_lists_each_clause(run_cli):
    result = run_cli("parse", "when someone approaches the entry say hello")
    assert result.code == 0 and result.err == []
    assert result.out == [
        "clause 1 (event): when someone approaches the entry",
        "  opener: when",
        "  trigger: when_approach()",
        "  detached: entry",
        "clause 2 (command): say hello",
        "  command: say('hello')",
    ]


def test_text_output_of_a_clause_with_nothing(run_cli):
    assert run_cli("parse", "Groceries; kitchen").out == [
        "clause 1 (command): Groceries", "  detached: groceries", "clause 2 (command): kitchen", "  detached: kitchen"]
    assert run_cli("parse", "OK.").out == ["clause 1 (command): OK", "  (nothing)"]


def test_text_output_names_unused_words(run_cli):
    assert run_cli("parse", "Stop.").out == ["clause 1 (command): Stop", "  unused verb: 'stop' matched no action"]


def test_text_output_of_an_empty_utterance(run_cli):
    assert run_cli("parse", "").out == ["(no clauses)"]


def test_json_output_is_the_documented_form(run_cli):
    result = run_cli("parse", "Put them in the cabinets. If they say yes", "--format", "json")
    assert result.code == 0
    assert json.loads("\n".join(result.out)) == {
        "clauses": [
            {
                "text": "Put them in the cabinets",
                "kind": "command",
                "commands": [{"alternatives": [{"action": "put", "args": {"item": None, "place": "cabinets"}}]}],
                "detached": [],
                "constraints": [],
                "unused": [],
            },
            {
                "text": "If they say yes",
                "kind": "event",
                "commands": [],
                "detached": [],
                "opener": "if",
                "trigger": {"action": "say", "args": {"speech": "yes"}},
                "constraints": [],
                "unused": [],
            },
        ]
    }


def test_json_output_is_byte_for_byte_deterministic(run_cli):
    first = run_cli("parse", "tell them about the bar celebration", "--format", "json").out
    assert first == run_cli("parse", "tell them about the bar celebration", "--format", "json").out


def test_domain_option_picks_the_domain(run_cli):
    result = run_cli("parse", "tell the story of Hamlet", "--domain", "office")
    assert "  command: tell(_, Hamlet)" in result.out


def test_case_option_takes_world_and_domain_from_the_case(run_cli, reference_dir):
    case = reference_dir / "cases" / "T8_groceries_conditional.json"
    assert "  command: moveTo(car)" in run_cli("parse", "go to the car", "--case", case).out
    assert "  command: moveTo(_)" in run_cli("parse", "go to the car").out


def test_domain_option_overrides_the_case_domain(run_cli, reference_dir):
    case = reference_dir / "cases" / "T8_groceries_conditional.json"
    result = run_cli("parse", "tell the person the story of Hamlet", "--case", case, "--domain", "office")
    assert "  command: tell(person, Hamlet)" in result.out


@pytest.mark.parametrize(
    "argv, message",
    [
        (("--domain", "moon"), "unknown domain"),
        (("--case", "no-such-case.json"), "no such file"),
    ],
)
def test_bad_input_is_exit_2_with_one_line(run_cli, argv, message):
    result = run_cli("parse", "say hello", *argv)
    assert result.code == 2 and result.out == []
    assert len(result.err) == 1 and result.err[0].startswith("tabula parse: error:") and message in result.err[0]


def test_a_bad_case_file_is_exit_2_with_one_line(run_cli, write_case):
    result = run_cli("parse", "say hello", "--case", write_case("{ not json"))
    assert result.code == 2 and len(result.err) == 1 and "not JSON" in result.err[0]


def test_missing_wordnet_is_exit_2_with_the_install_hint(run_cli, monkeypatch):
    def missing():
        raise LanguageError(wordnet.INSTALL_HINT)

    monkeypatch.setattr(verbtable, "load_verb_table", missing)
    result = run_cli("parse", "say hello")
    assert result.code == 2 and result.out == []
    assert len(result.err) == 1 and "apt-get install wordnet-base wordnet-sense-index" in result.err[0]


def test_no_wordnet_option_uses_lemma_lists_only(run_cli, monkeypatch):
    def missing():
        raise AssertionError("WordNet must not be loaded with --no-wordnet")

    monkeypatch.setattr(wordnet, "load_wordnet", missing)
    monkeypatch.setattr(verbtable, "load_verb_table", missing)
    result = run_cli("parse", "put the toys in the chest", "--no-wordnet")
    assert result.code == 0 and result.out == ["clause 1 (command): put the toys in the chest", "  command: put(toy, chest)"]


def test_bad_format_is_an_argparse_error(run_cli):
    with pytest.raises(SystemExit) as exit_:
        run_cli("parse", "say hello", "--format", "yaml")
    assert exit_.value.code == 2

"""Parse an utterance into hints: clauses, commands, detached entities and triggers."""

from __future__ import annotations

import argparse
import json

from tabula.model.domain import Domain
from tabula.model.hints import Clause, Hints


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """UTTERANCE [--domain NAME] [--case CASE] [--format text|json] [--no-wordnet] [--after PREVIOUS]."""
    parser.add_argument("utterance", help="what the person said, e.g. 'put the toys in the chest'")
    parser.add_argument("--domain", help="domain name or domain file (default: the case's domain, else home)")
    parser.add_argument("--case", help="case file whose world (and domain) to use")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format (default: text)")
    parser.add_argument("--after", metavar="PREVIOUS",
                        help="the previous recording's utterance: a pronoun with no antecedent may point into it")
    parser.add_argument(
        "--no-wordnet", action="store_true", help="match verbs by the domain's lemma lists only (no WordNet)"
    )


def run(args: argparse.Namespace) -> int:
    """Parse the utterance and print its hints."""
    from tabula.language import Parser
    from tabula.model.load import load_case, load_domain

    case = load_case(args.case) if args.case else None
    if args.domain:
        domain = load_domain(args.domain)
    else:
        domain = case.domain if case is not None else load_domain("home")
    world = case.world if case is not None else None
    hints = Parser(domain, world, use_wordnet=not args.no_wordnet).parse(args.utterance, args.after)
    print(render_json(hints, domain) if args.format == "json" else render_text(hints), end="")
    return 0


def render_json(hints: Hints, domain: Domain) -> str:
    """The documented JSON form, keys in a fixed order, one trailing newline."""
    return json.dumps(hints.as_json(domain), indent=2, ensure_ascii=False) + "\n"


def render_text(hints: Hints) -> str:
    """One block per clause: its kind and text, then its opener, trigger, commands, detached entities,
    constraints and unused words."""
    if not hints.clauses:
        return "(no clauses)\n"
    return "".join(_clause_text(n, clause) for n, clause in enumerate(hints.clauses, 1))


def _clause_text(number: int, clause: Clause) -> str:
    """The text block of one clause: opener, trigger, commands, detached, constraints, unused words."""
    lines = [f"clause {number} ({clause.kind}): {clause.text}"]
    if clause.opener is not None:
        lines.append(f"  opener: {clause.opener}")
    if clause.trigger is not None:
        lines.append(f"  trigger: {clause.trigger.describe()}")
    for hint in clause.commands:
        lines.append(f"  command: {' | '.join(a.describe() for a in hint.alternatives)}")
    if clause.detached:
        lines.append(f"  detached: {', '.join(clause.detached)}")
    for constraint in clause.constraints:
        lines.append(f"  constraint ({constraint.kind}): {constraint.property}")
    for word in clause.unused:
        lines.append(f"  unused {word.kind}: {word.describe()}")
    if len(lines) == 1:
        lines.append("  (nothing)")
    return "\n".join(lines) + "\n"

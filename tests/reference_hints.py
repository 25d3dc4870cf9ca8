"""Hints for every utterance of the reference suite, as its oracles imply the original parser made them.

Synthesis tests use these directly, so they test synthesis alone; the language tests check
that the parser produces the same hints.
"""

from tabula.model import ActionCall, Clause, CommandHint, Hints, Hole, Speech


def command(action: str, *args) -> CommandHint:
    return CommandHint(alternatives=(ActionCall(action=action, args=tuple(args)),))


def commands(text: str, *hints: CommandHint, detached: tuple[str, ...] = ()) -> Clause:
    return Clause(text=text, kind="command", commands=tuple(hints), detached=detached)


def event(text: str, trigger: ActionCall, detached: tuple[str, ...] = ()) -> Clause:
    return Clause(text=text, kind="event", trigger=trigger, detached=detached)


APPROACH = ActionCall(action="when_approach", args=())
PUT_AWAY = command("put", "groceries", Hole(category="container"))
HELLO = command("say", Speech(text="hello"))
SPILL = command("say", Speech(text="please be careful not to step in the spill"))

REFERENCE_HINTS: dict[str, Hints] = {
    "Put the groceries away.": Hints(clauses=(commands("Put the groceries away", PUT_AWAY),)),
    "Stop when I say exit.": Hints(
        clauses=(commands("Stop"), event("when I say exit", ActionCall(action="say", args=(Speech(text="exit"),))))
    ),
    "say hello": Hints(clauses=(commands("say hello", HELLO),)),
    "when someone approaches the entry say hello": Hints(
        clauses=(event("when someone approaches the entry", APPROACH, ("entry",)), commands("say hello", HELLO))
    ),
    "": Hints(),
    "say please be careful not to step in the spill": Hints(
        clauses=(commands("say please be careful not to step in the spill", SPILL),)
    ),
    "when someone approaches the aisle please say please be careful not to step in the spill": Hints(
        clauses=(
            event("when someone approaches the aisle", APPROACH),
            commands("please say please be careful not to step in the spill", SPILL),
        )
    ),
    "put the toys in the chest": Hints(clauses=(commands("put the toys in the chest", command("put", "toy", "chest")),)),
    "Move around the house.": Hints(
        clauses=(commands("Move around the house", command("moveTo", Hole(category="location"))),)
    ),
    "Groceries. Kitchen.": Hints(
        clauses=(commands("Groceries", detached=("groceries",)), commands("Kitchen", detached=("kitchen",)))
    ),
    "tell the story of Cinderella": Hints(
        clauses=(commands("tell the story of Cinderella", command("tell", "Cinderella")),)
    ),
    "Cinderella.": Hints(clauses=(commands("Cinderella", detached=("Cinderella",)),)),
    "Get groceries.": Hints(clauses=(commands("Get groceries", detached=("groceries",)),)),
    "Put them in the cabinets.": Hints(
        clauses=(commands("Put them in the cabinets", command("put", Hole(category="grabbable"), "cabinets")),)
    ),
    "Say hello. Put the groceries away.": Hints(
        clauses=(commands("Say hello", HELLO), commands("Put the groceries away", PUT_AWAY))
    ),
    "when I arrive bring in the groceries": Hints(
        clauses=(event("when I arrive", APPROACH), commands("bring in the groceries", PUT_AWAY))
    ),
    "when I arrive bring them in": Hints(
        clauses=(
            event("when I arrive", APPROACH),
            commands("bring them in", command("put", Hole(category="grabbable"), Hole(category="container"))),
        )
    ),
    "tell them about the bar celebration. Say would you like me to escort you there?": Hints(
        clauses=(
            commands("tell them about the bar celebration", command("tell", "bar celebration")),
            commands(
                "Say would you like me to escort you there",
                command("say", Speech(text="would you like me to escort you there")),
            ),
        )
    ),
    "If they say yes": Hints(clauses=(event("If they say yes", ActionCall(action="say", args=(Speech(text="yes"),))),)),
}

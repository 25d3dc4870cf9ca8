"""Quick start: synthesize the groceries example through the library and print its program.

Run: python examples/quickstart.py
"""

from pathlib import Path

from tabula.model.load import load_case
from tabula.program.legacy import render_legacy
from tabula.program.render import render_text
from tabula.session import Session

case = load_case(Path(__file__).with_name("groceries.json"))
session = Session.from_case(case)  # hints from the language front end, the A* backend
outcome = session.outcomes[0]
print(f"hints: {[h.alternatives[0].describe() for h in outcome.hints.commands]}")
print(f"cost: {outcome.result.cost.total} ({outcome.result.status.value})")
print(render_text(session.program), end="")
print(render_legacy(session.program), end="")

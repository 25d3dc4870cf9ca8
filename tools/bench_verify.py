"""Benchmark: how long ``verify_program`` takes on large generated programs (a benchmark, not a test).

``python tools/bench_verify.py [STATES ...]`` builds, for each size, a home-domain program of that many
visit states — a main loop through all of them, every tenth state waiting for an event (approach, hearing
yes) with a branch back, grabs and puts that make some runs unsafe — and prints the seconds of each part
of ``verify_program`` with one property. Deterministic programs: the same size gives the same program.
"""

from __future__ import annotations

import random
import sys
import time

from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.load import load_domain
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition

PLACES = ("kitchen", "garage", "cabinets", "living room", "bedroom")
ACTIONS = (
    GroundAction(action="grab", args=("groceries",)),
    GroundAction(action="put", args=("groceries", "cabinets")),
    GroundAction(action="say", args=(Speech(text="hello"),)),
)
EVENTS = (ActionCall(action="when_approach"), ActionCall(action="say", args=(Speech(text="yes"),)))


def big_program(n: int, seed: int = 7) -> Program:
    """A program of ``n`` visit states (see the module docstring)."""
    rng = random.Random(seed)
    states = [ProgramState(id=START, location="home base", recording=-1)]
    states += [ProgramState(id=f"s{i}", location=rng.choice(PLACES), recording=0,
                            actions=tuple(rng.choice(ACTIONS) for _ in range(rng.randint(0, 2)))) for i in range(n)]
    transitions = [Transition(source=START, target="s0", event=EVENTS[0])]
    for i in range(n):
        nxt = f"s{(i + 1) % n}"
        if i % 10 == 9:
            transitions.append(Transition(source=f"s{i}", target=nxt, event=EVENTS[i % 2]))
            transitions.append(Transition(source=f"s{i}", target=f"s{rng.randrange(n)}", event=EVENTS[(i + 1) % 2]))
        else:
            transitions.append(Transition(source=f"s{i}", target=nxt))
    part = RecordingPart(index=0, kind="main", start="home base", source=START,
                         visits=tuple(f"s{i}" for i in range(n)), loop_to="s0")
    return Program(domain="home", states=tuple(states), transitions=tuple(transitions), recordings=(part,))


def measure(n: int, properties: tuple[str, ...] = ("always (put -> carrying)",)) -> dict[str, float]:
    """Seconds of each part of verification for a program of ``n`` states."""
    from tabula.program.simulate import StepGraph
    from tabula.verify import verify_program
    from tabula.verify.configs import ConfigGraph
    from tabula.verify.safety import check_safety
    from tabula.verify.structure import check_structure

    domain = load_domain("home")
    program = big_program(n)
    times: dict[str, float] = {}
    started = time.perf_counter()
    steps = StepGraph(program, domain)
    times["steps"] = time.perf_counter() - started
    t = time.perf_counter()
    configs = ConfigGraph(steps)
    times["configs"] = time.perf_counter() - t
    t = time.perf_counter()
    check_structure(program)
    times["structure"] = time.perf_counter() - t
    t = time.perf_counter()
    safety = check_safety(configs)
    times["safety"] = time.perf_counter() - t
    t = time.perf_counter()
    report = verify_program(program, domain, properties)
    times["verify_program"] = time.perf_counter() - t
    times["configurations"] = len(configs)
    times["violations"] = len(safety.violations)
    times["holds"] = sum(r.holds for r in report.properties)
    return times


def main(argv: list[str]) -> int:
    for n in [int(a) for a in argv] or [1000, 2500, 10000]:
        figures = measure(n)
        shown = ", ".join(f"{k} {v:.2f} s" if isinstance(v, float) else f"{k} {v}" for k, v in figures.items())
        print(f"{n} states: {shown}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

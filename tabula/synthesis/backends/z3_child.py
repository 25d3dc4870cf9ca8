"""Z3's optimiser in a child process that is killed when it overruns its time limit.

``z3.Optimize.check`` may stay in ``Z3_optimize_check`` long past its own ``timeout`` and ignore
``Context.interrupt()`` (measured on the ladder: 30 s against 2 s). A forked child runs the check
and sends back the answer and the model's values; the parent waits at most the limit plus
:data:`GRACE` seconds, then kills it. So a Z3 optimisation never outlives its limit by more than that.
"""

from __future__ import annotations

import multiprocessing
import time
from typing import Sequence

import z3

__all__ = ["GRACE", "Child"]

GRACE = 0.25
"""Seconds past the time limit after which the child is killed."""


class Child:
    """One optimisation of ``text`` (SMT-LIB with soft constraints, parsed into a fresh ``z3.Optimize``) running in
    a forked child: started at once, waited for later (from another thread if need be), killed at the latest
    :data:`GRACE` seconds past its limit."""

    def __init__(self, text: str, symbols: Sequence[str | None], seconds: float, *, seed: int,
                 hints: Sequence[tuple[str, bool]] = ()) -> None:
        context = multiprocessing.get_context("fork")
        self._receiver, sender = context.Pipe(duplex=False)
        self._process = context.Process(target=_run, args=(sender, text, list(symbols), seconds, seed, list(hints)),
                                        daemon=True)
        self._process.start()
        sender.close()
        self._until = time.perf_counter() + seconds + GRACE
        self._answer: tuple[str, bytes | None] | None = None

    def wait(self) -> tuple[str, bytes | None]:
        """The answer, once it comes or the child's limit and grace are up (then ``("unknown", None)``):
        ``"sat"`` (optimal), ``"unsat"``, ``"model"`` (a model, optimality not proved) or ``"unknown"``, with
        ``values[i]`` the truth of ``symbols[i]`` (1 or 0) where there is a model. The child is reaped."""
        if self._answer is None:
            if self._receiver.poll(max(0.0, self._until - time.perf_counter())):
                try:
                    self._answer = self._receiver.recv()
                except EOFError:  # the child died (or was killed) without an answer
                    self._answer = ("unknown", None)
            else:
                self._answer = ("unknown", None)
            self.stop()
        return self._answer

    def kill(self) -> None:
        """Kill the child if it still runs (from any thread: a :meth:`wait` under way then ends)."""
        self._process.kill()

    def stop(self) -> None:
        """Kill the child if it still runs, and reap it (idempotent)."""
        if self._process.is_alive():
            self._process.kill()
        self._process.join()
        self._receiver.close()


def _run(sender, text: str, symbols: list, seconds: float, seed: int, hints: list) -> None:
    """The child: one check, then the answer and the values of every symbol."""
    try:
        sender.send(_check(text, symbols, seconds, seed, hints))
    except Exception:  # noqa: BLE001 - anything Z3 raises is an unknown answer to the parent
        sender.send(("unknown", None))
    finally:
        sender.close()


def _check(text: str, symbols: list, seconds: float, seed: int, hints: list) -> tuple[str, bytes | None]:
    opt = z3.Optimize()
    opt.set("random_seed", seed)
    opt.set("timeout", max(1, int(seconds * 1000)))
    opt.from_string(text)
    for name, value in hints:
        opt.set_initial_value(z3.Bool(name), z3.BoolVal(value))
    answer = opt.check()
    if answer == z3.unsat:
        return "unsat", None
    try:
        model = opt.model()
    except z3.Z3Exception:
        return "unknown", None
    if answer != z3.sat and len(model) == 0:
        return "unknown", None
    truth = {d.name(): z3.is_true(model[d]) for d in model.decls()}
    values = bytes(
        0 if not name else 1 if (truth[name] if name in truth else z3.is_true(
            model.eval(z3.Bool(name), model_completion=True))) else 0
        for name in symbols
    )
    return ("sat" if answer == z3.sat else "model"), values

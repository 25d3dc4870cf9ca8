"""Export a program and properties to Promela, and run SPIN on it: an independent check of our verdicts.

The model (``docs/verify.md``): one process walks the program's step positions; each step is one
``d_step`` (so every transition of the model is exactly one step of a run, with no intermediate state a
property could see), the environment's event choice is the nondeterminism of the ``do`` loop, and the
robot state is a set of ``byte`` variables updated by the postconditions written out per step (the
domain's rules are re-encoded here, not taken from the configuration graph). ``bad`` is set by a step that
runs with a broken precondition, so precondition safety is the LTL formula ``[] !bad``.

SPIN as packaged by Debian is built without the next operator ``X``. A property using ``next`` is
shifted instead: with *k* the deepest nesting of ``next``, the model keeps the values of each atom over
the last *k* steps (``h_<atom>_<d>`` is the atom *d* steps ago), an atom under *j* ``next`` operators
reads its value *k - j* steps ago, and the formula is evaluated at step *k*: ``[] ((t == k) -> F')``, where ``t`` counts the steps taken up to
one more than the deepest *k* of all claims of the model (so ``t == k`` holds at step *k* only). (The
equivalent ``(!(t >= k)) U ((t >= k) && F')`` makes SPIN's LTL translator take minutes on nested untils.)
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from tabula.errors import TabulaError
from tabula.model import World
from tabula.program.simulate import StepGraph, bind_conditions
from tabula.verify.ltl import (
    Always, And, Atom, AtomEvaluator, Const, Eventually, Formula, Iff, Implies, Next, Not, Or, Property, Until,
    children,
)

__all__ = ["SpinError", "PromelaModel", "export_promela", "run_spin", "spin_available", "SAFETY"]

SAFETY = "safe"
"""Name of the precondition-safety claim in an exported model."""


class SpinError(TabulaError):
    """SPIN or the C compiler is missing, or a run failed in a way that gives no verdict."""


def spin_available() -> bool:
    return shutil.which("spin") is not None and (shutil.which("gcc") is not None or shutil.which("cc") is not None)


@dataclass(frozen=True)
class PromelaModel:
    text: str
    claims: tuple[str, ...]  # ltl block names, in order: p0, p1, ... and SAFETY when requested


class _Exporter:
    def __init__(self, steps: StepGraph, world: World | None) -> None:
        self.steps = steps
        self.domain = steps.domain
        self.ev = AtomEvaluator(steps, world)
        self.codes: dict[object, int] = {}
        self._code(None)
        self._code(False)
        self._code(True)
        values: list[str] = []
        for v in steps.initial_robot_state():
            if isinstance(v, str):
                values.append(v)
        for p in steps.positions:
            for action, event in ((p.action, None), (None, p.event)):
                call = action or event
                if call is None or call.action not in self.domain.actions_by_name:
                    continue
                schema = self.domain.action(call.action)
                for conds in (schema.preconditions, schema.postconditions):
                    for _, value in bind_conditions(self.domain, call.action, call.args, conds):
                        if isinstance(value, str):
                            values.append(value)
        for value in sorted(set(values)):
            self._code(value)
        self.atoms: list[Atom] = []
        self.history: dict[int, int] = {}  # atom number -> slots kept

    def _code(self, value) -> int:
        key = (type(value).__name__, value)
        if key not in self.codes:
            self.codes[key] = len(self.codes)
        return self.codes[key]

    def code(self, value) -> int:
        return self.codes[(type(value).__name__, value)]

    def var(self, i: int) -> str:
        return f"v{i}"

    # -- atoms
    def atom_number(self, atom: Atom) -> int:
        if atom not in self.atoms:
            self.atoms.append(atom)
        return self.atoms.index(atom)

    def atom_expr(self, atom: Atom) -> str:
        if self.ev.position_only(atom):
            ids = [p.id for p in self.steps.positions if self.ev.holds(atom, p, ())]  # robot state unused
            return "(" + " || ".join(f"pos == {i}" for i in ids) + ")" if ids else "(0)"
        d = self.domain
        index = {v.name: i for i, v in enumerate(d.state)}
        if atom.kind == "carrying":
            v = self.var(index[d.carry_variable])
            if atom.name is None:
                return f"({v} != {self.code(None)} && {v} != {self._code('')})"
            return f"({v} == {self._code(atom.name)})"
        if atom.kind == "var":
            v = self.var(index[atom.name])  # type: ignore[index]
            if atom.value is None:
                if d.variables[atom.name].type == "bool":  # type: ignore[index]
                    return f"({v} == {self.code(True)})"
                return f"({v} != {self.code(None)} && {v} != {self._code('')})"
            return f"({v} == {self._code(atom.value)})"
        raise ValueError(atom.kind)  # pragma: no cover

    # -- formulas
    def depth(self, f: Formula, j: int = 0) -> int:
        if isinstance(f, Atom):
            return j
        if isinstance(f, Const):
            return 0
        if isinstance(f, Next):
            return self.depth(f.f, j + 1)
        return max(self.depth(child, j) for child in children(f))

    def ltl(self, f: Formula, k: int, j: int = 0) -> str:
        if isinstance(f, Const):
            return "true" if f.value else "false"
        if isinstance(f, Atom):
            n = self.atom_number(f)
            slot = k - j
            if slot == 0:
                return f"a{n}"
            self.history[n] = max(self.history.get(n, 0), slot)
            return f"h{n}_{slot}"
        if isinstance(f, Not):
            return f"!({self.ltl(f.f, k, j)})"
        if isinstance(f, Next):
            return self.ltl(f.f, k, j + 1)
        if isinstance(f, Always):
            return f"[] ({self.ltl(f.f, k, j)})"
        if isinstance(f, Eventually):
            return f"<> ({self.ltl(f.f, k, j)})"
        ops = {And: "&&", Or: "||", Implies: "->", Iff: "<->", Until: "U"}
        return f"(({self.ltl(f.left, k, j)}) {ops[type(f)]} ({self.ltl(f.right, k, j)}))"  # type: ignore[union-attr]

    # -- the model
    def export(self, properties: Sequence[Property], safety: bool) -> PromelaModel:
        claims: list[tuple[str, str, int]] = []
        for n, prop in enumerate(properties):
            k = self.depth(prop.formula)
            body = self.ltl(prop.formula, k)
            claims.append((f"p{n}", body, k))
        if safety:
            claims.append((SAFETY, "[] (!bad)", 0))
        kmax = max((k for _, _, k in claims), default=0)
        steps = self.steps
        defines = [f"#define a{n} {self.atom_expr(atom)}  /* {_comment(atom.text)} */" for n, atom in enumerate(self.atoms)]
        options = []
        for p in steps.positions:
            for q in steps.successors[p.id]:
                options.append(f"  :: d_step {{ pos == {p.id} -> {self.step_body(p.id, q, kmax)} }}"
                            f"  /* {_comment(self.describe(p.id))} -> {_comment(self.describe(q))} */")
        lines = [
            f"/* Tabula program exported for SPIN: domain {_comment(self.domain.name)}, {len(steps.positions)} positions */",
            "/* value codes: " + ", ".join(f"{c}={_comment(v[1])}" for v, c in self.codes.items()) + " */",
            f"{'byte' if len(steps.positions) < 255 else 'short'} pos = {steps.start};",
            "bool bad = 0;",
        ]
        kind = "byte" if len(self.codes) < 255 else "short"
        init = steps.initial_robot_state()
        for i, (v, value) in enumerate(zip(self.domain.state, init)):
            lines.append(f"{kind} {self.var(i)} = {self.code(value)};  /* {_comment(v.name)} */")
        for n in sorted(self.history):
            for d in range(1, self.history[n] + 1):
                lines.append(f"bool h{n}_{d} = 0;")
        if kmax:
            lines.append("byte t = 0;  /* steps taken, counted up to one more than the deepest next */")
        lines.extend(defines)
        lines += ["", "active proctype robot() {", "  do", *options, "  od", "}"]
        for name, body, k in claims:
            formula = f"[] ((t == {k}) -> ({body}))" if k and name != SAFETY else body
            lines.append(f"ltl {name} {{ {formula} }}")
        return PromelaModel("\n".join(lines) + "\n", tuple(name for name, _, _ in claims))

    def describe(self, pid: int) -> str:
        p = self.steps.positions[pid]
        on = f" on {p.event.action}" if p.event is not None else ""
        return f"{p.state}:{p.describe()}{on}"

    def assign(self, call) -> list[str]:
        schema = self.domain.action(call.action)
        return [f"{self.var(i)} = {self._code(value)}" for i, value in bind_conditions(self.domain, call.action, call.args,
                                                                          schema.postconditions)]

    def step_body(self, pid: int, q: int, kmax: int) -> str:
        """The d_step leaving position ``pid`` for ``q``: history, the step's own effects, the effects of the event
        ``q`` is taken on, then ``pos = q``. (A state of the model is a position with the robot state its step
        starts in, which for a move on an event is the state after the event.)"""
        parts: list[str] = []
        for n in sorted(self.history):
            for d in range(self.history[n], 1, -1):
                parts.append(f"h{n}_{d} = h{n}_{d - 1}")
            parts.append(f"h{n}_1 = a{n}")
        if kmax:
            parts.append(f"if :: t <= {kmax} -> t++ :: else -> skip fi")
        p = self.steps.positions[pid]
        if p.kind in ("wait", "start"):
            parts.append("bad = 0")
        else:
            schema = self.domain.action(p.action.action)  # type: ignore[union-attr]
            pre = [f"({self.var(i)} == {self.code(None)} || {self.var(i)} == {self._code(value)})"
                   for i, value in bind_conditions(self.domain, p.action.action, p.action.args, schema.preconditions)]  # type: ignore[union-attr]
            parts.append(f"bad = !({' && '.join(pre)})" if pre else "bad = 0")
            parts.extend(self.assign(p.action))
        nxt = self.steps.positions[q]
        if nxt.kind == "move" and nxt.event is not None and nxt.event.action in self.domain.actions_by_name:
            parts.extend(self.assign(nxt.event))  # the state a move on an event starts in is after the event
        parts.append(f"pos = {q}")
        return "; ".join(parts)


_COMMENT_SAFE = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 _-.,:;()[]=!&|+<>'")
"""Characters a comment may show as they are: nothing that could end the comment (``*/``), continue a line
(``\\``), start a preprocessor directive or string, or break the line."""


def _comment(value) -> str:
    """Text for inside a Promela comment: any character outside a small safe set is written ``%XX`` (its
    UTF-8 bytes), so no name can end the comment or reach the C code SPIN generates."""
    text = repr(value) if not isinstance(value, str) else value
    return "".join(ch if ch in _COMMENT_SAFE else "".join(f"%{b:02X}" for b in ch.encode("utf-8", "replace"))
                   for ch in text)


def export_promela(steps: StepGraph, properties: Sequence[Property] = (), *, world: World | None = None,
                   safety: bool = True) -> PromelaModel:
    """The Promela model of a program with one ``ltl`` claim per property (``p0``...) and, when ``safety``,
    the claim ``safe`` (precondition safety)."""
    return _Exporter(steps, world).export(properties, safety)


def run_spin(model: PromelaModel, claims: Sequence[str] | None = None, *, workdir: str | Path | None = None,
             timeout: float = 120.0) -> dict[str, bool]:
    """Verify each claim with SPIN (``spin -a``, ``gcc``, ``./pan -a -N claim``): claim -> holds."""
    if not spin_available():
        raise SpinError("spin: SPIN and a C compiler (gcc) are needed (Debian: apt-get install spin gcc)")
    claims = list(model.claims if claims is None else claims)
    tmp = tempfile.mkdtemp(prefix="tabula-spin-", dir=workdir)
    try:
        Path(tmp, "model.pml").write_text(model.text, encoding="utf-8")
        _run(["spin", "-a", "model.pml"], tmp, timeout, "spin -a")
        cc = shutil.which("gcc") or shutil.which("cc")
        _run([cc, "-O0", "-w", "-DNOREDUCE", "-DVECTORSZ=2048", "-o", "pan", "pan.c"], tmp, timeout, "gcc pan.c")
        verdicts = {}
        for claim in claims:
            out = _run([os.path.join(tmp, "pan"), "-a", "-m1000000", "-N", claim], tmp, timeout, f"pan -N {claim}",
                       check=False)
            if "max search depth too small" in out:
                raise SpinError(f"pan -N {claim}: search depth too small")
            m = re.search(r"errors:\s*(\d+)", out)
            if not m:
                raise SpinError(f"pan -N {claim}: no verdict in its output")
            verdicts[claim] = int(m.group(1)) == 0
        return verdicts
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _run(argv: list, cwd: str, timeout: float, what: str, check: bool = True) -> str:
    try:
        done = subprocess.run(argv, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                              errors="replace", timeout=timeout)  # a list, never a shell
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise SpinError(f"{what}: {exc}") from None
    if check and done.returncode != 0:
        tail = (done.stderr or done.stdout).strip().splitlines()[-1:] or ["failed"]
        raise SpinError(f"{what}: {tail[0]}")
    return done.stdout

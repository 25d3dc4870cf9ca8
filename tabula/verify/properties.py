"""User properties: a small linear temporal logic over a program's steps, parsed and checked exactly.

Syntax (``docs/verify.md`` has the full description)::

    formula  := formula -> formula | formula <-> formula | formula | formula | formula & formula
              | formula until formula | ! formula | always formula | eventually formula | next formula
              | ( formula ) | true | false | atom
    atom     := ACTION | ACTION(arg, ...)            put, grab(groceries), say("hello"), moveTo(kitchen); _ matches any
              | at(PLACE)                            the step happens at PLACE or at a place inside it
              | carrying | carrying(ITEM)           the robot holds something / ITEM
              | var(NAME) | var(NAME = VALUE)        a robot-state variable is true (set) / has VALUE
              | event(EVENT)                         the step is a move taken on EVENT (approach, hear:yes)
              | waiting | end                        the robot waits for an event forever / the program is over

Precedence, loosest first: ``->`` and ``<->`` (right-associative), ``|``, ``&``, ``until`` (right-associative),
then the prefix operators ``!``, ``always``, ``eventually``, ``next`` (also ``[]``, ``<>``, ``&&``, ``||``).

Semantics: a program's runs are infinite sequences of positions (see :mod:`tabula.program.simulate`);
a property holds when it holds at position 0 of every run (standard LTL over infinite words). The check
is exact: the negated property in negation normal form is expanded on the fly into a tableau (a
transition-based generalized Büchi automaton) synchronised with the finite configuration graph; the
property fails iff the product has a reachable strongly connected component that fulfils every
``until`` it postpones, and the lasso through it is the counterexample.
"""

from __future__ import annotations

import re
from collections import deque
from dataclasses import dataclass
from typing import Iterable

from tabula.errors import InputError
from tabula.model import Domain, Speech, World
from tabula.model.program import Program
from tabula.program.simulate import Position, RobotState, StepGraph, _token_key, event_token
from tabula.verify.configs import ConfigGraph, PathStep

__all__ = [
    "PropertyError", "Atom", "Not", "And", "Or", "Implies", "Iff", "Next", "Always", "Eventually", "Until", "Const",
    "Formula", "Property", "parse_property", "Counterexample", "PropertyResult", "check_property", "atoms_of",
    "AtomEvaluator",
]


class PropertyError(InputError):
    """A property that does not parse or names something the domain lacks; names the property and the position."""

    def __init__(self, text: str, position: int, message: str) -> None:
        self.text = text
        self.position = position
        super().__init__("property", None, f"{text!r}: position {position}: {message}")


# ---------------------------------------------------------------- syntax


@dataclass(frozen=True)
class Atom:
    """An atomic proposition; ``kind``: action, at, carrying, var, event, waiting, end."""

    kind: str
    name: str | None = None
    args: tuple[str | Speech | None, ...] | None = None  # None arg = wildcard; None args = any arguments
    value: bool | str | None = None
    text: str = ""

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Const:
    value: bool


@dataclass(frozen=True)
class Not:
    f: "Formula"


@dataclass(frozen=True)
class And:
    left: "Formula"
    right: "Formula"


@dataclass(frozen=True)
class Or:
    left: "Formula"
    right: "Formula"


@dataclass(frozen=True)
class Implies:
    left: "Formula"
    right: "Formula"


@dataclass(frozen=True)
class Iff:
    left: "Formula"
    right: "Formula"


@dataclass(frozen=True)
class Next:
    f: "Formula"


@dataclass(frozen=True)
class Always:
    f: "Formula"


@dataclass(frozen=True)
class Eventually:
    f: "Formula"


@dataclass(frozen=True)
class Until:
    left: "Formula"
    right: "Formula"


Formula = Atom | Const | Not | And | Or | Implies | Iff | Next | Always | Eventually | Until


@dataclass(frozen=True)
class Property:
    """A parsed property: its source text and formula."""

    text: str
    formula: Formula


KEYWORDS = {"always", "eventually", "next", "until", "true", "false"}
SPECIAL_ATOMS = ("at", "carrying", "var", "event", "waiting", "end")


class _Parser:
    def __init__(self, text: str, domain: Domain, names: set[str] | None) -> None:
        self.text = text
        self.i = 0
        self.domain = domain
        self.names = names

    # -- scanning
    def error(self, message: str, at: int | None = None):
        raise PropertyError(self.text, (self.i if at is None else at) + 1, message)

    def skip(self) -> None:
        while self.i < len(self.text) and self.text[self.i].isspace():
            self.i += 1

    def peek(self, token: str) -> bool:
        self.skip()
        if not self.text.startswith(token, self.i):
            return False
        if token[-1].isalpha():
            end = self.i + len(token)
            return end >= len(self.text) or not (self.text[end].isalnum() or self.text[end] == "_")
        return True

    def take(self, *tokens: str) -> str | None:
        for token in tokens:
            if self.peek(token):
                self.i += len(token)
                return token
        return None

    def found(self) -> str:
        self.skip()
        if self.i >= len(self.text):
            return "the end of the property"
        m = re.match(r"[A-Za-z_][A-Za-z0-9_]*|\S", self.text[self.i:])
        return repr(m.group(0)) if m else "the end of the property"

    # -- grammar
    def parse(self) -> Formula:
        self.skip()
        if self.i >= len(self.text):
            self.error("empty property: expected a formula")
        f = self.implication()
        self.skip()
        if self.i < len(self.text):
            self.error(f"unexpected {self.found()} (expected an operator or the end)")
        return f

    def implication(self) -> Formula:
        left = self.disjunction()
        if self.take("->"):
            return Implies(left, self.implication())
        if self.take("<->"):
            return Iff(left, self.implication())
        return left

    def disjunction(self) -> Formula:
        f = self.conjunction()
        while True:
            if self.peek("|"):
                self.take("||", "|")
                f = Or(f, self.conjunction())
            else:
                return f

    def conjunction(self) -> Formula:
        f = self.until()
        while True:
            if self.peek("&"):
                self.take("&&", "&")
                f = And(f, self.until())
            else:
                return f

    def until(self) -> Formula:
        left = self.unary()
        if self.take("until"):
            return Until(left, self.until())
        return left

    def unary(self) -> Formula:
        if self.peek("!") and not self.peek("!="):
            self.take("!")
            return Not(self.unary())
        for word, node in (("always", Always), ("[]", Always), ("eventually", Eventually), ("<>", Eventually),
                           ("next", Next)):
            if self.take(word):
                return node(self.unary())
        return self.primary()

    def primary(self) -> Formula:
        self.skip()
        start = self.i
        if self.take("("):
            f = self.implication()
            if not self.take(")"):
                self.error(f"expected ')' to close the '(' at position {start + 1}, found {self.found()}")
            return f
        m = re.match(r"[A-Za-z_][A-Za-z0-9_]*", self.text[self.i:])
        if not m:
            self.error(f"expected a formula, found {self.found()}")
        name = m.group(0)
        if name in ("until",):
            self.error(f"expected a formula before 'until', found {self.found()}")
        self.i += len(name)
        if name == "true":
            return Const(True)
        if name == "false":
            return Const(False)
        args = None
        self.skip()
        if self.i < len(self.text) and self.text[self.i] == "(":
            args = self.event_argument() if name == "event" else self.arguments()
        return self.atom(name, args, start)

    def event_argument(self) -> list[tuple[str, bool, int]]:
        """The one argument of ``event(...)``: raw text up to the closing parenthesis (quotes allowed)."""
        self.i += 1
        at, quoted = self.i, False
        while self.i < len(self.text) and (quoted or self.text[self.i] != ")"):
            if self.text[self.i] == '"':
                quoted = not quoted
            self.i += 1
        if self.i >= len(self.text):
            self.error("expected ')' to close event(")
        raw = self.text[at:self.i].strip()
        self.i += 1
        if not raw:
            self.error("expected an event, e.g. event(approach)", at)
        return [(raw, False, at)]

    def arguments(self) -> list[tuple[str, bool, int]]:
        """Raw arguments of an atom: (text, quoted, position)."""
        assert self.text[self.i] == "("
        self.i += 1
        args: list[tuple[str, bool, int]] = []
        while True:
            self.skip()
            at = self.i
            if self.i < len(self.text) and self.text[self.i] in "\"'":
                quote = self.text[self.i]
                end = self.text.find(quote, self.i + 1)
                if end < 0:
                    self.error("unterminated string")
                args.append((self.text[self.i + 1:end], True, at))
                self.i = end + 1
            else:
                m = re.match(r"[^,()\"']*", self.text[self.i:])
                raw = m.group(0) if m else ""
                self.i += len(raw)
                if not raw.strip():
                    self.error(f"expected an argument, found {self.found()}")
                args.append((" ".join(raw.split()), False, at))
            self.skip()
            if self.take(")"):
                return args
            if not self.take(","):
                self.error(f"expected ',' or ')' in the argument list, found {self.found()}")

    # -- atoms
    def known(self, name: str, at: int, what: str) -> None:
        if self.names is not None and name not in self.names:
            self.error(f"unknown {what} {name!r}", at)

    def atom(self, name: str, args, start: int) -> Atom:
        text = self.text[start:self.i].strip()
        d = self.domain
        if name in ("waiting", "end"):
            if args is not None:
                self.error(f"{name} takes no arguments", start)
            return Atom(name, text=text)
        if name == "at":
            if not args or len(args) != 1:
                self.error("at takes one place: at(kitchen)", start)
            self.known(args[0][0], args[0][2], "place")
            return Atom("at", args[0][0], text=text)
        if name == "carrying":
            if args is None:
                return Atom("carrying", text=text)
            if len(args) != 1:
                self.error("carrying takes at most one item: carrying(groceries)", start)
            self.known(args[0][0], args[0][2], "item")
            return Atom("carrying", args[0][0], text=text)
        if name == "event":
            if not args or len(args) != 1:
                self.error("event takes one event: event(approach), event(hear:yes)", start)
            return Atom("event", _token_key(args[0][0]), text=text)
        if name == "var":
            if not args or len(args) != 1:
                self.error("var takes one variable: var(interruptable) or var(carryingItem = toy)", start)
            raw, _, at = args[0]
            var, _, value = raw.partition("=")
            var = var.strip()
            if var not in d.variables:
                self.error(f"unknown state variable {var!r} (the domain has {', '.join(d.variables)})", at)
            kind = d.variables[var].type
            if not value.strip():
                return Atom("var", var, text=text)
            value = value.strip()
            if kind == "bool":
                if value not in ("true", "false"):
                    self.error(f"{var} is a bool variable: compare it with true or false", at)
                return Atom("var", var, value=value == "true", text=text)
            if len(value) >= 2 and value[0] == value[-1] and value[0] in "\"'":
                value = value[1:-1]
            return Atom("var", var, value=value, text=text)
        schema = d.actions_by_name.get(name)
        if schema is None:
            actions = ", ".join(a.name for a in d.actions if a.is_command and not a.is_noop)
            self.error(f"unknown action or atom {name!r} (atoms: {', '.join(SPECIAL_ATOMS)}; actions: {actions})", start)
        if args is None:
            return Atom("action", name, text=text)
        if len(args) != len(schema.params):
            self.error(f"{name} takes {len(schema.params)} argument(s), got {len(args)}", start)
        bound: list[str | Speech | None] = []
        for (raw, quoted, at), param in zip(args, schema.params):
            if not quoted and raw == "_":
                bound.append(None)
            elif param.is_speech or quoted:
                bound.append(Speech(text=raw))
            else:
                self.known(raw, at, "entity")
                bound.append(raw)
        return Atom("action", name, tuple(bound), text=text)


def parse_property(text: str, domain: Domain, names: Iterable[str] | None = None) -> Property:
    """Parse a property; :class:`PropertyError` names the position of the first problem.

    ``names``, when given, are the places and entities atoms may mention (others are rejected).
    """
    return Property(text, _Parser(text, domain, set(names) if names is not None else None).parse())


def known_names(program: Program, domain: Domain, world: World | None) -> set[str]:
    """Places and entities a property may mention: the catalog, the world, and the program's own."""
    names = {e.name for e in domain.catalog}
    if world is not None:
        names |= set(world.names)
    for s in program.states:
        names.add(s.location)
        for a in s.actions:
            names |= {x for x in a.args if isinstance(x, str)}
    return names


def atoms_of(f: Formula) -> list[Atom]:
    out: list[Atom] = []

    def walk(g):
        if isinstance(g, Atom):
            if g not in out:
                out.append(g)
        elif isinstance(g, Const):
            return
        else:
            for child in g.__dict__.values():
                walk(child)

    walk(f)
    return out


# ---------------------------------------------------------------- atoms


class AtomEvaluator:
    """Truth of atoms at positions (with a robot state)."""

    def __init__(self, steps: StepGraph, world: World | None = None) -> None:
        self.steps = steps
        self.world = world
        d = steps.domain
        self.var_index = {v.name: i for i, v in enumerate(d.state)}
        self.carry = self.var_index[d.carry_variable]

    def position_only(self, atom: Atom) -> bool:
        return atom.kind in ("action", "at", "event", "waiting", "end")

    def at_place(self, location: str, place: str) -> bool:
        return location == place or (self.world is not None and location in self.world
                                     and self.world.is_inside(location, place))

    def holds(self, atom: Atom, p: Position, robot: RobotState) -> bool:
        k = atom.kind
        if k == "action":
            a = p.action
            if p.kind not in ("move", "act") or a is None or a.action != atom.name:
                return False
            if atom.args is None:
                return True
            for have, want in zip(a.args, atom.args):
                if want is None:
                    continue
                if isinstance(want, Speech):
                    if not isinstance(have, Speech) or " ".join(have.text.lower().split()) != " ".join(
                            want.text.lower().split()):
                        return False
                elif have != want:
                    return False
            return True
        if k == "at":
            return self.at_place(p.location, atom.name)  # type: ignore[arg-type]
        if k == "event":
            return p.kind == "move" and p.event is not None and _token_key(event_token(p.event)) == atom.name
        if k == "waiting":
            return p.kind == "wait"
        if k == "end":
            return p.kind == "wait" and not self.steps.outgoing[p.state]
        if k == "carrying":
            have = robot[self.carry]
            return have not in (None, "") if atom.name is None else have == atom.name
        if k == "var":
            have = robot[self.var_index[atom.name]]  # type: ignore[index]
            if atom.value is None:
                return have is True or (isinstance(have, str) and have != "")
            return have == atom.value
        raise ValueError(atom.kind)  # pragma: no cover


# ---------------------------------------------------------------- checking

# NNF formulas as tuples: ("T",) ("F",) ("lit", atom, positive) ("and", a, b) ("or", a, b) ("X", a) ("U", a, b) ("R", a, b)
_T = ("T",)
_F = ("F",)


def nnf(f: Formula, positive: bool = True) -> tuple:
    """Negation normal form (negated when ``positive`` is False), with release as the dual of until."""
    if isinstance(f, Const):
        return _T if f.value == positive else _F
    if isinstance(f, Atom):
        return ("lit", f, positive)
    if isinstance(f, Not):
        return nnf(f.f, not positive)
    if isinstance(f, And):
        return ("and" if positive else "or", nnf(f.left, positive), nnf(f.right, positive))
    if isinstance(f, Or):
        return ("or" if positive else "and", nnf(f.left, positive), nnf(f.right, positive))
    if isinstance(f, Implies):
        return nnf(Or(Not(f.left), f.right), positive)
    if isinstance(f, Iff):
        return nnf(And(Implies(f.left, f.right), Implies(f.right, f.left)), positive)
    if isinstance(f, Next):
        return ("X", nnf(f.f, positive))
    if isinstance(f, Always):
        return ("R", _F, nnf(f.f, True)) if positive else ("U", _T, nnf(f.f, False))
    if isinstance(f, Eventually):
        return ("U", _T, nnf(f.f, True)) if positive else ("R", _F, nnf(f.f, False))
    if isinstance(f, Until):
        if positive:
            return ("U", nnf(f.left, True), nnf(f.right, True))
        return ("R", nnf(f.left, False), nnf(f.right, False))
    raise TypeError(f)  # pragma: no cover


def _untils(f: tuple, out: list) -> list:
    if f[0] == "U" and f not in out:
        out.append(f)
    for child in f[1:]:
        if isinstance(child, tuple):
            _untils(child, out)
    return out


@dataclass(frozen=True)
class Counterexample:
    """A run that breaks a property: ``steps`` then, from ``loop_start``, the steps repeat forever."""

    steps: tuple[PathStep, ...]
    loop_start: int
    events: tuple[str, ...]  # the event script that makes :func:`simulate` follow it (one loop round more)
    sim_steps: int  # the step limit that shows the prefix and two rounds of the loop
    configs: tuple[int, ...] = ()  # the configuration ids of the steps

    def unrolled(self, rounds: int = 2) -> list[PathStep]:
        loop = list(self.steps[self.loop_start:])
        return list(self.steps[: self.loop_start]) + loop * rounds


@dataclass(frozen=True)
class PropertyResult:
    property: Property
    holds: bool
    counterexample: Counterexample | None
    product_states: int


class _Checker:
    def __init__(self, configs: ConfigGraph, evaluator: AtomEvaluator, formula: tuple) -> None:
        self.configs = configs
        self.ev = evaluator
        self.formula = formula
        self.untils = _untils(formula, [])
        self.memo: dict[tuple[int, frozenset], list[tuple[frozenset, frozenset]]] = {}
        self.lit_cache: dict[tuple[int, Atom], bool] = {}

    def lit(self, c: int, atom: Atom) -> bool:
        key = (c, atom)
        v = self.lit_cache.get(key)
        if v is None:
            config = self.configs.configs[c]
            v = self.ev.holds(atom, self.configs.steps.positions[config.position], config.robot)
            self.lit_cache[key] = v
        return v

    def expand(self, c: int, obligations: frozenset) -> list[tuple[frozenset, frozenset]]:
        key = (c, obligations)
        got = self.memo.get(key)
        if got is not None:
            return got
        out: set[tuple[frozenset, frozenset]] = set()

        def go(todo: tuple, seen: frozenset, nxt: frozenset, post: frozenset) -> None:
            if not todo:
                out.add((nxt, post))
                return
            f, rest = todo[0], todo[1:]
            if f in seen:
                go(rest, seen, nxt, post)
                return
            seen = seen | {f}
            tag = f[0]
            if tag == "T":
                go(rest, seen, nxt, post)
            elif tag == "F":
                return
            elif tag == "lit":
                if self.lit(c, f[1]) == f[2]:
                    go(rest, seen, nxt, post)
            elif tag == "and":
                go((f[1], f[2]) + rest, seen, nxt, post)
            elif tag == "or":
                go((f[1],) + rest, seen, nxt, post)
                go((f[2],) + rest, seen, nxt, post)
            elif tag == "X":
                go(rest, seen, nxt | {f[1]}, post)
            elif tag == "U":
                go((f[2],) + rest, seen, nxt, post)
                go((f[1],) + rest, seen, nxt | {f}, post | {f})
            elif tag == "R":
                go((f[1], f[2]) + rest, seen, nxt, post)
                go((f[2],) + rest, seen, nxt | {f}, post)

        go(tuple(sorted(obligations, key=repr)), frozenset(), frozenset(), frozenset())
        result = sorted(out, key=lambda pair: (sorted(map(repr, pair[0])), sorted(map(repr, pair[1]))))
        self.memo[key] = result
        return result

    def run(self) -> tuple[bool, list[int] | None, int, int]:
        """(holds, product path as config ids, loop start, product size)."""
        init = (0, frozenset({self.formula}))
        index = {init: 0}
        nodes = [init]
        edges: list[list[tuple[int, frozenset]]] = []
        parent: list[int | None] = [None]
        queue = deque([0])
        edges.append([])
        while queue:
            n = queue.popleft()
            c, obligations = nodes[n]
            for nxt, post in self.expand(c, obligations):
                for d in self.configs.successors[c]:
                    node = (d, nxt)
                    m = index.get(node)
                    if m is None:
                        m = len(nodes)
                        index[node] = m
                        nodes.append(node)
                        edges.append([])
                        parent.append(n)
                        queue.append(m)
                    edges[n].append((m, post))
        for component in _sccs(len(nodes), edges):
            members = set(component)
            internal = [(a, b, post) for a in component for b, post in edges[a] if b in members]
            if not internal:
                continue
            witnesses = []
            for u in self.untils:
                w = next(((a, b) for a, b, post in internal if u not in post), None)
                if w is None:
                    break
                witnesses.append(w)
            else:
                path, loop_start = self.lasso(component, members, edges, parent, witnesses)
                return False, [nodes[n][0] for n in path], loop_start, len(nodes)
        return True, None, 0, len(nodes)

    def lasso(self, component, members, edges, parent, witnesses) -> tuple[list[int], int]:
        entry = min(component)  # BFS numbering: the member closest to the start
        prefix = []
        node: int | None = entry
        while node is not None:
            prefix.append(node)
            node = parent[node]
        prefix.reverse()
        cycle: list[int] = []
        current = entry
        for a, b in witnesses:
            cycle += _inner_path(current, a, members, edges)[1:]
            cycle.append(b)
            current = b
        if current == entry and not cycle:
            b = next(b for b, _ in edges[entry] if b in members)
            cycle.append(b)
            current = b
        back = _inner_path(current, entry, members, edges)[1:]
        cycle += back
        if cycle and cycle[-1] == entry:
            cycle.pop()
        else:  # pragma: no cover - the cycle always returns to the entry
            raise AssertionError("lasso does not close")
        return prefix + cycle, len(prefix) - 1


def _inner_path(src: int, dst: int, members: set[int], edges) -> list[int]:
    """A shortest path from src to dst inside one component (src itself when equal)."""
    if src == dst:
        return [src]
    parent = {src: None}
    queue = deque([src])
    while queue:
        n = queue.popleft()
        for m, _ in edges[n]:
            if m in members and m not in parent:
                parent[m] = n
                if m == dst:
                    path = [m]
                    while parent[path[-1]] is not None:
                        path.append(parent[path[-1]])
                    return path[::-1]
                queue.append(m)
    raise AssertionError("no path inside a strongly connected component")  # pragma: no cover


def _sccs(n: int, edges) -> list[list[int]]:
    """Strongly connected components (iterative Tarjan), in an order fixed by the node numbering."""
    index_of = [-1] * n
    low = [0] * n
    on_stack = [False] * n
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in range(n):
        if index_of[root] != -1:
            continue
        work = [(root, 0)]
        index_of[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, i = work[-1]
            if i < len(edges[v]):
                work[-1] = (v, i + 1)
                w = edges[v][i][0]
                if index_of[w] == -1:
                    index_of[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, 0))
                elif on_stack[w]:
                    low[v] = min(low[v], index_of[w])
            else:
                work.pop()
                if work:
                    u = work[-1][0]
                    low[u] = min(low[u], low[v])
                if low[v] == index_of[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on_stack[w] = False
                        comp.append(w)
                        if w == v:
                            break
                    out.append(sorted(comp))
    out.sort(key=min)
    return out


def check_property(configs: ConfigGraph, prop: Property, world: World | None = None) -> PropertyResult:
    """Whether ``prop`` holds on every run; a counterexample lasso when it does not."""
    checker = _Checker(configs, AtomEvaluator(configs.steps, world), nnf(prop.formula, positive=False))
    holds, path, loop_start, size = checker.run()
    if holds:
        return PropertyResult(prop, True, None, size)
    assert path is not None
    loop = path[loop_start:]
    unrolled = path + loop
    events = configs.events_of(unrolled + [loop[0]])
    cx = Counterexample(tuple(configs.describe_path(path)), loop_start, tuple(events), len(unrolled) - 1, tuple(path))
    return PropertyResult(prop, False, cx, size)

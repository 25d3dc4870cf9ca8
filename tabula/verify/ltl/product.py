"""Checking a property: the tableau of its negation synchronised with the configuration graph.

The product is explored breadth first from (start configuration, {negated property}); its nodes are
numbered in that order and each remembers the node it was first reached from, so a shortest prefix to
any node is known. The property fails iff some strongly connected component of the product has, for
every until of the negation, an internal transition that does not postpone it (``docs/verify.md``, "How
properties are checked"); the counterexample is a lasso through the first such component in node order.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from tabula.model import World
from tabula.program.simulate import StepGraph
from tabula.verify.configs import ConfigGraph, PathStep, path_from_parents
from tabula.verify.ltl.ast import Property
from tabula.verify.ltl.nnf import Nnf, NUntil, nnf, untils
from tabula.verify.ltl.semantics import AtomEvaluator
from tabula.verify.ltl.tableau import Obligations, Tableau

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["Counterexample", "PropertyResult", "check_property", "Product", "explore_product", "find_lasso"]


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

    def as_json(self, graph: StepGraph) -> dict[str, Any]:
        return {"steps": [s.as_json(graph) for s in self.steps], "loop_start": self.loop_start,
                "events": list(self.events), "simulate_steps": self.sim_steps}


@dataclass(frozen=True)
class PropertyResult:
    """The verdict on one property, its counterexample when it fails, and the size of the product."""

    property: Property
    holds: bool
    counterexample: Counterexample | None
    product_states: int


Edge = tuple[int, Obligations]
"""A product transition: the target node and the untils the move postpones."""


@dataclass(frozen=True)
class Product:
    """The reachable product: ``nodes[n]`` = (configuration, obligations); ``edges[n]`` in exploration order;
    ``parent[n]`` the node ``n`` was first reached from (breadth first)."""

    nodes: tuple[tuple[int, Obligations], ...]
    edges: tuple[tuple[Edge, ...], ...]
    parent: tuple[int | None, ...]

    def graph(self) -> nx.DiGraph:
        import networkx as nx  # on use: networkx is slow to import

        g = nx.DiGraph()
        g.add_nodes_from(range(len(self.nodes)))
        g.add_edges_from((a, b) for a, out in enumerate(self.edges) for b, _ in out)
        return g


def explore_product(configs: ConfigGraph, tableau: Tableau, formula: Nnf) -> Product:
    """Every product node reachable from (start, {formula}), breadth first."""
    init = (0, frozenset({formula}))
    index = {init: 0}
    nodes, edges, parent = [init], [[]], [None]
    queue = deque([0])
    while queue:
        n = queue.popleft()
        c, obligations = nodes[n]
        for nxt, post in tableau.expand(c, obligations):
            for d in configs.successors[c]:
                node = (d, nxt)
                m = index.get(node)
                if m is None:
                    m = index[node] = len(nodes)
                    nodes.append(node)
                    edges.append([])
                    parent.append(n)
                    queue.append(m)
                edges[n].append((m, post))
    return Product(tuple(nodes), tuple(tuple(e) for e in edges), tuple(parent))


def _accepting(product: Product, component: list[int], conditions: list[NUntil]) -> list[tuple[int, int]] | None:
    """For each until, the first internal transition of ``component`` that does not postpone it; None if
    the component has no internal transition or some until is postponed on all of them."""
    members = set(component)
    internal = [(a, b, post) for a in component for b, post in product.edges[a] if b in members]
    if not internal:
        return None
    witnesses = []
    for u in conditions:
        w = next(((a, b) for a, b, post in internal if u not in post), None)
        if w is None:
            return None
        witnesses.append(w)
    return witnesses


def find_lasso(product: Product, conditions: list[NUntil]) -> tuple[list[int], int] | None:
    """A lasso of product nodes through the first accepting component (in node order), with the index its
    loop starts at; None when no component accepts (the property holds)."""
    import networkx as nx  # on use: networkx is slow to import

    components = sorted((sorted(c) for c in nx.strongly_connected_components(product.graph())), key=min)
    for component in components:
        witnesses = _accepting(product, component, conditions)
        if witnesses is not None:
            return _lasso(product, component, witnesses)
    return None


def _lasso(product: Product, component: list[int], witnesses: list[tuple[int, int]]) -> tuple[list[int], int]:
    """A shortest prefix to the component's first node, then a cycle inside it through every witness."""
    import networkx as nx  # on use: networkx is slow to import

    members = set(component)
    inner = nx.DiGraph()
    inner.add_nodes_from(component)
    inner.add_edges_from((a, b) for a in component for b, _ in product.edges[a] if b in members)
    paths: dict[int, dict[int, list[int]]] = {}

    def path(src: int, dst: int) -> list[int]:  # breadth first, successors in exploration order
        if src not in paths:
            paths[src] = nx.single_source_shortest_path(inner, src)
        return paths[src][dst]

    entry = component[0]  # breadth-first numbering: the member closest to the start
    prefix = path_from_parents(product.parent, entry)
    cycle: list[int] = []
    current = entry
    for a, b in witnesses:
        cycle += path(current, a)[1:] + [b]
        current = b
    if current == entry and not cycle:
        current = next(iter(inner.successors(entry)))
        cycle.append(current)
    cycle += path(current, entry)[1:]
    if not cycle or cycle[-1] != entry:  # pragma: no cover - the cycle always returns to the entry
        raise AssertionError("lasso does not close")
    cycle.pop()
    return prefix + cycle, len(prefix) - 1


def check_property(configs: ConfigGraph, prop: Property, world: World | None = None) -> PropertyResult:
    """Whether ``prop`` holds on every run; a counterexample lasso when it does not."""
    negation = nnf(prop.formula, positive=False)
    product = explore_product(configs, Tableau(configs, AtomEvaluator(configs.steps, world)), negation)
    lasso = find_lasso(product, untils(negation))
    if lasso is None:
        return PropertyResult(prop, True, None, len(product.nodes))
    nodes, loop_start = lasso
    path = [product.nodes[n][0] for n in nodes]
    loop = path[loop_start:]
    unrolled = path + loop
    events = configs.events_of(unrolled + [loop[0]])
    cx = Counterexample(tuple(configs.describe_path(path)), loop_start, tuple(events), len(unrolled) - 1, tuple(path))
    return PropertyResult(prop, False, cx, len(product.nodes))

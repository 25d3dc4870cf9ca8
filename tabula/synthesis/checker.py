"""An independent trace checker: replays a trace against rules 1-8 and recomputes its cost.

It shares no code with the backends' search or encodings: it reads the schemas of the domain
directly, splits the trace into visits and checks each rule on the whole trace, the way a
validator replays a plan. Every backend's answer goes through it in the tests.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tabula.model import GroundAction, Hole, ParamRef, Speech, Trace
from tabula.model.world import entity_categories
from tabula.synthesis.constraint_check import constraint_violations
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Cost

__all__ = ["Report", "evaluate", "check"]


@dataclass
class Report:
    """What the checker found: violations (empty when admissible), the cost and the created objects."""

    violations: list[str] = field(default_factory=list)
    cost: Cost = field(default_factory=Cost)
    created: tuple[tuple[str, str], ...] = ()

    @property
    def admissible(self) -> bool:
        return not self.violations


@dataclass
class _Visit:
    location: str
    move: GroundAction
    actions: list[GroundAction]
    first: bool
    existing: bool = False  # a rejoin into an earlier recording's state


def check(problem: TraceProblem, trace: Trace) -> Report:
    """Alias of :func:`evaluate`; a report whose ``admissible`` says whether rules 1-8 hold."""
    return evaluate(problem, trace)


def evaluate(problem: TraceProblem, trace: Trace) -> Report:
    """Validate ``trace`` against ``problem`` and compute its cost."""
    report = Report()
    if not _check_candidates(problem, trace, report):
        return report
    visits = _split(problem, trace, report)
    if visits is None:
        return report
    _check_targets(problem, visits, report)
    _check_loops(visits, report)
    _check_conditions_and_cost(problem, visits, report)
    _check_requirements(problem, visits, report)
    _check_metadata(trace, visits, report)
    report.violations.extend(constraint_violations(problem, trace))  # rule 8, from the constraints themselves
    return report


def _check_candidates(problem: TraceProblem, trace: Trace, report: Report) -> bool:
    """Every action is a candidate of the problem (docs/semantics.md, "The trace problem"): a
    command of the domain that is not a no-op, with one argument per parameter, each of its
    parameter's category. Checked from the definition, not from the grounded candidate list: a move
    goes to a move target (rule 7, checked below) or a rejoin target; speech is a text of the speech
    pool (checked below); an entity argument is a catalog entity of the category or one a core
    command names at that position of that action."""
    domain = problem.domain
    for i, action in enumerate(trace.actions):
        schema = domain.actions_by_name.get(action.action)
        if schema is None or not schema.is_command or schema.is_noop or len(schema.params) != len(action.args):
            report.violations.append(f"action {i + 1}: {action} is not a candidate: not a command of the domain "
                                     f"(no-ops excluded) with one argument per parameter")
            return False
        if action.action == domain.move_action:
            continue
        for position, (param, arg) in enumerate(zip(schema.params, action.args)):
            if not _of_category(problem, action.action, position, param.category, arg):
                report.violations.append(f"action {i + 1}: {action} is not a candidate: {arg} is not a "
                                         f"{param.category} (parameter {param.name!r})")
                return False
    return _check_allowed(problem, trace, report)


def _check_allowed(problem: TraceProblem, trace: Trace, report: Report) -> bool:
    """Every non-move action is one the problem keeps: the insert level (and spoken constraints) restrict a
    recording's candidates (tabula.synthesis.automation); moves are checked by rule 7 below."""
    allowed = {g.action for g in problem.non_moves}
    move = problem.domain.move_action
    for i, action in enumerate(trace.actions):
        if action.action != move and action not in allowed:
            report.violations.append(f"action {i + 1}: {action} is not a candidate: the recording's candidates "
                                     f"(at this insert level) leave it out")
            return False
    return True


def _of_category(problem: TraceProblem, action: str, position: int, category: str, arg) -> bool:
    if category == "content":
        return isinstance(arg, Speech)
    if isinstance(arg, Speech):
        return False
    if category in entity_categories(problem.domain, problem.world, arg):
        return True
    return any(alt.action == action and position < len(alt.args) and alt.args[position] == arg
               for hint in problem.hints for alt in hint.alternatives)


def _split(problem: TraceProblem, trace: Trace, report: Report) -> list[_Visit] | None:
    move = problem.domain.move_action
    if not trace.actions:
        report.violations.append("the trace is empty: it must begin with a move")
        return None
    if trace.actions[0].action != move:
        report.violations.append(f"the trace begins with {trace.actions[0]}, not a move")
        return None
    visits: list[_Visit] = []
    seen: set[str] = set()
    for i, a in enumerate(trace.actions):
        if a.action == move:
            target = a.args[0] if a.args else ""
            if not isinstance(target, str):
                report.violations.append(f"action {i + 1}: a move target must be an entity")
                return None
            existing = trace.rejoins and i == len(trace.actions) - 1
            if existing and target in seen:
                report.violations.append(f"the trace rejoins {target!r}, a place it has visited itself")
            visits.append(_Visit(target, a, [], first=target not in seen and not existing, existing=existing))
            seen.add(target)
        else:
            visits[-1].actions.append(a)
    return visits


def _check_targets(problem: TraceProblem, visits: list[_Visit], report: Report) -> None:
    """Rule 7: moves go to the candidate targets only."""
    allowed = set(problem.move_targets) | set(problem.rejoin)
    for v in visits:
        if v.location not in allowed:
            report.violations.append(f"rule 7: moveTo({v.location}) goes to a place that is not a move target")
        if v.existing and v.location not in problem.rejoin:
            report.violations.append(f"the trace rejoins {v.location!r}, which no earlier program state has")


def _check_loops(visits: list[_Visit], report: Report) -> None:
    """Rule 6: every visit of a location has the same actions and the same next location."""
    behaviour: dict[str, tuple] = {}
    for i, v in enumerate(visits):
        if v.existing:
            continue
        nxt = visits[i + 1].location if i + 1 < len(visits) else None
        actions = tuple(v.actions)
        if v.location not in behaviour:
            behaviour[v.location] = (actions, nxt)
            continue
        first_actions, first_next = behaviour[v.location]
        if actions != first_actions:
            report.violations.append(f"rule 6: a revisit of {v.location!r} does not repeat the actions of its first visit")
        if nxt is not None and first_next is not None and nxt != first_next:
            report.violations.append(f"rule 6: revisits of {v.location!r} go on to different locations")
        if nxt is not None and first_next is None:
            behaviour[v.location] = (first_actions, nxt)


def _resolve(value, binding: dict):
    if isinstance(value, ParamRef):
        bound = binding[value.param]
        return bound.text if isinstance(bound, Speech) else bound
    return value


def _check_conditions_and_cost(problem: TraceProblem, visits: list[_Visit], report: Report) -> None:
    """Rules 4 and 5, and the cost of first visits."""
    domain = problem.domain
    state = {v.name: value for v, value in zip(domain.state, problem.initial_state)}  # after the trigger
    effects = {domain.state[i].name: value for i, value in problem.loop_effects}
    cycle_start = next((v.location for v in visits if not v.first and not v.existing), None)
    pen = problem.penalties
    n_actions = n_empty = 0
    creations: dict[tuple[str, str], bool] = {}
    previous = problem.start
    closing: dict | None = None
    for v in visits:
        if not v.first and v.location == cycle_start:
            state.update(effects)  # each round of the lasso waits for the trigger again
            closing = dict(state) if closing is None else closing
        for action in [v.move, *v.actions]:
            schema = domain.actions_by_name[action.action]  # a candidate: checked first
            binding = {p.name: a for p, a in zip(schema.params, action.args)}
            for var, want in schema.preconditions.items():
                have = state.get(var)
                if have is not None and have != _resolve(want, binding):
                    report.violations.append(f"rule 4: before {action}, {var} is {have!r}, not {_resolve(want, binding)!r}")
            if v.first and action is not v.move:
                carried = state.get(domain.carry_variable)
                for p, a in zip(schema.params, action.args):
                    if isinstance(a, Speech):
                        if a.text not in problem.speech:
                            report.violations.append(f"{action}: speech {a.text!r} is not in the utterance")
                        continue
                    if domain.is_abstract(p.category) or a == carried or a == v.location:
                        continue
                    creations.setdefault((a, v.location), problem.world.placed_by_user(a))
            for var, value in schema.postconditions.items():
                state[var] = _resolve(value, binding)
        if v.first:
            n_actions += len(v.actions)
            n_empty += not v.actions
            target = v.location
            if target not in problem.world and target not in problem.waypoints and target != problem.start:
                creations.setdefault((target, previous), False)
        previous = v.location
    if closing is not None:
        _check_round(problem, [v for v in visits if v.first], cycle_start, closing, report)
    created = tuple(creations)
    report.created = created
    report.cost = Cost(
        actions=n_actions * pen.new_action,
        empty_waypoints=n_empty * pen.empty_waypoint,
        creations=len(created) * pen.creation,
        duplicate_creations=sum(creations.values()) * pen.duplicate_creation,
    )


def _check_round(problem: TraceProblem, firsts: list[_Visit], start: str, state: dict, report: Report) -> None:
    """Rule 4 for the loop the program repeats forever: one whole round of the cycle from the closing move (the
    trace may end before it does; every later round starts in the same state)."""
    domain = problem.domain
    cycle = firsts[next(i for i, v in enumerate(firsts) if v.location == start):]
    for v in cycle:
        for action in [v.move, *v.actions]:
            schema = domain.actions_by_name[action.action]
            binding = {p.name: a for p, a in zip(schema.params, action.args)}
            for var, want in schema.preconditions.items():
                have = state.get(var)
                if have is not None and have != _resolve(want, binding):
                    report.violations.append(f"rule 4: the loop cannot repeat: in a later round, before {action}, "
                                             f"{var} is {have!r}, not {_resolve(want, binding)!r}")
                    return
            for var, value in schema.postconditions.items():
                state[var] = _resolve(value, binding)


def _hint_matches(problem: TraceProblem, action: GroundAction, hint) -> bool:
    for alt in hint.alternatives:
        if alt.action != action.action or len(alt.args) != len(action.args):
            continue
        ok = True
        for have, want in zip(action.args, alt.args):
            if isinstance(want, Hole):
                ok = isinstance(have, str) and want.category in entity_categories(problem.domain, problem.world, have)
            else:
                ok = have == want
            if not ok:
                break
        if ok:
            return True
    return False


def _inside(problem: TraceProblem, inner: str, outer: str) -> bool:
    return inner == outer or (inner in problem.world and problem.world.is_inside(inner, outer))


def _progress_after(problem: TraceProblem, visits: list[_Visit]) -> list[tuple[int, int, frozenset]]:
    """(waypoints matched, hints matched, detached covered) after each visit, greedily in order."""
    wi = hk = 0
    covered: set[str] = set()
    out = []
    for v in visits:
        for action in [v.move, *v.actions]:
            if action is v.move and wi < len(problem.waypoints) and _inside(problem, v.location, problem.waypoints[wi]):
                wi += 1
            if hk < len(problem.hints) and _hint_matches(problem, action, problem.hints[hk]):
                hk += 1
            for a in action.args:
                if isinstance(a, str):
                    covered.update(e for e in problem.detached if _inside(problem, a, e))
        out.append((wi, hk, frozenset(covered)))
    return out


def _check_requirements(problem: TraceProblem, visits: list[_Visit], report: Report) -> None:
    """Rules 1-3 hold at the end, and at no earlier visit (the trace ends at the first such visit)."""
    progress = _progress_after(problem, visits)
    want = (len(problem.waypoints), len(problem.hints), frozenset(problem.detached))
    wi, hk, covered = progress[-1]
    if wi < want[0]:
        report.violations.append(f"rule 1: waypoint {wi + 1} ({problem.waypoints[wi]!r}) is not matched")
    if hk < want[1]:
        report.violations.append(f"rule 2: core command {hk + 1} is not matched")
    if covered != want[2]:
        missing = sorted(set(problem.detached) - covered)
        report.violations.append(f"rule 3: detached entities {missing} do not appear")
    for i, p in enumerate(progress[:-1]):
        if p == want:
            report.violations.append(f"the trace goes on after visit {i + 1}, where every requirement already holds")
            break


def _check_metadata(trace: Trace, visits: list[_Visit], report: Report) -> None:
    firsts = sum(v.first for v in visits)
    if trace.first_visits != firsts:
        report.violations.append(f"the trace says {trace.first_visits} first visits, it has {firsts}")
    revisits = [v for v in visits if not v.first and not v.existing]
    if revisits and trace.loop_start is None:
        report.violations.append("the trace revisits a location but has no loop start")
    if trace.loop_start is not None:
        order = list(dict.fromkeys(v.location for v in visits if not v.existing))
        if not revisits or trace.loop_start >= len(order) or order[trace.loop_start] != revisits[0].location:
            report.violations.append(f"loop start {trace.loop_start} is not where the lasso closes")

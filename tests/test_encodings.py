"""Exported encodings: SMT-LIB 2 solved by Z3 alone and CP-SAT model files solved by CP-SAT alone
give the backends' optimum; the variable pool maps keys to variables and back; the export command.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from problems import reference_examples
from reference_hints import REFERENCE_HINTS

from tabula.synthesis import get_backend
from tabula.synthesis.backends.export import cpsat_text, smt2_text
from tabula.synthesis.backends.smtlib import SmtLibSink
from tabula.synthesis.bounded.analysis import analyse
from tabula.synthesis.bounded.pb import END, Formula, K, Key

z3 = pytest.importorskip("z3")

REPO = Path(__file__).resolve().parent.parent
ENCODINGS = REPO / "encodings"


def example(prefix: str):
    return next(e for e in reference_examples() if e.id.startswith(prefix))


def z3_optimum(path_or_text: str, *, is_file: bool) -> tuple[str, list[int]]:
    opt = z3.Optimize()
    if is_file:
        opt.from_file(path_or_text)
    else:
        opt.from_string(path_or_text)
    answer = opt.check()
    if answer != z3.sat:
        return str(answer), []
    model = opt.model()
    return "sat", [model.eval(o).as_long() for o in opt.objectives()]


def cpsat_optimum(text: str) -> tuple[str, float | None]:
    from ortools.sat.python import cp_model

    model = cp_model.CpModel()
    if hasattr(model.proto, "parse_text_format"):  # OR-Tools >= 9.12: the model is a C++ proto
        assert model.proto.parse_text_format(text)
    else:  # pragma: no cover - older OR-Tools: a Python protobuf message
        from google.protobuf import text_format

        text_format.Parse(text, model.proto)
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    status = solver.solve(model)
    return solver.status_name(status), solver.objective_value if status == cp_model.OPTIMAL else None


@pytest.mark.parametrize("case", ["T1_groceries", "T7_hello_then_groceries", "T17_social", "T19_store"])
def test_exported_smtlib_solved_by_z3_alone_gives_the_optimum(case, tmp_path):
    e = example(case)
    result = get_backend("cpsat").solve(e.problem)
    path = tmp_path / "model.smt2"
    path.write_text(smt2_text(e.problem, result.stats.length_bound), encoding="utf-8")
    answer, (cost, length) = z3_optimum(str(path), is_file=True)
    assert answer == "sat"
    assert (cost, length) == (result.cost.total, len(result.trace.actions))


def test_exported_smtlib_is_standard_smtlib_with_the_optimisation_commands():
    e = example("T1_")
    text = smt2_text(e.problem, 4)
    assert "(minimize cost)" in text and "(minimize length)" in text and "(check-sat)" in text
    assert "_ pbeq" not in text and "_ at-most" not in text  # no Z3-only operators
    commands = {m.group(1) for m in re.finditer(r"^\(([^\s)]+)", text, re.M)}
    assert commands <= {"set-option", "declare-const", "assert", "define-fun", "minimize", "check-sat", "get-objectives"}


def test_exported_smtlib_of_an_infeasible_problem_is_unsat():
    from test_backends import _lock_problem

    p = _lock_problem()
    answer, _ = z3_optimum(smt2_text(p, analyse(p).structural_bound), is_file=False)
    assert answer == "unsat"


def test_exported_cpsat_model_solved_by_cpsat_alone_gives_the_optimum():
    pytest.importorskip("ortools")
    e = example("T1_")
    result = get_backend("z3").solve(e.problem)
    N = result.stats.length_bound
    text = cpsat_text(e.problem, N)
    multiplier = int(re.search(r"objective = cost \* (\d+) \+ length", text).group(1))
    status, objective = cpsat_optimum(text)
    assert status == "OPTIMAL"
    assert objective == result.cost.total * multiplier + len(result.trace.actions)


def test_export_is_deterministic():
    e = example("T7_")
    assert smt2_text(e.problem, 6) == smt2_text(e.problem, 6)


def test_export_without_a_bound_uses_the_bound_a_solve_settles_on():
    e = example("T15_")
    text = smt2_text(e.problem)
    result = get_backend("z3").solve(e.problem)
    assert f"first-visit bound N = {result.stats.length_bound};" in text
    assert f"expected optimum: cost = {result.cost.total}, length = {len(result.trace.actions)}" in text


# ---------------------------------------------------------------- committed example encodings


def committed(suffix: str) -> list[Path]:
    return sorted(ENCODINGS.glob(f"*{suffix}"))


def expected_optimum(text: str) -> tuple[int, int] | None:
    found = re.search(r"expected optimum: cost = (\d+), length = (\d+)", text)
    return (int(found.group(1)), int(found.group(2))) if found else None


def test_every_example_recording_has_committed_encodings():
    from conftest import EXAMPLES

    names = {p.name for p in ENCODINGS.iterdir()} if ENCODINGS.is_dir() else set()
    for path in EXAMPLES:
        assert f"{path.stem}-1.smt2" in names and f"{path.stem}-1.cpsat.txt" in names
    assert (ENCODINGS / "README.md").is_file()


@pytest.mark.parametrize("path", committed(".smt2"), ids=lambda p: p.name)
def test_committed_smtlib_solves_to_its_recorded_optimum(path):
    text = path.read_text(encoding="utf-8")
    expected = expected_optimum(text)
    answer, values = z3_optimum(str(path), is_file=True)
    assert (answer, tuple(values)) == (("sat", expected) if expected else ("unsat", ()))


@pytest.mark.parametrize("path", committed(".cpsat.txt"), ids=lambda p: p.name)
def test_committed_cpsat_model_solves_to_its_recorded_optimum(path):
    pytest.importorskip("ortools")
    text = path.read_text(encoding="utf-8")
    cost, length = expected_optimum(text)
    multiplier = int(re.search(r"objective = cost \* (\d+) \+ length", text).group(1))
    assert cpsat_optimum(text) == ("OPTIMAL", cost * multiplier + length)


# ---------------------------------------------------------------- the variable pool


def test_pool_maps_keys_to_variables_and_back():
    sink = SmtLibSink()
    f = Formula(sink)
    a, b = f.var(K("act", 0, 3)), f.var(K("act", 0, END))
    assert a != b and f.var(K("act", 0, 3)) == a
    assert f.pool.key(a) == Key("act", (0, 3)) and f.pool.key(-b) == Key("act", (0, END))
    assert f.pool.get(K("act", 1, 3)) is None


def test_formula_folds_constants_without_new_variables():
    from tabula.synthesis.bounded.pb import FALSE, TRUE

    f = Formula(SmtLibSink())
    x = f.var(K("x"))
    before = len(f.pool)
    assert f.AND(K("a"), [x, TRUE]) == x and f.OR(K("o"), [x, FALSE]) == x
    assert f.AND(K("a2"), [x, FALSE]) == FALSE and f.OR(K("o2"), [x, TRUE]) == TRUE
    assert f.AND(K("a3"), [x, -x]) == FALSE
    assert len(f.pool) == before


def test_variable_names_are_readable_and_injective():
    e = example("T1_")
    text = smt2_text(e.problem, 4)
    names = re.findall(r"\(declare-const (\|[^|]*\|) Bool\)", text)
    assert len(names) == len(set(names))
    assert any("moveTo(garage)" in n for n in names)


# ---------------------------------------------------------------- the command


def _hints_file(tmp_path, utterance: str) -> Path:
    path = tmp_path / "hints.json"
    path.write_text(REFERENCE_HINTS[utterance].model_dump_json(), encoding="utf-8")
    return path


def test_export_command_writes_smtlib_that_z3_solves(run_cli, reference_dir, tmp_path):
    case = reference_dir / "cases" / "T1_groceries.json"
    utterance = json.loads(case.read_text(encoding="utf-8"))["nl"][0]
    out = tmp_path / "t1.smt2"
    r = run_cli("export-encoding", case, "--to", "smt2", "-o", out, "--hints", _hints_file(tmp_path, utterance))
    assert r.code == 0, r.err
    answer, values = z3_optimum(str(out), is_file=True)
    assert (answer, values) == ("sat", [2, 8])


def test_export_command_writes_a_cpsat_model(run_cli, reference_dir, tmp_path):
    pytest.importorskip("ortools")
    case = reference_dir / "cases" / "T15_simple_hello.json"
    utterance = json.loads(case.read_text(encoding="utf-8"))["nl"][0]
    r = run_cli("export-encoding", case, "--to", "cpsat", "--bound", "3", "--hints", _hints_file(tmp_path, utterance))
    assert r.code == 0, r.err
    text = "\n".join(r.out) + "\n"
    assert "first-visit bound N = 3;" in text
    assert cpsat_optimum(text)[0] == "OPTIMAL"


def test_export_command_reads_the_documented_parse_form_of_hints(run_cli, reference_dir, tmp_path):
    from tabula.model.load import load_domain

    case = reference_dir / "cases" / "T1_groceries.json"
    utterance = json.loads(case.read_text(encoding="utf-8"))["nl"][0]
    path = tmp_path / "parsed.json"
    path.write_text(json.dumps(REFERENCE_HINTS[utterance].as_json(load_domain("home"))), encoding="utf-8")
    r = run_cli("export-encoding", case, "--bound", "4", "--hints", path)
    assert r.code == 0, r.err
    assert any("hints: put(groceries, _)" in line for line in r.out)


@pytest.mark.parametrize("args, field", [
    (["--recording", "3"], "--recording"),
    (["--bound", "0"], "--bound"),
    (["--hints", "missing.json"], "--hints"),
])
def test_export_command_bad_input_is_one_clear_line(run_cli, reference_dir, args, field):
    r = run_cli("export-encoding", reference_dir / "cases" / "T1_groceries.json", *args)
    assert r.code == 2
    assert len(r.err) == 1 and field in r.err[0]


# ---------------------------------------------------------------- encoded cost of given traces


def encoded_cost(problem, first_visits, N: int):
    """Solve the CP-SAT model with its first-visit positions fixed to ``first_visits`` (actions)."""
    pytest.importorskip("ortools")
    from tabula.synthesis.backends.cpsat import CpSatRun

    session = CpSatRun(problem, analyse(problem), N, False, workers=1, seed=0)
    enc = session.encoding
    fixed = [problem.by_action[a].index for a in first_visits]
    for i in range(N):
        enc.formula.clause([enc.act(i, fixed[i] if i < len(fixed) else END)])
    return session.minimize(enc.objective(), 10)


def test_a_place_created_by_the_first_move_is_not_created_again_at_the_start():
    """The first move goes to chest, unknown to the world: it creates (chest, start). A later visit of
    the start that puts something in the chest uses the same (object, place): one creation."""
    from tabula.model import Clause, Hints, Region, World, WorldObject
    from tabula.model import GroundAction as A
    from tabula.model import Trace
    from tabula.model.load import load_domain
    from tabula.sketch import waypoints_from_regions
    from tabula.synthesis import build_problem, evaluate
    from reference_hints import command

    world = World(regions=(Region(name="kitchen", objects=(WorldObject(name="toy"),)), Region(name="garage")))
    hints = Hints(clauses=(Clause(text="", kind="command", commands=(command("put", "toy", "chest"),)),))
    p = build_problem(load_domain("home"), world, waypoints_from_regions(["kitchen", "garage", "kitchen"]), hints)
    trace = Trace(actions=(A(action="moveTo", args=("chest",)), A(action="moveTo", args=("garage",)),
                           A(action="moveTo", args=("kitchen",)), A(action="grab", args=("toy",)),
                           A(action="put", args=("toy", "chest"))), first_visits=3)
    report = evaluate(p, trace)
    assert report.admissible and report.cost.creations == 2
    status, solution = encoded_cost(p, trace.actions, 5)
    assert status == "optimal" and solution.trace == trace
    assert solution.cost == report.cost.total


def _forced_prefixes():
    from hypothesis import strategies as st
    from test_backends import small_problems

    @st.composite
    def draw(d):
        p = d(small_problems())
        moves = [g for g in p.candidates if g.is_move]
        others = [g for g in p.candidates if not g.is_move]
        n = d(st.integers(1, 5))
        seq = [d(st.sampled_from(moves))]
        for _ in range(n - 1):
            seq.append(d(st.sampled_from(others + moves)))
        return p, tuple(g.action for g in seq)

    return draw()


def test_encoded_cost_of_forced_first_visits_is_the_checkers():
    """Whatever the first visits, the closure the model picks is a real trace, and at the optimum
    of that restricted model its encoded cost is the checker's (the one-sided literals are exact)."""
    from hypothesis import HealthCheck, given, settings

    from tabula.synthesis import evaluate

    @settings(max_examples=300, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
    @given(_forced_prefixes())
    def check(case):
        p, first = case
        status, solution = encoded_cost(p, first, len(first) + 1)
        if status != "optimal":
            return
        report = evaluate(p, solution.trace)
        assert report.admissible, (solution.trace, report.violations)
        assert report.cost.total == solution.cost, str(solution.trace)
        assert len(solution.trace.actions) == solution.length

    check()


def test_export_of_a_problem_infeasible_before_encoding_has_no_solution():
    from tabula.model import Clause, Hints
    from tabula.model.load import load_domain
    from tabula.sketch import waypoints_from_regions
    from tabula.synthesis import build_problem
    from reference_hints import command
    from test_backends import home_world

    p = build_problem(load_domain("home"), home_world(kitchen=()), waypoints_from_regions(["kitchen", "kitchen"]),
                      Hints(clauses=(Clause(text="", kind="command", commands=(command("put", "unicorn", "chest"),)),)))
    assert analyse(p).reason
    assert z3_optimum(smt2_text(p, 2), is_file=False)[0] == "unsat"
    pytest.importorskip("ortools")
    assert cpsat_optimum(cpsat_text(p, 2))[0] == "INFEASIBLE"


# ---------------------------------------------------------------- hints files, recordings, regeneration


def test_hints_files_in_either_form_read_back_to_the_same_hints(tmp_path):
    from tabula.bench import read_hints
    from tabula.errors import DomainError
    from tabula.model.load import load_domain

    domain = load_domain("home")
    path = tmp_path / "hints.json"
    read = 0
    for hints in REFERENCE_HINTS.values():
        try:
            documented = hints.as_json(domain)
        except DomainError:  # an action of another domain
            continue
        path.write_text(json.dumps(documented), encoding="utf-8")
        assert read_hints(path, domain) == hints
        path.write_text(hints.model_dump_json(), encoding="utf-8")
        assert read_hints(path, domain) == hints
        read += 1
    assert read >= 5


def test_a_bad_hints_file_names_the_field(tmp_path):
    from tabula.bench import read_hints
    from tabula.errors import InputError
    from tabula.model.load import load_domain

    path = tmp_path / "hints.json"
    path.write_text(json.dumps({"clauses": [{"text": "x", "kind": "wish"}]}), encoding="utf-8")
    with pytest.raises(InputError) as caught:
        read_hints(path, load_domain("home"))
    assert caught.value.field == "--hints.clauses[0].kind" and caught.value.value == "wish"


def test_a_recording_problem_with_given_hints_keeps_the_earlier_recordings_parse():
    from conftest import EXAMPLES_DIR

    from tabula.bench import recording_problem
    from tabula.model import Hints
    from tabula.model.load import load_case
    from tabula.session import Session

    case = load_case(EXAMPLES_DIR / "spill.json")
    outcomes = Session.from_case(case).outcomes
    assert recording_problem(case, 1, outcomes[1].hints) == outcomes[1].problem
    changed = Hints(clauses=(REFERENCE_HINTS["say hello"].clauses[0],))
    problem = recording_problem(case, 1, changed)
    assert problem.hints == changed.commands
    assert problem.world == outcomes[1].problem.world and problem.rejoin == outcomes[1].problem.rejoin
    assert recording_problem(case, 0, changed).hints == changed.commands


def test_regenerating_encodings_rewrites_exactly_the_stale_files(tmp_path, monkeypatch):
    import importlib
    import shutil

    from conftest import EXAMPLES_DIR

    monkeypatch.syspath_prepend(str(REPO / "tools"))
    regen = importlib.import_module("regen_encodings")
    (tmp_path / "examples").mkdir()
    shutil.copy(EXAMPLES_DIR / "groceries.json", tmp_path / "examples")
    shutil.copytree(EXAMPLES_DIR / "maps", tmp_path / "examples" / "maps")
    (tmp_path / "encodings").mkdir()
    fresh, stale = tmp_path / "encodings" / "groceries-1.smt2", tmp_path / "encodings" / "groceries-1.cpsat.txt"
    shutil.copy(ENCODINGS / fresh.name, fresh)
    stale.write_text("outdated\n", encoding="utf-8")
    assert regen.regenerate(tmp_path, True) == [stale]
    assert stale.read_text(encoding="utf-8") == "outdated\n"
    assert regen.regenerate(tmp_path, False) == [stale]
    assert stale.read_text(encoding="utf-8") == (ENCODINGS / stale.name).read_text(encoding="utf-8")
    assert regen.regenerate(tmp_path, True) == []


# ---------------------------------------------------------------- the CP-SAT model, written as proto text


class _ApiSink:
    """A reference sink writing the same primitives through CP-SAT's Python API, object by object."""

    named = True

    def __init__(self) -> None:
        from ortools.sat.python import cp_model

        self.cp_model = cp_model
        self.model = cp_model.CpModel()
        self.vars = [None]

    def new_var(self, var, name):
        self.vars.append(self.model.new_bool_var(name))

    def _lits(self, lits):
        return [self.vars[x] if x > 0 else ~self.vars[-x] for x in lits]

    def clause(self, lits):
        self.model.add_bool_or(self._lits(lits))

    def exactly_one(self, lits):
        self.model.add_exactly_one(self._lits(lits))

    def at_most_one(self, lits):
        self.model.add_at_most_one(self._lits(lits))

    def linear(self, terms, lo, hi):
        inf = self.cp_model.INT_MAX
        expr = self.cp_model.LinearExpr.weighted_sum([self.vars[x] for _, x in terms], [c for c, _ in terms])
        self.model.add_linear_constraint(expr, -inf if lo is None else lo, inf if hi is None else hi)

    def shape(self, rows):
        kinds = []
        for i, (_, action, end) in enumerate(rows):
            kind = self.model.new_int_var(0, 2, f"kind[{i}]")
            self.model.add(kind == self.vars[action] + 2 * self.vars[end])
            kinds.append(kind)
        self.model.add_automaton(kinds, 0, [1, 2], [(0, 0, 1), (0, 2, 2), (1, 0, 1), (1, 1, 1), (1, 2, 2), (2, 2, 2)])

    def comment(self, text):
        pass


def _cases_for_the_proto_text():
    from tabula.bench import ladder_problem

    return [(e.id, e.problem) for e in reference_examples()] + [
        (f"r{r} c{c} {'loop' if loop else 'open'}", ladder_problem(r, c, loop)) for r, c, loop in
        ((4, 2, True), (6, 3, False), (6, 1, True))]


@pytest.mark.parametrize("name, problem", _cases_for_the_proto_text(), ids=lambda x: x if isinstance(x, str) else "")
def test_the_cpsat_model_written_as_text_is_the_one_the_api_writes(name, problem):
    """The CP-SAT sink writes protobuf text in bulk; the model it builds (variables, names, constraints,
    objective and hint, all in order) is exactly the one CP-SAT's Python API builds from the same primitives."""
    pytest.importorskip("ortools")
    from tabula.synthesis.backends.cpsat import CpSatSink
    from tabula.synthesis.bounded.encoding import Encoding
    from tabula.synthesis.bounded.pb import normalize
    from tabula.synthesis.bounded.tiebreak import TieBreak

    analysis = analyse(problem)
    if analysis.reason:
        pytest.skip("infeasible before encoding: no model")
    N = analysis.initial_bound()
    models = []
    for sink in (CpSatSink(named=True), _ApiSink()):
        enc = Encoding(problem, analysis, N, Formula(sink, problem))
        enc.formula.linear(enc.cost_terms, 1, None)
        TieBreak(enc, N).require_smaller([0] * N)
        offset, norm = normalize(enc.objective().weighted())
        hint = [enc.act(i, END) for i in range(N)] + [-enc.lasso]
        if isinstance(sink, CpSatSink):
            sink.minimize(norm, offset)
            sink.hint(hint)
            models.append(str(sink.flush().proto))
        else:
            cp = sink.cp_model
            sink.model.minimize(cp.LinearExpr.weighted_sum([sink.vars[x] for _, x in norm], [c for c, _ in norm]) + offset)
            for lit in dict.fromkeys(hint):
                if abs(lit) > 1:
                    sink.model.add_hint(sink.vars[abs(lit)], lit > 0)
            models.append(str(sink.model.proto))
    assert models[0] == models[1]
    assert "bool_or" in models[0] and "objective" in models[0] and "solution_hint" in models[0]

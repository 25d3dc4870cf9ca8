"""Time synthesis backends side by side on cases (every recording) or on a generated scaling ladder.

Prints, per problem and backend, the status, the cost, the gap to the proven lower bound (0: the
cost is optimal) and the median time over ``--repeat`` runs, and whether the backends agree (same
status and cost among those that proved their answer).
"""

from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("cases", nargs="*", help="case files (default: none; use --ladder for generated problems)")
    parser.add_argument("--backends", default="astar", help="comma-separated backends (default: astar)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per problem and backend; the median is printed")
    parser.add_argument("--format", choices=("table", "json"), default="table")
    parser.add_argument("--ladder", action="store_true", help="add the scaling ladder: 2-12 regions x 1-3 commands, loop or not")
    parser.add_argument("--time-limit", type=float, default=60.0, help="seconds per solve (default 60)")
    parser.add_argument("--workers", type=int, default=1, help="CP-SAT search workers (default 1)")


def _progress(done: int, total: int, label: str) -> None:
    if not sys.stderr.isatty():
        return
    width = 30
    filled = width * done // max(total, 1)
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {label[:40]:<40}")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def run(args: argparse.Namespace) -> int:
    from tabula import bench
    from tabula.errors import InputError
    from tabula.synthesis import get_backend

    backends = [b.strip() for b in args.backends.split(",") if b.strip()]
    for name in backends:
        get_backend(name)  # unknown or missing solvers fail before any work
    if args.repeat < 1:
        raise InputError("--repeat", args.repeat, "must be at least 1")
    from tabula.synthesis.limits import check_time_limit, check_workers

    check_time_limit(args.time_limit, "--time-limit")
    check_workers(args.workers, "--workers")
    jobs = bench.case_problems(args.cases)
    if args.ladder:
        jobs += bench.ladder()
    if not jobs:
        raise InputError("cases", [], "nothing to run: give case files or --ladder")
    rows = bench.run(jobs, backends, args.repeat, args.time_limit, _progress, args.workers)
    if args.format == "json":
        print(json.dumps([r.__dict__ for r in rows], indent=2))
    else:
        print(_table(rows, backends))
    return 0


def _table(rows, backends) -> str:
    jobs = list(dict.fromkeys(r.job for r in rows))
    by = {(r.job, r.backend): r for r in rows}
    width = max(len(j) for j in jobs)
    head = f"{'problem':<{width}}  " + "  ".join(f"{b + ' (status cost gap ms)':>32}" for b in backends) + "  agree"
    lines = [head, "-" * len(head)]
    for job in jobs:
        cells = []
        for b in backends:
            r = by[(job, b)]
            gap = "-" if r.gap is None else str(r.gap)
            cells.append(f"{r.status:>10} {str(r.cost if r.cost is not None else '-'):>5} {gap:>3} {r.median_ms:>10.2f}")
        agree = by[(job, backends[0])].agree
        lines.append(f"{job:<{width}}  " + "  ".join(f"{c:>32}" for c in cells) + f"  {'yes' if agree else 'NO'}")
    times = {b: sorted(by[(j, b)].median_ms for j in jobs) for b in backends}
    for b in backends:
        t = times[b]
        lines.append(f"{b}: total {sum(t):.1f} ms, median {t[len(t) // 2]:.2f} ms, max {t[-1]:.2f} ms")
    return "\n".join(lines)

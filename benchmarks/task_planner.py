"""Benchmark `tamp-mj plan` against Fast Downward and pyperplan on IPC problem sets.

For every ``SET/<domain>/instance-*.pddl`` (domain file ``domain.pddl`` or, per problem,
``domain-N.pddl``) it runs, one after the other as whole processes with the same limit:

* ours: ``python -m tamp_mj plan`` (EHC with helpful actions, then lazy greedy search);
* fd: Fast Downward from PyPI ``up-fast-downward`` (its driver and binary), lazy greedy
  best-first search on h_FF with preferred operators, the configuration the task planner
  is compared with (``--evaluator h=ff() --search lazy_greedy([h],preferred=[h])``);
* pyperplan: ``pyperplan -H hff -s gbf`` (greedy best-first on h_FF), on a copy of the
  problem since it writes its ``.soln`` beside it.

Every plan, whoever found it, is checked by our validator (a plan that fails counts as
unsolved).  Printed per problem: time (s), plan length and states (evaluated; pyperplan
reports expanded nodes).  Then coverage per planner, the geometric means of our time over
Fast Downward's (where it needs >= 1 s, and on all commonly solved problems) and over
pyperplan's, and plan lengths against Fast Downward's.  A set's ``ff23_times.csv`` /
``fd_times.csv`` (recorded FF 2.3 / Fast Downward times) is shown beside when present.

    .venv/bin/python benchmarks/task_planner.py [SET ...] [--limit 60] [--planners ours fd]
        [--domains blocks grid] [--problems instance-1] [--save runs.json] [--load runs.json]

``--rates`` instead measures h_FF evaluations per second on the selected problems, in this
process: through the evaluator call the Python searches use (on 2,000 states of a seeded
random walk) and inside the compiled lazy greedy search (20,000 evaluations, from the
start again whenever it finds a plan) and in compiled EHC (likewise); best of three.  With
``PYTHONPATH`` naming an older checkout it measures that one's evaluator (one without a
compiled search prints only the figures it has).
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from tamp_mj.task import parse_domain, parse_plan, parse_problem, validate_plan

SHARED = Path(__file__).resolve().parents[2] / "shared"
DEFAULT_SETS = [SHARED / "pddl", SHARED / "pddl2"]
PLANNERS = ("ours", "fd", "pyperplan")
FD_SEARCH = ["--evaluator", "h=ff()", "--search", "lazy_greedy([h],preferred=[h])"]


@dataclass
class Run:
    solved: bool
    time: float
    length: int | None = None
    states: int | None = None
    note: str = ""


def _process(cmd: list[str], limit: float, cwd: Path) -> tuple[int | None, float, str]:
    """(exit code or None on timeout, wall time, stdout + stderr); the whole process group
    is killed at the limit (Fast Downward's driver starts the search as a child)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
        return None, time.perf_counter() - t0, out
    return proc.returncode, time.perf_counter() - t0, out


def _checked(domain: Path, problem: Path, plan_text: str | None, elapsed: float,
             states: int | None) -> Run:
    """A run whose plan (IPC text) our validator accepts; unsolved otherwise."""
    if plan_text is None:
        return Run(False, elapsed, states=states)
    d = parse_domain(domain)
    p = parse_problem(problem, d)
    steps = parse_plan(plan_text)
    verdict = validate_plan(d, p, steps)
    if not verdict.valid:
        return Run(False, elapsed, len(steps), states, f"invalid plan: {verdict.message}")
    return Run(True, elapsed, len(steps), states)


def _number(pattern: str, text: str) -> int | None:
    found = re.findall(pattern, text)
    return int(found[-1]) if found else None


def run_ours(domain: Path, problem: Path, limit: float, work: Path) -> Run:
    code, elapsed, out = _process([sys.executable, "-m", "tamp_mj", "plan", str(domain),
                                   str(problem), "--time-limit", str(limit)], limit + 10, work)
    states = _number(r"evaluated: (\d+)", out)
    text = "".join(line + "\n" for line in out.splitlines() if line.startswith("("))
    return _checked(domain, problem, text if code == 0 else None, elapsed, states)


def fast_downward() -> Path | None:
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or spec.origin is None:
        return None
    driver = Path(spec.origin).parent / "downward" / "fast-downward.py"
    return driver if driver.exists() else None


def run_fd(domain: Path, problem: Path, limit: float, work: Path) -> Run:
    driver = fast_downward()
    if driver is None:
        return Run(False, 0.0, note="up-fast-downward is not installed")
    plan_file = work / "fd.plan"
    plan_file.unlink(missing_ok=True)
    code, elapsed, out = _process([sys.executable, str(driver), "--plan-file", str(plan_file),
                                   str(domain), str(problem), *FD_SEARCH], limit, work)
    states = _number(r"Evaluated (\d+) state", out)
    text = plan_file.read_text() if code == 0 and plan_file.exists() else None
    return _checked(domain, problem, text, elapsed, states)


def run_pyperplan(domain: Path, problem: Path, limit: float, work: Path) -> Run:
    exe = Path(sys.executable).with_name("pyperplan")
    copy = work / problem.name
    shutil.copy(problem, copy)
    soln = copy.with_name(copy.name + ".soln")
    soln.unlink(missing_ok=True)
    code, elapsed, out = _process([str(exe), "-H", "hff", "-s", "gbf", str(domain), str(copy)],
                                  limit, work)
    states = _number(r"(\d+) Nodes expanded", out)
    text = soln.read_text() if code == 0 and soln.exists() else None
    return _checked(domain, problem, text, elapsed, states)


RUNNERS = {"ours": run_ours, "fd": run_fd, "pyperplan": run_pyperplan}


def problems(sets: list[Path], domains: list[str] | None, names: list[str] | None
             ) -> list[tuple[str, Path, Path]]:
    """(key, domain file, problem file) in set, domain and instance-number order."""
    found = []
    for root in sets:
        for ddir in sorted(p for p in root.iterdir() if p.is_dir()):
            if domains and ddir.name not in domains:
                continue
            for prob in sorted(ddir.glob("instance-*.pddl"),
                               key=lambda p: int(re.sub(r"\D", "", p.stem) or 0)):
                if names and prob.stem not in names:
                    continue
                dom = ddir / "domain.pddl"
                if not dom.exists():
                    dom = ddir / prob.name.replace("instance", "domain")
                found.append((f"{root.name}/{ddir.name}/{prob.stem}", dom, prob))
    return found


def recorded(sets: list[Path]) -> dict[str, float]:
    """Recorded reference times by problem key (FF 2.3 or Fast Downward, as the set has)."""
    times: dict[str, float] = {}
    for root in sets:
        for name, column in (("ff23_times.csv", "ff23_s"), ("fd_times.csv", "fd_s")):
            path = root / name
            if path.exists():
                with path.open() as fh:
                    for rec in csv.DictReader(fh):
                        key = f"{root.name}/{rec['domain']}/{Path(rec['problem']).stem}"
                        times[key] = float(rec[column])
    return times


def _cell(run: Run | None) -> str:
    if run is None:
        return f"{'-':>19}"
    if not run.solved:
        return f"{'fail' if not run.note else 'INVALID':>7} {'':>4} {run.states or '':>6}"
    return f"{run.time:7.2f} {run.length:4d} {run.states if run.states is not None else '':>6}"


def gmean(xs: list[float]) -> float:
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else float("nan")


def summary(table: dict[str, dict[str, Run]], planners: list[str], limit: float) -> None:
    keys = list(table)
    print()
    for name in planners:
        solved = sum(1 for k in keys if table[k].get(name, Run(False, 0)).solved)
        invalid = [k for k in keys if table[k].get(name, Run(False, 0)).note.startswith("inv")]
        print(f"coverage {name:9}: {solved}/{len(keys)} solved in {limit:g} s"
              + (f"  INVALID plans: {', '.join(invalid)}" if invalid else ""))

    def both(a: str, b: str) -> list[str]:
        return [k for k in keys if a in table[k] and b in table[k]
                and table[k][a].solved and table[k][b].solved]

    def time_or_limit(run: Run) -> float:
        return run.time if run.solved else limit

    if "ours" in planners and "fd" in planners:
        slow = [k for k in keys if "fd" in table[k] and table[k]["fd"].solved
                and table[k]["fd"].time >= 1.0 and "ours" in table[k]]
        ratios = [time_or_limit(table[k]["ours"]) / table[k]["fd"].time for k in slow]
        over = [k for k, r in zip(slow, ratios, strict=True) if r > 2.0]
        print(f"ours / fd time where fd needs >= 1 s ({len(slow)} problems, unsolved = limit):"
              f" geometric mean {gmean(ratios):.2f}x, over 2x on {len(over)}"
              + (f" ({', '.join(over)})" if over else ""))
        common = both("ours", "fd")
        print(f"ours / fd time on the {len(common)} problems both solve: geometric mean "
              f"{gmean([table[k]['ours'].time / table[k]['fd'].time for k in common]):.2f}x")
        lengths = [(k, table[k]["ours"].length or 0, table[k]["fd"].length or 0)
                   for k in common]
        long = [(k, a, b) for k, a, b in lengths if a > 1.25 * b]
        print(f"plan length within 25% of fd's: {len(lengths) - len(long)}/{len(lengths)}"
              + ("  (over: " + ", ".join(f"{k} {a} vs {b}" for k, a, b in long) + ")"
                 if long else "")
              + f"; ours/fd length geometric mean {gmean([a / b for _, a, b in lengths if b]):.3f}")
    if "ours" in planners and "pyperplan" in planners:
        common = both("ours", "pyperplan")
        print(f"pyperplan / ours time on the {len(common)} problems both solve: geometric mean "
              f"{gmean([table[k]['pyperplan'].time / table[k]['ours'].time for k in common]):.1f}x")


def rates(domain: Path, problem: Path) -> str:
    """h_FF evaluations/s of one problem (see the module docstring)."""
    from tamp_mj.task import ground_task
    from tamp_mj.task.heuristics import make_hff

    d = parse_domain(domain)
    task = ground_task(d, parse_problem(problem, d))
    evaluate = make_hff(task, "numba")
    rng = random.Random(1)
    states: list[frozenset[int]] = []
    state = task.init
    while len(states) < 2000:
        states.append(state)
        ops = [o for o in range(task.n_ops) if task.applicable(state, o)]
        state = task.apply(state, rng.choice(ops)) if ops and rng.random() > 0.02 else task.init
    evaluate(states[0])  # loads the kernel
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for state in states:
            evaluate(state)
        best = min(best, time.perf_counter() - t0)
    line = f"evaluator call {len(states) / best:9,.0f}/s"
    try:
        from tamp_mj.task import search_kernel
        from tamp_mj.task.heuristics import HffFamily
        from tamp_mj.task.search import Deadline, SearchStats
    except ImportError:
        return line
    packed = HffFamily(task, "numba").packed()
    next(search_kernel.lazy_greedy_steps(task, packed, Deadline(None), SearchStats(),
                                         block=1), None)  # loads the compiled search
    best_rate = 0.0
    for _ in range(3):
        stats = SearchStats()
        t0 = time.perf_counter()
        while stats.evaluated < 20_000:  # searches from the start until that many
            next(search_kernel.lazy_greedy_steps(task, packed, Deadline(None), stats,
                                                 block=20_000 - stats.evaluated), None)
        best_rate = max(best_rate, stats.evaluated / (time.perf_counter() - t0))
    line += f", in the compiled search {best_rate:9,.0f}/s"
    if not hasattr(search_kernel, "enforced_hill_climbing"):
        return line
    best_rate = 0.0
    for _ in range(3):
        stats = SearchStats()
        t0 = time.perf_counter()
        while stats.evaluated < 20_000:  # EHC from the start (to its end) until that many
            search_kernel.enforced_hill_climbing(task, packed, Deadline(None), stats)
        best_rate = max(best_rate, stats.evaluated / (time.perf_counter() - t0))
    return line + f", in compiled EHC {best_rate:9,.0f}/s"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sets", nargs="*", type=Path, default=DEFAULT_SETS,
                    help="problem sets (folders of domain folders); default shared/pddl and "
                    "shared/pddl2 beside the clone")
    ap.add_argument("--limit", type=float, default=60.0, help="seconds per problem and planner")
    ap.add_argument("--planners", nargs="+", choices=PLANNERS, default=list(PLANNERS))
    ap.add_argument("--domains", nargs="+", help="only these domain folders")
    ap.add_argument("--problems", nargs="+", help="only these problems (e.g. instance-1)")
    ap.add_argument("--save", type=Path, help="write all runs to this JSON file")
    ap.add_argument("--load", type=Path, action="append", default=[],
                    help="reuse runs from this JSON file instead of running them (repeatable)")
    ap.add_argument("--rates", action="store_true",
                    help="measure h_FF evaluations/s on the selected problems instead")
    args = ap.parse_args()
    missing = [s for s in args.sets if not s.is_dir()]
    if missing:
        print(f"no problem set {missing[0]}", file=sys.stderr)
        return 2
    if args.rates:
        for key, domain, problem in problems(args.sets, args.domains, args.problems):
            print(f"{key:32} {rates(domain, problem)}", flush=True)
        return 0
    table: dict[str, dict[str, Run]] = {}
    for path in args.load:
        for key, runs in json.loads(path.read_text()).items():
            table.setdefault(key, {}).update({n: Run(**r) for n, r in runs.items()})
    reference = recorded(args.sets)
    todo = problems(args.sets, args.domains, args.problems)
    print(f"{'problem':32} " + " ".join(f"{n + ' s/len/states':>19}" for n in args.planners)
          + f" {'recorded':>8}")
    work = Path(tempfile.mkdtemp(prefix="tamp_bench_"))
    try:
        for key, domain, problem in todo:
            runs = table.setdefault(key, {})
            for name in args.planners:
                if name not in runs:
                    runs[name] = RUNNERS[name](domain, problem, args.limit, work)
            ref = reference.get(key)
            print(f"{key:32} " + " ".join(_cell(runs.get(n)) for n in args.planners)
                  + f" {ref if ref is not None else '-':>8}", flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if args.save is not None:
        args.save.write_text(json.dumps({k: {n: asdict(r) for n, r in v.items()}
                                         for k, v in table.items()}, indent=1))
    summary({k: table[k] for k, _, _ in todo}, args.planners, args.limit)
    return 0


if __name__ == "__main__":
    sys.exit(main())

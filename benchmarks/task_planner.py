"""Benchmark tamp_mj.task against pyperplan (and FF 2.3's recorded times) on IPC problems.

For every ``DIR/<domain>/instance-*.pddl`` (with ``DIR/<domain>/domain.pddl``) it measures
our planner in-process (parse + ground + search) and as a whole ``tamp-mj plan`` process,
pyperplan ``-H hff -s ehs`` and ``-s gbf`` as processes (each with ``--limit``), validates
our plans, and prints a table and the target ratios.  Pyperplan runs on copies of the
problems (it writes ``.soln`` files next to them).  ``--save`` writes all measurements to a
JSON file; ``--load`` (repeatable) reuses earlier ones, so the slow pyperplan runs and ours
can be measured separately and summarised together.

    .venv/bin/python benchmarks/task_planner.py [--dir DIR] [--limit 60] [--skip-pyperplan]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from tamp_mj.task import parse_domain, parse_problem, plan, validate_plan

DEFAULT_DIR = Path(__file__).resolve().parents[2] / "shared" / "pddl"
PYPERPLAN = Path(sys.executable).with_name("pyperplan")


def _instances(domain_dir: Path, ff: dict[tuple[str, str], tuple[float, int]]) -> list[Path]:
    probs = list(domain_dir.glob("instance-*.pddl"))
    return sorted(probs, key=lambda p: (ff.get((domain_dir.name, p.name), (math.inf,))[0],
                                        int(re.sub(r"\D", "", p.stem) or 0)))


def _ours_in_process(domain: Path, problem: Path, limit: float) -> dict[str, object]:
    t0 = time.perf_counter()
    d = parse_domain(domain)
    p = parse_problem(problem, d)
    r = plan(d, p, time_limit=limit)
    elapsed = time.perf_counter() - t0
    valid = validate_plan(d, p, r.plan).valid if r.plan is not None else None
    return {"solved": r.solved, "time": elapsed, "length": len(r.plan or []) if r.solved
            else None, "valid": valid, "search": r.stats.search}


def _process(cmd: list[str], limit: float) -> tuple[bool, float, str]:
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return False, time.perf_counter() - t0, ""
    return proc.returncode == 0, time.perf_counter() - t0, proc.stdout + proc.stderr


def _ours_process(domain: Path, problem: Path, limit: float) -> dict[str, object]:
    ok, elapsed, _ = _process([sys.executable, "-m", "tamp_mj", "plan", str(domain),
                               str(problem), "--time-limit", str(limit)], limit + 5)
    return {"solved": ok, "time": elapsed}


def _pyperplan(domain: Path, problem: Path, search: str, limit: float, tmp: Path
               ) -> dict[str, object]:
    work = tmp / f"{problem.parent.name}-{problem.name}"
    shutil.copy(problem, work)
    soln = work.with_name(work.name + ".soln")
    soln.unlink(missing_ok=True)
    ok, elapsed, _ = _process([str(PYPERPLAN), "-H", "hff", "-s", search, str(domain),
                               str(work)], limit)
    length = None
    if ok and soln.exists():
        length = sum(1 for line in soln.read_text().splitlines() if line.strip().startswith("("))
    return {"solved": ok and length is not None, "time": elapsed, "length": length}


def _gmean(xs: list[float]) -> float:
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else float("nan")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", type=Path, default=DEFAULT_DIR, help="IPC problem directory")
    ap.add_argument("--limit", type=float, default=60.0, help="seconds per problem and planner")
    ap.add_argument("--skip-pyperplan", action="store_true", help="only run our planner")
    ap.add_argument("--skip-ours", action="store_true", help="only run pyperplan (with --save)")
    ap.add_argument("--save", type=Path, help="write all measurements to this JSON file")
    ap.add_argument("--load", type=Path, action="append", default=[],
                    help="reuse measurements from this JSON file (repeatable)")
    ap.add_argument("--domains", nargs="*", help="only these domain folders")
    args = ap.parse_args()
    if not args.dir.is_dir():
        print(f"no problem directory {args.dir}", file=sys.stderr)
        return 2
    ff: dict[tuple[str, str], tuple[float, int]] = {}
    ff_csv = args.dir / "ff23_times.csv"
    if ff_csv.exists():
        with ff_csv.open() as fh:
            for rec in csv.DictReader(fh):
                ff[(rec["domain"], rec["problem"])] = (float(rec["ff23_s"]),
                                                       int(rec["ff23_plan_len"]))
    known: dict[str, dict[str, dict[str, Any]]] = {}
    for path in args.load:
        for key, runs in json.loads(path.read_text()).items():
            known.setdefault(key, {}).update(runs)
    rows: list[dict[str, Any]] = []
    tmp = Path(tempfile.mkdtemp(prefix="tamp_bench_"))
    print(f"{'domain':10} {'problem':12} {'ours':>7} {'ours-p':>7} {'pp-ehs':>7} "
          f"{'pp-gbf':>7} {'ff23':>6} | {'len':>4} {'ehs':>4} {'gbf':>4} {'ff':>4} valid search")
    try:
        for ddir in sorted(p for p in args.dir.iterdir() if (p / "domain.pddl").exists()):
            if args.domains and ddir.name not in args.domains:
                continue
            domain = ddir / "domain.pddl"
            for prob in _instances(ddir, ff):
                key = f"{ddir.name}/{prob.name}"
                runs = known.setdefault(key, {})
                if not args.skip_ours and "ours" not in runs:
                    runs["ours"] = _ours_in_process(domain, prob, args.limit)
                    runs["proc"] = _ours_process(domain, prob, args.limit)
                if not args.skip_pyperplan:
                    for search in ("ehs", "gbf"):
                        if search not in runs:
                            runs[search] = _pyperplan(domain, prob, search, args.limit, tmp)
                row: dict[str, Any] = {"domain": ddir.name, "problem": prob.stem, **runs}
                row["ff"] = ff.get((ddir.name, prob.name))
                rows.append(row)
                _print_row(row)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if args.save is not None:
        args.save.write_text(json.dumps(known, indent=1))
    if all("ours" in r for r in rows):
        _summary(rows, args.limit)
    return 0


def _cell(r: Any, key: str = "time") -> str:
    if not r:
        return "-"
    if not r.get("solved"):
        return "fail"
    v = r[key]
    return f"{v:.2f}" if isinstance(v, float) else str(v)


def _print_row(row: dict[str, Any]) -> None:
    ours, proc = row.get("ours"), row.get("proc")
    ehs, gbf, ff = row.get("ehs"), row.get("gbf"), row.get("ff")
    print(f"{row['domain']:10} {row['problem']:12} {_cell(ours):>7} {_cell(proc):>7} "
          f"{_cell(ehs):>7} {_cell(gbf):>7} {ff[0] if ff else '-':>6} | "
          f"{_cell(ours, 'length'):>4} {_cell(ehs, 'length'):>4} {_cell(gbf, 'length'):>4} "
          f"{ff[1] if ff else '-':>4} {ours.get('valid') if ours else '-'!s:5} "
          f"{ours.get('search') if ours else ''}", flush=True)


def _summary(rows: list[dict[str, Any]], limit: float) -> None:
    def ok(r: Any) -> bool:
        return isinstance(r, dict) and bool(r.get("solved"))

    ours_ok = [r for r in rows if ok(r["ours"]) and ok(r["proc"])]
    print(f"\nours: {len(ours_ok)}/{len(rows)} solved within {limit:g} s, "
          f"{sum(1 for r in ours_ok if r['ours']['valid'])} valid plans")
    with_ff = [r for r in ours_ok if r["ff"]]
    long = [r for r in with_ff if r["ours"]["length"] > 1.25 * r["ff"][1]]
    print(f"plan length within 25% of FF 2.3: {len(with_ff) - len(long)}/{len(with_ff)}"
          + ("  (over: " + ", ".join(f"{r['domain']}/{r['problem']} {r['ours']['length']} vs "
                                     f"{r['ff'][1]}" for r in long) + ")" if long else ""))
    slow_ff = [r for r in rows if r["ff"] and r["ff"][0] >= 0.5]
    ratios = [(r["proc"]["time"] if ok(r["proc"]) else limit) / r["ff"][0]
              for r in slow_ff]
    print(f"whole-process time / FF 2.3 on the {len(slow_ff)} problems where FF needs >= 0.5 s:"
          f" geometric mean {_gmean(ratios):.2f}x (target <= 5x; unsolved count as the limit)")
    if not any("ehs" in r for r in rows):
        return
    common = [r for r in ours_ok if ok(r.get("ehs")) and r["ehs"]["time"] >= 1.0]
    speedups = [r["ehs"]["time"] / r["proc"]["time"] for r in common]
    print(f"pyperplan ehs / ours whole-process on the {len(common)} commonly solved problems "
          f"where pyperplan needs >= 1 s: geometric mean {_gmean(speedups):.1f}x (target >= 10x)")
    worse = []
    for dom in sorted({str(r["domain"]) for r in rows}):
        mine = sum(1 for r in rows if r["domain"] == dom and ok(r["proc"]))
        best = max(sum(1 for r in rows if r["domain"] == dom and ok(r.get(s)))
                   for s in ("ehs", "gbf"))
        print(f"  {dom:10} solved: ours {mine}, pyperplan best {best}")
        if mine < best:
            worse.append(dom)
    print("solved at least as many as pyperplan in every domain: "
          + ("yes" if not worse else "no (" + ", ".join(worse) + ")"))


if __name__ == "__main__":
    sys.exit(main())

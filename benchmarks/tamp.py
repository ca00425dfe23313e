"""Benchmark: the TAMP client on every shipped instance, warm and cold, stage by stage.

*Warm*: :func:`tamp_mj.tamp.solve` in one process with the scene loaded once and passed in
(what a library user or a batch run pays per solve). *Cold*: a fresh ``python -m tamp_mj
solve CONFIG -o DIR --seed S`` process per run (what a user waits for at the command line:
imports, scene load, validation, solve, outputs); its whole wall time is measured here and
its stages are read from the ``report.json`` it writes. Each instance runs in its own child
process, so one instance's state never leaks into another's times.

The table gives the median and 90th percentile per stage (task_planning, grasp_selection,
motion_planning, simplification, validation, total; cold adds ``process``, the whole
process) and, per stage, the ratio of the median to the one stored in
``benchmarks/baseline.json`` (< 1: faster than the baseline). The baseline is the figures of
an earlier run, written only when asked (``--write-baseline``), so a regression shows as a
ratio, not as an absolute time on whatever machine runs it. ``--tree DIR`` measures another
checkout of the project (e.g. the previous commit), to compare two versions in one run.

Targets (issue 18): the paper's task (``redcan``) median total <= 0.15 s warm and the whole
``tamp-mj solve`` process <= 1.0 s cold; every instance median total <= 0.5 s warm and
p90 <= 1.5 s; grasp selection at most a third of any instance's time; every feasible
instance solved on every seed, the infeasible one failing with its documented reason.

    .venv/bin/python benchmarks/tamp.py [--seeds 20] [--instances redcan twocans]
        [--mode warm|cold|both] [--write-baseline] [--baseline FILE] [--tree DIR]
        [--against DIR] [--json FILE]
    .venv/bin/python benchmarks/tamp.py --campaign WORKERS [--seeds N] [--instances ...]

``--campaign`` runs the instances as a campaign instead (``tamp_mj.batch.run``, one process
per run) and prints its summary: success with a confidence interval, stage medians and p90.

``cpu`` is the solve's (warm) or the whole process's (cold) CPU time: on a shared machine
it moves less with the load than the wall times. After the warm tables, per instance:
grasp selection's share of the total, and the IK calls per solve (``tamp_mj.ik.solve_ik``:
grasp and place candidates, approach offsets) with their mean time per call, the other
checkout's in brackets.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "benchmarks" / "baseline.json"
STAGES = ("task_planning", "grasp_selection", "motion_planning", "simplification",
          "validation", "total", "cpu")
COLD_STAGES = (*STAGES, "process")
WARM_TOTAL_TARGET, WARM_P90_TARGET = 0.5, 1.5
PAPER_INSTANCE, PAPER_WARM_TARGET, PAPER_COLD_TARGET = "redcan", 0.15, 1.0
GRASP_SHARE_TARGET = 1.0 / 3.0

Run = dict[str, Any]  # seed, status, reason, times (stage -> s)


# ---------------------------------------------------------------- child processes


def warm_worker(name: str, seeds: int) -> list[Run]:
    """Solve instance ``name`` for seeds 0..seeds-1 in this process, one loaded world."""
    from tamp_mj.config import load_world, parse_config
    from tamp_mj.instances import get_instance
    from tamp_mj.tamp import solve

    config = parse_config(get_instance(name).config)
    world = load_world(config)
    solve(config, world=world, seed=10_000)  # first solve pays the lazy imports: not timed
    tally = count_ik()
    runs = []
    for seed in range(seeds):
        for held in list(world.attached):  # a failed solve may leave its object held
            world.detach(held)
        tally.update(calls=0, seconds=0.0)
        cpu = time.process_time()
        result = solve(config, world=world, seed=seed)
        cpu = time.process_time() - cpu
        runs.append({"seed": seed, "status": result.status.value, "reason": result.reason,
                     "times": {**result.times.to_dict(), "cpu": cpu}, "ik": dict(tally)})
    return runs


def count_ik() -> dict[str, float]:
    """Counts the calls of ``tamp_mj.ik.solve_ik`` in this process from now on (grasp and
    place candidates, approach offsets) and the seconds spent in them."""
    import tamp_mj.ik as ik

    tally: dict[str, float] = {"calls": 0, "seconds": 0.0}
    solve_ik = ik.solve_ik

    def counted(*args: Any, **kwargs: Any) -> Any:
        t0 = time.perf_counter()
        try:
            return solve_ik(*args, **kwargs)
        finally:
            tally["calls"] += 1
            tally["seconds"] += time.perf_counter() - t0

    ik.solve_ik = counted  # the callers import it when they call it
    return tally


def cold_worker(name: str, seeds: int) -> list[Run]:
    """One fresh ``python -m tamp_mj solve`` process per seed."""
    from tamp_mj.instances import get_instance

    config = get_instance(name).config
    runs = []
    for seed in range(seeds):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "out"
            t0, cpu = time.perf_counter(), _children_cpu()
            done = subprocess.run([sys.executable, "-m", "tamp_mj", "solve", str(config),
                                   "-o", str(out), "--seed", str(seed)],
                                  capture_output=True, text=True, check=False)
            process, cpu = time.perf_counter() - t0, _children_cpu() - cpu
            report_file = out / "report.json"
            if not report_file.is_file():
                raise SystemExit(f"{name} seed {seed}: no report.json (exit {done.returncode})"
                                 f": {done.stderr.strip()[-500:]}")
            report = json.loads(report_file.read_text())
        runs.append({"seed": seed, "status": report["status"], "reason": report["reason"],
                     "times": {**report["times"], "process": process, "cpu": cpu}})
    return runs


def _children_cpu() -> float:
    """CPU seconds (user + system) of the finished child processes so far."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_child(tree: Path, mode: str, name: str, seeds: int) -> list[Run]:
    """The worker for (mode, name) in a child process importing the project at ``tree``."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    done = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--worker", mode,
                           name, "--seeds", str(seeds)], cwd=tree, env=env,
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{mode} {name}: the worker failed:\n{done.stderr.strip()[-2000:]}")
    runs: list[Run] = json.loads(done.stdout.strip().splitlines()[-1])
    return runs


def tree_instances(tree: Path) -> list[str]:
    """The instance names the checkout at ``tree`` ships."""
    done = subprocess.run([sys.executable, "-c", "from tamp_mj.instances import instance_names;"
                           " print(' '.join(instance_names()))"], cwd=tree,
                          env={**os.environ, "PYTHONPATH": str(tree)}, capture_output=True,
                          text=True, check=True)
    return done.stdout.split()


# ---------------------------------------------------------------- figures


def percentile(values: list[float], q: float) -> float:
    """The q-quantile (0..1), linear between order statistics."""
    ordered = sorted(values)
    pos = q * (len(ordered) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (pos - lo)


def summary(runs: list[Run], stages: tuple[str, ...]) -> dict[str, Any]:
    """Median and p90 per stage, and the outcomes."""
    figures: dict[str, Any] = {"runs": len(runs),
                               "solved": sum(r["status"] == "solved" for r in runs),
                               "reasons": sorted({r["reason"] for r in runs if r["reason"]})}
    for stage in stages:
        values = [float(r["times"][stage]) for r in runs]
        figures[stage] = {"median": statistics.median(values),
                          "p90": percentile(values, 0.9)}
    if runs and all("ik" in r for r in runs):
        calls = sum(r["ik"]["calls"] for r in runs)
        figures["ik"] = {"calls": statistics.median(r["ik"]["calls"] for r in runs),
                         "ms_per_call": 1000 * sum(r["ik"]["seconds"] for r in runs)
                         / max(calls, 1),
                         "ms": 1000 * statistics.median(r["ik"]["seconds"] for r in runs)}
    return figures


def print_ik_table(results: dict[str, dict[str, Any]], reference: dict[str, Any] | None
                   ) -> None:
    """Grasp selection's share of the total (medians) and the IK calls per solve, per
    instance; with a reference (the other checkout), its figures beside."""
    print("\nwarm: grasp selection share of the total (medians), IK calls per solve (median),"
          " ms per IK call (mean), IK ms per solve (median)" + ("; previous in brackets"
                                                                if reference else ""))
    print(f"{'instance':15s} {'share':>13s} {'IK calls':>13s} {'ms/call':>15s} {'IK ms':>15s}")

    def cells(fig: dict[str, Any]) -> tuple[str, ...]:
        share = fig["grasp_selection"]["median"] / max(fig["total"]["median"], 1e-9)
        ik = fig.get("ik", {"calls": float("nan"), "ms_per_call": float("nan"),
                            "ms": float("nan")})
        return (f"{100 * share:4.0f}%", f"{ik['calls']:5.0f}", f"{ik['ms_per_call']:6.2f}",
                f"{ik['ms']:6.1f}")

    for name, fig in results.items():
        ours = cells(fig)
        prev = (reference or {}).get(name)
        theirs = cells(prev) if prev is not None else None
        line = f"{name:15s}"
        for k, width in enumerate((13, 13, 15, 15)):
            text = ours[k] if theirs is None else f"{ours[k]} ({theirs[k].strip()})"
            line += f" {text:>{width}s}"
        print(line)


def print_table(mode: str, results: dict[str, dict[str, Any]],
                reference: dict[str, Any] | None, against: str) -> None:
    """Median and p90 per stage; x: the median over the reference's median."""
    stages = COLD_STAGES if mode == "cold" else STAGES
    print(f"\n{mode}: median p90 (s) and x = median / {against} median per stage")
    print(f"{'instance':15s} {'solved':>6s} " + " ".join(f"{s[:15]:>21s}" for s in stages))
    for name, fig in results.items():
        base = (reference or {}).get(mode, {}).get(name)
        line = f"{name:15s} {fig['solved']:2d}/{fig['runs']:<3d}"
        for stage in stages:
            med, p90 = fig[stage]["median"], fig[stage]["p90"]
            ratio = "   - "
            if base is not None and stage in base and base[stage]["median"] > 1e-4:
                ratio = f"{med / base[stage]['median']:5.2f}"
            line += f" {med:7.3f} {p90:6.3f} {ratio}"
        print(line)


def check_targets(results: dict[str, dict[str, dict[str, Any]]]) -> list[str]:
    """The issue's targets that are not met (empty: all met)."""
    from tamp_mj.instances import INSTANCES

    missed: list[str] = []
    failure = {i.name: i.failure for i in INSTANCES}
    for mode, per in results.items():
        for name, fig in per.items():
            expected = failure.get(name)
            if expected is None and fig["solved"] != fig["runs"]:
                missed.append(f"{mode} {name}: solved {fig['solved']}/{fig['runs']}")
            if expected is not None and (fig["solved"] or any(
                    expected not in reason for reason in fig["reasons"])):
                missed.append(f"{mode} {name}: not failing with {expected!r}")
            total = fig["total"]["median"]
            if mode == "warm":
                if total > WARM_TOTAL_TARGET or fig["total"]["p90"] > WARM_P90_TARGET:
                    missed.append(f"warm {name}: median {total:.3f} s / p90 "
                                  f"{fig['total']['p90']:.3f} s")
                if fig["grasp_selection"]["median"] > GRASP_SHARE_TARGET * total:
                    missed.append(f"warm {name}: grasp selection "
                                  f"{fig['grasp_selection']['median']:.3f} s of {total:.3f} s")
            if name == PAPER_INSTANCE and mode == "warm" and total > PAPER_WARM_TARGET:
                missed.append(f"warm {name}: median total {total:.3f} s > {PAPER_WARM_TARGET}")
            if (name == PAPER_INSTANCE and mode == "cold"
                    and fig["process"]["median"] > PAPER_COLD_TARGET):
                missed.append(f"cold {name}: process {fig['process']['median']:.3f} s > "
                              f"{PAPER_COLD_TARGET}")
    return missed


def campaign(instances: list[str] | None, seeds: int, workers: int) -> int:
    """The instances as a campaign: what a user running many seeds sees (each run in a
    forked process with the scene loaded in it: between the warm and the cold figures)."""
    from tamp_mj.batch import Grid, LocalBackend, format_table, run, summarize
    from tamp_mj.instances import instance_names

    grid = Grid(instances=tuple(instances or instance_names()), seeds=tuple(range(seeds)),
                planners=("RRTConnect",))
    rows = run(grid, LocalBackend(workers), progress=True)
    print(format_table(summarize(rows)))
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20, help="seeds 0..N-1 per instance")
    parser.add_argument("--instances", nargs="+", default=None, help="default: all shipped")
    parser.add_argument("--mode", choices=("warm", "cold", "both"), default="both")
    parser.add_argument("--baseline", type=Path, default=BASELINE)
    parser.add_argument("--write-baseline", action="store_true",
                        help="store this run's figures as the baseline (deliberately)")
    parser.add_argument("--tree", type=Path, default=ROOT,
                        help="the project checkout to measure (default: this one)")
    parser.add_argument("--against", type=Path, default=None,
                        help="also measure this checkout (the previous code), instance by "
                        "instance in the same run, and give ratios against it")
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here")
    parser.add_argument("--campaign", type=int, default=None, metavar="WORKERS",
                        help="instead: every instance x seed as a campaign (tamp_mj.batch, "
                        "one process per run, WORKERS at a time) and its summary table")
    parser.add_argument("--worker", nargs=2, metavar=("MODE", "INSTANCE"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.seeds < 1:
        parser.error("--seeds must be >= 1")
    if args.campaign is not None:
        return campaign(args.instances, args.seeds, args.campaign)
    if args.worker:
        mode, name = args.worker
        worker = warm_worker if mode == "warm" else cold_worker
        print(json.dumps(worker(name, args.seeds)))
        return 0

    from tamp_mj.instances import instance_names

    names = args.instances or list(instance_names())
    modes = ("warm", "cold") if args.mode == "both" else (args.mode,)
    baseline = json.loads(args.baseline.read_text()) if args.baseline.is_file() else None
    results: dict[str, dict[str, dict[str, Any]]] = {}
    previous: dict[str, dict[str, dict[str, Any]]] = {}
    trees = [(args.tree, results)] + ([(args.against, previous)] if args.against else [])
    shipped = {tree: tree_instances(tree.resolve()) for tree, _ in trees}
    for mode in modes:
        for name in names:
            for tree, into in trees:  # back to back: both see the same machine load
                if name not in shipped[tree]:
                    continue  # an instance the other checkout does not have
                t0 = time.perf_counter()
                runs = run_child(tree.resolve(), mode, name, args.seeds)
                stages = COLD_STAGES if mode == "cold" else STAGES
                into.setdefault(mode, {})[name] = summary(runs, stages)
                print(f"{mode} {name} ({tree}): {args.seeds} seeds in "
                      f"{time.perf_counter() - t0:.1f} s", flush=True)
    print(f"\ntree: {args.tree.resolve()}  seeds: {args.seeds}  baseline: "
          f"{args.baseline if baseline else 'none'}")
    for mode in modes:
        print_table(mode, results[mode], baseline, "baseline")
    if args.against:
        print(f"\nagainst {args.against.resolve()}, measured in this run:")
        for mode in modes:
            print_table(mode, previous[mode], None, "-")
            print_table(mode, results[mode], previous, "that")
    if "warm" in modes:
        print_ik_table(results["warm"], previous.get("warm"))
    if args.json is not None:
        args.json.write_text(json.dumps({"tree": results, "against": previous}, indent=1)
                             + "\n")
    if args.write_baseline:
        stored: dict[str, Any] = {**(baseline or {}), "seeds": args.seeds}
        for mode in modes:
            stored.setdefault(mode, {}).update(results[mode])
        args.baseline.write_text(json.dumps(stored, indent=1) + "\n")
        print(f"wrote {args.baseline}")
    missed = check_targets(results)
    print("\ntargets: " + ("all met" if not missed else "NOT met:\n  " + "\n  ".join(missed)))
    return 0 if not missed else 1


if __name__ == "__main__":
    raise SystemExit(main())

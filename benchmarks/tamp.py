"""Benchmark: the paper's kitchen task (pick the red can at counter A, move, place at B).

Solves the shipped configuration once per seed in one process (imports and the first scene
load excluded from the times: the world is loaded once and reused) and prints the success
rate and the time per stage. Target (issue 6): 100% solved over 20 seeds, median total
planning time <= 1 s.

    .venv/bin/python benchmarks/tamp.py [--seeds 20] [--config FILE] [--planner NAME]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from tamp_mj.config import parse_config, validate_config
from tamp_mj.paths import KITCHEN_CONFIGS
from tamp_mj.tamp import StageTimes, solve

STAGES = ("task_planning", "grasp_selection", "motion_planning", "simplification", "total")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--config", type=Path, default=KITCHEN_CONFIGS / "tampconfig_redcan.xml")
    parser.add_argument("--planner", default="RRTConnect")
    args = parser.parse_args()

    t0 = time.perf_counter()
    config = parse_config(args.config)
    world = validate_config(config)
    load_time = time.perf_counter() - t0
    rows: list[StageTimes] = []
    solved = 0
    for seed in range(args.seeds):
        result = solve(config, world=world, seed=seed, planner=args.planner)
        solved += result.ok
        rows.append(result.times)
        rows_total = sum(len(s.path) for s in result.segments)
        print(f"seed {seed:3d}: {result.status.value:16s} total {result.times.total:.3f} s, "
              f"{len(result.segments)} segments, {rows_total} rows")
    print(f"\nconfig: {args.config}  planner: {args.planner}")
    print(f"parse + validate + scene load (once): {load_time:.3f} s")
    print(f"solved: {solved}/{args.seeds} ({100.0 * solved / args.seeds:.0f}%)")
    print(f"{'stage':18s} {'median':>9s} {'mean':>9s} {'max':>9s}   (s)")
    for stage in STAGES:
        values = [getattr(r, stage) for r in rows]
        print(f"{stage:18s} {statistics.median(values):9.4f} {statistics.fmean(values):9.4f} "
              f"{max(values):9.4f}")
    median_total = statistics.median(r.total for r in rows)
    ok = solved == args.seeds and median_total <= 1.0
    print(f"target (100% solved, median total <= 1 s): {'met' if ok else 'NOT met'}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())

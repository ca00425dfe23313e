"""Benchmark: OMPL planners on the kitchen motion queries through ``plan_motion``.

Queries (TIAGo at counter A unless said): ``base`` counter A -> counter B (base control
set); ``top`` home -> the paper's top grasp (the Kautham kitchen demo's); ``lateral`` home -> the
first collision-free lateral grasp of cokecan_2 found by IK; ``transfer`` top grasp ->
can lifted 15 cm and pulled 20 cm back, with cokecan_2 attached; ``cluttered`` home -> the
gripper between cokecan_2 and glass_2. Each query x seed x planner runs the planner
(``direct=False``: the straight-segment shortcut of ``plan_motion`` is off, so these are
honest planner runs; the table says which queries the shortcut alone would solve).

Targets, RRT-Connect: 100 % success within 5 s, median planning time <= 5 ms (arm queries,
issue 18) and <= 20 ms (base), post-processing <= 50 ms per query (issue 5). ``plan chk`` is
the median of the checks made in the planning stages (end checks, end legs, OMPL runs,
repairs: what the planning time pays for), ``us/chk`` the median planning time per such
check. Ends next to contact (the grasp goals, the transfer's start with the can on the
counter) are joined by straight legs that OMPL plans to (:mod:`tamp_mj.motion.legs`).

Also writes one OMPL benchmark log per query and turns them into a Planner Arena database
with the ``ompl_benchmark_statistics`` script of the ompl wheel.

    .venv/bin/python benchmarks/motion.py [--seeds 20] [--planners RRTConnect RRT PRM]
        [--time-limit 5] [--out out/benchmarks/motion]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tamp_mj.batch.ompl_log import STATUS_CODE, planner_arena_db, write_log
from tamp_mj.controls import ControlSet, shipped_control_set
from tamp_mj.geometry import Pose
from tamp_mj.ik import cylinder_grasps, solve_ik
from tamp_mj.motion import MotionResult, MotionStatus, plan_motion
from tamp_mj.paths import KITCHEN_SCENE
from tamp_mj.world import World

TOP_GRASP_ARM = (0.315, 1.3744, 0.9045, -0.3691, 1.1742, 1.3614, -1.1027, 0.0)
COUNTER_B = (-0.15, 0.30, np.pi)
CAN, CAN_RADIUS, CAN_HEIGHT = "cokecan_2", 0.033, 0.12
#: The benchmark log's run properties (OMPL's names and types).
RUN_PROPERTIES = (
    ("time", "REAL"), ("solved", "BOOLEAN"), ("approximate solution", "BOOLEAN"),
    ("status", "ENUM"), ("simplification time", "REAL"), ("simplified solution length", "REAL"),
    ("waypoints", "INTEGER"), ("collision checks", "INTEGER"),
)


@dataclass
class Query:
    name: str
    world: World
    control_set: ControlSet
    start: np.ndarray
    goal: np.ndarray
    arm: bool


def build_queries() -> list[Query]:
    """The five kitchen queries; each has its own World (the transfer one holds the can)."""
    def fresh() -> tuple[World, ControlSet, ControlSet, np.ndarray]:
        world = World.load(KITCHEN_SCENE)
        base = shipped_control_set("tiago_base", world.robot)
        arm = shipped_control_set("tiago_torso_arm_gripper", world.robot)
        return world, base, arm, world.config()

    world, base, arm, home = fresh()
    counter_b = home.copy()
    counter_b[:3] = COUNTER_B
    top = home.copy()
    top[3:11] = TOP_GRASP_ARM
    queries = [Query("base", world, base, home, counter_b, False),
               Query("top", world, arm, home, top, True)]

    lateral = None
    for grasp in cylinder_grasps(world.object_pose(CAN), CAN_RADIUS, CAN_HEIGHT, top=False,
                                 facing=home[:2]):
        lateral = solve_ik(world, arm, grasp, home, seed=0)
        if lateral is not None:
            break
    if lateral is None:
        raise SystemExit("no collision-free lateral grasp of cokecan_2 (IK)")
    queries.append(Query("lateral", world, arm, home, lateral, True))

    carry_world, _, carry_arm, _ = fresh()
    carry_world.set_config(top)
    carry_world.attach(CAN)
    tool = carry_world.tool_pose(top)
    carry = solve_ik(carry_world, carry_arm, Pose(tool.pos + [0.0, -0.2, 0.15], tool.quat), top)
    if carry is None:
        raise SystemExit("no carry configuration with the can attached (IK)")
    queries.append(Query("transfer", carry_world, carry_arm, top, carry, True))

    can, glass = world.object_pose(CAN).pos, world.object_pose("glass_2").pos
    between = np.array([*(0.5 * (can[:2] + glass[:2])), 1.0])
    gap = Pose.from_matrix(between, np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]))
    reach = solve_ik(world, arm, gap, home, seed=0)
    if reach is None:
        raise SystemExit("no configuration reaching between cokecan_2 and glass_2 (IK)")
    queries.append(Query("cluttered", world, arm, home, reach, True))
    return queries


def run(query: Query, planner: str, seed: int, time_limit: float) -> MotionResult:
    return plan_motion(query.world, query.control_set, query.start, query.goal,
                       planner=planner, seed=seed, time_limit=time_limit, direct=False)


def log_query(path: Path, query: Query, results: dict[str, list[MotionResult]],
              time_limit: float, total: float) -> None:
    """One query's runs as an experiment of OMPL's benchmark log."""
    planners = {planner: [(r.plan_time, r.ok, r.status is MotionStatus.APPROXIMATE,
                           STATUS_CODE[r.status.value], r.simplify_time,
                           r.length if r.ok else None, r.waypoints, r.checks) for r in rs]
                for planner, rs in results.items()}
    write_log(path, experiment=f"kitchen_{query.name}",
              setup=f"tamp_mj.motion.plan_motion, control set {query.control_set.name}, "
                    "direct=False",
              planners=planners, properties=RUN_PROPERTIES, time_limit=time_limit,
              total_time=total)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--planners", nargs="+", default=["RRTConnect", "RRT", "PRM"])
    parser.add_argument("--time-limit", type=float, default=5.0)
    parser.add_argument("--out", type=Path, default=Path("out/benchmarks/motion"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    queries = build_queries()
    header = (f"{'query':10} {'planner':10} {'success':>7} {'med ms':>8} {'max ms':>8} "
              f"{'simp med':>8} {'simp max':>8} {'length':>7} {'checks':>7} {'plan chk':>8} "
              f"{'us/chk':>6}  direct?")
    print(header)
    print("-" * len(header))
    logs: list[Path] = []
    failures: list[str] = []
    for query in queries:
        direct = plan_motion(query.world, query.control_set, query.start, query.goal)
        results: dict[str, list[MotionResult]] = {}
        t0 = time.perf_counter()
        for planner in args.planners:
            rs = [run(query, planner, seed, args.time_limit) for seed in range(args.seeds)]
            results[planner] = rs
            ok = [r for r in rs if r.ok]
            times = np.array([r.plan_time for r in rs]) * 1e3
            simp = np.array([r.simplify_time for r in ok] or [np.nan]) * 1e3
            length = np.median([r.length for r in ok]) if ok else np.nan
            checks = np.median([r.checks for r in rs])
            plan_checks = np.array([max(r.plan_checks, 1) for r in rs])
            per_check = np.median(times / plan_checks) * 1e3
            print(f"{query.name:10} {planner:10} {len(ok) / len(rs):7.0%} "
                  f"{np.median(times):8.1f} {times.max():8.1f} {np.median(simp):8.1f} "
                  f"{np.max(simp):8.1f} {length:7.2f} {checks:7.0f} "
                  f"{np.median(plan_checks):8.0f} {per_check:6.1f}  "
                  f"{'yes' if direct.planner == 'direct' else 'no'}")
            if planner == "RRTConnect":
                failures += _target_failures(query, rs, times, simp)
        log = args.out / f"motion_{query.name}.log"
        log_query(log, query, results, args.time_limit, time.perf_counter() - t0)
        logs.append(log)

    database = args.out / "motion.db"
    stored = planner_arena_db(logs, database)
    expected = len(queries) * len(args.planners) * args.seeds
    print(f"\nOMPL logs: {', '.join(str(p) for p in logs)}")
    print(f"Planner Arena database {database}: {stored} runs (expected {expected})")
    if stored != expected:
        failures.append("ompl_benchmark_statistics did not store every run")
    print("targets: " + ("all met" if not failures else "; ".join(failures)))
    return 0 if not failures else 1


def _target_failures(query: Query, rs: list[MotionResult], times: np.ndarray,
                     simp: np.ndarray) -> list[str]:
    out: list[str] = []
    if not all(r.ok for r in rs):
        out.append(f"{query.name}: RRTConnect success below 100 %")
    limit = 5.0 if query.arm else 20.0
    if float(np.median(times)) > limit:
        out.append(f"{query.name}: median planning time above {limit:g} ms")
    if float(np.nanmax(simp)) > 50.0:
        out.append(f"{query.name}: post-processing above 50 ms")
    return out


if __name__ == "__main__":
    raise SystemExit(main())

"""Benchmark: collision checks per second through ``World.is_valid`` vs a bare MuJoCo loop.

Two state sets on the shipped kitchen: random torso + arm states with the base at counter A
(the pick/place motions) and random base poses (x, y, yaw over the whole kitchen, arm at
home). The bare loop writes qpos (a numpy slice assignment, as a plain script would) and
calls ``mj_kinematics`` + ``mj_collision`` on the same planning model: MuJoCo's own work per
check plus the least Python around it (``World.is_valid`` writes the row through a typed
memoryview, 0.4 us cheaper, so it may run above 1.00x the loop). Targets: >= 100,000 arm
checks/s through the API (issue 18; issue 4 asked 80,000), API overhead under 40 %. Best of
``--repeats`` interleaved runs (the machine is shared, so single runs are noisy); rates are
CPU-time rates.

``focused``: the arm states checked inside ``World.focused`` for the torso + arm joints, as
every motion query of ``plan_motion`` checks them (the pairs that cannot change left out:
the base against the kitchen, geometry beyond the arm's reach). It moves the bare loop's
limit; target (issue 18): >= 100,000 checks/s, with the same answers as the full check.
``in query``: the same states through what OMPL's callback calls inside a query (the
planning point checker of ``plan_motion`` on planning coordinates, inside the focus), with
the same answers too.

    .venv/bin/python benchmarks/collision.py [--states 20000] [--repeats 3] [--seed 0]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence
from typing import Any

import mujoco
import numpy as np

from tamp_mj.controls import shipped_control_set
from tamp_mj.motion.chart import joint_chart
from tamp_mj.motion.query import point_checker
from tamp_mj.paths import KITCHEN_SCENE
from tamp_mj.world import World


def _rate(check: Callable[[Any], object], states: Sequence[Any]) -> float:
    t0 = time.process_time()
    for q in states:
        check(q)
    return len(states) / (time.process_time() - t0)


def _bare_loop(world: World) -> Callable[[np.ndarray], object]:
    model, data = world.model, mujoco.MjData(world.model)
    adr = world.robot.qpos_adr
    sel = slice(int(adr[0]), int(adr[-1]) + 1)
    kinematics, collision = mujoco.mj_kinematics, mujoco.mj_collision

    def check(q: np.ndarray) -> bool:
        data.qpos[sel] = q
        kinematics(model, data)
        collision(model, data)
        return data.ncon == 0

    return check


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    world = World.load(KITCHEN_SCENE)
    rng = np.random.default_rng(args.seed)
    lo, hi = world.robot.lower, world.robot.upper
    home = world.config()
    arm = np.tile(home, (args.states, 1))
    arm[:, 3:11] = rng.uniform(lo[3:11], hi[3:11], (args.states, 8))
    base = np.tile(home, (args.states, 1))
    base[:, 0:3] = rng.uniform(lo[0:3], hi[0:3], (args.states, 3))
    bare = _bare_loop(world)

    print(f"scene {KITCHEN_SCENE.name}: {world.model.ngeom} geoms, {world.model.nbody} bodies")
    for label, states in (("torso+arm", arm), ("base", base)):
        api_rates, bare_rates = [], []
        for _ in range(args.repeats):
            api_rates.append(_rate(world.is_valid, states))
            bare_rates.append(_rate(bare, states))
        valid = np.mean([world.is_valid(q) for q in states])
        api, raw = max(api_rates), max(bare_rates)
        target = (f"; target >= 100,000/s: {'met' if api >= 100_000 else 'NOT met'}"
                  if label == "torso+arm" else "")
        print(
            f"{label:10s} states {args.states} (valid {valid:.0%}): API {api:,.0f} checks/s, "
            f"bare loop {raw:,.0f} checks/s, API/bare {api / raw:.2f} "
            f"(overhead {100 * (1 - api / raw):.0f} %){target}"
        )
    arm_set = shipped_control_set("tiago_torso_arm_gripper", world.robot)
    arm_joints = list(arm_set.joint_indices)
    full = [world.is_valid(q) for q in arm]
    focused_rates, bare_rates = [], []
    for _ in range(args.repeats):
        with world.focused(arm_joints, home):
            focused_rates.append(_rate(world.is_valid, arm))
        bare_rates.append(_rate(bare, arm))
    with world.focused(arm_joints, home):
        same = [world.is_valid(q) for q in arm] == full
    best, raw = max(focused_rates), max(bare_rates)
    print(f"{'focused':10s} torso+arm states: API {best:,.0f} checks/s, bare loop {raw:,.0f} "
          f"checks/s, focused/bare {best / raw:.2f}, same answers: {same}; target >= "
          f"100,000/s: {'met' if best >= 100_000 else 'NOT met'}")
    chart = joint_chart(world, arm_set, home)
    points = [list(x) for x in chart.from_q(arm)]  # indexable by planning dimension
    check = point_checker(world, chart)
    query_rates, bare_rates = [], []
    for _ in range(args.repeats):
        with world.focused(arm_joints, home):
            query_rates.append(_rate(check, points))
        bare_rates.append(_rate(bare, arm))
    with world.focused(arm_joints, home):
        in_query_same = [check(x) for x in points] == full
    best, raw = max(query_rates), max(bare_rates)
    print(f"{'in query':10s} torso+arm states: {best:,.0f} checks/s, bare loop {raw:,.0f} "
          f"checks/s, in query/bare {best / raw:.2f}, same answers: {in_query_same}")
    return 0 if same and in_query_same else 1


if __name__ == "__main__":
    raise SystemExit(main())

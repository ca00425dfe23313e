"""Benchmark of the execution check: replay speed and off-screen rendering speed.

Targets (issue 7): replay >= 10x real time without rendering; >= 15 fps at 640x480.
Replays the paper's task as the TAMP client plans it (shipped tampconfig_redcan.xml, seed 0:
pick the red can at counter A, move, place it at counter B), then renders the kitchen with
the fast defaults, then films the whole replay to mp4.

    .venv/bin/python benchmarks/sim.py [--json FILE]
"""

from __future__ import annotations

import argparse
import functools
import json
import tempfile
import time
from pathlib import Path

from tamp_mj.paths import KITCHEN_CONFIGS
from tamp_mj.sim import simulate
from tamp_mj.taskfile import TaskPlan


@functools.cache
def paper_plan() -> TaskPlan:
    """The client's plan for the paper's task (planning is not part of what is timed)."""
    from tamp_mj.tamp import solve

    result = solve(KITCHEN_CONFIGS / "tampconfig_redcan.xml", seed=0)
    assert result.task_plan is not None, result.reason
    return result.task_plan


def replay_speed() -> dict[str, float]:
    report = simulate(paper_plan())
    assert report.success, report.reasons
    return {"sim_time_s": report.sim_time, "wall_time_s": report.wall_time,
            "real_time_factor": report.real_time_factor}


def render_speed(width: int = 640, height: int = 480, frames: int = 120) -> dict[str, float]:
    import mujoco

    from tamp_mj.paths import KITCHEN_SCENE
    from tamp_mj.render import Renderer, gl_backend

    model = mujoco.MjModel.from_xml_path(str(KITCHEN_SCENE))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    result: dict[str, float] = {}
    for camera in ("overview", "follow"):
        with Renderer(model, width=width, height=height, camera=camera) as renderer:
            renderer.render(data)  # warm-up (context, textures)
            start = time.perf_counter()
            for _ in range(frames):
                mujoco.mj_step(model, data)
                renderer.render(data)
            result[f"render_fps_{camera}"] = frames / (time.perf_counter() - start)
    with tempfile.TemporaryDirectory() as tmp:
        report = simulate(paper_plan(), video=Path(tmp) / "run.mp4",
                          width=width, height=height, fps=30)
    result["video_fps_with_physics_and_encoding"] = report.sim_time * 30 / report.wall_time
    result["backend"] = gl_backend()  # type: ignore[assignment]
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    args = parser.parse_args()
    numbers = {**replay_speed(), **render_speed()}
    for key, value in numbers.items():
        print(f"{key:40s} {value:.2f}" if isinstance(value, float) else f"{key:40s} {value}")
    if args.json:
        args.json.write_text(json.dumps(numbers, indent=2) + "\n")


if __name__ == "__main__":
    main()

"""Solve, write, simulate: the one orchestration shared by ``tamp-mj solve`` and the script.

Stages: :func:`tamp_mj.tamp.solve` (task + motion), then the outputs a user keeps
(``plan.txt``, ``taskfile.xml``), then optionally :func:`tamp_mj.sim.simulate` (with video
and keyframes), then ``report.json`` with both reports. Progress goes to stdout as short
lines; nothing in an existing output folder is overwritten without ``force``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tamp_mj.errors import OutputExistsError

if TYPE_CHECKING:
    from tamp_mj.sim import ExecutionReport
    from tamp_mj.tamp import TampResult

OUTPUT_FILES = ("plan.txt", "taskfile.xml", "report.json")


def prepare_outdir(outdir: Path, *, force: bool) -> None:
    """Create OUTDIR; refuse an existing non-empty one unless ``force``."""
    if outdir.exists() and not outdir.is_dir():
        raise OutputExistsError(f"{outdir} exists and is not a folder")
    if outdir.is_dir() and any(outdir.iterdir()) and not force:
        raise OutputExistsError(
            f"{outdir} already exists and is not empty; choose another output folder or "
            "pass --force"
        )
    outdir.mkdir(parents=True, exist_ok=True)


@dataclass(slots=True)
class Run:
    """What one solve (and replay) produced."""

    result: TampResult
    execution: ExecutionReport | None
    report: dict[str, Any]

    @property
    def ok(self) -> bool:
        """Solved, and executed successfully when it was simulated."""
        return self.result.ok and (self.execution is None or self.execution.success)


def solve_and_simulate(
    config: Path,
    outdir: Path,
    *,
    seed: int = 0,
    planner: str = "RRTConnect",
    time_limit: float = 5.0,
    simulate: bool = True,
    video: Path | None = None,
    keyframes: Path | None = None,
    width: int = 640,
    height: int = 480,
    fps: int = 30,
    extra: dict[str, Any] | None = None,
    indent: str = "",
) -> Run:
    """Solve ``config``, write the outputs into ``outdir`` (already prepared) and replay."""
    from tamp_mj.tamp import solve
    from tamp_mj.taskfile import write_taskfile

    result = solve(config, seed=seed, planner=planner, time_limit=time_limit)
    report: dict[str, Any] = {**(extra or {}), "config": str(config.resolve()),
                              **result.to_dict()}
    t = result.times
    print(f"{indent}status: {result.status.value}"
          + (f" ({result.reason})" if result.reason else ""))
    print(f"{indent}times (s): task planning {t.task_planning:.3f}, grasp selection/IK "
          f"{t.grasp_selection:.3f}, motion planning {t.motion_planning:.3f}, simplification "
          f"{t.simplification:.3f}, validation {t.validation:.3f}, total {t.total:.3f}")
    execution = None
    if result.ok:
        assert result.task_plan is not None
        (outdir / "plan.txt").write_text(result.plan_text())
        write_taskfile(result.task_plan, outdir / "taskfile.xml")
        print(f"{indent}plan:")
        for action in result.actions:
            print(f"{indent}  {action.action}  [{action.chosen}]")
        if simulate or video or keyframes:
            from tamp_mj.sim import simulate as replay

            execution = replay(result.task_plan, video=video, keyframes=keyframes,
                               width=width, height=height, fps=fps)
            report["execution"] = execution.to_dict()
            _print_execution(execution, indent)
    (outdir / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"{indent}wrote {outdir}/")
    return Run(result, execution, report)


def _print_execution(execution: ExecutionReport, indent: str) -> None:
    for o in execution.objects:
        if o.moved:
            x, y, z = o.final.pos
            print(f"{indent}{o.name} ended at ({x:.3f}, {y:.3f}, {z:.3f}), "
                  f"{o.position_error * 1000:.1f} mm / "
                  f"{math.degrees(o.orientation_error):.1f} deg from the planned place pose")
    verdict = "ok" if execution.success else "FAILED: " + "; ".join(execution.reasons)
    print(f"{indent}execution ({execution.sim_time:.1f} s simulated, "
          f"{execution.wall_time:.1f} s wall): {verdict}")

"""`tamp-mj solve CONFIG`: task and motion planning for a TAMP configuration.

Writes ``plan.txt`` (IPC format), ``taskfile.xml`` (Kautham task format) and
``report.json`` (per action: candidates tried and chosen, motions, times, checks) into
OUTDIR (default ``out/<config name>``), which is never overwritten without ``--force``.
With ``--simulate`` (implied by ``--video``/``--keyframes``) the plan is replayed under
MuJoCo dynamics and the execution report is added to ``report.json``.

Exit 0 when solved (and, if simulated, executed successfully), 1 when planning or the
execution check fails, 2 for bad input.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tamp_mj.errors import OutputExistsError

OUTPUT_FILES = ("plan.txt", "taskfile.xml", "report.json")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", type=Path, help="TAMP configuration XML")
    parser.add_argument("-o", "--outdir", type=Path, default=None,
                        help="output folder (default: out/<config name>)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--planner", default="RRTConnect",
                        help="OMPL planner, e.g. RRTConnect, RRT, PRM (Kautham names too)")
    parser.add_argument("--time-limit", type=float, default=5.0, metavar="S",
                        help="seconds per motion query and for the task planner (default 5)")
    parser.add_argument("--force", action="store_true", help="overwrite OUTDIR's files")
    parser.add_argument("--simulate", action="store_true",
                        help="replay the plan under dynamics and check the execution")
    parser.add_argument("--video", type=Path, default=None, help="write an mp4 of the replay")
    parser.add_argument("--keyframes", type=Path, default=None,
                        help="write a PNG strip with one frame per action")


def default_outdir(config: Path) -> Path:
    return Path("out") / config.stem


def prepare_outdir(outdir: Path, *, force: bool) -> None:
    """Create OUTDIR; refuse an existing non-empty one unless ``force``."""
    if outdir.exists() and not outdir.is_dir():
        raise OutputExistsError(f"{outdir} exists and is not a folder")
    if outdir.is_dir() and any(outdir.iterdir()) and not force:
        raise OutputExistsError(
            f"{outdir} already exists and is not empty; choose another -o or pass --force"
        )
    outdir.mkdir(parents=True, exist_ok=True)


def run(args: argparse.Namespace) -> int:
    from tamp_mj.tamp import solve
    from tamp_mj.taskfile import write_taskfile

    outdir = args.outdir or default_outdir(args.config)
    prepare_outdir(outdir, force=args.force)
    result = solve(args.config, seed=args.seed, planner=args.planner,
                   time_limit=args.time_limit)
    report = {"config": str(args.config.resolve()), **result.to_dict()}
    print(f"status: {result.status.value}" + (f" ({result.reason})" if result.reason else ""))
    t = result.times
    print(f"times (s): task planning {t.task_planning:.3f}, grasp selection/IK "
          f"{t.grasp_selection:.3f}, motion planning {t.motion_planning:.3f}, simplification "
          f"{t.simplification:.3f}, validation {t.validation:.3f}, total {t.total:.3f}")
    code = 0
    if result.ok:
        assert result.task_plan is not None
        (outdir / "plan.txt").write_text(result.plan_text())
        write_taskfile(result.task_plan, outdir / "taskfile.xml")
        print("plan:")
        for action in result.actions:
            print(f"  {action.action}  [{action.chosen}]")
        if args.simulate or args.video or args.keyframes:
            from tamp_mj.sim import simulate

            execution = simulate(result.task_plan, video=args.video, keyframes=args.keyframes)
            report["execution"] = execution.to_dict()
            print("execution: " + ("ok" if execution.success
                                   else "FAILED: " + "; ".join(execution.reasons)))
            code = 0 if execution.success else 1
    else:
        code = 1
    (outdir / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"wrote {outdir}/")
    return code

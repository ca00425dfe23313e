"""The TAMP client: the paper's kitchen task, grasp order, backtracking, failure, the CLI."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tamp_mj.paths import ASSETS_DIR, KITCHEN_CONFIGS
from tamp_mj.tamp import TampStatus, solve
from tamp_mj.taskfile import read_taskfile, write_taskfile

REDCAN = KITCHEN_CONFIGS / "tampconfig_redcan.xml"
CONTROLS = ASSETS_DIR / "tiago_kitchen" / "controls"
HOME = "0.300 0.020 0.590 0.690 0.750 0.150 0.960 0.500 1.000"
TOP = "0.900 0.500 0.930 0.620 0.570 0.825 0.110 0.500 1.000"
#: Lateral grasp of the red can from counter A (IK on a cylinder grasp, approach +y).
LATERAL = "1.000 0.305 0.585 0.442 0.854 0.823 0.944 0.192 1.000"
#: Base controls (x, y, rz) of the regions (the Kautham kitchen demo's regions); C is an open spot
#: between the counters, used as a detour.
BASE = {"counterA": "0.700 0.300 0.250", "counterB": "0.475 0.550 0.500",
        "counterC": "0.550 0.300 0.250"}
#: Base inside counter B's cabinets: a Move ending there cannot be grounded.
BASE_IN_CABINET = "0.333 0.550 0.500"


# ---- configuration builder (paper dialect) ----------------------------------------------


def problem_file(tmp_path: Path, regions: tuple[str, ...]) -> Path:
    path = tmp_path / "problem.pddl"
    path.write_text(
        f"(define (problem p) (:domain manipulation)\n"
        f" (:objects {' '.join(regions)} - location redcan - obstacle Tiago - robot)\n"
        f" (:init (at Tiago counterA) (in redcan counterA) (handEmpty))\n"
        f" (:goal (in redcan counterB)))\n"
    )
    return path


def manipulation(kind: str, region: str, grasps: list[tuple[str, str]]) -> str:
    link = "<Link>arm_7_link</Link>" if kind == "Pick" else ""
    confs = "".join(f'<Graspconf grasp="{n}">{c}</Graspconf>' for n, c in grasps)
    return (f'<{kind} robot="Tiago" object="redcan" region="{region}"><Obj>cokecan_2</Obj>'
            f"{link}<Cont>{CONTROLS / 'tiago_torso_arm_gripper.cntr'}</Cont>"
            f"<Regioncontrols>{HOME}</Regioncontrols>{confs}</{kind}>")


def move(a: str, b: str, to: str | None = None) -> str:
    return (f'<Move robot="Tiago" region_from="{a}" region_to="{b}">'
            f"<Cont>{CONTROLS / 'tiago_base.cntr'}</Cont>"
            f"<Conf>{BASE[a]}</Conf><Conf>{to or BASE[b]}</Conf></Move>")


def kitchen_config(tmp_path: Path, *, regions: tuple[str, ...] = ("counterA", "counterB"),
                   objects: str = "", pick_a: list[tuple[str, str]] | None = None,
                   moves: list[str] | None = None, place_b: str | None = None) -> Path:
    """A one-can kitchen task with every ground action covered (top grasp everywhere
    unless overridden; ``place_b`` is a whole Place element)."""
    top = [("topgrasp", TOP)]
    actions = [manipulation("Pick", "counterA", pick_a or top),
               place_b or manipulation("Place", "counterB", top)]
    actions += [manipulation(kind, r, top) for r in regions for kind in ("Pick", "Place")
                if (kind, r) not in (("Pick", "counterA"), ("Place", "counterB"))]
    actions += moves or [move("counterA", "counterB")]
    problem = problem_file(tmp_path, regions)
    text = f"""<?xml version="1.0"?>
<Config>
  <Problemfiles>
    <pddldomain name="{KITCHEN_CONFIGS / 'domain.pddl'}"/>
    <pddlproblem name="{problem}"/>
    <scene name="{ASSETS_DIR / 'tiago_kitchen' / 'scene.xml'}"/>
  </Problemfiles>
  <States><Initial>
    {objects}
    <Robot name="Tiago" controlfile="{CONTROLS / 'tiago_base.cntr'}">{BASE['counterA']}</Robot>
  </Initial></States>
  <Actions>
    {chr(10).join(actions)}
  </Actions>
</Config>
"""
    path = tmp_path / "config.xml"
    path.write_text(text)
    return path


# ---- the paper's task -------------------------------------------------------------------


@pytest.mark.slow
def test_paper_kitchen_task_solves_and_round_trips(tmp_path: Path) -> None:
    result = solve(REDCAN, seed=0)
    assert result.status is TampStatus.SOLVED, result.reason
    assert [str(a) for a in result.plan or []] == [
        "(pick Tiago redcan counterA)", "(move Tiago counterA counterB)",
        "(place Tiago redcan counterB)",
    ]
    assert [a.chosen for a in result.actions] == ["topgrasp", "to", "topgrasp"]
    kinds = [(s.kind, s.object) for s in result.segments]
    assert kinds == [("transit", None), ("transfer", "cokecan_2"), ("transit", None)]
    for before, after in zip(result.segments, result.segments[1:], strict=False):
        np.testing.assert_allclose(before.path[-1], after.path[0])  # state carries over
    for segment in result.segments:  # no jumps inside a segment (yaw unwrapped too)
        assert np.max(np.abs(np.diff(segment.path, axis=0))) <= 0.05 + 1e-9
    # the can ends on counter B where the top grasp releases it (the Kautham kitchen demo's)
    can = result.final_objects["cokecan_2"]
    assert np.linalg.norm(can.pos[:2] - [-0.935, 0.268]) < 0.03
    assert abs(can.pos[2] - 0.902) < 0.03
    assert result.times.motion_planning > 0

    assert result.task_plan is not None
    write_taskfile(result.task_plan, tmp_path / "taskfile.xml")
    back = read_taskfile(tmp_path / "taskfile.xml")
    assert [(s.kind, s.object, s.link, s.marks) for s in back.segments] == [
        (s.kind, s.object, s.link, s.marks) for s in result.segments
    ]
    for a, b in zip(back.segments, result.segments, strict=True):
        np.testing.assert_allclose(np.delete(a.path, 2, axis=1), np.delete(b.path, 2, axis=1),
                                   atol=1e-9)
        yaw_error = np.angle(np.exp(1j * (a.path[:, 2] - b.path[:, 2])))  # yaw is an angle
        np.testing.assert_allclose(yaw_error, 0.0, atol=1e-9)
    np.testing.assert_allclose(back.initial_objects["cokecan_2"].pos, [1.17, -0.40, 0.902])


def test_segments_mark_where_each_action_ends() -> None:
    result = solve(REDCAN, seed=0)
    assert result.ok, result.reason
    marks = [(i, row, action) for i, s in enumerate(result.segments) for row, action in s.marks]
    assert [action for _, _, action in marks] == [str(a) for a in result.plan or []]
    pick, move, place = marks
    # the transfer spans the end of the pick (can lifted, arm at the region configuration),
    # the whole move, and the place's approach; the place ends with the last row
    assert pick[0] == move[0] == 1 and 0 < pick[1] < move[1] < len(result.segments[1].path) - 1
    transfer = result.segments[1].path
    assert np.ptp(transfer[: pick[1] + 1, :3], axis=0).max() < 1e-9  # base still at counter A
    np.testing.assert_allclose(transfer[move[1], :2], [-0.15, 0.30], atol=1e-6)  # at B
    assert place[:2] == (2, len(result.segments[2].path) - 1)
    assert result.to_dict()["segments"][1]["marks"] == [list(pick[1:]), list(move[1:])]


def test_same_seed_same_paths() -> None:
    a, b = solve(REDCAN, seed=3), solve(REDCAN, seed=3)
    assert a.ok and b.ok
    for sa, sb in zip(a.segments, b.segments, strict=True):
        np.testing.assert_array_equal(sa.path, sb.path)


# ---- candidates, backtracking, failure --------------------------------------------------


def test_blocked_first_grasp_candidate_picks_the_second(tmp_path: Path) -> None:
    # lateral grasp of the red can from the robot's side (found by IK), then the top grasp;
    # the can is put down anywhere in a patch of counter B (IK on Poseregion samples)
    grasps = [("lateral", LATERAL), ("topgrasp", TOP)]
    place = (f'<Place robot="Tiago" object="redcan" region="counterB"><Obj>cokecan_2</Obj>'
             f"<Cont>{CONTROLS / 'tiago_torso_arm_gripper.cntr'}</Cont>"
             f"<Regioncontrols>{HOME}</Regioncontrols>"
             f"<Poseregion>-1.05 -0.85 0.2 0.4 0.902 0 0 0 1</Poseregion></Place>")
    free = solve(kitchen_config(tmp_path, pick_a=grasps, place_b=place), seed=0)
    assert free.ok, free.reason
    assert free.actions[0].chosen == "lateral"
    assert free.actions[2].chosen is not None and free.actions[2].chosen.startswith("region")
    # a glass next to the can, on the robot's side, blocks the lateral grasp
    glass = '<Object name="glass_1">1.17 -0.57 0.902 0 0 0 1</Object>'
    blocked = solve(kitchen_config(tmp_path, objects=glass, pick_a=grasps, place_b=place),
                    seed=0)
    assert blocked.ok, blocked.reason
    pick = blocked.actions[0]
    assert pick.chosen == "topgrasp"
    assert [c.name for c in pick.candidates] == ["lateral", "topgrasp"]
    assert pick.candidates[0].outcome.startswith("in collision") and "glass_1" in (
        pick.candidates[0].outcome)


def test_a_region_with_two_base_poses_stops_before_planning(tmp_path: Path) -> None:
    """One Move puts counter B's base pose in the cabinet, another where it is: before the
    semantic check this was a backtracking test (the first plan failed with invalid_goal);
    now the configuration is refused before any planning, naming both places (backtracking
    is covered by the greycan_detour regression instance)."""
    from tamp_mj.errors import ConfigError

    regions = ("counterA", "counterB", "counterC")
    moves = [move("counterA", "counterB", to=BASE_IN_CABINET), move("counterA", "counterC"),
             move("counterC", "counterB")]
    config = kitchen_config(tmp_path, regions=regions, moves=moves)
    with pytest.raises(ConfigError, match=r"a second base pose for counterB .* 85 cm"):
        solve(config, seed=0)


def test_infeasible_task_reports_failure(tmp_path: Path) -> None:
    # a glass stands where the top grasp would put the can down on counter B
    glass = '<Object name="glass_2">-0.935 0.268 0.902 0 0 0 1</Object>'
    result = solve(kitchen_config(tmp_path, objects=glass), seed=0)
    assert result.status is TampStatus.GEOMETRY_FAILED
    assert result.plan is None and result.segments == [] and result.task_plan is None
    assert result.rounds[0].failed_action == "(place Tiago redcan counterB)"
    assert "glass_2" in result.reason and "no other task plan" in result.reason
    json.dumps(result.to_dict())  # the report serializes


# ---- straight moves next to grasps and places -------------------------------------------

#: A wide patch of counter B next to the hob, the can turned as the robot turns: at some
#: samples the top grasp backs off only 5 cm after the release (the arm's reach), which
#: leaves the fingers just above the can.
WIDE_REGION = (f'<Place robot="Tiago" object="redcan" region="counterB"><Obj>cokecan_2</Obj>'
               f"<Cont>{CONTROLS / 'tiago_torso_arm_gripper.cntr'}</Cont>"
               f"<Regioncontrols>{HOME}</Regioncontrols>"
               f"<Poseregion>-1.05 -0.85 0.20 0.40 0.902 0 0 0.7071068 0.7071068</Poseregion>"
               f"</Place>")


@pytest.mark.parametrize("seed", [1, 3])
def test_retreat_from_a_released_can_keeps_clear_of_the_scene(tmp_path: Path,
                                                                seed: int) -> None:
    from tamp_mj.world import World

    result = solve(kitchen_config(tmp_path, place_b=WIDE_REGION), seed=seed)
    assert result.ok, result.reason
    place = result.actions[2]
    retreats = [m for m in place.motions if m.purpose == "retreat"]
    # the long leg was not planned at contact distance because the short one ended next
    # to the can: the can counts as pushed on along the short leg for its clearance
    assert retreats and retreats[-1].status.value == "exact" and retreats[-1].clearance > 0
    # and the returned path still never touches the can where it really is
    world = World.load(ASSETS_DIR / "tiago_kitchen" / "scene.xml")
    for name, pose in result.final_objects.items():
        world.set_object_pose(name, pose)
    path = result.segments[-1].path
    assert all(world.is_valid(q) for q in path)
    assert "cokecan_2" not in str(world.collisions(path[1]))


def test_carried_object_is_never_moved_by_a_plain_motion(tmp_path: Path,
                                                         monkeypatch) -> None:
    from tamp_mj.tamp import approach

    # no straight move exists next to any grasp: the approach (empty hand) may still be one
    # plain motion, the retreat carrying the can may not (it could slide along the counter)
    monkeypatch.setattr(approach, "offset_config", lambda ctx, cset, q, offset: None)
    result = solve(kitchen_config(tmp_path), seed=0)
    assert result.status is TampStatus.GEOMETRY_FAILED
    pick = result.rounds[0].actions[0]
    assert result.rounds[0].failed_action == "(pick Tiago redcan counterA)"
    assert [c.outcome for c in pick.candidates] == [approach.NO_STRAIGHT_APPROACH]
    purposes = [m.purpose for m in pick.motions]
    assert "approach" in purposes and not any(p.startswith("retreat") for p in purposes)


# ---- the CLI ----------------------------------------------------------------------------


def _solve_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "tamp_mj", "solve", *args],
                          capture_output=True, text=True, timeout=300)


def test_solve_refuses_to_overwrite_outdir(tmp_path: Path) -> None:
    (tmp_path / "keep.txt").write_text("mine")
    proc = _solve_cli(str(REDCAN), "-o", str(tmp_path))
    assert proc.returncode == 2
    assert "--force" in proc.stderr and "Traceback" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]


@pytest.mark.slow
def test_solve_cli_writes_outputs(tmp_path: Path) -> None:
    out = tmp_path / "out"
    proc = _solve_cli(str(REDCAN), "-o", str(out), "--seed", "1")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (out / "plan.txt").read_text().splitlines()[:3] == [
        "(pick Tiago redcan counterA)", "(move Tiago counterA counterB)",
        "(place Tiago redcan counterB)",
    ]
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "solved" and len(report["actions"]) == 3
    assert set(report["times"]) >= {"task_planning", "grasp_selection", "motion_planning",
                                     "simplification", "total"}
    assert len(read_taskfile(out / "taskfile.xml").segments) == 3


# ---- configured candidates are checked against the object ------------------------------


def test_configured_grasp_far_from_the_object_is_rejected_with_the_distance(
        tmp_path: Path) -> None:
    lifted = '<Object name="cokecan_2">1.17 -0.40 2.5 0 0 0 1</Object>'  # 1.6 m up
    result = solve(kitchen_config(tmp_path, objects=lifted), seed=0)
    assert result.status is TampStatus.GEOMETRY_FAILED
    pick = result.rounds[0].actions[0]
    assert pick.action == "(pick Tiago redcan counterA)"
    (outcome,) = [c.outcome for c in pick.candidates]
    assert outcome.startswith("the gripper is ") and "cm from cokecan_2 (limit 3 cm)" in outcome
    assert float(outcome.split()[3]) > 100


def test_configured_place_in_mid_air_is_rejected(tmp_path: Path) -> None:
    raised = TOP.split()
    raised[0] = "1.000"  # torso 3.5 cm higher than at the grasp: the can would drop
    high = manipulation("Place", "counterB", [("topgrasp", " ".join(raised))])
    result = solve(kitchen_config(tmp_path, place_b=high), seed=0)
    place = next(a for r in result.rounds for a in r.actions if a.kind == "place")
    (outcome,) = [c.outcome for c in place.candidates]
    assert outcome.startswith("cokecan_2 would be released 3."), outcome
    assert outcome.endswith("cm above anything to rest on (limit 2 cm)")


# ---- statuses, budgets and per-action results -------------------------------------------


def test_running_out_of_time_is_a_timeout_at_its_level_never_infeasibility() -> None:
    budget = solve(REDCAN, time_limit=1e-4)
    assert budget.status is TampStatus.TASK_TIMEOUT and budget.status.timed_out
    task = solve(REDCAN, task_time_limit=1e-5)
    assert task.status is TampStatus.TASK_TIMEOUT and "time limit" in task.reason
    # far below any OMPL query of the kitchen (the fastest take 1-2 ms: with 3 ms a fast
    # machine sometimes solved it all)
    motion = solve(REDCAN, motion_time_limit=2e-4)
    assert motion.status is TampStatus.MOTION_TIMEOUT
    assert all(r.timeout == "motion" for r in motion.rounds)
    # an action that only ran out of time is tried again before it is forbidden
    assert motion.rounds[1].plan == motion.rounds[0].plan


def test_every_action_has_its_own_path_with_joint_names() -> None:
    from tamp_mj.robot import TIAGO

    result = solve(REDCAN, seed=0)
    assert result.ok and result.joint_names == TIAGO.joints
    paths = result.action_paths()
    assert [p.action for p in paths] == [str(a) for a in result.plan or []]
    rows = np.vstack([paths[0].path] + [p.path[1:] for p in paths[1:]])
    segments = np.vstack([result.segments[0].path]
                         + [s.path[1:] for s in result.segments[1:]])
    np.testing.assert_array_equal(rows, segments)  # the actions' paths make up the plan
    for action in result.actions:
        assert all(m.rows == (0 if m.path is None else len(m.path)) for m in action.motions)
    place = result.actions[-1]
    assert place.object_pose is not None and place.object_pose.pos[2] > 0.85
    assert result.to_dict()["actions"][-1]["object_pose"] == place.object_pose.to_xyz_xyzw()


def test_actions_without_an_element_are_kept_out_of_plans_and_reported(
        tmp_path: Path) -> None:
    path = kitchen_config(tmp_path)
    text = path.read_text()
    start = text.index('<Pick robot="Tiago" object="redcan" region="counterB">')
    path.write_text(text[:start] + text[text.index("</Pick>", start) + len("</Pick>"):])
    result = solve(path, seed=0)
    assert result.ok and result.uncovered == ("(pick Tiago redcan counterB)",)
    assert result.to_dict()["uncovered"] == ["(pick Tiago redcan counterB)"]


# ---- places that leave room for the picks after them ------------------------------------


def test_footprints_and_crowding() -> None:
    from tamp_mj.geometry import Pose
    from tamp_mj.tamp.candidates import GRASP_ROOM, crowded, footprint
    from tamp_mj.world import World

    world = World.load(ASSETS_DIR / "tiago_kitchen" / "scene.xml")
    assert footprint(world, "cokecan_2") == pytest.approx(0.033)
    assert footprint(world, "glass_1") == pytest.approx(0.046)  # the bowl, not the foot
    grey = world.object_pose("cokecan_1")
    upright = np.array([1.0, 0.0, 0.0, 0.0])
    beside = Pose(grey.pos + [0.066 + GRASP_ROOM - 0.005, 0.0, 0.0], upright)
    roomy = Pose(grey.pos + [0.066 + GRASP_ROOM + 0.005, 0.0, 0.0], upright)
    above = Pose(grey.pos + [0.0, 0.0, 0.3], upright)
    assert crowded(world, "cokecan_2", beside, ["glass_2", "cokecan_1"]) == "cokecan_1"
    assert crowded(world, "cokecan_2", roomy, ["cokecan_1"]) == ""
    assert crowded(world, "cokecan_2", above, ["cokecan_1"]) == ""  # another level
    assert crowded(world, "cokecan_1", beside, ["cokecan_1"]) == ""  # itself


def test_a_pick_crowded_by_a_place_is_retried_with_room(monkeypatch) -> None:
    """The swap instance with its first place forced onto the spot next to the grey can
    (the robot's side, 1.7 cm off it) where the previous code put it on two seeds of 20:
    the grey can's pick then fails, and the same plan is tried again with places leaving
    the gripper room around it."""
    from tamp_mj.geometry import Pose, yaw_to_quat
    from tamp_mj.instances import get_instance
    from tamp_mj.tamp import candidates

    sampled = candidates.place_candidates

    def next_to_the_grey_can(ctx, spec, cset, held, q_region, picked_later=(),
                             room_required=False):
        if room_required or not picked_later:
            yield from sampled(ctx, spec, cset, held, q_region, picked_later, room_required)
            return
        world = ctx.world
        tool = world.link_pose(held.link, q_region).inverse() * world.tool_pose(q_region)
        for turn in range(-180, 180, 30):
            pose = world.resting(held.obj, Pose(np.array([-0.927, 0.320, 0.907]),
                                                yaw_to_quat(np.radians(turn))), above=0.005)
            yield (f"beside{turn}", "ik-region",
                   ctx.ik(cset, pose * held.relative.inverse() * tool, q_region))

    monkeypatch.setattr(candidates, "place_candidates", next_to_the_grey_can)
    result = solve(get_instance("swap").config, seed=2)
    assert result.ok, result.reason
    first, second = result.rounds
    assert first.failed_action == "(pick Tiago greycan counterB)"
    assert first.actions[2].chosen.startswith("beside")
    assert second.plan == first.plan  # the same task plan again
    placed = second.actions[2]
    assert placed.chosen.startswith("region")
    assert placed.object_pose is not None  # round the grey can, room for the fingers
    gap = np.linalg.norm(placed.object_pose.pos[:2] - [-0.95, 0.40]) - 2 * 0.033
    assert gap >= candidates.GRASP_ROOM


def test_box_grasps_refused_before_ik_leave_the_same_plan(monkeypatch) -> None:
    """The box's grasps from the far side and the +x side put the wrist out of reach, those
    from -x the palm into the red can: IK refuses them before any descent. The pick still
    takes the first grasp in order that works, and the plan is the one IK makes without
    those checks."""
    import tamp_mj.ik as ik
    from tamp_mj.instances import get_instance

    config = get_instance("box").config
    descents: list[int] = []
    descend = ik._descend

    def counted(*args):
        descents.append(1)
        return descend(*args)

    monkeypatch.setattr(ik, "_descend", counted)
    result = solve(config, seed=1)
    assert result.ok, result.reason
    checked = len(descents)
    pick = result.actions[0]
    names = [c.name for c in pick.candidates]
    assert pick.chosen == "side_ny" == names[-1]
    assert names[:6] == ["side_px", "side_px_flip", "side_nx", "side_nx_flip", "side_py",
                         "side_py_flip"]
    assert all(c.outcome == "no collision-free IK solution" for c in pick.candidates[:6])
    monkeypatch.setattr(ik._Kinematics, "wrist_gap", lambda *args: -np.inf)
    monkeypatch.setattr(ik._Kinematics, "gripper_sunk", lambda *args: False)
    unchecked = solve(config, seed=1)
    assert len(descents) - checked > 2 * checked  # the refused grasps' descents, skipped
    assert [c.outcome for c in unchecked.actions[0].candidates] == \
        [c.outcome for c in pick.candidates]
    for a, b in zip(result.segments, unchecked.segments, strict=True):
        np.testing.assert_array_equal(a.path, b.path)

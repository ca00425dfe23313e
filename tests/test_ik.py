"""tamp_mj.ik: damped-least-squares IK for the tool site, cylinder grasp poses."""

from __future__ import annotations

import numpy as np
import pytest

from tamp_mj.geometry import Pose
from tamp_mj.ik import TOP_GRASP_TILT, cylinder_grasps, solve_ik
from tamp_mj.robot import TIAGO

TOP_GRASP_ARM = (0.315, 1.3744, 0.9045, -0.3691, 1.1742, 1.3614, -1.1027, 0.0)
CAN_RADIUS, CAN_HEIGHT = 0.033, 0.12


@pytest.fixture(scope="module")
def kitchen():
    from tamp_mj.controls import shipped_control_set
    from tamp_mj.paths import KITCHEN_SCENE
    from tamp_mj.world import World

    world = World.load(KITCHEN_SCENE)
    return world, shipped_control_set("tiago_torso_arm_gripper", world.robot), world.config()


def test_reaches_the_papers_top_grasp_pose_within_tolerance(kitchen) -> None:
    world, arm, home = kitchen
    top = home.copy()
    top[3:11] = TOP_GRASP_ARM
    target = world.tool_pose(top)
    before = world.config()
    q = solve_ik(world, arm, target, home, seed=0)
    assert q is not None
    pos_err, rot_err = world.tool_pose(q).distance(target)
    assert pos_err <= 0.005 and rot_err <= 0.05
    moved = np.flatnonzero(q != home)
    assert set(moved) <= set(arm.joint_indices.tolist())
    np.testing.assert_allclose(q[11:13], home[11:13])  # fingers cannot move the tool: kept
    assert np.all(q >= world.robot.lower - 1e-12) and np.all(q <= world.robot.upper + 1e-12)
    assert world.is_valid(q)
    np.testing.assert_array_equal(world.config(), before)  # the world's state is untouched


def test_unreachable_target_gives_none(kitchen) -> None:
    world, arm, home = kitchen
    far = Pose(np.array([-2.5, 2.5, 0.9]), np.array([1.0, 0.0, 0.0, 0.0]))
    assert solve_ik(world, arm, far, home, seed=0, restarts=2) is None


def test_seeded_and_collision_free_grasps_for_the_red_can(kitchen) -> None:
    world, arm, home = kitchen
    grasps = cylinder_grasps(world.object_pose("cokecan_2"), CAN_RADIUS, CAN_HEIGHT,
                             facing=home[:2])
    solutions = [solve_ik(world, arm, g, home, seed=4) for g in grasps[:5]]
    found = [q for q in solutions if q is not None]
    assert found, "no lateral or top grasp of cokecan_2 reachable from counter A"
    assert all(world.is_valid(q) for q in found)
    again = [solve_ik(world, arm, g, home, seed=4) for g in grasps[:5]]
    for a, b in zip(solutions, again, strict=True):
        assert (a is None and b is None) or np.array_equal(a, b)


def _axes(pose: Pose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    m = pose.matrix()
    return m[:, 0], m[:, 1], m[:, 2]


def test_cylinder_grasps_geometry_and_order() -> None:
    can = Pose(np.array([1.0, 0.5, 0.9]), np.array([1.0, 0.0, 0.0, 0.0]))
    robot_xy = (1.0, -0.5)  # robot south of the can, so +y is "toward the can"
    grasps = cylinder_grasps(can, 0.03, 0.12, n_lateral=8, n_top=4, facing=robot_xy)
    assert len(grasps) == 12
    lateral = [g for g in grasps if abs(_axes(g)[2][2]) < 1e-9]
    tops = [g for g in grasps if _axes(g)[2][2] < -0.5]
    assert len(lateral) == 8 and len(tops) == 4
    for g in lateral:
        x, y, z = _axes(g)
        np.testing.assert_allclose(g.pos, [1.0, 0.5, 0.96], atol=1e-12)  # axis, mid-height
        assert abs(y[2]) < 1e-9 and abs(z @ y) < 1e-9  # closing axis horizontal
        np.testing.assert_allclose(x, [0, 0, 1], atol=1e-9)
    first_approach = _axes(grasps[0])[2]
    np.testing.assert_allclose(first_approach, [0, 1, 0], atol=1e-9)  # from the robot side
    for g in tops:
        z = _axes(g)[2]
        assert z[2] == pytest.approx(-np.cos(TOP_GRASP_TILT))
        assert z[1] > 0  # tilted away from the robot
        assert g.pos[2] == pytest.approx(0.9 + 0.12 - 0.04)
    # Front lateral grasps (approach within 90 degrees of robot->can) come before the tops.
    first_top = next(i for i, g in enumerate(grasps) if g is tops[0])
    assert all(_axes(g)[2][1] > 0 for g in grasps[:first_top])
    assert all(_axes(g)[2][1] <= 1e-9 for g in grasps[first_top + 4 :])


def test_cylinder_grasps_without_robot_and_too_wide() -> None:
    can = Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))
    grasps = cylinder_grasps(can, 0.03, 0.1, n_lateral=4, top=False)
    approaches = np.array([_axes(g)[2] for g in grasps])
    np.testing.assert_allclose(approaches, [[-1, 0, 0], [0, -1, 0], [1, 0, 0], [0, 1, 0]],
                               atol=1e-9)
    assert cylinder_grasps(can, TIAGO.gripper_max_opening, 0.1) == []


def test_base_control_set_ik_moves_only_the_base(kitchen) -> None:
    from tamp_mj.controls import shipped_control_set

    world, _, home = kitchen
    base = shipped_control_set("tiago_base", world.robot)
    moved = home.copy()
    moved[:3] = 1.0, -1.35, np.pi - 0.1  # yaw near +pi: the solver must wrap, not clamp
    start = home.copy()
    start[2] = -np.pi + 0.2
    q = solve_ik(world, base, world.tool_pose(moved), start, seed=0)
    assert q is not None
    np.testing.assert_allclose(q[3:], home[3:])
    assert np.linalg.norm(q[:2] - moved[:2]) < 0.01
    assert abs((q[2] - moved[2] + np.pi) % (2 * np.pi) - np.pi) < 0.05


def _descents(monkeypatch) -> list[int]:
    """Counts the iterations of every descent solve_ik makes from now on."""
    import tamp_mj.ik as ik

    counts: list[int] = []
    descend = ik._descend

    def counted(kin, chart, target, x, tol, budget):
        before = budget[0]
        result = descend(kin, chart, target, x, tol, budget)
        counts.append(before - budget[0])
        return result

    monkeypatch.setattr(ik, "_descend", counted)
    return counts


def test_out_of_reach_target_is_refused_before_any_descent(kitchen, monkeypatch) -> None:
    world, arm, home = kitchen
    counts = _descents(monkeypatch)
    shoulder = world.link_pose("arm_1_link", home).pos
    far = Pose(shoulder + np.array([0.0, 1.6, 0.0]), np.array([1.0, 0.0, 0.0, 0.0]))
    assert solve_ik(world, arm, far, home, seed=0) is None
    assert counts == []
    top = home.copy()
    top[3:11] = TOP_GRASP_ARM
    solve_ik(world, arm, world.tool_pose(top), home, seed=0, restarts=1)
    assert counts  # within reach: tried


def test_a_wrist_centre_out_of_reach_is_refused_before_any_descent(kitchen,
                                                                 monkeypatch) -> None:
    import tamp_mj.ik as ik
    from tamp_mj.motion.chart import joint_chart, moved_joints

    world, arm, home = kitchen
    # the red can grasped from its far side, the gripper pointing back at the robot: the
    # tool point is within the arm's length, the wrist 24 cm behind it is not
    behind = cylinder_grasps(world.object_pose("cokecan_2"), CAN_RADIUS, CAN_HEIGHT)[2]
    moved = moved_joints(joint_chart(world, arm, home))
    assert ik._within_reach(world, moved, home, behind.pos, 0.005)
    counts = _descents(monkeypatch)
    assert solve_ik(world, arm, behind, home, seed=0, restarts=8) is None
    assert counts == []
    monkeypatch.setattr(ik._Kinematics, "wrist_gap", lambda *args: -np.inf)
    assert solve_ik(world, arm, behind, home, seed=0, restarts=8) is None
    assert counts  # the same answer, after descents


def test_arm_reach_bounds_the_wrist_centre_in_every_posture(kitchen) -> None:
    import mujoco

    from tamp_mj.world_reach import arm_reach

    world, _, home = kitchen
    m = world.model
    d = mujoco.MjData(m)
    d.qpos[world.robot.qpos_adr] = home
    mujoco.mj_kinematics(m, d)
    arm_joints = [int(world.robot.joint_ids[i]) for i in range(3, 11)]  # torso, arm 1-7
    reach = arm_reach(d, set(arm_joints), world.robot.spec.tool_site)
    assert reach is not None
    assert 0.2 < reach.span[0] < reach.span[1] < 0.8 and reach.slack <= 0.005
    lower, upper = m.jnt_range[arm_joints].T
    rng = np.random.default_rng(0)
    site = m.site(world.robot.spec.tool_site).id
    gaps = []
    for k in range(400):  # uniform postures, and postures at the limits (the extremes)
        q = rng.uniform(lower, upper) if k % 2 else np.where(rng.random(8) < 0.5, lower, upper)
        q[0] = rng.uniform(lower[0], upper[0])
        d.qpos[m.jnt_qposadr[arm_joints]] = q
        mujoco.mj_kinematics(m, d)
        centre = d.site_xpos[site] + d.site_xmat[site].reshape(3, 3) @ reach.centre_in_tool
        np.testing.assert_allclose(centre, d.xanchor[arm_joints[-1]], atol=1e-9)
        rot = d.xmat[reach.base].reshape(3, 3)
        gaps.append(reach.gap(rot.T @ (centre - d.xpos[reach.base])))
    assert max(gaps) <= 0.0  # never refused where the arm gets
    assert max(gaps) > -0.02  # and tight: the stretched arm comes near the bound


def test_descent_slides_along_joint_limits_instead_of_crawling(kitchen, monkeypatch) -> None:
    world, arm, home = kitchen
    top = home.copy()
    top[3:11] = TOP_GRASP_ARM
    tool = world.tool_pose(top)
    counts = _descents(monkeypatch)
    backed = tool * Pose(np.array([0.0, 0.0, -0.10]), np.array([1.0, 0.0, 0.0, 0.0]))
    q = solve_ik(world, arm, backed, top, restarts=0)
    assert q is not None
    assert world.tool_pose(q).distance(backed)[0] <= 0.005
    assert counts[0] <= 20  # clamped at a limit each step, it took 75


def test_warm_starts_come_before_random_restarts_and_budget_bounds_all(kitchen,
                                                                      monkeypatch) -> None:
    import tamp_mj.ik as ik

    world, arm, home = kitchen
    top = home.copy()
    top[3:11] = TOP_GRASP_ARM
    target = world.tool_pose(top)
    starts: list[np.ndarray] = []
    descend = ik._descend

    def first_fails(kin, chart, target_, x, tol, budget):
        starts.append(chart.to_q(x))
        if len(starts) == 1:
            return None, 1.5  # near, not within the tolerance
        return descend(kin, chart, target_, x, tol, budget)

    monkeypatch.setattr(ik, "_descend", first_fails)
    q = solve_ik(world, arm, target, home, seed=0, restarts=3, starts=[top])
    assert q is not None and np.max(np.abs(q - top)) < 0.01  # from the nearby solution
    assert len(starts) == 2  # q_init (failed here), then the warm start: no random restart
    np.testing.assert_allclose(starts[0], home)
    np.testing.assert_allclose(starts[1], top)
    monkeypatch.setattr(ik, "_descend", descend)
    counts = _descents(monkeypatch)
    monkeypatch.setattr(ik, "ITERATION_BUDGET", 40)
    hard = Pose(target.pos + np.array([0.0, 0.0, 0.2]), target.quat)
    solve_ik(world, arm, hard, home, seed=0, restarts=8)
    assert 0 < sum(counts) <= 40


def test_a_target_out_of_the_arms_orientations_is_given_up_early(kitchen,
                                                                   monkeypatch) -> None:
    import tamp_mj.ik as ik

    world, arm, home = kitchen
    # the red can's far-side grasp (the gripper pointing back at the robot) 20 cm nearer
    # the robot: the wrist centre within reach, but no posture takes that orientation there
    far_side = cylinder_grasps(world.object_pose("cokecan_2"), CAN_RADIUS, CAN_HEIGHT)[2]
    np.testing.assert_allclose(far_side.matrix()[:, 2], [0.0, -1.0, 0.0], atol=1e-9)
    behind = Pose(far_side.pos + np.array([0.0, -0.2, 0.0]), far_side.quat)
    counts = _descents(monkeypatch)
    assert solve_ik(world, arm, behind, home, seed=0, restarts=8) is None
    assert len(counts) == 1 + ik.PROGRESS_RESTARTS  # q_init, then a few random starts
    monkeypatch.setattr(ik, "HOPELESS", np.inf)
    counts.clear()
    assert solve_ik(world, arm, behind, home, seed=0, restarts=8) is None
    assert len(counts) == 1 + 8  # every restart, for the same answer


def test_a_gripper_in_collision_at_the_target_ends_the_search(kitchen, monkeypatch) -> None:
    import tamp_mj.ik as ik

    world, arm, home = kitchen
    grasp = cylinder_grasps(world.object_pose("cokecan_2"), CAN_RADIUS, CAN_HEIGHT,
                            facing=home[:2])[0]
    # pushed 6 cm on along the approach: the palm inside the can, in every posture
    inside = Pose(grasp.pos + 0.06 * grasp.matrix()[:, 2], grasp.quat)
    q = solve_ik(world, arm, inside, home, seed=0, collision_free=False)
    assert q is not None and "cokecan_2_geom" in str(world.collisions(q))
    counts = _descents(monkeypatch)
    assert solve_ik(world, arm, inside, home, seed=0, restarts=8) is None
    assert counts == []  # the gripper put there alone collides: no descent at all
    monkeypatch.setattr(ik._Kinematics, "gripper_sunk", lambda *args: False)
    assert solve_ik(world, arm, inside, home, seed=0, restarts=8) is None
    stopped = len(counts)
    assert stopped > 0
    monkeypatch.setattr(ik, "_gripper_blocked", lambda *args: False)
    counts.clear()
    assert solve_ik(world, arm, inside, home, seed=0, restarts=8) is None
    assert stopped < len(counts)  # the first solution in collision ended it


def test_the_gripper_moved_alone_collides_as_it_does_on_the_arm(kitchen) -> None:
    import tamp_mj.ik as ik

    world, arm, home = kitchen
    kin = ik._kinematics(world)
    grasps = cylinder_grasps(world.object_pose("cokecan_2"), CAN_RADIUS, CAN_HEIGHT,
                             facing=home[:2])
    inside = Pose(grasps[0].pos + 0.06 * grasps[0].matrix()[:, 2], grasps[0].quat)
    q_in = solve_ik(world, arm, inside, home, seed=0, collision_free=False)
    q_free = next(q for q in (solve_ik(world, arm, g, home, seed=4) for g in grasps)
                  if q is not None)
    assert q_in is not None and not world.is_valid(q_in) and world.is_valid(q_free)
    # from home (another posture) the gripper is moved to each tool pose rigidly
    assert kin.gripper_sunk(world, home, world.tool_pose(q_in), 0.0, 0.0)
    assert not kin.gripper_sunk(world, home, world.tool_pose(q_free), 0.0, 0.0)
    # 6 cm on: deeper than any pose within the IK's tolerances can take it out; 4 cm on:
    # in contact at the target itself, but a pose 5 mm and 0.05 rad off may be clear
    assert kin.gripper_sunk(world, home, inside, 0.005, 0.05)
    shallow = Pose(grasps[0].pos + 0.04 * grasps[0].matrix()[:, 2], grasps[0].quat)
    assert kin.gripper_sunk(world, home, shallow, 0.0, 0.0)
    assert not kin.gripper_sunk(world, home, shallow, 0.005, 0.05)

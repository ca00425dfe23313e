"""World model: names, poses, collision checking against a full contact scan, attach/detach."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from tamp_mj.errors import ModelError, UnknownNameError
from tamp_mj.geometry import Pose
from tamp_mj.paths import KITCHEN_SCENE
from tamp_mj.robot import TIAGO
from tamp_mj.world import World

HOME_ARM = [0.07, 0.0550, -0.0004, -0.0118, 1.6690, -1.4661, 1.3006, 0.0, 0.045, 0.045]
TOP_GRASP = [0.315, 1.3744, 0.9045, -0.3691, 1.1742, 1.3614, -1.1027, 0.0, 0.045, 0.045]
COUNTER_A = [1.2, -1.2, np.pi / 2]
COUNTER_B = [-0.15, 0.30, np.pi]


@pytest.fixture()
def world() -> World:
    return World.load(KITCHEN_SCENE)


def _q(base: list[float], rest: list[float]) -> np.ndarray:
    q = np.zeros(len(TIAGO.joints))
    q[0:3] = base
    q[3:13] = rest
    q[14] = -0.1309
    return q


def test_robot_bookkeeping(world: World) -> None:
    robot = world.robot
    assert robot.joints == TIAGO.joints and robot.name == "tiago"
    assert robot.index("arm_4_joint") == 7
    assert robot.lower[3] == 0 and robot.upper[3] == pytest.approx(0.35)
    assert not robot.limited[2] and robot.limited[4]
    assert "arm_7_link" in robot.links and "cokecan_2" not in robot.links
    assert world.objects == ("cokecan_1", "cokecan_2", "glass_1", "glass_2")
    assert np.allclose(world.config(), _q(COUNTER_A, HOME_ARM), atol=1e-6)  # keyframe home


def test_unknown_names_list_the_valid_ones(world: World) -> None:
    with pytest.raises(UnknownNameError, match="cokecan_2") as info:
        world.object_pose("redcan")
    assert "glass_1" in info.value.valid
    with pytest.raises(UnknownNameError, match="arm_7_link"):
        world.link_pose("gripper")
    with pytest.raises(UnknownNameError, match="arm_3_joint"):
        world.robot.index("elbow")
    with pytest.raises(UnknownNameError):
        world.attach("cokecan_2", link="head_2_link")
    with pytest.raises(ModelError):
        world.set_config(np.zeros(3))


def test_paper_configurations_are_valid(world: World) -> None:
    for base in (COUNTER_A, COUNTER_B):
        for arm in (HOME_ARM, TOP_GRASP):
            q = _q(base, arm)
            assert world.is_valid(q), (base, arm, world.collisions(q))
    tcp = world.tool_pose(_q(COUNTER_A, TOP_GRASP)).pos
    can = world.object_pose("cokecan_2").pos
    assert np.linalg.norm(tcp[:2] - can[:2]) < 0.02


def test_closed_fingers_on_the_can_collide_until_it_is_attached(world: World) -> None:
    q = _q(COUNTER_A, TOP_GRASP)
    q[11:13] = 0.0
    assert not world.is_valid(q)
    pairs = world.collisions(q)
    assert ("cokecan_2_geom", "gripper_left_finger_pad") in pairs or (
        "gripper_left_finger_pad",
        "cokecan_2_geom",
    ) in pairs
    world.set_config(q)
    world.attach("cokecan_2")
    assert world.is_valid(q), world.collisions(q)  # held can on the counter, in the gripper


def _physics_contacts(world: World, data: mujoco.MjData, q: np.ndarray) -> bool:
    """Full mj_forward scan of the physics model; pairs without a robot geom are ignored."""
    m = world.physics_model
    data.qpos[: len(q)] = q
    mujoco.mj_forward(m, data)
    root = m.body("base_link").id
    robot = m.body_rootid[m.geom_bodyid] == root
    return any(robot[c.geom1] or robot[c.geom2] for c in data.contact[: data.ncon])


def test_is_valid_agrees_with_a_full_contact_scan(world: World) -> None:
    rng = np.random.default_rng(7)
    data = mujoco.MjData(world.physics_model)
    mujoco.mj_resetDataKeyframe(world.physics_model, data, 0)
    lo, hi = world.robot.lower, world.robot.upper
    outcomes = []
    for i in range(1000):
        q = rng.uniform(lo, hi)
        base = COUNTER_A if i % 2 else COUNTER_B
        q[0:3] = np.asarray(base) + rng.uniform([-0.4, -0.4, -0.5], [0.4, 0.4, 0.5])
        valid = world.is_valid(q)
        assert valid != _physics_contacts(world, data, q), (q, world.collisions(q))
        outcomes.append(valid)
    assert 0.2 < np.mean(outcomes) < 0.8  # both kinds of state were exercised


@pytest.mark.parametrize("carrying", [False, True])
def test_planning_copy_without_multi_ccd_answers_as_with_it(world: World, carrying: bool) -> None:
    """The planning copy turns multi-CCD off (one contact per convex pair, its deepest):
    the same answers as with it, at contact distance and with clearances."""
    with_it = World.load(KITCHEN_SCENE)
    with_it.model.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
    assert world.model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
    if carrying:
        for w in (world, with_it):
            w.set_config(_q(COUNTER_A, TOP_GRASP))
            w.attach("cokecan_2")
    rng = np.random.default_rng(11)
    lo, hi = world.robot.lower, world.robot.upper
    qs = [rng.uniform(lo, hi) for _ in range(1500)]
    for q in qs:
        q[0:3] = np.asarray(COUNTER_A) + rng.uniform([-0.4, -0.4, -0.5], [0.4, 0.4, 0.5])
    for clearances in ((0.0, 0.0), (0.03, 0.0), (0.05, 0.05)):
        for w in (world, with_it):
            w.set_clearance(*clearances)
        answers = [world.is_valid(q) for q in qs]
        assert answers == [with_it.is_valid(q) for q in qs], clearances
        assert 0.2 < np.mean(answers) < 0.8


class _StateLike:
    """Indexable only, as an OMPL state is: no len, no buffer."""

    def __init__(self, values: np.ndarray) -> None:
        self._values = [float(v) for v in values]

    def __getitem__(self, k: int) -> float:
        return self._values[k]


@pytest.mark.parametrize("carrying", [False, True])
def test_partial_checker_agrees_with_is_valid(world: World, carrying: bool) -> None:
    q_ref = _q(COUNTER_A, TOP_GRASP)
    if carrying:
        world.set_config(q_ref)
        world.attach("cokecan_2")
    lead = list(range(3, 12))  # torso, arm, left finger; the right finger follows it
    right = TIAGO.joints.index("gripper_right_finger_joint")
    valid = world.partial_checker(q_ref, lead, [(right, 0.0, [(8, 1.0)])])
    rng = np.random.default_rng(3)
    lo, hi = world.robot.lower[lead], world.robot.upper[lead]
    outcomes = []
    for _ in range(300):
        x = q_ref[lead] + rng.normal(0.0, 0.4, len(lead))
        x = np.clip(x, lo, hi)
        q = q_ref.copy()
        q[lead] = x
        q[right] = x[8]
        world.is_valid(_q(COUNTER_B, HOME_ARM))  # something else used the planning data
        outcome = valid(_StateLike(x))
        assert outcome == world.is_valid(q)
        outcomes.append(outcome)
    assert 0.1 < np.mean(outcomes) < 0.9


def test_attached_object_follows_collides_and_is_released_where_carried(world: World) -> None:
    q = _q(COUNTER_A, TOP_GRASP)
    world.set_config(q)
    start = world.object_pose("cokecan_2")
    relative = world.attach("cokecan_2")
    assert set(world.attached) == {"cokecan_2"}
    assert world.attached["cokecan_2"].link == "arm_7_link"
    expected = world.link_pose("arm_7_link").inverse() * start
    assert np.allclose(relative.pos, expected.pos) and np.allclose(relative.quat, expected.quat)

    lifted = q.copy()
    lifted[3] += 0.03
    lifted[10] = 0.8  # also turn the wrist: the can turns with it
    world.set_config(lifted)
    carried = world.object_pose("cokecan_2")
    link = world.link_pose("arm_7_link")
    assert np.allclose(carried.pos, (link * relative).pos)
    assert carried.pos[2] == pytest.approx(start.pos[2] + 0.03, abs=0.01)
    assert world.is_valid(lifted)

    sunk = q.copy()
    sunk[3] -= 0.08  # push the held can into the worktop
    assert not world.is_valid(sunk)
    names = {n for pair in world.collisions(sunk) for n in pair}
    assert "cokecan_2_geom" in names and "counter_a_top" in names

    world.detach("cokecan_2")
    assert not world.attached
    released = world.object_pose("cokecan_2")
    assert np.allclose(released.pos, carried.pos) and np.allclose(released.quat, carried.quat)
    world.set_config(q)
    assert np.allclose(world.object_pose("cokecan_2").pos, carried.pos)  # stays put
    with pytest.raises(ModelError):
        world.detach("cokecan_2")


def test_set_object_pose_moves_the_obstacle(world: World) -> None:
    q = _q(COUNTER_A, TOP_GRASP)
    assert world.is_valid(q)
    world.set_object_pose("glass_2", Pose(world.tool_pose(q).pos, [1, 0, 0, 0]))
    assert not world.is_valid(q)


def test_clearance_margin(world: World) -> None:
    q = _q(COUNTER_A, TOP_GRASP)
    assert world.is_valid(q)
    assert not World.load(KITCHEN_SCENE, clearance=0.03).is_valid(q)  # fingers near the can
    assert World.load(KITCHEN_SCENE, clearance=0.03).is_valid(_q([0.3, -0.3, 0.0], HOME_ARM))
    with pytest.raises(ModelError):
        world.set_clearance(-0.01)


#: Arm stretched out over open floor (base facing -y): nothing within 5 cm of the robot.
OPEN_FLOOR = [0.3, -0.3, -np.pi / 2]


def _distance(world: World, geom1: str, geom2: str) -> float:
    m, d = world.physics_model, mujoco.MjData(world.physics_model)
    d.qpos[world.robot.qpos_adr] = world.config()
    adr = int(m.jnt_qposadr[m.joint("glass_2_joint").id])
    pose = world.object_pose("glass_2")
    d.qpos[adr:adr + 7] = [*pose.pos, *pose.quat]
    mujoco.mj_kinematics(m, d)
    return mujoco.mj_geomDistance(m, d, m.geom(geom1).id, m.geom(geom2).id, 1.0, None)


def test_clearance_holds_for_bodies_with_several_geoms(world: World) -> None:
    """A glass (foot, stem, bowl) 1 cm from a finger: MuJoCo prunes multi-geom bodies with
    bounding volumes whose margin is cached at compile time; the clearance must reach them."""
    q = _q(OPEN_FLOOR, TOP_GRASP)
    world.set_config(q)
    m = world.physics_model
    data = mujoco.MjData(m)
    data.qpos[world.robot.qpos_adr] = q
    mujoco.mj_kinematics(m, data)
    x, y, z = data.geom_xpos[m.geom("gripper_left_finger_pad").id]  # the finger on the -x side
    glass = Pose(np.array([x - 0.062, y, z - 0.191]), np.array([1.0, 0.0, 0.0, 0.0]))
    world.set_object_pose("glass_2", glass)
    assert _distance(world, "gripper_left_finger_pad", "glass_2_bowl") == pytest.approx(
        0.01, abs=0.001)
    assert world.is_valid(q)
    with world.keeping(0.02):
        assert world.clearance == 0.02
        assert not world.is_valid(q)
        assert ("glass_2_bowl", "gripper_left_finger_pad") in world.collisions(q)
    assert world.clearance == 0.0 and world.is_valid(q)  # restored
    world.set_clearance(0.005)
    assert world.is_valid(q)
    loaded = World.load(KITCHEN_SCENE, clearance=0.02)  # the same when given at load time
    loaded.set_object_pose("glass_2", glass)
    assert not loaded.is_valid(q)


def _closest_surrounding(world: World, data: mujoco.MjData, q: np.ndarray,
                         reach: float) -> float:
    """Smallest distance (capped at ``reach``) between a robot geom and a geom it may collide
    with outside the robot, every such pair measured (physics model, as authored)."""
    m = world.physics_model
    data.qpos[world.robot.qpos_adr] = q
    mujoco.mj_kinematics(m, data)
    root = m.body("base_link").id
    collides = (m.geom_contype | m.geom_conaffinity) > 0
    robot = (m.body_rootid[m.geom_bodyid] == root) & collides
    others = np.flatnonzero(~robot & collides)
    best = reach
    for g in np.flatnonzero(robot):
        pairs = others[((m.geom_contype[g] & m.geom_conaffinity[others])
                        | (m.geom_contype[others] & m.geom_conaffinity[g])) > 0]
        gap = np.linalg.norm(data.geom_xpos[pairs] - data.geom_xpos[g], axis=1)
        near = pairs[(m.geom_rbound[pairs] == 0)  # planes
                     | (gap - m.geom_rbound[pairs] - m.geom_rbound[g] < reach)]
        for other in near:
            best = min(best, mujoco.mj_geomDistance(m, data, int(g), int(other), reach, None))
    return best


def test_clearance_agrees_with_measured_distances() -> None:
    """At clearance c, is_valid is: no contact (full scan) and every robot geom at least c
    from everything it may collide with outside the robot (measured pair by pair)."""
    clearance = 0.02
    world = World.load(KITCHEN_SCENE, clearance=clearance)
    rng = np.random.default_rng(11)
    data = mujoco.MjData(world.physics_model)
    mujoco.mj_resetDataKeyframe(world.physics_model, data, 0)
    outcomes = []
    for i in range(600):
        q = rng.uniform(world.robot.lower, world.robot.upper)
        base = COUNTER_A if i % 2 else COUNTER_B
        q[0:3] = np.asarray(base) + rng.uniform([-0.3, -0.3, -0.5], [0.3, 0.3, 0.5])
        if _physics_contacts(world, data, q):
            continue
        expected = _closest_surrounding(world, data, q, 2 * clearance) >= clearance
        assert world.is_valid(q) == expected, (q, world.collisions(q))
        outcomes.append(expected)
    # both kinds: clear configurations, and ones closer than c to something but not touching
    assert outcomes.count(True) >= 10 and outcomes.count(False) >= 5


def test_carried_clearance_keeps_the_held_object_off_the_scene(world: World) -> None:
    q = _q(COUNTER_A, TOP_GRASP)
    world.set_config(q)
    world.attach("cokecan_2")
    assert world.is_valid(q)  # resting on the counter
    lifted = q.copy()
    lifted[3] += 0.03  # torso up: the can 3 cm above the worktop
    with world.keeping(0.0, carried_clearance=0.01):
        assert world.carried_clearance == 0.01
        assert not world.is_valid(q)  # on its support: closer than 1 cm
        assert ("cokecan_2_geom", "counter_a_top") in world.collisions(q)
        assert world.is_valid(lifted)
    with world.keeping(0.0, carried_clearance=0.05):
        assert not world.is_valid(lifted)
    assert world.is_valid(q)
    # a resting glass 1.5 cm behind the lifted can (seen from the robot)
    world.set_config(lifted)
    held = world.object_pose("cokecan_2")
    radius = float(world.physics_model.geom("cokecan_2_geom").size[0])
    glass_y = held.pos[1] + radius + 0.046 + 0.015  # the glass bowl's radius is 4.6 cm
    world.set_object_pose("glass_2", Pose(np.array([held.pos[0], glass_y, 0.902]),
                                          np.array([1.0, 0.0, 0.0, 0.0])))
    assert world.is_valid(lifted)
    with world.keeping(0.0, carried_clearance=0.01):
        assert world.is_valid(lifted)
    with world.keeping(0.0, carried_clearance=0.02):
        assert not world.is_valid(lifted)
        assert any("glass_2" in " ".join(pair) for pair in world.collisions(lifted))


def test_load_errors(tmp_path) -> None:
    with pytest.raises(ModelError):
        World.load(tmp_path / "missing.xml")
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><geom type='sphere' size='0.1'/></worldbody></mujoco>")
    with pytest.raises(ModelError, match="base_x"):
        World.load(bad)


def _arm_samples(world: World, n: int, seed: int) -> np.ndarray:
    """Random torso + arm configurations around the home one (base where it is)."""
    rng = np.random.default_rng(seed)
    qs = np.tile(world.config(), (n, 1))
    qs[:, 3:11] = rng.uniform(world.robot.lower[3:11], world.robot.upper[3:11], (n, 8))
    return qs


def test_reach_bounds_every_moving_part_and_refuses_the_base(world) -> None:
    from tamp_mj.controls import shipped_control_set

    arm = shipped_control_set("tiago_torso_arm_gripper", world.robot)
    base = shipped_control_set("tiago_base", world.robot)
    home = world.config()
    bounds = world.reach(list(arm.joint_indices), home)
    assert bounds is not None and 0 < bounds.tool <= bounds.radius
    assert np.linalg.norm(bounds.end - bounds.start) == pytest.approx(0.35)  # the torso lift
    body = world.model.body("arm_7_link").id
    for q in _arm_samples(world, 300, seed=1):
        assert bounds.distance(world.tool_pose(q).pos) <= bounds.tool + 1e-9
        world.set_config(q)
        assert bounds.distance(world.data.xpos[body]) <= bounds.radius + 1e-9
        assert not bounds.moving[world.model.body("base_link").id]
    assert world.reach(list(base.joint_indices), home) is None  # x, y and yaw together


def test_focused_checks_answer_as_the_full_ones_and_restore_the_bits(world) -> None:
    from tamp_mj.controls import shipped_control_set

    arm = shipped_control_set("tiago_torso_arm_gripper", world.robot)
    home = world.config()
    assert world.is_valid(home)
    world.set_config(home)
    world.attach("cokecan_2")  # the ghost moves with the gripper: never switched off
    try:
        bits = world.model.geom_contype.copy(), world.model.body_conaffinity.copy()
        qs = _arm_samples(world, 1500, seed=2)
        for clearance in (0.0, 0.02):
            with world.keeping(clearance, clearance):
                full = [world.is_valid(q) for q in qs]
                with world.focused(list(arm.joint_indices), home) as on:
                    assert on
                    assert np.sum(world.model.geom_contype == 0) > np.sum(bits[0] == 0)
                    focused = [world.is_valid(q) for q in qs]
                assert focused == full
                assert 0.2 < np.mean(full) < 0.9  # both answers are common among the samples
        assert np.array_equal(world.model.geom_contype, bits[0])
        assert np.array_equal(world.model.body_conaffinity, bits[1])
    finally:
        world.detach("cokecan_2")


def test_object_gap_tells_free_supported_and_colliding_poses(world) -> None:
    can = world.object_pose("cokecan_2")  # standing on counter A
    up = np.array([0.0, 0.0, 1.0])
    assert abs(world.object_gap("cokecan_2", can)) < 0.003
    assert world.object_gap("cokecan_2", Pose(can.pos + 0.005 * up, can.quat)) == (
        pytest.approx(0.005, abs=0.003))
    assert world.object_gap("cokecan_2", Pose(can.pos + 0.3 * up, can.quat), limit=0.1) == 0.1
    assert world.object_gap("cokecan_2", Pose(can.pos - 0.03 * up, can.quat)) < -0.02
    after = world.object_pose("cokecan_2")  # the world is left as it was
    assert np.array_equal(after.pos, can.pos) and np.array_equal(after.quat, can.quat)


def test_focused_partial_checks_agree_with_a_plain_full_scene_scan(world) -> None:
    """What every motion query runs (a partial checker inside ``focused``) against plain
    MuJoCo on the unmodified physics model: the same answer on every random state, so
    no false "valid" and no false "invalid"."""
    from tamp_mj.controls import shipped_control_set

    arm = shipped_control_set("tiago_torso_arm_gripper", world.robot)
    home = world.config()
    lead = list(range(3, 12))  # torso, arm, left finger; the right finger follows it
    right = TIAGO.joints.index("gripper_right_finger_joint")
    data = mujoco.MjData(world.physics_model)
    mujoco.mj_resetDataKeyframe(world.physics_model, data, 0)
    rng = np.random.default_rng(11)
    lo, hi = world.robot.lower[lead], world.robot.upper[lead]
    outcomes = []
    with world.focused(list(arm.joint_indices), home) as on:
        assert on
        valid = world.partial_checker(home, lead, [(right, 0.0, [(8, 1.0)])])
        for _ in range(1500):
            x = rng.uniform(lo, hi)
            q = home.copy()
            q[lead], q[right] = x, x[8]
            outcome = valid(_StateLike(x))
            assert outcome != _physics_contacts(world, data, q), (q, world.collisions(q))
            outcomes.append(outcome)
    assert 0.2 < np.mean(outcomes) < 0.9  # both answers are common among the samples


def test_focus_follows_the_objects_it_was_computed_for(world) -> None:
    """The focused bits are kept per state: an object moved into the arm's reach after a
    focus was computed without it is checked in the next focus."""
    from tamp_mj.controls import shipped_control_set

    joints = list(shipped_control_set("tiago_torso_arm_gripper", world.robot).joint_indices)
    home = world.config()
    qs = _arm_samples(world, 1500, seed=4)
    near = world.object_pose("cokecan_2")
    answers = []
    for pose in (Pose(np.array([-3.0, 3.0, 0.95]), near.quat), near):  # far away, then back
        world.set_object_pose("cokecan_2", pose)
        full = [world.is_valid(q) for q in qs]
        with world.focused(joints, home):
            assert [world.is_valid(q) for q in qs] == full
        answers.append(full)
    assert answers[0] != answers[1]  # the can is in the way of some samples


def test_near_resting_object_sees_the_can_between_the_fingers_not_the_counter(world) -> None:
    top = _q(COUNTER_A, TOP_GRASP)
    assert world.near_resting_object(top, 0.05)  # the can between the fingers
    assert not world.near_resting_object(_q(COUNTER_A, HOME_ARM), 0.05)
    world.set_config(top)
    world.attach("cokecan_2")  # now carried: the counter under it is no resting object
    with world.keeping(0.05, 0.05):
        assert not world.is_valid(top)
    assert not world.near_resting_object(top, 0.05)
    assert (world.clearance, world.carried_clearance) == (0.0, 0.0)  # restored


# Body pairs tiago.xml excludes because they can never touch within the joint ranges:
# (body, body, grid step: how far (m) a point moves between neighbours, least distance
# the proof must leave (m)).
NEVER_TOUCHING = [
    ("arm_1_link", "head_1_link", 0.02, 0.03),
    ("arm_1_link", "head_2_link", 0.02, 0.03),
    ("base_link", "arm_2_link", 0.015, 0.005),
    ("arm_3_link", "arm_5_link", 0.02, 0.01),
    ("arm_5_link", "arm_7_link", 0.01, 0.005),
]


@pytest.mark.parametrize(("first", "second", "step", "least"), NEVER_TOUCHING)
def test_excluded_body_pairs_never_touch(world: World, first: str, second: str, step: float,
                                         least: float) -> None:
    """tiago.xml excludes these body pairs, which collision checks would otherwise test in
    most arm configurations (they sit inside each other's bounding spheres): a proof that
    they cannot touch. Their relative pose depends only on the joints on the tree path
    between them; on a grid over those joints' ranges no point moves farther than
    sum(r_j * h_j / 2) from where the nearest grid point has it (r_j: how far the moving
    geoms reach from hinge j, 1 for a slide), so the smallest grid distance minus that
    bound is a lower bound over the whole ranges."""
    m = world.physics_model
    a, b = m.body(first).id, m.body(second).id
    excluded = {(int(s) >> 16, int(s) & 0xFFFF) for s in m.exclude_signature}
    assert tuple(sorted((a, b))) in excluded
    common = _common_ancestor(m, a, b)
    chains = [_chain(m, common, a), _chain(m, common, b)]
    slide, hinge = int(mujoco.mjtJoint.mjJNT_SLIDE), int(mujoco.mjtJoint.mjJNT_HINGE)
    for chain in chains:  # a slide below a hinge would change the hinge's reach
        kinds = [int(m.jnt_type[j]) for j in chain]
        assert set(kinds) <= {slide, hinge}
        assert kinds == sorted(kinds, key=lambda k: k != slide)
    data = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, data, 0)
    mujoco.mj_kinematics(m, data)
    geoms = [[g for g in range(m.ngeom) if m.geom_bodyid[g] == body
              and (m.geom_contype[g] or m.geom_conaffinity[g])] for body in (a, b)]
    assert geoms[0] and geoms[1]

    def reach(geoms: list[int], chain: list[int]) -> list[float]:
        # per joint of the chain (top down): 1 for a slide; for a hinge, the farthest geom
        # point from its anchor, through the anchors below it (fixed within each link)
        anchors = [data.xanchor[j] for j in chain]
        out = []
        for i, j in enumerate(chain):
            via = sum(float(np.linalg.norm(anchors[k + 1] - anchors[k]))
                      for k in range(i, len(chain) - 1))
            out.append(1.0 if int(m.jnt_type[j]) == slide else max(
                via + float(np.linalg.norm(data.geom_xpos[g] - anchors[-1]))
                + float(m.geom_rbound[g]) for g in geoms))
        return out

    joints = chains[0] + chains[1]
    radius = reach(geoms[0], chains[0]) + reach(geoms[1], chains[1])
    # spacing step / r_j: no point moves more than step from one grid point to the next
    grids = [np.linspace(lo, hi, int(np.ceil((hi - lo) * r / step)) + 1)
             for (lo, hi), r in zip(m.jnt_range[joints], radius, strict=True)]
    slack = sum(r * (g[1] - g[0]) / 2 for r, g in zip(radius, grids, strict=True))
    pairs = [(g, h, float(m.geom_rbound[g] + m.geom_rbound[h]))
             for g in geoms[0] for h in geoms[1]]
    adr = m.jnt_qposadr[joints]
    closest = np.inf
    for values in itertools.product(*grids):
        data.qpos[adr] = values
        mujoco.mj_kinematics(m, data)
        for g, h, bound in pairs:
            # the bounding spheres' gap is a lower bound: exact distances only near
            apart = float(np.linalg.norm(data.geom_xpos[g] - data.geom_xpos[h])) - bound
            closest = min(closest, apart if apart > least + slack
                          else mujoco.mj_geomDistance(m, data, g, h, 1.0, None))
    assert closest - slack > least, (closest, slack)  # as tiago.xml says


def _chain(m: mujoco.MjModel, ancestor: int, body: int) -> list[int]:
    """Joints of the bodies on the tree path from ``ancestor`` (its own joints excluded)
    down to ``body``, top down."""
    bodies = []
    while body != ancestor:
        bodies.append(body)
        body = int(m.body_parentid[body])
    return [j for body in reversed(bodies)
            for j in range(m.body_jntadr[body], m.body_jntadr[body] + m.body_jntnum[body])]


def _common_ancestor(m: mujoco.MjModel, a: int, b: int) -> int:
    above_a = [a]
    while above_a[-1]:
        above_a.append(int(m.body_parentid[above_a[-1]]))
    while b not in above_a:
        b = int(m.body_parentid[b])
    return b

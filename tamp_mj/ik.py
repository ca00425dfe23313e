"""Inverse kinematics for the tool site and grasp poses around cylinders.

:func:`solve_ik` is damped least squares on ``mj_jacSite`` over the planning dimensions of a
control set (the same dimensions :mod:`tamp_mj.motion` plans in; coupled fingers follow
their lead joint), on a private ``MjData`` of the world's planning model, so the world's
own state is never touched. Joint limits are enforced by clamping every step, and a joint
at a limit that a step would push beyond it sits that step out (the others then make the
whole step instead of crawling along the limit). The first attempt starts at ``q_init``,
then at the caller's warm starts (solutions for nearby targets; a solution from any of
these is returned as is: the least motion), the others at seeded uniform samples within the
limits, and of the first few of those that succeed the one nearest ``q_init`` is returned.
Cheap rejection first, each a bound that holds for every tool pose within the tolerances
of the target, so no target IK could solve is refused: no descent at all for a target
farther from the arm's pivot than the arm reaches (:meth:`World.reach`), for one whose
wrist centre (fixed by the tool pose: the point where the wrist's axes meet) is out of the
shoulder's reach (:class:`~tamp_mj.world_reach.ArmReach`: this is what rules out most
grasps from the wrong side), and for one that puts the gripper (or what it carries) deep
in the scene (:meth:`_Kinematics.gripper_sunk`: the gripper is rigid below the grasping
link, so it is there in every posture). All the descents of one call share
``ITERATION_BUDGET`` iterations. A target is also given up early when the gripper collides
with the scene at a solution, and when no descent of the first few got anywhere near it
(``HOPELESS``: an orientation the arm cannot take there).

Tool frame (the robot's tool site): z = approach direction, y = closing axis.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from tamp_mj.errors import TampError
from tamp_mj.geometry import Pose, wrap_angles
from tamp_mj.robot import TIAGO
from tamp_mj.seeding import check_seed
from tamp_mj.world_reach import ArmReach, arm_reach

if TYPE_CHECKING:
    from tamp_mj.controls import ControlSet
    from tamp_mj.motion.chart import JointChart
    from tamp_mj.world import World

TOP_GRASP_DEPTH = 0.04  # m, tool site below the top of the object in top grasps
TOP_GRASP_TILT = 0.2  # rad, top-grasp approach tilted away from the robot
_DAMPING = 0.05
_MAX_STEP = 0.2  # rad or m per iteration
_ITERATIONS = 150
_CANDIDATES = 3  # random-start solutions compared before choosing one
_PATIENCE = 15  # iterations without a 1 % improvement before a start is abandoned
#: Iterations of all the descents of one :func:`solve_ik` together: a target that is out
#: of reach (or only reached in collision) costs a bounded time.
ITERATION_BUDGET = 600
#: A target is given up when none of the descents from q_init, the warm starts and the
#: first PROGRESS_RESTARTS random starts came within HOPELESS times the tolerance (the
#: worse of position and orientation): of the shipped instances' reachable grasp targets
#: one came within 11 that way, the others within 3.5; the box's grasps from its far side
#: stay above 40.
HOPELESS = 20.0
PROGRESS_RESTARTS = 3
_DAMPED = _DAMPING**2 * np.eye(6)


class IkError(TampError, ValueError):
    """An IK query asked with arguments that cannot make sense."""


def _rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Rotation vector (world frame) turning ``current`` into ``target`` (quats w x y z)."""
    import mujoco

    inverse, dq = np.empty(4), np.empty(4)
    mujoco.mju_negQuat(inverse, current)
    mujoco.mju_mulQuat(dq, target, inverse)
    if dq[0] < 0:
        dq = -dq
    s = math.sqrt(float(dq[1:] @ dq[1:]))
    if s < 1e-12:
        return np.zeros(3)
    return (2.0 * math.atan2(s, float(dq[0])) / s) * dq[1:]


def _solve_spd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a`` x = ``b`` for a small symmetric positive definite ``a`` (overwritten), by
    MuJoCo's Cholesky: numpy's general solver costs more in its checks than in the
    solve."""
    import mujoco

    mujoco.mju_cholFactor(a, 0.0)
    x = np.empty(len(b))
    mujoco.mju_cholSolve(x, a, b)
    return x


class _Kinematics:
    """Forward kinematics and the tool Jacobian on a private MjData (one per world, kept:
    allocating an MjData of the kitchen costs more than a short solve), and the collision
    labels of the gripper and of the whole robot."""

    def __init__(self, world: World) -> None:
        import mujoco

        from tamp_mj.world_build import geom_label, in_subtree

        self._mj = mujoco
        m = self.model = world.model
        self.data = mujoco.MjData(self.model)
        self.qpos_adr = world.robot.qpos_adr
        self.dof_adr = self.model.jnt_dofadr[world.robot.joint_ids]
        self.joint_ids = world.robot.joint_ids
        self.site_name = world.robot.spec.tool_site
        self.site = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, self.site_name)
        self._arms: dict[tuple[int, ...], ArmReach | None] = {}
        self._jac = np.zeros((6, self.model.nv))  # rows: position, then rotation

        def labels(link: str) -> frozenset[str]:
            top = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, link)
            return frozenset(geom_label(m, {}, g) for g in range(m.ngeom)
                             if in_subtree(m, int(m.geom_bodyid[g]), top))

        # below the grasping link nothing moves with the arm's joints: the gripper is
        # where the tool target puts it, whatever the posture
        self.gripper = labels(world.robot.spec.grasp_link)
        self.robot = labels(world.robot.spec.root)
        link = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, world.robot.spec.grasp_link)
        root = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, world.robot.spec.root)
        self.hand_bodies = np.array([b for b in range(m.nbody) if in_subtree(m, b, link)])
        self.hand_geoms = np.isin(m.geom_bodyid, self.hand_bodies)
        self.robot_geoms = np.array([in_subtree(m, int(b), root) for b in m.geom_bodyid])

    def tool(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.data.qpos[self.qpos_adr] = q
        self._mj.mj_kinematics(self.model, self.data)
        self._mj.mj_comPos(self.model, self.data)
        quat = np.empty(4)
        self._mj.mju_mat2Quat(quat, self.data.site_xmat[self.site])
        return self.data.site_xpos[self.site].copy(), quat

    def arm(self, moved: Sequence[int]) -> ArmReach | None:
        """The :class:`ArmReach` of the arm that the robot joints ``moved`` (indices into
        q) form (cached per set of joints: it holds in any posture)."""
        key = tuple(moved)
        if key not in self._arms:
            joints = {int(self.joint_ids[i]) for i in key}
            self._arms[key] = arm_reach(self.data, joints, self.site_name)
        return self._arms[key]

    def wrist_gap(self, moved: Sequence[int], target: Pose) -> float:
        """How far (m) the wrist centre of a tool at ``target`` is out of reach of the arm
        ``moved`` forms, at least (-inf when unknown), the base where the last
        configuration passed to :meth:`tool` puts it."""
        arm = self.arm(moved)
        if arm is None:
            return -math.inf
        rot = self.data.xmat[arm.base].reshape(3, 3)
        centre = target.pos + target.matrix() @ arm.centre_in_tool - self.data.xpos[arm.base]
        return arm.gap(rot.T @ centre)

    def wrist_lever(self, moved: Sequence[int]) -> float:
        """Distance (m) from the tool site to the wrist centre (0 when unknown): how far an
        orientation error of 1 rad moves that centre at most."""
        arm = self.arm(moved)
        return 0.0 if arm is None else float(np.linalg.norm(arm.centre_in_tool))

    def gripper_sunk(self, world: World, q: np.ndarray, target: Pose, position_tol: float,
                     orientation_tol: float) -> bool:
        """Whether the gripper, or what it carries, with the tool site at ``target`` (the
        fingers as in ``q``) sinks into the robot's surroundings (the world's state) deeper
        than any tool pose within the tolerances can take it out: then it collides at every
        solution. A geom whose farthest point is r from the tool site moves by at most
        ``position_tol + orientation_tol * r`` between the two poses, and the depth of a
        contact changes by no more than the geom moves.

        The gripper is moved there rigidly, without the arm: its bodies and geoms are
        placed by the tool's displacement after the kinematics of ``q``, then MuJoCo's
        collision of the planning model (the world's bits and ghosts) runs."""
        mj, m, d = self._mj, self.model, self.data
        d.qpos[:] = world.data.qpos
        d.qpos[self.qpos_adr] = q
        mj.mj_kinematics(m, d)
        turn = target.matrix() @ d.site_xmat[self.site].reshape(3, 3).T
        shift = target.pos - turn @ d.site_xpos[self.site]
        hand = self.hand_bodies
        for pos, mat in ((d.xpos, d.xmat), (d.xipos, d.ximat)):
            pos[hand] = pos[hand] @ turn.T + shift
            mat[hand] = (turn @ mat[hand].reshape(-1, 3, 3)).reshape(-1, 9)
        for b in hand:
            mj.mju_mat2Quat(d.xquat[b], d.xmat[b])
        geoms = self.hand_geoms
        d.geom_xpos[geoms] = d.geom_xpos[geoms] @ turn.T + shift
        d.geom_xmat[geoms] = (turn @ d.geom_xmat[geoms].reshape(-1, 3, 3)).reshape(-1, 9)
        mj.mj_collision(m, d)
        if not d.ncon:
            return False
        pairs = d.contact.geom[:d.ncon]
        held = np.isin(m.geom_bodyid, [m.body(name).id for name in world.attached])
        other = self.robot_geoms | held
        ours = np.where(self.hand_geoms[pairs[:, 0]] & ~other[pairs[:, 1]], pairs[:, 0],
                        np.where(self.hand_geoms[pairs[:, 1]] & ~other[pairs[:, 0]],
                                 pairs[:, 1], -1))
        sunk = ours >= 0
        if not sunk.any():
            return False
        g = ours[sunk]
        lever = np.linalg.norm(d.geom_xpos[g] - target.pos, axis=1) + m.geom_rbound[g]
        depth = -d.contact.dist[:d.ncon][sunk]
        return bool(np.any(depth > position_tol + orientation_tol * lever))

    def jacobian(self) -> np.ndarray:
        """(6, 15) d[pos; rot] / dq at the last configuration passed to :meth:`tool`."""
        self._mj.mj_jacSite(self.model, self.data, self._jac[:3], self._jac[3:], self.site)
        return self._jac[:, self.dof_adr]


_KINEMATICS: weakref.WeakKeyDictionary[World, _Kinematics] = weakref.WeakKeyDictionary()


def _kinematics(world: World) -> _Kinematics:
    kin = _KINEMATICS.get(world)
    if kin is None or kin.model is not world.model:
        kin = _KINEMATICS[world] = _Kinematics(world)
    return kin


def solve_ik(
    world: World,
    control_set: ControlSet,
    target: Pose,
    q_init: np.ndarray,
    *,
    seed: int = 0,
    restarts: int = 8,
    collision_free: bool = True,
    position_tol: float = 0.005,
    orientation_tol: float = 0.05,
    starts: Sequence[np.ndarray] = (),
) -> np.ndarray | None:
    """Configuration (15,) putting the tool site at ``target``, or None when none is found.

    Only the control set's joints move; the rest stay as in ``q_init``. With
    ``collision_free`` a solution must also pass ``world.is_valid`` (attached objects count).
    ``starts``: further configurations to descend from, after ``q_init`` and before the
    random ``restarts`` (solutions for nearby targets); their joints outside the control
    set are ignored. A target beyond the arm's reach is refused before any descent, and
    so, when more than one descent may be made, is one whose wrist centre is out of reach
    or that sinks the gripper into the scene; all descents together stop after
    ``ITERATION_BUDGET`` iterations.
    """
    from tamp_mj.motion.chart import joint_chart, moved_joints

    if not isinstance(target, Pose):
        raise IkError(f"target must be a Pose, got {type(target).__name__}")
    q_init = np.array(q_init, dtype=float)
    if q_init.shape != (world.robot.dof,) or not np.all(np.isfinite(q_init)):
        raise IkError(f"q_init must be {world.robot.dof} finite joint values, got shape "
                      f"{q_init.shape}")
    if not (isinstance(restarts, int) and restarts >= 0):
        raise IkError(f"restarts must be an integer >= 0, got {restarts!r}")
    chart = joint_chart(world, control_set, q_init)
    kin = _kinematics(world)
    moved = moved_joints(chart)
    if not _within_reach(world, moved, q_init, target.pos, position_tol):
        return None
    rng = np.random.default_rng(check_seed(seed))
    x0 = _bounded(chart, chart.from_q(q_init))
    kin.tool(chart.to_q(x0))
    # Dimensions that cannot move the tool (the fingers) keep their q_init values.
    active = np.any(np.abs(kin.jacobian() @ chart.mix) > 1e-9, axis=0)
    if restarts or starts:  # a single descent from q_init costs less than these checks
        lever = kin.wrist_lever(moved)
        if kin.wrist_gap(moved, target) > position_tol + orientation_tol * lever:
            return None  # no solution within the tolerances: the wrist is out of reach
        if collision_free and kin.gripper_sunk(world, chart.to_q(x0), target, position_tol,
                                               orientation_tol):
            return None  # the gripper is in something at every solution
    tol = np.array([position_tol, orientation_tol])
    warm = [x0] + [_bounded(chart, chart.from_q(np.asarray(q, dtype=float))) for q in starts]
    found: list[np.ndarray] = []
    budget = [ITERATION_BUDGET]
    nearest = np.inf  # the best score of any descent so far
    for attempt in range(len(warm) + restarts):
        if budget[0] <= 0:
            break
        if attempt == len(warm) + PROGRESS_RESTARTS and nearest > HOPELESS:
            break  # nothing came near it: an orientation the arm does not take there
        if attempt < len(warm):
            x = warm[attempt].copy()
        else:
            x = x0.copy()
            x[active] = rng.uniform(chart.lower[active], chart.upper[active])
        x, score = _descend(kin, chart, target, x, tol, budget)
        nearest = min(nearest, score)
        if x is None:
            continue
        q = chart.to_q(x)
        if collision_free and not world.is_valid(q):
            if _gripper_blocked(world, kin, q):
                return None  # so it is in every solution
            continue
        if attempt < len(warm):
            return q  # reached from q_init or a nearby solution: the least motion
        found.append(q)
        if len(found) == _CANDIDATES:
            break
    if not found:
        return None
    # Of a few random-start solutions, the one nearest q_init: random starts land in
    # odd postures (pinned at limits, elbow in a pocket) that planners connect poorly.
    return min(found, key=lambda q: float(np.sum(np.abs(q - q_init))))


def _within_reach(world: World, joints: list[int], q: np.ndarray, point: np.ndarray,
                  tol: float) -> bool:
    """Whether the tool site can get within ``tol`` of ``point`` moving ``joints`` from
    ``q`` (:meth:`World.reach`; a world without it, or no bound: maybe)."""
    reach = getattr(world, "reach", None)
    bounds = reach(joints, q) if reach is not None else None
    if bounds is None or bounds.tool < 0:
        return True
    return float(bounds.distance(point)) <= bounds.tool + tol


def _gripper_blocked(world: World, kin: _Kinematics, q: np.ndarray) -> bool:
    """Whether the gripper, or what it carries, collides with the robot's surroundings at
    ``q`` (a solution: the gripper is where the target puts it in every posture)."""
    held = frozenset(world.attached)
    hand, robot = kin.gripper | held, kin.robot | held
    return any((a in hand and b not in robot) or (b in hand and a not in robot)
               for a, b in world.collisions(q))


def _descend(
    kin: _Kinematics,
    chart: JointChart,
    target: Pose,
    x: np.ndarray,
    tol: np.ndarray,
    budget: list[int],
) -> tuple[np.ndarray | None, float]:
    """Damped least squares from ``x``: the point reached when within ``tol``, else None,
    and the best score on the way (the worse of the position and orientation errors, in
    tolerances).

    It polishes to a tenth of the tolerance when it can, and gives up early on a start
    that stops improving (a local minimum or a joint limit). Each iteration is taken off
    ``budget[0]`` (shared by all the descents of one solve); none is made without.
    """
    best, since_best, reached = np.inf, 0, None
    goal, turn = target.pos, np.asarray(target.quat, dtype=float)
    tol_pos, tol_rot = float(tol[0]), float(tol[1])
    err = np.empty(6)  # position, then rotation error
    for _ in range(min(_ITERATIONS, budget[0])):
        budget[0] -= 1
        pos, quat = kin.tool(chart.to_q(x))
        np.subtract(goal, pos, out=err[:3])
        err[3:] = _rotation_error(turn, quat)
        score = max(math.sqrt(float(err[:3] @ err[:3])) / tol_pos,
                    math.sqrt(float(err[3:] @ err[3:])) / tol_rot)
        if score <= 1.0:
            reached = x.copy()
            if score <= 0.1:
                break
        if score < 0.99 * best:
            best, since_best = score, 0
        else:
            since_best += 1
            if since_best > _PATIENCE:
                break
        dx = _step(kin.jacobian() @ chart.mix, err, chart, x)
        x = _bounded(chart, x + dx)
    return reached, best


def _step(jac: np.ndarray, err: np.ndarray, chart: JointChart, x: np.ndarray) -> np.ndarray:
    """One damped least-squares step, at most _MAX_STEP per dimension. Dimensions at a
    limit that the step would push beyond it are left out and the step is solved again
    without them: clamped afterwards, they would eat most of every step (the descent then
    crawls along the limit)."""
    dx = jac.T @ _solve_spd(jac @ jac.T + _DAMPED, err)
    blocked = ((x <= chart.lower) & (dx < 0)) | ((x >= chart.upper) & (dx > 0))
    if chart.wrapped.any():
        blocked &= ~chart.wrapped
    if blocked.any():
        jac = np.where(blocked, 0.0, jac)
        dx = jac.T @ _solve_spd(jac @ jac.T + _DAMPED, err)
    biggest = float(np.abs(dx).max())
    if biggest > _MAX_STEP:
        dx *= _MAX_STEP / biggest
    return dx


def _bounded(chart: JointChart, x: np.ndarray) -> np.ndarray:
    """Limited joints clamped to their range, wrapped ones (base yaw) wrapped."""
    clamped = np.minimum(np.maximum(x, chart.lower), chart.upper)
    if not chart.wrapped.any():
        return clamped  # the arm's charts: no numpy select per iteration
    return np.where(chart.wrapped, wrap_angles(x), clamped)


def cylinder_grasps(
    object_pose: Pose,
    radius: float,
    height: float,
    *,
    n_lateral: int = 8,
    top: bool = True,
    n_top: int = 4,
    facing: Sequence[float] | None = None,
    top_depth: float = TOP_GRASP_DEPTH,
    top_tilt: float = TOP_GRASP_TILT,
    max_opening: float = TIAGO.gripper_max_opening,
) -> list[Pose]:
    """Tool-site target poses for grasping a cylinder (bottom centre ``object_pose``, z = axis).

    Lateral grasps put the tool at mid-height on the axis, approaching horizontally from
    ``n_lateral`` directions, closing axis horizontal (tool x along the cylinder axis).
    Top grasps approach along -axis with the tool ``top_depth`` below the top (so the
    fingertips stay clear of the support and the palm clear of the top), ``n_top`` closing
    directions over half a turn (the gripper is symmetric); with ``facing`` the approach is
    tilted by ``top_tilt`` away from the robot, as the paper's kitchen top grasp is (a
    vertical one is out of TIAGo's reach from a counter's edge).
    Order with ``facing`` (robot base, world xy): lateral grasps approaching within 90 deg
    of the robot-to-object direction (nearest first), then top grasps, then the other
    lateral ones. Without it: lateral grasps by angle, then top grasps. [] when the
    cylinder is wider than the open gripper (``max_opening``, m).
    """
    if 2.0 * radius >= max_opening:
        return []
    rot = object_pose.matrix()
    u, v, axis = rot[:, 0], rot[:, 1], rot[:, 2]
    middle = object_pose.transform_point([0.0, 0.0, 0.5 * height])
    toward = None
    if facing is not None:
        toward = middle[:2] - np.asarray(facing, dtype=float)[:2]
        toward = np.array([*toward, 0.0]) / max(float(np.linalg.norm(toward)), 1e-12)
    lateral: list[tuple[float, Pose]] = []
    for k in range(n_lateral):
        theta = 2.0 * np.pi * k / n_lateral
        approach = -(np.cos(theta) * u + np.sin(theta) * v)
        score = float(k) if toward is None else -float(approach @ toward)
        lateral.append((score, _tool_pose(middle, approach, np.cross(approach, axis))))
    lateral.sort(key=lambda item: item[0])
    tops: list[Pose] = []
    if top:
        grip = object_pose.transform_point([0.0, 0.0, max(0.5 * height, height - top_depth)])
        down = -axis
        if toward is not None:
            away = toward - (toward @ axis) * axis
            down = np.cos(top_tilt) * down + np.sin(top_tilt) * away / np.linalg.norm(away)
        for k in range(n_top):
            phi = np.pi * k / n_top
            tops.append(_tool_pose(grip, down, np.cos(phi) * u + np.sin(phi) * v))
    if toward is None:
        return [pose for _, pose in lateral] + tops
    front = [pose for score, pose in lateral if score < 0.0]
    back = [pose for score, pose in lateral if score >= 0.0]
    return front + tops + back


def _tool_pose(position: np.ndarray, approach: np.ndarray, closing: np.ndarray) -> Pose:
    z = approach / np.linalg.norm(approach)
    y = closing - (closing @ z) * z
    y = y / np.linalg.norm(y)
    x = np.cross(y, z)
    return Pose.from_matrix(position, np.column_stack([x, y, z]))

"""How far moving robot parts can get (:meth:`tamp_mj.world.World.reach`): a bound from the
distances between consecutive joint anchors, used to leave far geometry out of a focused
motion query and to let IK refuse a target out of reach before any descent; and, for an arm
with a spherical shoulder and wrist, how far its wrist centre can get from the shoulder
(:class:`ArmReach`), which refuses tool poses whose orientation puts the wrist out of reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True, eq=False)
class Reach:
    """Where moving robot parts can get (:meth:`World.reach`): within ``radius`` (the tool
    site within ``tool``; -1 when it does not move) of the segment ``start``-``end`` (the
    path of the joint they all hang from; one point for a hinge), world frame.
    ``moving``: per body of the planning model, whether it moves."""

    start: np.ndarray
    end: np.ndarray
    radius: float
    tool: float
    moving: np.ndarray

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Distance of each of ``points`` (..., 3) from the segment."""
        points = np.asarray(points, dtype=float)
        axis = self.end - self.start
        span = float(axis @ axis)
        t = (np.zeros(points.shape[:-1]) if span < 1e-18
             else np.clip((points - self.start) @ axis / span, 0.0, 1.0))
        closest = self.start + t[..., None] * axis
        return np.asarray(np.linalg.norm(points - closest, axis=-1))


def moving_reach(d: mujoco.MjData, moved_joints: set[int], tool_site: str) -> Reach | None:
    """The :class:`Reach` of the bodies that ``moved_joints`` (joint ids) move, from the
    kinematics in ``d``; None when they hang from no single hinge or slide."""
    m = d.model
    moving = np.zeros(m.nbody, dtype=bool)
    for b in range(1, m.nbody):  # parents come before their children
        own = {j for j in range(m.body_jntadr[b], m.body_jntadr[b] + m.body_jntnum[b])
               if m.body_jntnum[b] > 0}
        moving[b] = moving[m.body_parentid[b]] or bool(own & moved_joints)
    tops = [int(b) for b in np.flatnonzero(moving) if not moving[m.body_parentid[b]]]
    if len(tops) != 1:
        return None
    top = int(tops[0])
    pivot = [j for j in range(m.body_jntadr[top], m.body_jntadr[top] + m.body_jntnum[top])
             if j in moved_joints]
    if len(pivot) != 1:
        return None
    j0 = pivot[0]
    anchor = np.array(d.xanchor[j0])
    start = end = anchor
    if m.jnt_type[j0] == mujoco.mjtJoint.mjJNT_SLIDE:
        value, (lo, hi) = float(d.qpos[m.jnt_qposadr[j0]]), m.jnt_range[j0]
        start, end = anchor + (lo - value) * d.xaxis[j0], anchor + (hi - value) * d.xaxis[j0]
    elif m.jnt_type[j0] != mujoco.mjtJoint.mjJNT_HINGE:
        return None
    jointed = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    if any(int(m.jnt_type[j]) not in jointed for j in moved_joints):
        return None
    radius = 0.0
    for g in np.flatnonzero(moving[m.geom_bodyid]):  # ghosts too, switched on or not
        reach = _point_reach(d, d.geom_xpos[g], int(m.geom_bodyid[g]), top, moved_joints)
        radius = max(radius, reach + float(m.geom_rbound[g]))
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, tool_site)
    tool = -1.0
    if site >= 0 and moving[m.site_bodyid[site]]:
        tool = _point_reach(d, d.site_xpos[site], int(m.site_bodyid[site]), top, moved_joints)
    return Reach(start, end, radius, tool, moving)


def _point_reach(d: mujoco.MjData, point: np.ndarray, body: int, top: int,
                 moved: set[int]) -> float:
    """Bound on the distance of a point fixed on ``body`` from the anchor of the pivot
    joint (in ``top``): each moving joint's anchor is fixed in the frame of the moving
    joint before it on the chain, so the distance between the two never changes (a
    slide between them adds its travel), and the point is fixed in the last one's;
    the sum of those distances bounds it."""
    m = d.model
    chain: list[int] = []  # moving joints from the point's body up to the pivot
    b = body
    while True:
        own = range(m.body_jntadr[b], m.body_jntadr[b] + m.body_jntnum[b])
        chain += [j for j in reversed(own) if j in moved]
        if b == top:
            break
        b = int(m.body_parentid[b])
    reach = 0.0
    for j in chain:
        reach += float(np.linalg.norm(point - d.xanchor[j]))
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE and j != chain[-1]:
            reach += float(m.jnt_range[j][1] - m.jnt_range[j][0])
        point = d.xanchor[j]
    return reach


#: Largest error (m) of the sampled parts of an :class:`ArmReach` (the shoulder's grid, the
#: elbow's sweep): it is added to the bounds, so they stay bounds.
GRID_SLACK = 0.004


@dataclass(frozen=True, eq=False)
class ArmReach:
    """How far the wrist centre of an arm can get from its shoulder, for an arm with a
    spherical wrist (the axes of its last three hinges meet in the wrist centre) and a
    spherical shoulder (the axes of the two hinges before the elbow meet in the shoulder):
    the distance between the two centres depends on the elbow alone, within ``span``. The
    shoulder moves with the joints above it (a torso, a first hinge): over the segments
    from ``shoulders`` (a grid over those hinges, in the frame of body ``base``, every point
    of the shoulder's range within ``slack`` of one) to ``shoulders + travel`` (a first
    slide's). A tool pose fixes the wrist centre (``centre_in_tool``), so a target is out
    of reach in every posture when that centre is farther from all the shoulder's points
    than ``span`` allows, or nearer to all of them."""

    base: int
    shoulders: np.ndarray
    travel: np.ndarray
    slack: float
    span: tuple[float, float]
    centre_in_tool: np.ndarray

    def gap(self, centre: np.ndarray) -> float:
        """How far (m) wrist centre ``centre`` (base frame) is out of the arm's reach at
        least; <= 0 when it may be within it."""
        rel = centre - self.shoulders
        length = float(self.travel @ self.travel)
        along = np.zeros(len(rel)) if length < 1e-18 else \
            np.clip(rel @ self.travel / length, 0.0, 1.0)
        nearest = np.linalg.norm(rel - along[:, None] * self.travel, axis=1)
        farthest = np.maximum(np.linalg.norm(rel, axis=1),
                              np.linalg.norm(rel - self.travel, axis=1))
        return max(float(nearest.min()) - self.span[1],
                   self.span[0] - float(farthest.max())) - self.slack


def arm_reach(d: mujoco.MjData, moved_joints: set[int], tool_site: str) -> ArmReach | None:
    """The :class:`ArmReach` of the arm that ``moved_joints`` (joint ids) form above
    ``tool_site``, from the kinematics in ``d``; None for an arm of another build (or one
    with a joint in it that does not move: the bound would hold for its value only)."""
    m = d.model
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, tool_site)
    if site < 0:
        return None
    chain: list[int] = []  # the joints from the tool's body up to the root, then reversed
    b = int(m.site_bodyid[site])
    while b > 0:
        own = range(m.body_jntadr[b], m.body_jntadr[b] + m.body_jntnum[b])
        chain += list(reversed(own))
        b = int(m.body_parentid[b])
    chain.reverse()
    moved = [j for j in chain if j in moved_joints]
    if len(moved) < 6 or chain[chain.index(moved[0]):] != moved:
        return None
    hinge, slide = int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)
    upper, shoulder, elbow, wrist = moved[:-6], moved[-6:-4], moved[-4], moved[-3:]
    if len(upper) > 2 or any(int(m.jnt_type[j]) not in (hinge, slide) for j in upper) \
            or any(int(m.jnt_type[j]) != hinge for j in moved[-6:]):
        return None
    centre, pivot = _axes_meet(d, wrist), _axes_meet(d, shoulder)
    if centre is None or pivot is None:
        return None
    base = int(m.body_parentid[m.jnt_bodyid[moved[0]]])
    to_base = d.xmat[base].reshape(3, 3).T
    # the shoulder over a grid of the hinges above it, along a first slide's travel
    slack, travel = 0.0, np.zeros(3)
    values: dict[int, np.ndarray] = {}
    if upper and int(m.jnt_type[upper[0]]) == slide:
        lo, hi = _joint_range(m, upper[0])
        values[upper[0]] = np.array([lo])
        travel = (hi - lo) * (to_base @ d.xaxis[upper[0]])
    steps = []
    for j in upper[len(values):]:
        lo, hi = _joint_range(m, j)
        lever = _lever(d, j, pivot, upper)
        n = max(2, int(np.ceil(lever * (hi - lo) * len(upper) / (2 * GRID_SLACK))) + 1)
        steps.append(np.linspace(lo, hi, n))
        slack += lever * (hi - lo) / (n - 1) / 2
    grid = np.meshgrid(*steps, indexing="ij")
    count = grid[0].size if steps else 1
    values = {j: np.broadcast_to(v, count) for j, v in values.items()}
    values.update((j, g.ravel()) for j, g in zip(upper[len(values):], grid, strict=True))
    if values:
        inner = int(m.jnt_bodyid[shoulder[0]])
        rot, pos = _chain_frames(d, base, inner, values, stop=shoulder[0])
        frame = d.xmat[inner].reshape(3, 3).T
        shoulders = pos + rot @ (frame @ (pivot - d.xpos[inner]))
    else:
        shoulders = (to_base @ (pivot - d.xpos[base]))[None, :]
    # the elbow's sweep: distances between the two centres
    outer, hand = int(m.jnt_bodyid[shoulder[1]]), int(m.jnt_bodyid[wrist[0]])
    lo, hi = _joint_range(m, elbow)
    lever = float(np.linalg.norm(centre - d.xanchor[elbow]))
    n = max(2, int(np.ceil(lever * (hi - lo) / GRID_SLACK)) + 1)
    rot, pos = _chain_frames(d, outer, hand, {elbow: np.linspace(lo, hi, n)}, stop=wrist[0])
    pivot_outer = d.xmat[outer].reshape(3, 3).T @ (pivot - d.xpos[outer])
    centre_hand = d.xmat[hand].reshape(3, 3).T @ (centre - d.xpos[hand])
    spans = np.linalg.norm(pos + rot @ centre_hand - pivot_outer, axis=1)
    slack += lever * (hi - lo) / (n - 1) / 2
    tool = d.site_xmat[site].reshape(3, 3).T
    return ArmReach(base, shoulders, travel, slack, (float(spans.min()), float(spans.max())),
                    tool @ (centre - d.site_xpos[site]))


def _lever(d: mujoco.MjData, joint: int, point: np.ndarray, upper: list[int]) -> float:
    """Bound (m) on the distance of ``point`` from hinge ``joint``'s anchor in any posture of
    the joints ``upper`` (the anchors of those after it: the distances between consecutive
    ones never change; a slide between them adds its travel)."""
    m = d.model
    later = upper[upper.index(joint) + 1:]
    lever, here = 0.0, point
    for j in reversed(later):
        lever += float(np.linalg.norm(here - d.xanchor[j]))
        if int(m.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_SLIDE):
            lever += float(m.jnt_range[j][1] - m.jnt_range[j][0])
        here = d.xanchor[j]
    return lever + float(np.linalg.norm(here - d.xanchor[joint]))


def _axes_meet(d: mujoco.MjData, joints: list[int]) -> np.ndarray | None:
    """The point where the axes of ``joints`` (two or more hinges) meet, within 10 um; None
    when they do not."""
    a, b = d.xanchor[joints[0]], d.xanchor[joints[1]]
    u, v = d.xaxis[joints[0]], d.xaxis[joints[1]]
    w = a - b
    uv = float(u @ v)
    det = 1.0 - uv * uv
    if det < 1e-9:
        return None  # parallel
    s = (uv * float(v @ w) - float(u @ w)) / det
    t = (float(v @ w) - uv * float(u @ w)) / det
    point = 0.5 * (a + s * u + b + t * v)
    for j in joints:
        off = point - d.xanchor[j]
        if float(np.linalg.norm(off - (off @ d.xaxis[j]) * d.xaxis[j])) > 1e-5:
            return None
    return np.asarray(point)


def _joint_range(m: mujoco.MjModel, j: int) -> tuple[float, float]:
    if m.jnt_limited[j]:
        return float(m.jnt_range[j][0]), float(m.jnt_range[j][1])
    return -np.pi, np.pi


def _chain_frames(d: mujoco.MjData, base: int, body: int, values: dict[int, np.ndarray],
                  stop: int) -> tuple[np.ndarray, np.ndarray]:
    """Frames (rotations (N, 3, 3), positions (N, 3)) of ``body`` in ``base``'s frame with
    the joints in ``values`` at those values (N each) and the others as in ``d``, computed
    as MuJoCo's kinematics does; ``body``'s own joints from ``stop`` on are left out."""
    m = d.model
    path = []
    b = body
    while b != base:
        path.append(b)
        b = int(m.body_parentid[b])
    n = len(next(iter(values.values())))
    rot = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    pos = np.zeros((n, 3))
    for b in reversed(path):
        pos = pos + rot @ m.body_pos[b]
        rot = rot @ _quat_matrix(m.body_quat[b])
        for j in range(m.body_jntadr[b], m.body_jntadr[b] + m.body_jntnum[b]):
            if b == body and j >= stop:
                break
            adr = m.jnt_qposadr[j]
            angle = values.get(j, np.full(n, d.qpos[adr])) - m.qpos0[adr]
            if int(m.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_SLIDE):
                pos = pos + (rot @ m.jnt_axis[j]) * angle[:, None]
            else:
                anchor = pos + rot @ m.jnt_pos[j]
                rot = rot @ _axis_rotations(m.jnt_axis[j], angle)
                pos = anchor - rot @ m.jnt_pos[j]
    return rot, pos


def _quat_matrix(quat: np.ndarray) -> np.ndarray:
    mat = np.empty(9)
    mujoco.mju_quat2Mat(mat, np.asarray(quat, dtype=float))
    return mat.reshape(3, 3)


def _axis_rotations(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rotation matrices (N, 3, 3) about ``axis`` by ``angles`` (Rodrigues)."""
    x, y, z = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)

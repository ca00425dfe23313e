"""Physical execution check: replay a task plan under MuJoCo dynamics and judge the outcome.

The planner reasons kinematically (an attached object is a rigid appendage, the gripper
never closes); this module runs the same plan through the physics model: each segment is
time-parameterized, the position actuators ``<joint>_pos`` track it, a transfer closes the
fingers and then switches on the weld ``grasp_<object>`` at the current relative pose,
carries, and at its end opens the fingers and lets the object settle. The report says
where every object ended up compared with where the plan said it would be, what the robot
(or what it carried) hit, and whether anything slipped.

Everything is deterministic: fixed timestep, no randomness, fresh ``MjData``.
"""

from __future__ import annotations

import json
import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from contextlib import ExitStack
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tamp_mj.errors import ConfigError, ModelError, UnknownNameError
from tamp_mj.geometry import Pose
from tamp_mj.taskfile import Segment, TaskPlan

if TYPE_CHECKING:
    import mujoco

# Default joint limits per joint group: (speed in rad/s or m/s, acceleration in rad/s² or
# m/s²). Speeds are deliberately below the hardware's: PAL's tiago_description
# arm.urdf.xacro gives arm_1..4 2.7, 3.66, 4.58, 4.58 rad/s and the torso 0.07 m/s; the
# base's wheel velocity range +-5 rad/s (tiago_facts.md §3) times the wheel radius 0.0985 m
# (§5) is ~0.49 m/s. Accelerations are our choice, smooth enough that the position actuators
# track within a few mrad.
_JOINT_LIMITS: tuple[tuple[tuple[str, ...], float, float], ...] = (
    (("base_x", "base_y"), 0.4, 0.5),
    (("base_yaw",), 0.8, 1.0),
    (("torso_lift_joint",), 0.07, 0.2),
    (("arm_1_joint", "arm_2_joint", "arm_3_joint", "arm_4_joint"), 1.0, 2.0),
    (("arm_5_joint", "arm_6_joint", "arm_7_joint"), 1.5, 3.0),
    (("gripper_left_finger_joint", "gripper_right_finger_joint"), 0.05, 0.5),
    (("head_1_joint", "head_2_joint"), 1.0, 2.0),
)
#: Default joint speed limits (rad/s or m/s).
DEFAULT_MAX_VELOCITY: Mapping[str, float] = {
    joint: speed for joints, speed, _ in _JOINT_LIMITS for joint in joints}
#: Default joint acceleration limits (rad/s² or m/s²).
DEFAULT_MAX_ACCELERATION: Mapping[str, float] = {
    joint: acceleration for joints, _, acceleration in _JOINT_LIMITS for joint in joints}
_FINGERS = (11, 12)  # indices of the finger joints in the configuration


@dataclass(frozen=True, slots=True)
class SimSettings:
    """Physics and execution parameters of the replay (all times in seconds)."""

    timestep: float = 0.002
    integrator: str = "implicitfast"
    max_velocity: Mapping[str, float] = field(default_factory=lambda: dict(DEFAULT_MAX_VELOCITY))
    max_acceleration: Mapping[str, float] = field(
        default_factory=lambda: dict(DEFAULT_MAX_ACCELERATION))
    initial_settle: float = 0.3  # objects come to rest before the robot moves
    finger_closed: float = 0.0  # finger ctrl when grasping (they stop on the object)
    finger_timeout: float = 1.0  # longest wait for the fingers to stop
    settle_time: float = 0.75  # after a release, before the next segment
    hold_tolerance: float = 2e-3  # tracking converged at a segment end (rad or m)
    hold_timeout: float = 1.5
    weld: bool = True  # False: carry by finger friction only
    contact_force: float = 5.0  # N; weaker robot-environment contacts are ignored
    support_force: float = 60.0  # N; a carried object pressed harder onto its support fails
    support_radius: float = 0.02  # carried object this close to its pick/place pose: support
    slip_tolerance: float = 0.01  # m, carried object drifting from the gripper
    place_tolerance: float = 0.01  # m, moved objects
    place_angle_tolerance: float = math.radians(5.0)
    unmoved_tolerance: float = 0.005  # m, objects the plan does not move


@dataclass(frozen=True, slots=True)
class ObjectResult:
    """Where one movable object ended up, against where the plan said it would."""

    name: str
    moved: bool  # transferred by the plan
    initial: Pose
    expected: Pose
    final: Pose
    position_error: float  # m
    orientation_error: float  # rad
    ok: bool

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name, "moved": self.moved, "ok": self.ok,
            "initial": self.initial.to_xyz_xyzw(), "expected": self.expected.to_xyz_xyzw(),
            "final": self.final.to_xyz_xyzw(), "position_error": self.position_error,
            "orientation_error_deg": math.degrees(self.orientation_error),
        }


@dataclass(frozen=True, slots=True)
class SegmentResult:
    """How one segment (action) of the plan went."""

    index: int
    kind: str
    action: str
    object: str | None
    start_time: float
    end_time: float
    max_tracking_error: float  # rad or m, over the arm, torso, head and base
    converged: bool  # tracking settled within hold_timeout at the segment's end
    max_slip: float | None = None  # transfer only: drift of the object in the gripper (m)
    grasped: bool | None = None  # transfer only: fingers touched the object


@dataclass(frozen=True, slots=True)
class ContactEvent:
    """Strongest moment of one unexpected contact (per body pair and segment)."""

    time: float
    segment: int
    body1: str  # robot link or carried object
    body2: str  # what it hit
    force: float  # N, normal force
    carried: bool  # body1 is the carried object


@dataclass(frozen=True, slots=True)
class ExecutionReport:
    """Outcome of a replay; ``to_dict``/``to_json`` for machines, ``reasons`` for people."""

    success: bool
    reasons: list[str]
    objects: list[ObjectResult]
    actions: list[SegmentResult]
    contacts: list[ContactEvent]
    slipped: bool
    sim_time: float
    wall_time: float

    @property
    def real_time_factor(self) -> float:
        return self.sim_time / self.wall_time if self.wall_time > 0 else math.inf

    def to_dict(self) -> dict[str, Any]:
        return {
            "success": self.success, "reasons": list(self.reasons),
            "objects": [o.to_dict() for o in self.objects],
            "actions": [asdict(a) for a in self.actions],
            "contacts": [asdict(c) for c in self.contacts],
            "slipped": self.slipped, "sim_time": self.sim_time, "wall_time": self.wall_time,
        }

    def to_json(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_dict(), indent=2) + "\n")


# ---------------------------------------------------------------- time parameterization


@dataclass(frozen=True, slots=True)
class Trajectory:
    """A piecewise-linear joint path timed leg by leg with trapezoidal speed profiles.

    The path parameter s is "seconds at full speed": a leg's length is the time its slowest
    joint needs at its velocity limit, so ds/dt <= 1 keeps every joint within its limit.
    Each leg has the largest d2s/dt2 its joints' acceleration limits allow, and the speed at
    a waypoint is capped so no joint's velocity jumps by more than it could change in
    ``corner_time`` (position actuators cannot follow an instantaneous change).
    """

    path: np.ndarray  # (N, n) waypoints
    knots: np.ndarray  # (N,) s at the waypoints
    accel: np.ndarray  # (N-1,) d2s/dt2 per leg
    v_in: np.ndarray  # (N-1,) ds/dt at each leg's start
    v_peak: np.ndarray  # (N-1,)
    v_out: np.ndarray  # (N-1,)
    t_start: np.ndarray  # (N,) time at the waypoints; t_start[-1] is the duration
    row_times: np.ndarray  # time at each row of the input path (repeated rows included)

    @property
    def duration(self) -> float:
        return float(self.t_start[-1])

    def sample(self, t: np.ndarray) -> np.ndarray:
        """Configurations at times t, (len(t), n)."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        if len(self.path) == 1 or self.duration <= 0.0:
            return np.repeat(self.path[-1:], len(t), axis=0)
        k = np.clip(np.searchsorted(self.t_start, t, side="right") - 1, 0, len(self.accel) - 1)
        a, v0, vp, v1 = self.accel[k], self.v_in[k], self.v_peak[k], self.v_out[k]
        tau = t - self.t_start[k]
        length = self.knots[k + 1] - self.knots[k]
        t1 = (vp - v0) / a
        d1 = 0.5 * (vp + v0) * t1
        t3 = (vp - v1) / a
        t2 = (length - d1 - 0.5 * (vp + v1) * t3) / vp
        back = np.maximum(self.t_start[k + 1] - t, 0.0)  # time left in the leg
        s = np.where(
            tau < t1, v0 * tau + 0.5 * a * tau**2,
            np.where(tau < t1 + t2, d1 + vp * (tau - t1), length - v1 * back - 0.5 * a * back**2))
        frac = np.clip(np.divide(s, length, out=np.ones_like(s), where=length > 0), 0.0, 1.0)
        return self.path[k] + frac[:, None] * (self.path[k + 1] - self.path[k])


def time_parameterize(
    path: np.ndarray, max_velocity: np.ndarray, max_acceleration: np.ndarray,
    *, corner_time: float = 0.05,
) -> Trajectory:
    """Time a waypoint path (rest to rest) under per-joint velocity and acceleration limits."""
    path = np.asarray(path, dtype=float)
    keep = np.concatenate([[True], np.any(np.abs(np.diff(path, axis=0)) > 1e-12, axis=1)])
    waypoint_of_row = np.cumsum(keep) - 1
    path = path[keep]  # repeated waypoints carry no motion
    if len(path) == 1:
        empty = np.zeros(0)
        return Trajectory(path, np.zeros(1), empty, empty, empty, empty, np.zeros(1),
                          np.zeros(len(keep)))
    delta = np.diff(path, axis=0)
    lengths = np.max(np.abs(delta) / max_velocity, axis=1)
    rate = delta / lengths[:, None]  # dq/ds per leg, |rate_j| <= vmax_j
    with np.errstate(divide="ignore"):
        accel = np.min(max_acceleration / np.abs(rate), axis=1)
    # speed allowed at each waypoint: rest at both ends, bounded velocity jumps inside
    v = np.zeros(len(path))
    jump = np.abs(np.diff(rate, axis=0))
    with np.errstate(divide="ignore"):
        v[1:-1] = np.minimum(1.0, np.min(max_acceleration * corner_time / jump, axis=1))
    for k in range(len(lengths)):  # forward: reachable by accelerating
        v[k + 1] = min(v[k + 1], math.sqrt(v[k] ** 2 + 2 * accel[k] * lengths[k]))
    for k in range(len(lengths) - 1, -1, -1):  # backward: able to brake
        v[k] = min(v[k], math.sqrt(v[k + 1] ** 2 + 2 * accel[k] * lengths[k]))
    v_in, v_out = v[:-1], v[1:]
    v_peak = np.minimum(1.0, np.sqrt(accel * lengths + 0.5 * (v_in**2 + v_out**2)))
    v_peak = np.maximum(v_peak, np.maximum(v_in, v_out))
    t1, t3 = (v_peak - v_in) / accel, (v_peak - v_out) / accel
    cruise = lengths - 0.5 * (v_peak + v_in) * t1 - 0.5 * (v_peak + v_out) * t3
    durations = t1 + t3 + np.maximum(cruise, 0.0) / v_peak
    t_start = np.concatenate([[0.0], np.cumsum(durations)])
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    return Trajectory(path, knots, accel, v_in, v_peak, v_out, t_start,
                      t_start[waypoint_of_row])


# ---------------------------------------------------------------- replay


def _load_model(scene: Path, settings: SimSettings) -> mujoco.MjModel:
    import mujoco

    try:
        model = mujoco.MjModel.from_xml_path(str(scene))
    except (ValueError, OSError) as exc:
        raise ModelError(f"cannot load scene {scene}: {exc}") from None
    model.opt.timestep = settings.timestep
    try:
        model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{settings.integrator.upper()}")
    except AttributeError:
        valid = [n[6:].lower() for n in dir(mujoco.mjtIntegrator) if n.startswith("mjINT_")]
        raise UnknownNameError("integrator", settings.integrator, valid) from None
    return model


def _name_id(model: mujoco.MjModel, kind: str, name: str) -> int:
    import mujoco

    obj = getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}")
    i = mujoco.mj_name2id(model, obj, name)
    if i < 0:
        count = {"body": model.nbody, "joint": model.njnt, "actuator": model.nu,
                 "equality": model.neq}[kind]
        valid = [mujoco.mj_id2name(model, obj, k) or "" for k in range(count)]
        raise UnknownNameError(kind, name, valid)
    return i


class _Replay:
    """The simulation state of one replay and the primitive phases it is made of."""

    def __init__(self, plan: TaskPlan, settings: SimSettings) -> None:
        import mujoco

        from tamp_mj.world import ROBOT_JOINTS

        self.mj = mujoco
        self.settings = settings
        self.on_step: Callable[[mujoco.MjData], None] | None = None
        self.on_action_end: Callable[[str], None] | None = None
        self.model = model = _load_model(plan.scene, settings)
        self.data = mujoco.MjData(model)
        jids = [_name_id(model, "joint", j) for j in ROBOT_JOINTS]
        self.qadr = model.jnt_qposadr[jids].copy()
        self.dadr = model.jnt_dofadr[jids].copy()
        self.act = np.array([_name_id(model, "actuator", f"{j}_pos") for j in ROBOT_JOINTS])
        self.vmax = np.array([settings.max_velocity[j] for j in ROBOT_JOINTS])
        self.amax = np.array([settings.max_acceleration[j] for j in ROBOT_JOINTS])
        kp = model.actuator_gainprm[self.act, 0]
        self.lead = (-model.actuator_biasprm[self.act, 2] + model.dof_damping[self.dadr]) / kp
        self.finger_open = model.jnt_range[[jids[i] for i in _FINGERS], 1].copy()
        self.tracked = np.ones(len(ROBOT_JOINTS), dtype=bool)
        self.tracked[list(_FINGERS)] = False
        self.objects = _movable_objects(model)
        for name in plan.initial_objects:
            if name not in self.objects:
                raise UnknownNameError("object", name, self.objects)
        for seg in plan.segments:  # fail before simulating, not halfway through
            if seg.link:
                _name_id(model, "body", seg.link)
            if seg.kind == "transfer":
                if seg.object not in self.objects:
                    raise UnknownNameError("object", str(seg.object), self.objects)
                _name_id(model, "equality", f"grasp_{seg.object}")
        robot_root = int(model.body_rootid[model.jnt_bodyid[jids[0]]])
        # body category: 0 environment, 1 robot, 2 + k object k (by its root body)
        root = model.body_rootid
        self.body_cat = np.where(root == robot_root, 1, 0)
        for k, body in enumerate(self.objects.values()):
            self.body_cat[root == body] = 2 + k
        self.geom_body = model.geom_bodyid.copy()
        self.force = np.zeros(6)
        self.ctrl = np.zeros(len(ROBOT_JOINTS))
        self.carried: int | None = None  # body id of the carried object
        self.grasp_bodies = np.zeros(model.nbody, dtype=bool)  # link subtree, current transfer
        self.touchable: set[int] = set()  # objects the gripper may touch in this segment
        self.slip_ref: tuple[int, Pose] | None = None  # (link, object in link frame) if carried
        self.max_slip = 0.0
        self.segment = -1
        self.events: dict[tuple[int, int, int], ContactEvent] = {}
        self.support: list[tuple[float, int, int, float, np.ndarray]] = []

    # -- state helpers
    def q(self) -> np.ndarray:
        return self.data.qpos[self.qadr].copy()

    def body_pose(self, body: int) -> Pose:
        return Pose(self.data.xpos[body].copy(), self.data.xquat[body].copy())

    def set_ctrl(self, q: np.ndarray) -> None:
        self.ctrl[:] = q
        self.data.ctrl[self.act] = q

    def reset(self, plan: TaskPlan) -> None:
        mj, data, model = self.mj, self.data, self.model
        mj.mj_resetData(model, data)
        for name, pose in plan.initial_objects.items():
            adr = model.jnt_qposadr[model.body_jntadr[self.objects[name]]]
            data.qpos[adr:adr + 3] = pose.pos
            data.qpos[adr + 3:adr + 7] = pose.quat
        q0 = plan.segments[0].path[0]
        data.qpos[self.qadr] = q0
        data.eq_active[:] = 0
        self.set_ctrl(q0)
        mj.mj_forward(model, data)

    # -- stepping
    def step(self) -> None:
        self.mj.mj_step(self.model, self.data)
        if self.data.ncon:
            self.check_contacts()
        if self.slip_ref is not None and self.carried is not None:
            self.max_slip = max(self.max_slip, self.slip(*self.slip_ref, self.carried))
        if self.on_step is not None:
            self.on_step(self.data)

    def check_contacts(self) -> None:
        data = self.data
        ncon = data.ncon
        geoms = data.contact.geom[:ncon]
        cats = self.body_cat[self.geom_body[geoms]]  # (ncon, 2)
        carried_cat = -1 if self.carried is None else int(self.body_cat[self.carried])
        active = (cats == 1) | (cats == carried_cat)
        # robot or carried object on exactly one side (robot self-contacts do not count)
        candidates = np.nonzero(active[:, 0] != active[:, 1])[0]
        for i in candidates:
            side = 0 if active[i, 0] else 1
            mine, other = geoms[i, side], geoms[i, 1 - side]
            b_mine, b_other = int(self.geom_body[mine]), int(self.geom_body[other])
            other_root = int(self.model.body_rootid[b_other])
            is_carried = cats[i, side] == carried_cat and cats[i, side] != 1
            if not is_carried and other_root in self.touchable and self.grasp_bodies[b_mine]:
                continue  # the gripper on the object it picks or places
            self.mj.mj_contactForce(self.model, data, int(i), self.force)
            force = abs(float(self.force[0]))
            if force < self.settings.contact_force:
                continue
            if is_carried:  # judged at the end of the carry: support or collision?
                self.support.append((float(data.time), b_mine, b_other, force,
                                     data.xpos[self.carried].copy()))
                continue
            self.record(b_mine, b_other, force, carried=False)

    def record(self, b_mine: int, b_other: int, force: float, *, carried: bool,
               at: float | None = None) -> None:
        key = (self.segment, b_mine, b_other)
        old = self.events.get(key)
        if old is None or force > old.force:
            self.events[key] = ContactEvent(
                float(self.data.time if at is None else at), self.segment,
                self.model.body(b_mine).name, self.model.body(b_other).name, force, carried)

    def run_for(self, duration: float) -> None:
        for _ in range(round(duration / self.model.opt.timestep)):
            self.step()

    def follow(self, traj: Trajectory, keep: np.ndarray | None,
               marks: Sequence[tuple[float, str]] = ()) -> float:
        """Track ``traj``; ``keep`` overrides the finger targets. Max tracking error.
        ``marks``: (time in ``traj``, action) of actions that end on the way, reported to
        ``on_action_end`` at the first step at or after that time."""
        dt = self.model.opt.timestep
        pending = list(marks) if self.on_action_end is not None else []
        refs = traj.sample(np.arange(1, math.ceil(traj.duration / dt) + 1) * dt)
        # velocity feedforward: a position actuator with damping lags v * (kv + b) / kp
        commands = refs + np.diff(refs, axis=0, prepend=refs[:1]) / dt * self.lead
        if keep is not None:
            refs[:, list(_FINGERS)] = keep
            commands[:, list(_FINGERS)] = keep
        worst = 0.0
        qadr, tracked = self.qadr, self.tracked
        for k, (ref, command) in enumerate(zip(refs, commands, strict=True)):
            self.data.ctrl[self.act] = command
            self.step()
            err = np.abs(self.data.qpos[qadr] - ref)
            worst = max(worst, float(err[tracked].max()))
            while pending and pending[0][0] <= (k + 1) * dt + 1e-9:
                self.end_action(pending.pop(0)[1])
        for _, action in pending:  # at the very end (or a motionless trajectory)
            self.end_action(action)
        if len(refs):
            self.ctrl[:] = refs[-1]
        return worst

    def end_action(self, action: str) -> None:
        if self.on_action_end is not None:
            self.on_action_end(action)

    def hold(self) -> tuple[float, bool]:
        """Keep the last target until tracking converges; (max error, converged)."""
        dt, s = self.model.opt.timestep, self.settings
        worst = 0.0
        for _ in range(round(s.hold_timeout / dt)):
            err = float(np.abs(self.q() - self.ctrl)[self.tracked].max())
            worst = max(worst, err)
            if err < s.hold_tolerance and np.abs(self.data.qvel[self.dadr]).max() < 0.05:
                return worst, True
            self.step()
        return worst, False

    def move_fingers(self, target: float | np.ndarray) -> None:
        """Drive both fingers to ``target`` and wait until they stop (blocked or arrived)."""
        dt, s = self.model.opt.timestep, self.settings
        ctrl = self.ctrl.copy()
        ctrl[list(_FINGERS)] = target
        self.set_ctrl(ctrl)
        fingers = self.dadr[list(_FINGERS)]
        min_steps = round(0.1 / dt)
        for k in range(round(s.finger_timeout / dt)):
            self.step()
            if k >= min_steps and np.abs(self.data.qvel[fingers]).max() < 1e-3:
                return

    def touching(self, body_a_mask: np.ndarray, body_b: int) -> bool:
        data = self.data
        geoms = data.contact.geom[: data.ncon]
        bodies = self.geom_body[geoms]
        a = body_a_mask[bodies]
        b = self.model.body_rootid[bodies] == body_b
        return bool(np.any((a[:, 0] & b[:, 1]) | (a[:, 1] & b[:, 0])))

    def weld(self, eq: int, link: int, obj: int) -> Pose:
        """Switch on weld ``eq`` holding ``obj`` where it is now relative to ``link``."""
        rel = self.body_pose(link).inverse() * self.body_pose(obj)
        # mujoco 4: eq_data = anchor(3), relpos(3), relquat(4), torquescale, ...
        self.model.eq_data[eq, 0:3] = 0.0
        self.model.eq_data[eq, 3:6] = rel.pos
        self.model.eq_data[eq, 6:10] = rel.quat
        self.data.eq_active[eq] = 1
        return rel

    def slip(self, link: int, rel: Pose, obj: int) -> float:
        """How far ``obj`` is from where it was attached in ``link``'s frame (m)."""
        xpos, rot = self.data.xpos, self.data.xmat[link].reshape(3, 3)
        return float(np.linalg.norm(rot.T @ (xpos[obj] - xpos[link]) - rel.pos))


def _subtree(model: mujoco.MjModel, root: int) -> np.ndarray:
    """Mask of ``root`` and its descendants (MuJoCo lists parents before children)."""
    mask = np.zeros(model.nbody, dtype=bool)
    mask[root] = True
    for b in range(root + 1, model.nbody):
        mask[b] = mask[model.body_parentid[b]]
    return mask


def _align_yaw(path: np.ndarray, yaw_now: float) -> np.ndarray:
    """Unwrap the yaw column and shift it by whole turns to start nearest ``yaw_now``."""
    path = path.copy()
    path[:, 2] = np.unwrap(path[:, 2])
    path[:, 2] += 2 * np.pi * round((yaw_now - path[0, 2]) / (2 * np.pi))
    return path


def predicted_poses(plan: TaskPlan, model: mujoco.MjModel | None = None) -> dict[str, Pose]:
    """Kinematic prediction of the objects' final poses: each transferred object keeps its
    pose relative to ``link`` from its transfer's first row to its last (DESIGN.md)."""
    import mujoco

    from tamp_mj.world import ROBOT_JOINTS

    model = model if model is not None else _load_model(plan.scene, SimSettings())
    data = mujoco.MjData(model)
    poses = {**_model_poses(model), **plan.initial_objects}
    qadr = model.jnt_qposadr[[_name_id(model, "joint", j) for j in ROBOT_JOINTS]]

    def link_pose(link: int, q: np.ndarray) -> Pose:
        data.qpos[qadr] = q
        mujoco.mj_kinematics(model, data)
        return Pose(data.xpos[link].copy(), data.xquat[link].copy())

    for seg in plan.segments:
        if seg.kind == "transfer" and seg.object in poses and seg.link:
            link = _name_id(model, "body", seg.link)
            rel = link_pose(link, seg.path[0]).inverse() * poses[seg.object]
            poses[seg.object] = link_pose(link, seg.path[-1]) * rel
    return poses


def _model_poses(model: mujoco.MjModel) -> dict[str, Pose]:
    """Object poses as the scene file places them (for objects a plan does not list)."""
    import mujoco

    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    return {name: Pose(data.xpos[b].copy(), data.xquat[b].copy())
            for name, b in _movable_objects(model).items()}


def _movable_objects(model: mujoco.MjModel) -> dict[str, int]:
    """Bodies on a free joint named ``<body>_joint`` (DESIGN.md), name -> body id."""
    import mujoco

    objects = {}
    for j in range(model.njnt):
        body = int(model.jnt_bodyid[j])
        name = model.body(body).name
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE and model.joint(j).name == \
                f"{name}_joint":
            objects[name] = body
    return objects


def _transfer(rp: _Replay, seg: Segment, path: np.ndarray, link: int,
              marks: Sequence[tuple[int, str]]) -> tuple[float, bool, bool]:
    """Grasp, carry (``marks``: actions ending at rows of the segment on the way), release;
    (max tracking error, converged at the end, fingers touched)."""
    s = rp.settings
    name = str(seg.object)
    obj = rp.objects[name]
    eq = _name_id(rp.model, "equality", f"grasp_{name}")
    worst = rp.follow(time_parameterize(path[:2], rp.vmax, rp.amax), keep=None)
    worst = max(worst, rp.hold()[0])
    rp.move_fingers(s.finger_closed)
    grasped = rp.touching(rp.grasp_bodies, obj)
    pick_pos = rp.data.xpos[obj].copy()
    rp.max_slip = 0.0
    if grasped:
        rel = rp.weld(eq, link, obj) if s.weld else \
            rp.body_pose(link).inverse() * rp.body_pose(obj)
        rp.carried, rp.slip_ref = obj, (link, rel)
    keep = rp.ctrl[list(_FINGERS)].copy()
    carry = time_parameterize(path[1:], rp.vmax, rp.amax)  # path[1:] is the segment
    worst = max(worst, rp.follow(carry, keep, [(carry.row_times[r], a) for r, a in marks]))
    hold_err, converged = rp.hold()
    _judge_support(rp, pick_pos, rp.data.xpos[obj].copy())
    rp.data.eq_active[eq] = 0
    rp.carried, rp.slip_ref = None, None
    rp.move_fingers(rp.finger_open)
    rp.run_for(s.settle_time)
    return max(worst, hold_err), converged, grasped


def _judge_support(rp: _Replay, pick_pos: np.ndarray, place_pos: np.ndarray) -> None:
    """Carried-object contacts near the pick or place pose are its support, others hits."""
    s = rp.settings
    for when, b_obj, b_other, force, pos in rp.support:
        near = min(np.linalg.norm(pos - pick_pos), np.linalg.norm(pos - place_pos))
        if near > s.support_radius or force > s.support_force:
            rp.record(b_obj, b_other, force, carried=True, at=when)
    rp.support = []


def _action_ends(plan: TaskPlan) -> list[tuple[tuple[int, str], ...]]:
    """Per segment, (row, action) of the actions that end in it: the segments' marks, or
    for a plan without marks (an older task file) one per segment, at its end."""
    if any(seg.marks for seg in plan.segments):
        return [seg.marks for seg in plan.segments]
    return [((len(seg.path) - 1, seg.action or seg.kind),) for seg in plan.segments]


def _replay(rp: _Replay, plan: TaskPlan) -> list[SegmentResult]:
    """Run every segment; ``rp.on_action_end`` hears of each action as it ends."""
    results: list[SegmentResult] = []
    transfer_objects = [rp.objects.get(seg.object or "", -1) if seg.kind == "transfer" else -1
                        for seg in plan.segments]
    default_link = next((p.link for p in plan.segments if p.link), "arm_7_link")
    rp.run_for(rp.settings.initial_settle)
    for index, (seg, ends) in enumerate(zip(plan.segments, _action_ends(plan), strict=True)):
        rp.segment = index
        start = float(rp.data.time)
        # the gripper may touch the object of this transfer and of its neighbours
        # (approach before a pick, retreat after a place)
        rp.touchable = {b for b in transfer_objects[max(0, index - 1): index + 2] if b >= 0}
        link = _name_id(rp.model, "body", seg.link or default_link)
        rp.grasp_bodies = _subtree(rp.model, link)
        path = _align_yaw(seg.path, float(rp.data.qpos[rp.qadr[2]]))
        path = np.vstack([rp.ctrl[None, :], path])  # from the current target: nothing jumps
        last = len(seg.path) - 1
        on_the_way = [(r, a) for r, a in ends if r < last]  # the rest: once it has settled
        slip: float | None = None
        grasped: bool | None = None
        if seg.kind == "transfer":
            worst, converged, grasped = _transfer(rp, seg, path, link, on_the_way)
            slip = rp.max_slip
        else:
            traj = time_parameterize(path, rp.vmax, rp.amax)  # path[r + 1] is row r
            worst = rp.follow(traj, None, [(traj.row_times[r + 1], a) for r, a in on_the_way])
            hold_err, converged = rp.hold()
            worst = max(worst, hold_err)
        results.append(SegmentResult(index, seg.kind, seg.action, seg.object, start,
                                     float(rp.data.time), worst, converged, slip, grasped))
        for _, action in ends[len(on_the_way):]:
            rp.end_action(action)
    return results


def _judge(rp: _Replay, plan: TaskPlan, expected: Mapping[str, Pose] | None,
           actions: list[SegmentResult]) -> tuple[list[ObjectResult], list[str]]:
    s = rp.settings
    predicted = predicted_poses(plan, rp.model)
    predicted.update(expected or {})
    moved = {seg.object for seg in plan.segments if seg.kind == "transfer"}
    initial = {**_model_poses(rp.model), **plan.initial_objects}
    results, reasons = [], []
    for name, body in rp.objects.items():
        final = rp.body_pose(body)
        goal = predicted[name] if name in moved or name in (expected or {}) else initial[name]
        dpos, dang = final.distance(goal)
        if name in moved:
            ok = dpos <= s.place_tolerance and dang <= s.place_angle_tolerance
            if not ok:
                reasons.append(
                    f"{name} ended {dpos * 100:.1f} cm / {math.degrees(dang):.1f} deg from its "
                    f"planned place pose (limits {s.place_tolerance * 100:g} cm, "
                    f"{math.degrees(s.place_angle_tolerance):g} deg)")
        else:
            ok = dpos <= s.unmoved_tolerance and dang <= s.place_angle_tolerance
            if not ok:
                reasons.append(
                    f"{name} was not to move but was displaced {dpos * 1000:.1f} mm / "
                    f"{math.degrees(dang):.1f} deg (limit {s.unmoved_tolerance * 1000:g} mm)")
        results.append(ObjectResult(name, name in moved, initial[name], goal, final,
                                    dpos, dang, ok))
    for a in actions:
        label = a.action or f"segment {a.index}"
        if a.grasped is False:
            reasons.append(f"{label}: the fingers closed without touching {a.object}")
        if a.max_slip is not None and a.max_slip > s.slip_tolerance:
            reasons.append(f"{label}: {a.object} slipped {a.max_slip * 100:.1f} cm in the "
                           "gripper")
    return results, reasons


def _estimated_duration(rp: _Replay, plan: TaskPlan) -> float:
    """Simulated seconds a replay will roughly take (for the progress bar)."""
    s = rp.settings
    total = s.initial_settle
    for seg in plan.segments:
        total += time_parameterize(seg.path, rp.vmax, rp.amax).duration
        if seg.kind == "transfer":
            total += 0.5 + s.settle_time  # close and open the fingers, let the object settle
    return total


class _Film:
    """Films a replay: a video frame every 1/fps of simulated time, a keyframe at the end of
    every action (of every segment for a task file without action marks)."""

    def __init__(self, stack: ExitStack, model: mujoco.MjModel, video: str | Path | None,
                 keyframes: bool, camera: str, width: int, height: int, fps: int) -> None:
        from tqdm import tqdm

        from tamp_mj.render import Renderer, VideoWriter

        self.renderer = stack.enter_context(
            Renderer(model, width=width, height=height, camera=camera))
        self.fps = fps
        self.writer = stack.enter_context(VideoWriter(video, fps=fps)) if video else None
        # a log file gets a line a second, not one per redraw of an interactive bar
        self.bar = stack.enter_context(tqdm(desc="rendering", unit="frame", leave=False,
                                            disable=self.writer is None,
                                            mininterval=0.1 if sys.stderr.isatty() else 1.0))
        self.keyframes: list[np.ndarray] | None = [] if keyframes else None
        self.labels: list[str] = []

    def on_step(self, data: mujoco.MjData) -> None:
        # frame k shows the first state at or after k / fps
        if self.writer is not None and data.time * self.fps + 1e-6 >= self.writer.frames:
            self.writer.append(self.renderer.render(data))
            self.bar.update()
            if self.bar.total is not None and self.bar.n > self.bar.total:
                self.bar.total = self.bar.n  # the replay settles longer than estimated

    def keyframe(self, data: mujoco.MjData, label: str) -> None:
        if self.keyframes is not None:
            self.keyframes.append(self.renderer.render(data))
            self.labels.append(label)


def simulate(
    plan: TaskPlan, *, expected: Mapping[str, Pose] | None = None,
    settings: SimSettings | None = None, video: str | Path | None = None,
    keyframes: str | Path | None = None, camera: str = "overview",
    width: int = 640, height: int = 480, fps: int = 30,
) -> ExecutionReport:
    """Replay ``plan`` under dynamics; optionally film it (mp4/gif) and save keyframes (PNG:
    one labelled panel per action, where the segments' marks say it ends; one per segment
    when the plan has no marks).

    ``expected`` overrides the kinematically predicted final pose of the objects it names.
    """
    settings = settings or SimSettings()
    if not plan.segments:
        raise ConfigError("the plan has no segments")
    wall_start = time.perf_counter()
    filming = video is not None or keyframes is not None
    if filming:
        from tamp_mj.render import gl_backend

        gl_backend()  # choose (and export MUJOCO_GL) before this process imports mujoco
    with ExitStack() as stack:
        rp = _Replay(plan, settings)
        for name in expected or {}:
            if name not in rp.objects:
                raise UnknownNameError("object", name, rp.objects)
        film = None
        if filming:
            film = _Film(stack, rp.model, video, keyframes is not None, camera, width, height,
                         fps)
            rp.on_step = film.on_step
            if keyframes is not None:
                rp.on_action_end = lambda action: film.keyframe(rp.data, action)
            film.bar.total = math.ceil(_estimated_duration(rp, plan) * fps) + 1
        rp.reset(plan)
        actions = _replay(rp, plan)
        objects, reasons = _judge(rp, plan, expected, actions)
        if keyframes is not None and film is not None and film.keyframes is not None:
            from tamp_mj.render import write_keyframe_strip

            write_keyframe_strip(film.keyframes, film.labels, keyframes)
    contacts = sorted(rp.events.values(), key=lambda c: (c.time, c.body1, c.body2))
    for c in contacts:
        what = "carried " + c.body1 if c.carried else c.body1
        label = plan.segments[c.segment].action or f"segment {c.segment}"
        reasons.append(f"unexpected contact {what} - {c.body2} ({c.force:.0f} N at "
                       f"t={c.time:.2f} s, {label})")
    slipped = any(a.max_slip is not None and a.max_slip > settings.slip_tolerance
                  for a in actions)
    return ExecutionReport(
        success=not reasons, reasons=reasons, objects=objects, actions=actions,
        contacts=contacts, slipped=slipped, sim_time=float(rp.data.time),
        wall_time=time.perf_counter() - wall_start)

"""The task and motion planning client: Algorithm 1 of the paper, with backtracking.

A task plan comes from the FF planner (:mod:`tamp_mj.task`); each of its ground actions is
grounded in the element of the TAMP configuration that names it:

* **PICK**: switch to the element's control set; from the region configuration
  (``Regioncontrols``) plan to the first feasible grasp candidate, in order (feasible =
  collision free and reachable by a path); attach the object to the link at its current
  relative pose; plan back to the region configuration carrying it. Candidates are the
  ``Graspconf`` elements, or, when there are none, inverse-kinematics solutions for the tool
  site at ``Grasptransf`` transforms of the object pose (``Pose``, else the object's current
  pose), or at lateral and top grasps of the object's cylinder when no transform is given.
* **PLACE**: the same with the place candidates (only those named like the grasp used at
  pick, when any is), or IK at ``Pose`` (object pose times the grasp used at pick), or at
  seeded samples of ``Poseregion`` (x, y uniform, z and orientation as given); the object
  is detached at the place configuration. For ``Pose`` and ``Poseregion`` the object may
  also be turned about the vertical (first not at all, then by the robot's own turn since
  the grasp, then in 30 degree steps around that): an upright object stays upright, and a
  grasp that cannot be repeated at the place often can be after such a turn. The report
  gives the pose the object was left at.
* **MOVE**: the element's (base) control set, from its ``from`` to its ``to``
  configuration.

Motions next to a grasp or place configuration are split in two: the stretch nearest to it
is a short straight move of the tool (backing off along the approach axis, or lifting what is
held), found by IK followed in small steps; the rest of the motion, and every connecting and
base motion, is planned with the largest of ``CLEARANCES`` that its ends allow, the carried
object included (``World.keeping(c, c)``: the carried object gets no resting exemption
there), so that the path survives tracking errors when executed under dynamics. Only what
must touch (the last centimetres of a grasp or a place) is planned at contact distance. The
object grasped or released at the end of a straight move is next to it by design: for the
clearance of the rest of the motion it counts, when no clearance can be kept from it as it
is, as pushed on along the straight move by the clearance kept, and the path is then checked
not to touch it where it is. A carried object
is never moved by a plain motion at contact distance (it could slide along its support):
a candidate without a straight move next to it while carrying is rejected.

Every action that moves the robot marks the row where it ends in its segment
(``Segment.marks``): the keyframe strip has one panel per action.

The robot state carries over between actions: every action starts where the previous one
ended, and a connecting motion (with the action's control set) is inserted when that is
not the action's start configuration. Configurations given in controls keep the joints the
control set does not move at their current values.

Backtracking (beyond the paper): when no candidate of an action works, or a path cannot be
found, the task planner is run again with that ground action forbidden, for at most
``max_rounds`` task plans; every round starts again from the initial state. The result
says which action failed in each round and why.

The initial robot configuration is the ``Robot`` element's controls mapped through its
control file, every joint that file does not control at the file's offsets (as in Kautham).

Randomness: query ``k`` of a solve (motion or IK) uses seed ``seed * 1000 + k``; region
samples draw from a generator seeded with ``(seed, k)``. A seed gives the same result.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tamp_mj.config import (
    ActionMatch,
    ActionSpec,
    Controls,
    FileRef,
    TampConfig,
    is_stay,
    parse_config,
    resolve_link,
    resolve_object,
    validate_config,
)
from tamp_mj.config.validate import quiet
from tamp_mj.errors import TampError
from tamp_mj.geometry import Pose, quat_mul, yaw_to_quat
from tamp_mj.taskfile import Segment, TaskPlan

if TYPE_CHECKING:
    from tamp_mj.controls import ControlSet
    from tamp_mj.motion import MotionResult
    from tamp_mj.task import GroundAction
    from tamp_mj.world import World

DEFAULT_MAX_ROUNDS = 8
#: Height (m) above a Pose or Poseregion sample at which an object is let go: IK is only
#: accurate to a few millimetres, and an object pressed into its support would be a
#: collision under dynamics.
RELEASE_HEIGHT = 0.005
#: Poseregion samples tried per Place (each solved by IK).
REGION_SAMPLES = 24
_SAME_CONFIG = 1e-6
#: Clearances (m) from the scene a motion keeps when its ends allow (see :func:`solve`):
#: planned paths are followed with some tracking error under dynamics.
CLEARANCES = (0.02, 0.01)
#: Share of the time limit a motion query gets with clearance before the fallback.
CLEARANCE_TIME_SHARE = 0.2
#: Tool travel (m) of the straight stretch next to a grasp or place configuration: at most
#: the first, at least the second.
APPROACH_DISTANCE = 0.15
MIN_APPROACH_DISTANCE = 0.05
#: Largest joint change (rad or m) allowed between a grasp configuration and its
#: offset configuration (a larger one means IK jumped to another arm posture).
_MAX_OFFSET_JOINT_CHANGE = 0.8


#: Outcome of a computed candidate without a straight approach or retreat (tried last).
NO_STRAIGHT_APPROACH = "no straight approach or retreat"
#: A tool pose moved by a distance (m): how the tool leaves a grasp or place configuration.
Offset = Callable[[Pose, float], Pose]
#: IK step (m) when following an offset: one solve per step, each seeded by the last.
_OFFSET_STEP = 0.05


def back_off(tool: Pose, distance: float) -> Pose:
    """The tool pulled back along its approach axis (tool z)."""
    return tool * Pose(np.array([0.0, 0.0, -distance]), np.array([1.0, 0.0, 0.0, 0.0]))


def lift(tool: Pose, distance: float) -> Pose:
    """The tool raised vertically (lifting what it holds off its support)."""
    return Pose(tool.pos + np.array([0.0, 0.0, distance]), tool.quat)


class TampStatus(Enum):
    SOLVED = "solved"
    TASK_UNSOLVABLE = "task_unsolvable"      # the task planner finds no plan at all
    GEOMETRY_FAILED = "geometry_failed"      # task plans exist, none could be grounded


@dataclass(slots=True)
class StageTimes:
    """Seconds per stage of a solve (summed over all rounds)."""

    validation: float = 0.0        # loading the scene and checking the configuration
    task_planning: float = 0.0
    grasp_selection: float = 0.0   # IK, candidate validity checks, region sampling
    motion_planning: float = 0.0   # plan_motion's plan_time (checks + planner)
    simplification: float = 0.0    # plan_motion's simplify_time
    total: float = 0.0

    def to_dict(self) -> dict[str, float]:
        return {k: round(getattr(self, k), 6) for k in self.__slots__}  # type: ignore[attr-defined]


@dataclass(slots=True)
class CandidateReport:
    name: str
    source: str           # "config", "ik-transform", "ik-cylinder", "ik-pose", "ik-region"
    outcome: str          # "chosen" or why it was rejected

    def to_dict(self) -> dict[str, str]:
        return {"name": self.name, "source": self.source, "outcome": self.outcome}


@dataclass(slots=True)
class MotionReport:
    purpose: str          # "connect", "approach", "approach-final", "retreat-first", ...
    status: str
    planner: str
    rows: int
    checks: int
    plan_time: float
    simplify_time: float
    clearance: float      # m kept from the scene by the world it was planned in
    message: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "purpose": self.purpose, "status": self.status, "planner": self.planner,
            "rows": self.rows, "checks": self.checks, "plan_time": round(self.plan_time, 6),
            "simplify_time": round(self.simplify_time, 6), "clearance": self.clearance,
            "message": self.message,
        }


@dataclass(slots=True)
class ActionReport:
    """How one ground action was grounded (or why it could not be)."""

    action: str
    kind: str
    element_line: int | None
    ok: bool = False
    reason: str = ""
    chosen: str | None = None
    candidates: list[CandidateReport] = field(default_factory=list)
    motions: list[MotionReport] = field(default_factory=list)
    grasp_time: float = 0.0
    object_pose: list[float] | None = None   # where a Place left the object (x y z qx qy qz qw)

    def to_dict(self) -> dict[str, Any]:
        return {
            "action": self.action, "kind": self.kind, "element_line": self.element_line,
            "ok": self.ok, "reason": self.reason, "chosen": self.chosen,
            "candidates": [c.to_dict() for c in self.candidates],
            "motions": [m.to_dict() for m in self.motions],
            "times": {
                "grasp_selection": round(self.grasp_time, 6),
                "motion_planning": round(sum(m.plan_time for m in self.motions), 6),
                "simplification": round(sum(m.simplify_time for m in self.motions), 6),
            },
            "checks": sum(m.checks for m in self.motions),
            "object_pose": self.object_pose,
        }


@dataclass(slots=True)
class RoundReport:
    """One task plan and the action where its grounding stopped (None: it all worked)."""

    plan: list[str]
    failed_action: str | None
    reason: str
    actions: list[ActionReport]

    def to_dict(self) -> dict[str, Any]:
        failed = [a.to_dict() for a in self.actions if not a.ok]
        return {
            "plan": self.plan, "failed_action": self.failed_action, "reason": self.reason,
            "failed": failed[0] if failed else None,
        }


@dataclass(slots=True)
class TampResult:
    """Outcome of :func:`solve`. ``plan``/``segments``/``task_plan`` are set when solved."""

    status: TampStatus
    reason: str
    plan: list[GroundAction] | None
    segments: list[Segment]
    task_plan: TaskPlan | None
    times: StageTimes
    rounds: list[RoundReport]
    seed: int
    planner: str
    final_objects: dict[str, Pose] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status is TampStatus.SOLVED

    @property
    def actions(self) -> list[ActionReport]:
        """Per-action reports of the last round (the successful one when solved)."""
        return self.rounds[-1].actions if self.rounds else []

    def plan_text(self) -> str:
        """The task plan in IPC format (one action per line, then the cost)."""
        steps = self.plan or []
        return "".join(f"{a}\n" for a in steps) + f"; cost = {len(steps)} (unit cost)\n"

    def to_dict(self) -> dict[str, Any]:
        return {
            "status": self.status.value,
            "reason": self.reason,
            "seed": self.seed,
            "planner": self.planner,
            "plan": [str(a) for a in self.plan] if self.plan else None,
            "times": self.times.to_dict(),
            "segments": [
                {"kind": s.kind, "rows": len(s.path), "object": s.object, "link": s.link,
                 "action": s.action, "marks": [list(m) for m in s.marks]}
                for s in self.segments
            ],
            "actions": [a.to_dict() for a in self.actions],
            "rounds": [r.to_dict() for r in self.rounds],
            "final_objects": {n: p.to_xyz_xyzw() for n, p in self.final_objects.items()},
        }


class GroundingFailure(TampError):
    """An action could not be grounded (internal to the client: triggers backtracking)."""


@dataclass(slots=True)
class _Piece:
    """One planned path of one action; ``ends`` on the action's last one."""

    kind: str
    path: np.ndarray
    object: str | None
    link: str | None
    action: str
    ends: bool = False


@dataclass(slots=True)
class _Held:
    obj: str
    link: str
    grasp: str
    relative: Pose  # object in the link frame
    base_yaw: float  # of the robot when it grasped


@dataclass(frozen=True, slots=True)
class _Aside:
    """A resting object that a motion's end is next to by design, and the way it is pushed
    for the motion's clearance queries (a unit vector: away from the other end)."""

    obj: str
    direction: np.ndarray


class _Client:
    """Grounds task plans in one world; owns the world's state while solving."""

    def __init__(self, config: TampConfig, world: World, clearances: tuple[float, ...], *,
                 seed: int, planner: str, time_limit: float, times: StageTimes) -> None:
        self.config = config
        self.world = world
        self.clearances = sorted((c for c in clearances if c > 0), reverse=True)
        self.seed = seed
        self.planner = planner
        self.time_limit = time_limit
        self.times = times
        self.control_sets: dict[Path, ControlSet] = {}
        self.queries = 0
        self.scene_poses = {name: world.object_pose(name) for name in world.objects}
        self.q_home = np.asarray(world.config(), dtype=float).copy()

    # ---- state ----------------------------------------------------------------------------

    def control_set(self, ref: FileRef | None) -> ControlSet:
        from tamp_mj.controls import load_control_set

        if ref is None:
            raise TampError("an action has no <Cont> control file")
        if ref.path not in self.control_sets:
            self.control_sets[ref.path] = load_control_set(ref.path, self.world.robot)
        return self.control_sets[ref.path]

    def reset(self) -> np.ndarray:
        """Initial state of the configuration: objects placed, nothing held; returns q0."""
        for held in list(self.world.attached):
            self.world.detach(held)
        for name, pose in self.initial_objects().items():
            self.world.set_object_pose(name, pose)
        q = self.q_home.copy()
        for robot in self.config.robots:
            # as in Kautham, the joints the control file does not move sit at its offsets
            if robot.control_file is not None:
                q = self.control_set(robot.control_file).to_config(
                    np.asarray(robot.controls.values)
                )
        self.world.set_config(q)
        return q

    def attach(self, obj: str, link: str, q: np.ndarray) -> Pose:
        """Attach ``obj`` to ``link`` at configuration ``q``; its pose in the link frame."""
        self.world.set_config(q)
        return self.world.attach(obj, link)

    def detach(self, obj: str, q: np.ndarray) -> None:
        self.world.set_config(q)
        self.world.detach(obj)

    def initial_objects(self) -> dict[str, Pose]:
        poses = dict(self.scene_poses)
        for obj in self.config.objects:
            poses[obj.body] = obj.pose
        return poses

    def next_seed(self) -> int:
        self.queries += 1
        return self.seed * 1000 + self.queries

    # ---- motions --------------------------------------------------------------------------

    def is_clear(self, clearance: float, *configs: np.ndarray) -> bool:
        """Whether the robot, and what it carries, keep ``clearance`` from the scene at
        every one of ``configs``."""
        with self.world.keeping(clearance, clearance):
            return all(self.world.is_valid(q) for q in configs)

    def motion(self, cset: ControlSet, start: np.ndarray, goal: np.ndarray, purpose: str,
               report: ActionReport, *, share: float = 1.0,
               aside: _Aside | None = None, fallback: bool = True) -> MotionResult:
        """Plan with the largest clearance both ends allow, carried object included (paths
        that keep away from the scene survive tracking errors); at the world's own
        clearance (contact distance) when none does or that fails, unless not ``fallback``.
        ``share`` of the time limit is given to the query at contact distance. ``aside``: a
        resting object one end is next to by design (just released, or about to be
        grasped); when no clearance is kept from it as it is, the clearance queries take it
        as pushed away from that end by the clearance kept, and the path must still not
        touch it where it is (checked at contact distance)."""
        from tamp_mj.motion import MotionResult, MotionStatus, path_collision, plan_motion

        def clear(c: float, pushed: _Aside | None) -> bool:
            with self.set_aside(pushed, c):
                return self.is_clear(c, start, goal)

        levels: list[tuple[float, _Aside | None]] = [(c, None) for c in self.clearances]
        levels += [(c, aside) for c in self.clearances] if aside is not None else []
        kept, pushed = next(((c, a) for c, a in levels if clear(c, a)), (None, None))
        if kept is None and not fallback:
            return MotionResult(MotionStatus.NO_SOLUTION, None, 0.0, 0.0, 0,
                                "no clearance at its ends")
        for clearance in ([kept] if kept is not None else []) + ([None] if fallback else []):
            # with clearance it is only worth a short try: contact distance is the fallback
            limit = self.time_limit * (share if clearance is None else CLEARANCE_TIME_SHARE)
            with ExitStack() as stack:
                if clearance is not None:
                    stack.enter_context(self.world.keeping(clearance, clearance))
                    stack.enter_context(self.set_aside(pushed, clearance))
                result = plan_motion(self.world, cset, start, goal, planner=self.planner,
                                     time_limit=limit, seed=self.next_seed())
            if result.path is not None and clearance is not None and pushed is not None:
                checks, why = path_collision(self.world, result.path)
                result.checks += checks
                if why:
                    result.status, result.path = MotionStatus.NO_SOLUTION, None
                    result.message = f"near {pushed.obj}: {why}"
            self.times.motion_planning += result.plan_time
            self.times.simplification += result.simplify_time
            report.motions.append(MotionReport(
                purpose, result.status.value, result.planner,
                0 if result.path is None else len(result.path), result.checks,
                result.plan_time, result.simplify_time,
                self.world.clearance if clearance is None else clearance, result.message,
            ))
            if result.ok:
                break
        return result

    @contextmanager
    def set_aside(self, aside: _Aside | None, distance: float) -> Iterator[None]:
        """The resting object of ``aside`` pushed ``distance`` along its direction for the
        block (None: nothing changes)."""
        if aside is None:
            yield
            return
        pose = self.world.object_pose(aside.obj)
        self.world.set_object_pose(aside.obj,
                                   Pose(pose.pos + distance * aside.direction, pose.quat))
        try:
            yield
        finally:
            self.world.set_object_pose(aside.obj, pose)

    def reach(self, cset: ControlSet, q_far: np.ndarray, q_near: np.ndarray,
              offsets: tuple[Offset, ...], purpose: str, report: ActionReport,
              *, outward: bool, strict: bool = False, obj: str | None = None
              ) -> tuple[np.ndarray | None, str]:
        """Path between a region configuration (``q_far``) and a grasp or place one
        (``q_near``), or None and why. It passes through a configuration where the tool is
        at an offset of its pose at ``q_near`` (the first of ``offsets`` that ends clear of the
        scene, else the first that exists), so the stretch next to ``q_near`` is a short
        straight move of the tool and the rest can keep clear of the scene; without such a
        configuration (no IK solution, no path) it is one plain motion, unless an object is
        carried (at contact distance it could slide along its support: the candidate is
        rejected). ``strict`` asks for an offset configuration clear of the scene and two
        paths through it, the long one keeping clearance, or nothing. ``obj``, the object
        grasped or placed at ``q_near``, is, while it rests there and only where needed,
        pushed on along the short leg by the clearance kept in the clearance queries of the
        long leg (see :meth:`motion`): the offset configuration is next to it by design (a
        back-off cut short ends just above a released can), and counting it as it is would
        plan the whole leg at contact distance."""
        resting = obj if obj is not None and obj not in self.world.attached else None
        carrying = bool(self.world.attached)
        q_mid, clear, aside = None, False, None
        for offset in offsets:
            q = self.offset_config(cset, q_near, offset)
            if q is not None and self.clearances:
                aside = self.aside(resting, q_near, q)
                clear = self.is_clear(self.clearances[-1], q)
                if not clear and aside is not None:
                    with self.set_aside(aside, self.clearances[-1]):
                        clear = self.is_clear(self.clearances[-1], q)
                if clear:
                    q_mid = q
                    break
            q_mid = q if q_mid is None else q_mid
        if strict and self.clearances and not clear:
            return None, NO_STRAIGHT_APPROACH
        if q_mid is not None:
            aside = self.aside(resting, q_near, q_mid)
            legs = ([(q_near, q_mid, f"{purpose}-first"), (q_mid, q_far, purpose)] if outward
                    else [(q_far, q_mid, purpose), (q_mid, q_near, f"{purpose}-final")])
            paths: list[np.ndarray] = []
            for a, b, label in legs:
                # the short leg is meant to be straight: no long search when it is not
                near = label != purpose
                result = self.motion(cset, a, b, label, report,
                                     share=CLEARANCE_TIME_SHARE if near else 1.0,
                                     aside=None if near else aside,
                                     fallback=near or not strict)
                if result.path is None or (near and carrying and result.planner != "direct"):
                    break  # a carried object only leaves or nears its support straight
                paths.append(result.path)
            else:
                return np.vstack([paths[0], paths[1][1:]]), ""
        if strict or carrying:
            return None, NO_STRAIGHT_APPROACH
        a, b = (q_near, q_far) if outward else (q_far, q_near)
        result = self.motion(cset, a, b, purpose, report)
        return result.path, "" if result.ok else f"no {purpose} path: {result.status.value}"

    def aside(self, obj: str | None, q_near: np.ndarray, q_mid: np.ndarray) -> _Aside | None:
        """``obj`` (resting next to the tool at ``q_near``) seen from ``q_mid``: pushed on
        the way the tool went from ``q_mid`` to ``q_near``."""
        if obj is None:
            return None
        way = self.world.tool_pose(q_near).pos - self.world.tool_pose(q_mid).pos
        norm = float(np.linalg.norm(way))
        return _Aside(obj, way / norm) if norm > 1e-9 else None

    def offset_config(self, cset: ControlSet, q: np.ndarray, offset: Offset
                      ) -> np.ndarray | None:
        """IK for the tool at ``offset`` of its pose at ``q``, followed from ``q`` in small
        steps without restarts (so the arm keeps its posture) up to APPROACH_DISTANCE, or as
        far as the arm gets beyond MIN_APPROACH_DISTANCE; None when it gets less far."""
        from tamp_mj.ik import solve_ik

        t0 = time.perf_counter()
        tool = self.world.tool_pose(q)
        steps = int(np.ceil(APPROACH_DISTANCE / _OFFSET_STEP))
        reached, q_mid = 0.0, q
        for k in range(1, steps + 1):
            distance = APPROACH_DISTANCE * k / steps
            q_next = solve_ik(self.world, cset, offset(tool, distance), q_mid,
                              seed=self.next_seed(), restarts=0)
            if q_next is None or np.max(np.abs(q_next - q)) > _MAX_OFFSET_JOINT_CHANGE:
                break
            reached, q_mid = distance, q_next
        self.times.grasp_selection += time.perf_counter() - t0
        return q_mid if reached >= MIN_APPROACH_DISTANCE - 1e-9 else None

    def connect(self, cset: ControlSet, q: np.ndarray, start: np.ndarray, pieces: list[_Piece],
                report: ActionReport, held: _Held | None) -> np.ndarray:
        """Move from the current ``q`` to the action's ``start`` when they differ; returns
        where the robot then is (``q`` itself when it is ``start`` up to a full yaw turn)."""
        gap = np.abs(q - start)
        gap[2] = abs(float(np.angle(np.exp(1j * (q[2] - start[2])))))  # yaw is an angle
        if np.max(gap) <= _SAME_CONFIG:
            return q
        path = self.required_path(cset, q, start, "connect", report,
                                  "cannot reach the action's start configuration")
        self.add(pieces, path, held, report.action)
        return path[-1].copy()  # the same configuration, yaw as the path has it

    def required_path(self, cset: ControlSet, start: np.ndarray, goal: np.ndarray,
                      purpose: str, report: ActionReport, failure: str) -> np.ndarray:
        """The path of a motion the action cannot do without (GroundingFailure if none)."""
        result = self.motion(cset, start, goal, purpose, report)
        if not result.ok or result.path is None:
            raise GroundingFailure(f"{failure}: {result.status.value} ({result.message})")
        return result.path

    @staticmethod
    def add(pieces: list[_Piece], path: np.ndarray, held: _Held | None, action: str) -> None:
        if held is None:
            pieces.append(_Piece("transit", path, None, None, action))
        else:
            pieces.append(_Piece("transfer", path, held.obj, held.link, action))

    def config_of(self, cset: ControlSet, controls: Controls | tuple[float, ...],
                  q_ref: np.ndarray) -> np.ndarray:
        values = controls.values if isinstance(controls, Controls) else controls
        return np.asarray(cset.to_config(np.asarray(values, dtype=float), q_ref), dtype=float)

    # ---- candidates -----------------------------------------------------------------------

    def ik(self, cset: ControlSet, target: Pose, q_init: np.ndarray) -> np.ndarray | None:
        from tamp_mj.ik import solve_ik

        return solve_ik(self.world, cset, target, q_init, seed=self.next_seed(),
                        collision_free=True)

    def pick_candidates(self, spec: ActionSpec, cset: ControlSet, obj: str,
                        q_region: np.ndarray) -> Iterator[tuple[str, str, np.ndarray | None]]:
        """(name, source, configuration or None when IK found nothing), lazily, in order."""
        for grasp in spec.grasps:
            yield grasp.name, "config", self.config_of(cset, grasp.values, q_region)
        if spec.grasps:
            return
        obj_pose = spec.pose.pose if spec.pose is not None else self.world.object_pose(obj)
        if spec.grasp_transforms:
            for gt in spec.grasp_transforms:
                yield gt.name, "ik-transform", self.ik(cset, obj_pose * gt.transform, q_region)
            return
        axis_pose, radius, height = object_cylinder(self.world, obj, obj_pose)
        from tamp_mj.ik import cylinder_grasps

        facing = (float(q_region[0]), float(q_region[1]))  # the robot base, world xy
        for i, target in enumerate(cylinder_grasps(axis_pose, radius, height, facing=facing)):
            yield f"cylinder{i}", "ik-cylinder", self.ik(cset, target, q_region)

    def place_candidates(self, spec: ActionSpec, cset: ControlSet, held: _Held,
                         q_region: np.ndarray) -> Iterator[tuple[str, str, np.ndarray | None]]:
        same = [g for g in spec.grasps if g.name == held.grasp]
        for grasp in same or spec.grasps:
            yield grasp.name, "config", self.config_of(cset, grasp.values, q_region)
        if spec.grasps:
            return
        link_to_tool = self.world.link_pose(held.link, q_region).inverse() * (
            self.world.tool_pose(q_region))
        tool_in_object = held.relative.inverse() * link_to_tool
        yaws = upright_yaws(float(q_region[2]) - held.base_yaw)
        drop = np.array([0.0, 0.0, RELEASE_HEIGHT])
        if spec.pose is not None:
            given = spec.pose.pose
            for yaw in yaws:
                pose = Pose(given.pos + drop, quat_mul(yaw_to_quat(yaw), given.quat))
                yield (_yaw_name("pose", yaw), "ik-pose",
                       self.ik(cset, pose * tool_in_object, q_region))
        region = spec.pose_region
        if region is None:
            return
        rng = np.random.default_rng([self.seed, self.next_seed()])
        upright = np.asarray(region.quat)
        for i in range(REGION_SAMPLES):
            x = rng.uniform(region.xmin, region.xmax)
            y = rng.uniform(region.ymin, region.ymax)
            yaw = yaws[i % len(yaws)]
            pose = Pose(np.array([x, y, region.z]) + drop, quat_mul(yaw_to_quat(yaw), upright))
            yield (_yaw_name(f"region{i}", yaw), "ik-region",
                   self.ik(cset, pose * tool_in_object, q_region))

    def first_feasible(self, candidates: Iterator[tuple[str, str, np.ndarray | None]],
                       report: ActionReport) -> Iterator[tuple[CandidateReport, np.ndarray]]:
        """Collision-free candidates, timing the selection work (IK, checks)."""
        while True:
            t0 = time.perf_counter()
            try:
                name, source, q = next(candidates)
            except StopIteration:
                self.add_grasp_time(report, t0)
                return
            entry = CandidateReport(name, source, "")
            report.candidates.append(entry)
            if q is None:
                entry.outcome = "no collision-free IK solution"
            elif not self.world.is_valid(q):
                pairs = self.world.collisions(q)
                entry.outcome = "in collision: " + ", ".join(f"{a}/{b}" for a, b in pairs)
            self.add_grasp_time(report, t0)
            if entry.outcome:
                continue
            assert q is not None
            yield entry, q

    def choose(self, candidates: Iterator[tuple[str, str, np.ndarray | None]],
               report: ActionReport, attempt: Callable[[CandidateReport, np.ndarray, bool], bool]
               ) -> bool:
        """Try the collision-free candidates in order with ``attempt(entry, q, strict)``.

        A candidate computed by the client (IK) must first also have a straight approach
        and a path keeping clearance beyond it (``strict``): those without are tried again,
        without it, only when no other candidate works. A candidate given in the
        configuration is tried once, as given.
        """
        deferred: list[tuple[CandidateReport, np.ndarray]] = []
        for entry, q in self.first_feasible(candidates, report):
            strict = entry.source != "config"
            if attempt(entry, q, strict):
                entry.outcome, report.chosen = "chosen", entry.name
                return True
            if entry.outcome == NO_STRAIGHT_APPROACH:
                deferred.append((entry, q))
        for entry, q in deferred:
            if attempt(entry, q, False):
                entry.outcome, report.chosen = "chosen (no straight approach)", entry.name
                return True
        return False

    def add_grasp_time(self, report: ActionReport, t0: float) -> None:
        dt = time.perf_counter() - t0
        report.grasp_time += dt
        self.times.grasp_selection += dt

    # ---- actions --------------------------------------------------------------------------

    def pick(self, match: ActionMatch, q: np.ndarray, held: _Held | None,
             pieces: list[_Piece], report: ActionReport) -> tuple[np.ndarray, _Held | None]:
        spec = match.spec
        if held is not None:
            raise GroundingFailure(f"the robot already holds {held.obj}")
        if spec.region_controls is None:
            raise GroundingFailure("the Pick has no <Regioncontrols>")
        cset = self.control_set(spec.control_file)
        obj = resolve_object(spec, self.config, self.world)
        link = resolve_link(spec.link, self.world)
        q_region = self.config_of(cset, spec.region_controls, q)
        q_region = self.connect(cset, q, q_region, pieces, report, None)
        grasped: list[_Held] = []  # what the last attempt attached

        def attempt(entry: CandidateReport, q_grasp: np.ndarray, strict: bool) -> bool:
            def grasp() -> _Held:
                relative = self.attach(obj, link, q_grasp)
                grasped[:] = [_Held(obj, link, entry.name, relative, float(q_grasp[2]))]
                return grasped[0]

            return self.visit(cset, q_region, q_grasp, entry, report, pieces, strict,
                              obj=obj, approach=(back_off,), retreat=(lift, back_off), held=None,
                              change=grasp, undo=lambda: self.detach(obj, q_grasp))

        if self.choose(self.pick_candidates(spec, cset, obj, q_region), report, attempt):
            return q_region, grasped[0]
        raise GroundingFailure(_no_candidate(report, "grasp"))

    def place(self, match: ActionMatch, q: np.ndarray, held: _Held | None,
              pieces: list[_Piece], report: ActionReport) -> tuple[np.ndarray, _Held | None]:
        spec = match.spec
        obj = resolve_object(spec, self.config, self.world)
        if held is None or held.obj != obj:
            raise GroundingFailure(f"the robot does not hold {obj}")
        if spec.region_controls is None:
            raise GroundingFailure("the Place has no <Regioncontrols>")
        cset = self.control_set(spec.control_file)
        q_region = self.config_of(cset, spec.region_controls, q)
        q_region = self.connect(cset, q, q_region, pieces, report, held)
        carried = held

        def attempt(entry: CandidateReport, q_place: np.ndarray, strict: bool) -> bool:
            def release() -> None:
                self.detach(obj, q_place)

            return self.visit(cset, q_region, q_place, entry, report, pieces, strict,
                              obj=obj, approach=(lift, back_off), retreat=(back_off, lift),
                              held=carried,
                              change=release, undo=lambda: self.attach(obj, carried.link, q_place))

        if self.choose(self.place_candidates(spec, cset, held, q_region), report, attempt):
            report.object_pose = self.world.object_pose(obj).to_xyz_xyzw()
            return q_region, None
        raise GroundingFailure(_no_candidate(report, "place configuration"))

    def visit(self, cset: ControlSet, q_region: np.ndarray, q_near: np.ndarray,
              entry: CandidateReport, report: ActionReport, pieces: list[_Piece], strict: bool,
              *, obj: str, approach: tuple[Offset, ...], retreat: tuple[Offset, ...],
              held: _Held | None, change: Callable[[], _Held | None],
              undo: Callable[[], object]) -> bool:
        """Region configuration -> grasp or place configuration ``q_near`` of ``obj`` ->
        region configuration, holding ``held`` on the way in and what ``change()`` (attach
        or detach at ``q_near``) returns on the way out. Adds both paths and returns True, or
        reverts the change (``undo()``), records why in ``entry`` and returns False."""
        path_in, why = self.reach(cset, q_region, q_near, approach, "approach", report,
                                  outward=False, strict=strict, obj=obj)
        if path_in is None:
            entry.outcome = why
            return False
        held_out = change()
        path_out, why = self.reach(cset, q_region, q_near, retreat, "retreat", report,
                                   outward=True, strict=strict, obj=obj)
        if path_out is None:
            undo()
            entry.outcome = why
            return False
        self.add(pieces, path_in, held, report.action)
        self.add(pieces, path_out, held_out, report.action)
        return True

    def move(self, match: ActionMatch, q: np.ndarray, held: _Held | None,
             pieces: list[_Piece], report: ActionReport) -> tuple[np.ndarray, _Held | None]:
        if match.from_controls is None or match.to_controls is None:
            raise GroundingFailure("the Move needs two configurations")
        cset = self.control_set(match.spec.control_file)
        q_from = self.config_of(cset, match.from_controls, q)
        q_to = self.config_of(cset, match.to_controls, q)
        q_from = self.connect(cset, q, q_from, pieces, report, held)
        path = self.required_path(cset, q_from, q_to, "move", report, "no base path")
        self.add(pieces, path, held, report.action)
        report.chosen = "to" if not match.reversed else "to (Move used in reverse)"
        return path[-1].copy(), held  # a wrapped yaw stays as the path left it

    def ground(self, plan: list[GroundAction]) -> tuple[list[_Piece], RoundReport]:
        """Ground a whole task plan from the initial state."""
        q = self.reset()
        held: _Held | None = None
        pieces: list[_Piece] = []
        reports: list[ActionReport] = []
        handlers = {"pick": self.pick, "place": self.place, "move": self.move}
        for action in plan:
            match = self.config.find_action(action.name, action.args)
            label = str(action)
            report = ActionReport(label, action.name.lower(),
                                  match.spec.source.line if match else None)
            reports.append(report)
            try:
                if match is None and is_stay(action.name, action.args):
                    report.ok, report.chosen = True, "stay (no motion)"
                    continue
                if match is None:
                    raise GroundingFailure("no element of the configuration grounds it")
                handler = handlers.get(match.spec.kind)
                if handler is None:
                    raise GroundingFailure(f"no grounding for {match.spec.kind!r} actions")
                before = len(pieces)
                q, held = handler(match, q, held, pieces, report)
                if len(pieces) > before:
                    pieces[-1].ends = True
                self.world.set_config(q)
            except GroundingFailure as exc:
                report.reason = str(exc)
                return pieces, RoundReport([str(a) for a in plan], label, report.reason,
                                           reports)
            report.ok = True
        return pieces, RoundReport([str(a) for a in plan], None, "", reports)


def object_cylinder(world: World, obj: str, obj_pose: Pose) -> tuple[Pose, float, float]:
    """(bottom-centre pose with z on the axis, radius, height) of the object's graspable
    cylinder: the tallest cylinder geom of its body that fits the open gripper."""
    import mujoco

    from tamp_mj.ik import GRIPPER_MAX_OPENING

    model = world.physics_model  # collision bits as authored (the planning copy's change)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, obj)
    best: tuple[float, int] | None = None
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != body or model.geom_type[g] != mujoco.mjtGeom.mjGEOM_CYLINDER:
            continue
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue  # visual only
        radius, half = float(model.geom_size[g][0]), float(model.geom_size[g][1])
        if 2 * radius <= GRIPPER_MAX_OPENING and (best is None or half > best[0]):
            best = (half, g)
    if best is None:
        raise GroundingFailure(f"{obj} has no cylinder that fits the gripper to grasp by IK; "
                               "give <Graspconf> or <Grasptransf> candidates")
    half, g = best
    local = Pose(model.geom_pos[g], model.geom_quat[g]) * Pose(np.array([0.0, 0.0, -half]),
                                                               np.array([1.0, 0.0, 0.0, 0.0]))
    return obj_pose * local, float(model.geom_size[g][0]), 2 * half


def upright_yaws(turn: float) -> list[float]:
    """Turns about the vertical tried for a placed object, in order: none (the pose as
    given), ``turn`` (the robot's own turn since the grasp, which keeps the grasp where
    it was relative to the robot), then ``turn`` +- 30, 60 ... 180 degrees."""
    yaws = [0.0]
    for k in (0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6):
        yaw = float(np.angle(np.exp(1j * (turn + k * np.pi / 6))))
        if all(abs(np.angle(np.exp(1j * (yaw - y)))) > 1e-3 for y in yaws):
            yaws.append(yaw)
    return yaws


def _yaw_name(name: str, yaw: float) -> str:
    return name if yaw == 0.0 else f"{name}-yaw{np.degrees(yaw):+.0f}"


def _no_candidate(report: ActionReport, what: str) -> str:
    if not report.candidates:
        return f"no {what} candidates"
    tried = "; ".join(f"{c.name}: {c.outcome}" for c in report.candidates)
    return f"no feasible {what} ({tried})"


@dataclass(slots=True)
class _Block:
    """A task-file segment being assembled from pieces."""

    kind: str
    rows: list[np.ndarray]
    object: str | None
    link: str | None
    actions: list[str]
    marks: list[tuple[int, str]] = field(default_factory=list)

    def segment(self) -> Segment:
        return Segment(self.kind, np.vstack(self.rows), self.object, self.link,  # type: ignore[arg-type]
                       " ".join(self.actions), tuple(self.marks))


def _segments(pieces: list[_Piece]) -> list[Segment]:
    """Task-file segments: one Transfer per carried stretch (Kautham's MOVE extends the
    open Transfer), transits merged within an action; each segment marks the rows where
    actions end (a Transfer spans the end of a pick, a move and the start of a place)."""
    blocks: list[_Block] = []
    length = 0  # rows of the last block
    for piece in pieces:
        last = blocks[-1] if blocks else None
        if last is not None and np.max(np.abs(last.rows[-1][-1] - piece.path[0])) > 1e-6:
            raise TampError(f"internal: {piece.action} starts away from where the robot is")
        if last is not None and last.kind == piece.kind and (
            (piece.kind == "transfer" and (last.object, last.link) == (piece.object, piece.link))
            or last.actions[-1] == piece.action
        ):
            last.rows.append(piece.path[1:])
            length += len(piece.path) - 1
            if piece.action not in last.actions:
                last.actions.append(piece.action)
        else:
            last = _Block(piece.kind, [piece.path], piece.object, piece.link, [piece.action])
            blocks.append(last)
            length = len(piece.path)
        if piece.ends:
            last.marks.append((length - 1, piece.action))
    return [b.segment() for b in blocks]


def solve(
    config: TampConfig | str | Path,
    *,
    world: World | None = None,
    seed: int = 0,
    planner: str = "RRTConnect",
    time_limit: float = 5.0,
    max_rounds: int = DEFAULT_MAX_ROUNDS,
    clearances: tuple[float, ...] = CLEARANCES,
) -> TampResult:
    """Solve a TAMP configuration: task plan, then ground every action (Algorithm 1).

    ``time_limit`` bounds each motion query and the task planner. A configuration given as
    a path is parsed and validated first (:class:`ConfigError` on the first problem).
    ``world`` reuses a loaded scene (its state is changed; its clearances are raised for
    clearance queries and restored after each). A motion keeps the largest of
    ``clearances`` (m) from the scene that its two ends allow, carried object included, and
    is planned at the world's own clearance (contact distance for a plain
    ``World.load``) when none does (or none is given).
    """
    from tamp_mj.motion import resolve_planner
    from tamp_mj.task import PlanStatus, parse_domain, parse_problem, plan

    t_start = time.perf_counter()
    times = StageTimes()
    planner = resolve_planner(planner)
    if not isinstance(config, TampConfig):
        config = parse_config(config)
    t0 = time.perf_counter()
    loaded = validate_config(config, world=world)  # loads the scene when world is None
    if world is None:
        times.validation = time.perf_counter() - t0
        world = loaded
    assert config.domain is not None and config.problem is not None
    domain = quiet(parse_domain, config.domain.path)
    problem = quiet(parse_problem, config.problem.path, domain)
    client = _Client(config, world, clearances, seed=seed, planner=planner,
                     time_limit=time_limit, times=times)
    forbidden: set[tuple[str, ...]] = set()
    rounds: list[RoundReport] = []

    def finish(status: TampStatus, reason: str, plan_: list[GroundAction] | None,
               segments: list[Segment], task_plan: TaskPlan | None) -> TampResult:
        times.total = time.perf_counter() - t_start
        finals = {name: world.object_pose(name) for name in world.objects}
        return TampResult(status, reason, plan_, segments, task_plan, times, rounds, seed,
                          planner, finals)

    for _ in range(max_rounds):
        t0 = time.perf_counter()
        result = plan(domain, problem, time_limit=time_limit, forbidden=frozenset(forbidden))
        times.task_planning += time.perf_counter() - t0
        if result.status is not PlanStatus.SOLVED or result.plan is None:
            if not rounds:
                return finish(TampStatus.TASK_UNSOLVABLE,
                              f"the task planner finds no plan: {result.reason}", None, [], None)
            return finish(TampStatus.GEOMETRY_FAILED,
                          _failure_summary(rounds, f"no other task plan ({result.reason})"),
                          None, [], None)
        pieces, report = client.ground(result.plan)
        rounds.append(report)
        if report.failed_action is None:
            segments = _segments(pieces)
            task_plan = TaskPlan(config.scene.path if config.scene else Path(),
                                 client.initial_objects(), segments)
            return finish(TampStatus.SOLVED, "", list(result.plan), segments, task_plan)
        failed = next(a for a in result.plan if str(a) == report.failed_action)
        forbidden.add(failed.key)
    return finish(TampStatus.GEOMETRY_FAILED,
                  _failure_summary(rounds, f"gave up after {max_rounds} task plans"),
                  None, [], None)


def _failure_summary(rounds: list[RoundReport], ending: str) -> str:
    parts = [f"task plan {i + 1}: {r.failed_action} failed: {r.reason}"
             for i, r in enumerate(rounds)]
    return "; ".join([*parts, ending])

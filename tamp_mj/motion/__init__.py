"""Motion planning for one control set with OMPL, validity from the MuJoCo world model.

Planning coordinates: one dimension per control of the control set that moves a joint.
A control that drives several joints (the gripper control moves both fingers) is planned as
one dimension, the first joint it moves; the others follow it with the ratio the control
set defines. Bounds are the joint limits of ``world.robot``; the unlimited base yaw is a
wrapped angle, so the base turns whichever way is shorter. Joints outside the control set
stay as in ``start`` (the goal's values for them are ignored).

Validity is ``world.is_valid`` on the full configuration, so objects attached in the world
(``world.attach``) are carried along and checked: a transfer motion is an ordinary query
made while the object is attached.

Pipeline of :func:`plan_motion`: start/goal checks (colliding geoms named) -> direct
segment (when valid, returned without a planner run; ``planner == "direct"``) -> OMPL
(first exact solution; approximate ones are failures) -> shortcutting (seeded, bounded by
validity checks) -> interpolation to ``max_step`` -> dense re-validation of every row and of
configurations between rows, so that no robot point (link origins, tool site, carried object)
moves more than ``sweep_step`` between checks (:mod:`tamp_mj.motion.sweep`; a joint step
alone moves the fingertips by centimetres). OMPL checks edges at its own sample points, so
the re-validation can still fail: a direct segment then goes to the planner, a planned path
reruns the query with a derived seed (at most three runs, all within ``time_limit``); a path
that fails is never returned.

Determinism: each OMPL run reseeds OMPL from the seed (see
:mod:`tamp_mj.motion.ompl_backend`) and shortcutting draws from
``numpy.random.default_rng(seed)`` with a budget in checks, not seconds, so one seed gives
one path, in one process or across processes. Exceptions: PRM/PRM* (threaded), runs that
end on the time limit, and shortcutting stopped by its 0.25 s safety clock on an overloaded
machine.
"""

from __future__ import annotations

import builtins
import time
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from tamp_mj.errors import UnknownNameError
from tamp_mj.motion import path as paths
from tamp_mj.motion import sweep

if TYPE_CHECKING:
    from tamp_mj.controls import ControlSet
    from tamp_mj.world import World

# Kept in step with ompl_backend.PLANNER_CLASSES (that module is imported lazily). Not here:
# LazyPRM (not in the ompl 2.0.1 bindings), AORRTC (anytime: always runs to the time limit).
PLANNERS: tuple[str, ...] = (
    "RRTConnect",
    "RRT",
    "RRTstar",
    "PRM",
    "PRMstar",
    "KPIECE1",
    "BKPIECE1",
    "LBKPIECE1",
    "BITstar",
    "SORRTstar",
    "FMT",
    "BFMT",
)
# Kautham's planner names (``omplRRTConnect`` ...) accepted as aliases.
KAUTHAM_ALIASES: dict[str, str] = {f"ompl{name}": name for name in PLANNERS}
# Shortcutting budget in validity checks (~10 us each in the kitchen: about 15 ms; sweep checks
# of accepted shortcuts count too, so paths come out a little longer than with rows only).
SIMPLIFY_CHECKS = 1500
# OMPL's edge-check step as a multiple of max_step. 2 saves ~15 % of the planner's checks on
# the kitchen queries and no query needed a rerun in 80 (3 and 4 made 5-25 % fail 3 runs).
EDGE_RESOLUTION = 2.0
_ATTEMPTS = 3  # OMPL runs per query when a row of its path fails the dense re-validation


class MotionStatus(Enum):
    EXACT = "exact"
    APPROXIMATE = "approximate"
    TIMEOUT = "timeout"
    INVALID_START = "invalid_start"
    INVALID_GOAL = "invalid_goal"
    NO_SOLUTION = "no_solution"


@dataclass(slots=True)
class MotionResult:
    status: MotionStatus
    path: np.ndarray | None          # (N, 15) full configurations; None unless EXACT
    plan_time: float                 # s, everything but simplify_time (checks, planner runs)
    simplify_time: float             # s, shortcutting + interpolation + re-validation
    checks: int                      # world.is_valid calls made for this query
    message: str = ""
    planner: str = ""                # planner that produced the path, or "direct"
    waypoints: int = 0               # path rows before interpolation
    length: float = 0.0              # path length in planning coordinates

    @property
    def ok(self) -> bool:
        return self.status is MotionStatus.EXACT


def resolve_planner(name: str) -> str:
    """Canonical planner name for ``name`` or a Kautham alias; UnknownNameError otherwise."""
    if name in PLANNERS:
        return name
    if name in KAUTHAM_ALIASES:
        return KAUTHAM_ALIASES[name]
    raise UnknownNameError("planner", name, [*PLANNERS, *KAUTHAM_ALIASES])


@dataclass(frozen=True, slots=True)
class JointChart:
    """Planning coordinates of a control set: ``q = offset + mix @ x`` (an affine map).

    Joints outside the control set keep their value in ``q_ref``; a coupled joint's row of
    ``mix`` holds its ratio to the lead joint it follows.
    """

    q_ref: np.ndarray        # (15,) reference configuration (the query's start)
    lead: np.ndarray         # (d,) index into q of each planning dimension
    lower: np.ndarray        # (d,)
    upper: np.ndarray        # (d,)
    wrapped: np.ndarray      # (d,) bool
    followers: np.ndarray    # (f,) q indices of coupled joints
    mix: np.ndarray          # (15, d)
    offset: np.ndarray       # (15,)

    def to_q(self, x: np.ndarray) -> np.ndarray:
        """Full configuration(s) for planning point(s) ``x`` of shape (d,) or (N, d)."""
        return self.offset + np.asarray(x, dtype=float) @ self.mix.T

    def from_q(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(q, dtype=float)[..., self.lead]


def joint_chart(world: World, control_set: ControlSet, q_ref: np.ndarray) -> JointChart:
    """Planning dimensions of ``control_set``, found by probing its control-to-joint map."""
    q_ref = np.asarray(q_ref, dtype=float).copy()
    lower_all, upper_all, wrapped_all = joint_limits(world)
    c_ref = np.asarray(control_set.from_config(q_ref), dtype=float)
    columns: list[np.ndarray] = []
    lead: list[int] = []
    followers: list[int] = []
    for k in range(len(c_ref)):
        # Two interior control values a quarter apart: no clamping, and a wrapped joint
        # (yaw = 2 pi c, returned wrapped) moves by a quarter turn, not a full one.
        c_lo, c_hi = c_ref.copy(), c_ref.copy()
        c_lo[k], c_hi[k] = 0.25, 0.5
        dq = control_set.to_config(c_hi, q_ref) - control_set.to_config(c_lo, q_ref)
        dq[wrapped_all] = (dq[wrapped_all] + np.pi) % (2 * np.pi) - np.pi
        moved = np.flatnonzero(np.abs(dq) > 1e-12)
        if len(moved) == 0:
            continue
        lead.append(int(moved[0]))
        followers.extend(int(j) for j in moved[1:])
        columns.append(np.where(np.abs(dq) > 1e-12, dq / dq[moved[0]], 0.0))
    idx = np.array(lead, dtype=int)
    mix = np.column_stack(columns) if columns else np.zeros((len(q_ref), 0))
    wrapped = wrapped_all[idx]
    return JointChart(
        q_ref=q_ref,
        lead=idx,
        lower=lower_all[idx],
        upper=upper_all[idx],
        wrapped=wrapped,
        followers=np.array(followers, dtype=int),
        mix=mix,
        offset=q_ref - mix @ q_ref[idx],
    )


def joint_limits(world: World) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lower, upper, wrapped) per robot joint; unlimited joints are wrapped angles."""
    robot = world.robot
    return robot.lower, robot.upper, ~np.asarray(robot.limited, dtype=bool)


def _joint_names(control_set: ControlSet, n: int) -> tuple[str, ...]:
    names = [f"q[{i}]" for i in range(n)]
    for i, name in zip(control_set.joint_indices, control_set.dof_joints, strict=True):
        names[int(i)] = name
    return tuple(names)


def _limit_violations(chart: JointChart, x: np.ndarray, names: tuple[str, ...]) -> list[str]:
    bad = (~chart.wrapped) & ((x < chart.lower - 1e-9) | (x > chart.upper + 1e-9))
    return [
        f"{names[chart.lead[i]]}={x[i]:.4f} outside [{chart.lower[i]:.4f}, {chart.upper[i]:.4f}]"
        for i in np.flatnonzero(bad)
    ]


def _describe_invalid(world: World, q: np.ndarray) -> str:
    pairs = world.collisions(q)
    if not pairs:
        return "invalid (no contact pair reported)"
    return "in collision: " + ", ".join(f"{a}/{b}" for a, b in pairs)


def path_collision(world: World, rows: np.ndarray, *, sweep_step: float | None = sweep.SWEEP_STEP,
                   points: sweep.Points | None = None) -> tuple[int, str]:
    """(validity checks made, why the path collides or ""): every row of ``rows`` (full
    configurations) and, with ``sweep_step``, configurations between rows so that no robot
    point moves more than ``sweep_step`` between checks. ``points``: the tracked points
    (default: :func:`sweep.robot_points` of ``world`` as it is now, attached objects too)."""
    if sweep_step is not None and points is None:
        points = sweep.robot_points(world)
    checks = 0
    before = None
    for i, q in enumerate(rows):
        checks += 1
        if not world.is_valid(q):
            return checks, f"row {i} failed dense re-validation: {_describe_invalid(world, q)}"
        if points is None or sweep_step is None:
            continue
        now = points(q)
        if before is not None:
            for q_mid in sweep.between(rows[i - 1], q, before, now, sweep_step):
                checks += 1
                if not world.is_valid(q_mid):
                    return checks, (f"sweep from row {i - 1} to {i} failed dense re-validation: "
                                    f"{_describe_invalid(world, q_mid)}")
        before = now
    return checks, ""


def plan_motion(
    world: World,
    control_set: ControlSet,
    start: np.ndarray,
    goal: np.ndarray,
    *,
    planner: str = "RRTConnect",
    time_limit: float = 5.0,
    range: float | None = None,  # shadows the builtin: the contract's (and OMPL's) name
    seed: int = 0,
    simplify: bool = True,
    max_step: float = 0.05,
    direct: bool = True,
    sweep_step: float | None = sweep.SWEEP_STEP,
) -> MotionResult:
    """Plan a collision-free path from ``start`` to ``goal`` moving only ``control_set``.

    ``max_step`` bounds every joint's change between returned rows (joint units); every
    returned row has been checked, and so have configurations between rows at which no robot
    point moves more than ``sweep_step`` (m; None: rows only). OMPL itself checks edges
    every ``2 * max_step``. ``direct=False`` always runs the planner (benchmarks).
    """
    from tamp_mj.motion import ompl_backend

    name = resolve_planner(planner)
    t0 = time.perf_counter()
    start = np.asarray(start, dtype=float).copy()
    goal = np.asarray(goal, dtype=float)
    chart = joint_chart(world, control_set, start)
    if not ompl_backend.supports(name, chart.wrapped):
        valid = [p for p in PLANNERS if ompl_backend.supports(p, chart.wrapped)]
        raise UnknownNameError(f"planner for control set {control_set.name!r}", name, valid)
    joint_names = _joint_names(control_set, len(start))
    x_start, x_goal = chart.from_q(start), chart.from_q(goal)
    goal_q = chart.to_q(x_goal)
    checks = 0
    points = sweep.robot_points(world) if sweep_step is not None else None

    def refine(xs: np.ndarray) -> np.ndarray:
        """The sweep's planning points between consecutive planning points ``xs``."""
        if points is None or sweep_step is None:
            return xs[:0]
        tracked = [points(q) for q in chart.to_q(xs)]
        return np.concatenate([xs[:0]] + [
            sweep.between(xs[i - 1], xs[i], tracked[i - 1], tracked[i], sweep_step)
            for i in builtins.range(1, len(xs))
        ])

    def is_valid_x(x: np.ndarray) -> bool:
        nonlocal checks
        checks += 1
        return bool(world.is_valid(chart.to_q(x)))

    def failed(status: MotionStatus, message: str) -> MotionResult:
        return MotionResult(status, None, time.perf_counter() - t0, 0.0, checks, message, name)

    for status, x, q, label in (
        (MotionStatus.INVALID_START, x_start, start, "start"),
        (MotionStatus.INVALID_GOAL, x_goal, goal_q, "goal"),
    ):
        violations = _limit_violations(chart, x, joint_names)
        if violations:
            return failed(status, f"{label} outside joint limits: " + "; ".join(violations))
        checks += 1
        if not world.is_valid(q):
            return failed(status, f"{label} {_describe_invalid(world, q)}")
    coupled = chart.followers
    if len(coupled) and not np.allclose(goal_q[coupled], goal[coupled], atol=1e-6):
        return failed(
            MotionStatus.INVALID_GOAL,
            "goal breaks the control set's coupling of "
            + ", ".join(joint_names[i] for i in coupled),
        )

    def post_process(waypoints: np.ndarray, attempt_seed: int) -> tuple[np.ndarray | None, str]:
        """Shortcut, interpolate and re-validate every row: (rows, "") or (None, why)."""
        if simplify and len(waypoints) > 2:
            waypoints = paths.shortcut(
                waypoints,
                max_step,
                chart.wrapped,
                is_valid_x,
                np.random.default_rng(attempt_seed),
                max_checks=SIMPLIFY_CHECKS,
                refine=refine,
            )
        rows = chart.to_q(paths.interpolate(waypoints, max_step, chart.wrapped))
        nonlocal checks
        n, why = path_collision(world, rows, sweep_step=sweep_step, points=points)
        checks += n
        if why:
            return None, why
        nonlocal kept
        kept = waypoints
        return rows, ""

    kept = np.empty((0, len(chart.lead)))
    simplify_time = 0.0
    rows: np.ndarray | None = None
    used = "direct"
    outcome = "timeout"
    if direct and paths.segment_valid(x_start, x_goal, max_step, chart.wrapped, is_valid_x,
                                      refine):
        t1 = time.perf_counter()
        rows, outcome = post_process(np.array([x_start, x_goal]), seed)
        simplify_time = time.perf_counter() - t1
    if rows is None:
        used = name
        # OMPL samples its edges every EDGE_RESOLUTION * max_step (Euclidean, joint units);
        # every row of the final path is checked afterwards. A row that fails (a collision
        # between OMPL's samples) reruns the query with a derived seed, within time_limit.
        for attempt in builtins.range(_ATTEMPTS):
            remaining = time_limit - (time.perf_counter() - t0)
            if remaining <= 0:
                outcome = "timeout"
                break
            result = ompl_backend.solve(
                lower=chart.lower,
                upper=chart.upper,
                wrapped=chart.wrapped,
                start=x_start,
                goal=x_goal,
                is_valid=is_valid_x,
                resolution=EDGE_RESOLUTION * max_step,
                planner=name,
                time_limit=remaining,
                range_=range,
                seed=seed + attempt * 1_000_003,
            )
            outcome = result.status
            if result.waypoints is None:
                break
            t1 = time.perf_counter()
            waypoints = paths.unwrap(result.waypoints, chart.wrapped, x_start)
            rows, why = post_process(waypoints, seed + attempt * 1_000_003)
            simplify_time += time.perf_counter() - t1
            if rows is not None:
                break
            outcome = why
    plan_time = time.perf_counter() - t0 - simplify_time  # checks, OMPL, edge bookkeeping
    if rows is None:
        status = {
            "approximate": MotionStatus.APPROXIMATE,
            "timeout": MotionStatus.TIMEOUT,
        }.get(outcome, MotionStatus.NO_SOLUTION)
        return MotionResult(
            status, None, plan_time, simplify_time, checks, f"{used}: {outcome}", used
        )
    return MotionResult(
        MotionStatus.EXACT,
        rows,
        plan_time,
        simplify_time,
        checks,
        "",
        used,
        len(kept),
        paths.length(kept, chart.wrapped),
    )


__all__ = [
    "KAUTHAM_ALIASES",
    "PLANNERS",
    "JointChart",
    "MotionResult",
    "MotionStatus",
    "joint_chart",
    "path_collision",
    "plan_motion",
    "resolve_planner",
]

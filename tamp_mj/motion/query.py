"""One motion query: end checks, direct edge, OMPL runs, settling, shortcuts, re-validation
(the pipeline the package docstring describes)."""

from __future__ import annotations

import builtins
import math
import time
from contextlib import ExitStack
from typing import TYPE_CHECKING

import numpy as np

from tamp_mj.errors import TampError, UnknownNameError
from tamp_mj.motion import legs, sweep
from tamp_mj.motion import path as paths
from tamp_mj.motion.chart import (
    JointChart,
    joint_chart,
    joint_names,
    limit_violations,
    moved_joints,
)
from tamp_mj.motion.planners import OPTIMIZING_PLANNERS, PLANNERS, resolve_planner
from tamp_mj.motion.results import MotionResult, MotionStatus
from tamp_mj.motion.validity import RowChecker, describe_invalid
from tamp_mj.seeding import check_seed, child_rng, child_seed

if TYPE_CHECKING:
    from collections.abc import Callable

    from tamp_mj.controls import ControlSet
    from tamp_mj.motion import ompl_backend
    from tamp_mj.world import Indexable, World

# Shortcutting budget per query in validity checks (~10 us each in the kitchen: about 15 ms),
# greedy tries while settling and random shortcuts together, their sweep checks included.
SIMPLIFY_CHECKS = 1500
# Random shortcut attempts after settling, per waypoint of the settled path (its greedy
# pass has already taken the easy shortcuts), at most SHORTCUT_ATTEMPTS. On the paper's
# task 3 per waypoint gives paths 2 % longer than 60 attempts at about a quarter of the
# shortcutting's checks; none gives 18 % longer ones.
SHORTCUTS_PER_WAYPOINT = 3
SHORTCUT_ATTEMPTS = 60
# ... and within SHORTCUT_SHARE times the checks that settling the path at its rows took (a
# budget proportional to the path). Settling checks the sweep only after shortcutting; at
# 2 the paths of benchmarks/motion.py (20 seeds) are as short as when settling checked the
# sweep first and shortcuts had a quarter of its checks (base 1 % longer, the arm queries
# 1-6 % shorter) at 29-47 % fewer checks per query; at 1 they are up to 7 % longer.
SHORTCUT_SHARE = 2.0
# OMPL's edge-check step as a multiple of max_step, per run of a query: a run whose path
# cannot be settled is followed by one with finer checks. On the kitchen benchmark queries
# (40 seeds x 5) a first run at 4 (0.2 rad, 2 % of the arm space's extent) takes 30-45 %
# less time than at 2; settling repairs 63 of the 200 paths and 13 queries rerun (at 2:
# 24 and 4), all 200 succeed. 5 and 6 planned no faster (more repairs), and without the
# finer reruns narrow goals (a lateral grasp) failed now and then.
EDGE_RESOLUTIONS = (4.0, 2.0, 2.0)
# Edge-check step of the local OMPL runs that repair an edge failing the final criterion,
# as a multiple of max_step; at most _REPAIRS of them per path, each stopped after
# REPAIR_BUDGET checks (a failed repair costs less than a rerun that starts over) and after
# REPAIR_TIME_SHARE of the time limit (a safety net: an unreachable end checks nothing).
REPAIR_RESOLUTION = 2.0
_REPAIRS = 4
REPAIR_BUDGET = 1000
REPAIR_TIME_SHARE = 0.1
# Before that OMPL run a repair tries one waypoint: the edge's midpoint moved at random
# (normal per dimension, DETOUR_SPREAD times the edge's length, at least
# EDGE_RESOLUTIONS[0] * max_step), DETOUR_TRIES times, kept when it is valid and both
# halves pass at their rows (settling then checks them at the final criterion like any
# edge). The OMPL run extends its trees by REPAIR_RANGE times the edge's length (OMPL's
# default, a fifth of the whole space, gives detours as long as the path they repair).
# On the kitchen's top and lateral grasp queries (40 seeds) most failing edges end at the
# grasp, a finger grazing the can 0.02-0.06 rad before reaching it; the waypoint does a
# quarter to a third of the repairs at about 45 checks (an OMPL repair: 250-350), and the
# repairs' checks fell by 23-28 %.
DETOUR_TRIES = 8
DETOUR_SPREAD = 0.3
REPAIR_RANGE = 0.5
# An end of a query closer than NEAR_CONTACT (m) to the robot's surroundings beyond the
# query's clearances (a grasp or place configuration) gets a straight leg
# (tamp_mj.motion.legs): OMPL plans to a point with the tool LEG_LENGTH (m) back along its
# approach axis (else up, else half as far), joined to the end by an edge checked at the
# final criterion before OMPL runs. Kitchen top and lateral grasp queries (20 seeds):
# median planning checks 598 -> 191 and 506 -> 290 (seeds 40-79: 549 -> 174, 527 -> 218);
# legs of 5, 10, 12 and 20 cm took more (386/360, 306/360, 224/280, 306/282: shorter ones
# leave the fingers around the can, whose 12 cm pads the edges out of the leg still graze).
# An end that needs no leg pays for it too: the transfer query's start (the can standing
# on the counter, the fingers 2 cm over it) took 36 -> 66 planning checks and a 20 % longer
# path with a leg, so an end with an object carried is near contact only by the resting
# objects (_Query.near_contact; TAMP instances: the same checks either way).
NEAR_CONTACT = 0.05
LEG_LENGTH = 0.15
# Share of the time limit an asymptotically optimal planner spends improving its path (it
# uses all the time it is given); the rest is left to settling, repairs and reruns.
OPTIMIZING_TIME_SHARE = 0.5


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
    clearance: float | None = None,
    first_solution: bool = False,
    search: bool = True,
) -> MotionResult:
    """Plan a collision-free path from ``start`` to ``goal`` moving only ``control_set``.

    ``clearance`` (m): the robot and what it carries keep at least this distance from the
    scene on the whole path (None: the world's own clearances, contact distance for a plain
    ``World.load``).

    ``first_solution``: the asymptotically optimal planners (RRTstar, PRMstar, BITstar,
    SORRTstar) stop at their first solution instead of improving it for the whole
    ``time_limit`` (OMPL's convention); the others always stop there.

    ``max_step`` bounds every joint's change between returned rows (joint units); every
    returned row has been checked, and so have configurations between rows at which no robot
    point moves more than ``sweep_step`` (m; None: rows only). OMPL itself checks edges
    every ``EDGE_RESOLUTIONS[0] * max_step`` (see the module docstring). ``direct=False``
    always runs the planner (benchmarks); ``search=False`` never does: the straight
    segment or nothing (NO_SOLUTION), for a move that is only worth having straight.
    """
    from tamp_mj.motion import ompl_backend

    name = resolve_planner(planner)
    seed = check_seed(seed)
    start, goal = _configuration(world, start, "start"), _configuration(world, goal, "goal")
    for label, value in (("time_limit", time_limit), ("max_step", max_step)):
        if not 0 < value < math.inf:
            raise MotionError(f"{label} must be finite and > 0, got {value!r}")
    chart = joint_chart(world, control_set, start)
    if not ompl_backend.supports(name, chart.wrapped):
        valid = [p for p in PLANNERS if ompl_backend.supports(p, chart.wrapped)]
        raise UnknownNameError(f"planner for control set {control_set.name!r}", name, valid)
    with ExitStack() as stack:
        if clearance is not None:
            stack.enter_context(world.keeping(clearance, clearance))
        query = _Query(world, chart, name, time_limit, range, max_step, sweep_step, simplify,
                       first_solution)
        refused = query.check_ends(start, np.asarray(goal, dtype=float),
                                   joint_names(control_set, len(start)))
        if refused is not None:
            return refused
        if search:  # only a search plans to the ends of legs
            query.near = query.near_contact()
        focus = getattr(world, "focused", None)  # stand-in worlds have none
        if focus is not None:  # the start is valid: pairs that cannot change are left out
            stack.enter_context(focus(moved_joints(chart), start))
        return query.run(seed, direct, search)


def point_checker(world: World, chart: JointChart) -> Callable[[Indexable], bool]:
    """Validity of a planning point of ``chart`` (anything indexable by planning dimension,
    an OMPL state included): the world's partial checker when it has one (it writes
    MuJoCo's qpos directly, no full configuration built per point), else ``is_valid`` of
    the full configuration."""
    make = getattr(world, "partial_checker", None)
    if make is None:
        dims = builtins.range(len(chart.lead))
        return lambda x: bool(world.is_valid(chart.to_q(np.array([x[k] for k in dims]))))
    follow = [(int(j), float(chart.offset[j]),
               [(int(k), float(chart.mix[j, k]))
                for k in np.flatnonzero(np.abs(chart.mix[j]) > 1e-12)])
              for j in chart.followers]
    return make(chart.q_ref, [int(i) for i in chart.lead], follow)


class MotionError(TampError, ValueError):
    """A motion query asked with arguments that cannot make sense (shapes, limits)."""


def _configuration(world: World, q: np.ndarray, label: str) -> np.ndarray:
    arr = np.array(q, dtype=float)
    n = len(world.robot.lower)
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise MotionError(f"{label} must be {n} finite joint values, got shape {arr.shape}")
    return arr


class _Query:
    """One :func:`plan_motion` call: its planning coordinates, counters and stages."""

    def __init__(self, world: World, chart: JointChart, planner: str, time_limit: float,
                 range_: float | None, max_step: float, sweep_step: float | None,
                 simplify: bool, first_solution: bool) -> None:
        self.t0 = time.perf_counter()
        self.world, self.chart, self.planner = world, chart, planner
        self.optimizing = not first_solution and planner in OPTIMIZING_PLANNERS
        self.joint_names = tuple(world.robot.joints)
        self.time_limit, self.range, self.max_step = time_limit, range_, max_step
        self.sweep_step, self.simplify = sweep_step, simplify
        self.points = sweep.robot_points(world) if sweep_step is not None else None
        self.checks = 0
        self.repair_time = 0.0   # s in OMPL runs repairing edges: planning, not simplification
        self.repair_checks = 0   # their validity checks (not charged to SIMPLIFY_CHECKS)
        self.simplified = 0      # checks charged to SIMPLIFY_CHECKS, all OMPL runs together
        self.simplify_checks = 0  # checks made in the stages simplify_time covers
        self.passed: set[bytes] = set()  # edge_key of the edges that passed edge_ok
        self.rows_passed: set[bytes] = set()  # ... and of those that passed rows_ok
        self.merged: dict[bytes, list[np.ndarray]] = {}  # edge_key -> waypoints merged away
        self.repairs = 0  # repairs settling the current OMPL path took
        self.x_start = self.x_goal = np.empty(0)
        self.near = (False, False)  # whether the start, the goal is next to contact
        self._valid_x = point_checker(world, chart)

    # ------------------------------------------------------------------ validity

    def is_valid_x(self, x: Indexable) -> bool:
        self.checks += 1
        return bool(self._valid_x(x))

    def state_checker(self) -> Callable[[Indexable], bool]:
        """is_valid_x for OMPL's inner loop, on anything indexable by planning dimension."""
        valid = point_checker(self.world, self.chart)

        def counted(x: Indexable) -> bool:
            self.checks += 1
            return valid(x)

        return counted

    def refine(self, xs: np.ndarray) -> np.ndarray:
        """The sweep's planning points between consecutive planning points ``xs``."""
        if self.points is None or self.sweep_step is None:
            return xs[:0]
        tracked = self.points(self.chart.to_q(xs))
        return sweep.along(xs, tracked, self.sweep_step)

    def spent(self) -> int:
        """Validity checks made outside repairs (the simplification budget's unit)."""
        return self.checks - self.repair_checks

    def edge_key(self, a: np.ndarray, b: np.ndarray) -> bytes:
        """The edge a -> b up to turns of its wrapped angles (they give the same checks)."""
        ends = np.array([a, b])
        wrapped = self.chart.wrapped
        ends[:, wrapped] = np.mod(ends[:, wrapped], 2 * np.pi)
        return ends.tobytes()

    def rows_ok(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The straight edge a -> b at its rows only (every ``max_step``, no sweep), ends
        excluded: the cheap test that proposes a shortcut, never the one that accepts it."""
        key = self.edge_key(a, b)
        if key in self.passed or key in self.rows_passed:
            return True
        if not paths.segment_valid(a, b, self.max_step, self.chart.wrapped, self.is_valid_x):
            return False
        self.rows_passed.add(key)
        return True

    def edge_ok(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The straight edge a -> b at the final criterion (every ``max_step``, then the
        sweep between those points), ends excluded; edges that pass are remembered (and the
        rows of one that passed :meth:`rows_ok` are not checked again)."""
        key = self.edge_key(a, b)
        if key in self.passed:
            return True
        if not paths.segment_valid(a, b, self.max_step, self.chart.wrapped, self.is_valid_x,
                                   self.refine, rows_known=key in self.rows_passed):
            return False
        self.passed.add(key)
        return True

    def kept(self, a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> None:
        """c -> d, a piece of the edge a -> b that a shortcut leaves in the path, cut at
        points of a -> b's rows (:func:`paths.shortcut`): its rows and sweep are among
        those of a -> b, so it passed if a -> b did."""
        key = self.edge_key(a, b)
        for known in (self.passed, self.rows_passed):
            if key in known:
                known.add(self.edge_key(c, d))

    def result(self, status: MotionStatus, message: str, used: str, simplify_time: float = 0.0,
               rows: np.ndarray | None = None, kept: np.ndarray | None = None) -> MotionResult:
        plan_time = time.perf_counter() - self.t0 - simplify_time
        plan_checks = self.checks - self.simplify_checks
        if rows is None or kept is None:
            return MotionResult(status, None, plan_time, simplify_time, self.checks, message,
                                used, joint_names=self.joint_names, plan_checks=plan_checks)
        wrapped, angular = self.chart.wrapped, self.chart.angular
        return MotionResult(status, rows, plan_time, simplify_time, self.checks, message, used,
                            len(kept), paths.length(kept, wrapped),
                            paths.length(kept, wrapped, ~angular),
                            paths.length(kept, wrapped, angular), self.joint_names, plan_checks)

    def check_ends(self, start: np.ndarray, goal: np.ndarray,
                   joint_names: tuple[str, ...]) -> MotionResult | None:
        """The refusal for a start or goal out of limits, in collision or breaking the
        control set's coupling; None when both are fine."""
        chart = self.chart
        self.x_start, self.x_goal = chart.from_q(start), chart.from_q(goal)
        goal_q = chart.to_q(self.x_goal)
        for status, x, q, label in (
            (MotionStatus.INVALID_START, self.x_start, start, "start"),
            (MotionStatus.INVALID_GOAL, self.x_goal, goal_q, "goal"),
        ):
            violations = limit_violations(chart, x, joint_names)
            if violations:
                return self.result(status, f"{label} outside joint limits: "
                                   + "; ".join(violations), self.planner)
            self.checks += 1
            if not self.world.is_valid(q):
                return self.result(status, f"{label} {describe_invalid(self.world, q)}",
                                   self.planner)
        coupled = chart.followers
        if len(coupled) and not np.allclose(goal_q[coupled], goal[coupled], atol=1e-6):
            return self.result(MotionStatus.INVALID_GOAL,
                               "goal breaks the control set's coupling of "
                               + ", ".join(joint_names[i] for i in coupled), self.planner)
        return None

    def near_contact(self) -> tuple[bool, bool]:
        """Whether the start, the goal (both valid) is closer than ``NEAR_CONTACT`` to the
        robot's surroundings beyond the query's clearances, what it carries included:
        checked with both clearances raised by that much, on the whole scene (before the
        focus); False where no leg could be made (a world without the clearance API, a
        chart that cannot move the tool freely).

        Carrying an object, only resting objects count: near the static scene alone, such
        an end is the carried object on its support and the fingers over it (a lift or a
        set-down), and what OMPL's coarse edges graze at a grasp is the object between the
        fingers, which is now carried (see ``NEAR_CONTACT``)."""
        world = self.world
        keeping = getattr(world, "keeping", None)
        if keeping is None or len(self.chart.lead) < 6:
            return False, False
        start, goal = self.chart.to_q(np.array([self.x_start, self.x_goal]))
        self.checks += 2
        resting = getattr(world, "near_resting_object", None)
        if resting is not None and getattr(world, "attached", None):
            return resting(start, NEAR_CONTACT), resting(goal, NEAR_CONTACT)
        with keeping(world.clearance + NEAR_CONTACT, world.carried_clearance + NEAR_CONTACT):
            return not world.is_valid(start), not world.is_valid(goal)

    def ends(self) -> tuple[np.ndarray, np.ndarray]:
        """The planning points OMPL joins: per end next to contact (:attr:`near`) the
        first of :func:`legs.retreats` that is valid and whose straight edge to the end
        passes the final criterion (remembered as passed), else the end itself."""
        out = []
        for end, near, outward in ((self.x_start, self.near[0], True),
                                   (self.x_goal, self.near[1], False)):
            point = end
            for leg in (legs.retreats(self.world, self.chart, end, LEG_LENGTH) if near else ()):
                a, b = (end, leg) if outward else (leg, end)  # edges are keyed in path order
                if self.is_valid_x(leg) and self.edge_ok(a, b):
                    point = leg
                    break
            out.append(point)
        return out[0], out[1]

    # ------------------------------------------------------------------ stages

    def ompl(self, a: np.ndarray, b: np.ndarray, factor: float, seed: int,
             budget: int | None = None, range_: float | None = None
             ) -> ompl_backend.BackendResult | None:
        """One OMPL run from ``a`` to ``b``, edges checked every ``factor * max_step``,
        stopped after ``budget`` validity checks, trees extended by the query's range, else
        ``range_`` (None: OMPL's default); None when the time limit is used up."""
        from tamp_mj.motion import ompl_backend

        remaining = self.time_limit - (time.perf_counter() - self.t0)
        if remaining <= 0:
            return None
        stop = None
        if budget is not None:
            last = self.checks + budget
            stop = lambda: self.checks >= last  # noqa: E731 (polled by OMPL: keep it small)
            # a safety net: the budget in checks is what normally ends a repair
            remaining = min(remaining, REPAIR_TIME_SHARE * self.time_limit)
        elif self.optimizing:  # improving its path, it would use up the post-processing's time
            remaining = min(remaining, OPTIMIZING_TIME_SHARE * self.time_limit)
        chart = self.chart
        return ompl_backend.solve(
            lower=chart.lower, upper=chart.upper, wrapped=chart.wrapped, start=a, goal=b,
            is_valid=self.state_checker(), resolution=factor * self.max_step,
            planner=self.planner,
            time_limit=remaining, range_=self.range if self.range is not None else range_,
            seed=seed, stop=stop,
            first_solution=not self.optimizing or budget is not None,  # repairs: be quick
        )

    def repair(self, a: np.ndarray, b: np.ndarray, seed: int) -> np.ndarray | None:
        """A local path from ``a`` to ``b`` (both valid) around what cut their edge: the
        one-waypoint :meth:`detour`, else OMPL at ``REPAIR_RESOLUTION`` within
        ``REPAIR_BUDGET`` checks, its range ``REPAIR_RANGE`` times the edge's length. None
        when neither finds one (then the query is rerun)."""
        t, checks = time.perf_counter(), self.checks
        path = self.detour(a, b, seed)
        if path is None:
            extension = max(REPAIR_RANGE * float(np.linalg.norm(b - a)),
                            REPAIR_RESOLUTION * self.max_step)
            found = self.ompl(a, b, REPAIR_RESOLUTION, seed, REPAIR_BUDGET, extension)
            if found is not None and found.waypoints is not None:
                path = paths.unwrap(found.waypoints, self.chart.wrapped, a)
        self.repair_time += time.perf_counter() - t
        self.repair_checks += self.checks - checks
        return path

    def detour(self, a: np.ndarray, b: np.ndarray, seed: int) -> np.ndarray | None:
        """``[a, m, b]`` for a valid waypoint ``m`` near the middle of the edge whose two
        halves pass at their rows (``DETOUR_TRIES`` random tries, see ``DETOUR_SPREAD``),
        else None."""
        chart = self.chart
        spread = DETOUR_SPREAD * max(float(np.linalg.norm(b - a)),
                                     EDGE_RESOLUTIONS[0] * self.max_step)
        bounded = ~chart.wrapped
        rng = child_rng(seed, 0)
        for _ in builtins.range(DETOUR_TRIES):
            m = 0.5 * (a + b) + rng.normal(0.0, spread, len(a))
            m[bounded] = np.clip(m[bounded], chart.lower[bounded], chart.upper[bounded])
            if self.is_valid_x(m) and self.rows_ok(a, m) and self.rows_ok(m, b):
                return np.array([a, m, b])
        return None

    def settle(self, waypoints: np.ndarray, seed: int, *, final: bool = True
               ) -> np.ndarray | None:
        """OMPL's waypoints with every edge checked (at the final criterion, or with
        ``final=False`` at its rows): a greedy pass
        drops waypoints whose neighbours see each other; an edge kept that fails (OMPL
        checked it more coarsely) is replaced by :meth:`repair`'s local path, whose edges
        are settled in turn. None when a repair fails or ``_REPAIRS`` are used up (both
        passes of one OMPL path together, :attr:`repairs`).

        The greedy pass is lazy: a waypoint is dropped when the edge joining its neighbours
        passes at the rows (every ``max_step``, no sweep: about a tenth of the checks), and
        the merged edge is then checked at the final criterion like any other; one that
        fails gets the dropped waypoints back (those are not merged again). Only the short
        path that is left pays for the sweep, not every edge OMPL returned.

        The pass runs from the goal backwards: the edges that cannot be repaired are almost
        always the goal's (a grasp or place configuration is a narrow spot), and finding
        that first wastes no work on the rest of a path that is then given up. Edges are
        checked start-to-goal all the same, as :meth:`finish` walks them.

        ``final=False``: edges are checked at their rows only, and the waypoints merged
        away are remembered per edge (:attr:`merged`); the pass that follows shortcutting
        (``final=True``, nothing merged) checks what is left of them at the final criterion
        and gives a failing edge its merged waypoints back. The sweep is then paid for the
        shortcut path only, not for the stretches that shortcuts cut out.
        """
        path = list(waypoints[::-1])
        edges = len(path) - 1
        test = self.edge_ok if final else self.rows_ok
        checked = [False] * edges  # per edge: known to pass test
        dropped: list[list[np.ndarray]] = [  # merged away
            list(self.merged.get(self.edge_key(path[i + 1], path[i]), []))
            for i in builtins.range(edges)]
        mergeable = [not final] * edges  # an edge whose dropped waypoints came back is not
        spent_before = self.spent()
        i = 0
        while i + 1 < len(path):
            if (self.simplify and i + 2 < len(path) and mergeable[i]
                    and self.simplified + self.spent() - spent_before < SIMPLIFY_CHECKS
                    and self.rows_ok(path[i + 2], path[i])):
                dropped[i:i + 2] = [dropped[i] + [path[i + 1]] + dropped[i + 1]]
                checked[i:i + 2] = [False]
                mergeable[i:i + 2] = [True]
                del path[i + 1]
                continue
            if not checked[i]:
                if test(path[i + 1], path[i]):
                    checked[i] = True
                    if not final:
                        self.merged[self.edge_key(path[i + 1], path[i])] = dropped[i]
                elif dropped[i]:
                    back = dropped[i]
                    path[i + 1:i + 1] = back
                    dropped[i:i + 1] = [[] for _ in builtins.range(len(back) + 1)]
                    checked[i:i + 1] = [False] * (len(back) + 1)
                    mergeable[i:i + 1] = [False] * (len(back) + 1)
                    continue
                else:
                    self.repairs += 1
                    detour = (self.repair(path[i], path[i + 1], child_seed(seed, self.repairs))
                              if self.repairs <= _REPAIRS else None)
                    if detour is None:
                        return None
                    path[i + 1:i + 1] = list(detour[1:-1])
                    n = len(detour) - 1
                    checked[i:i + 1] = [False] * n
                    dropped[i:i + 1] = [[] for _ in builtins.range(n)]
                    mergeable[i:i + 1] = [True] * n
                    continue
            i += 1
        return paths.unwrap(np.array(path[::-1]), self.chart.wrapped, path[-1])

    def shorten(self, waypoints: np.ndarray, seed: int, settled: int) -> np.ndarray:
        """Random shortcuts, what is left of ``SIMPLIFY_CHECKS`` and no more than
        ``SHORTCUT_SHARE`` of the ``settled`` checks that settling the path took (a budget
        proportional to the path); the new edges are checked at the final criterion."""
        if not self.simplify or len(waypoints) < 3:  # a straight path is left as it is
            return waypoints
        spent = self.spent()
        limit = min(SIMPLIFY_CHECKS, self.simplified + int(SHORTCUT_SHARE * settled))
        waypoints = paths.shortcut(
            waypoints, self.max_step, self.chart.wrapped, self.edge_ok, self.is_valid_x,
            child_rng(seed, 0), kept=self.kept,
            exhausted=lambda: self.simplified + self.spent() - spent >= limit,
            max_attempts=min(SHORTCUT_ATTEMPTS, SHORTCUTS_PER_WAYPOINT * len(waypoints)),
        )
        self.simplified += self.spent() - spent
        return waypoints

    def finish(self, waypoints: np.ndarray) -> tuple[np.ndarray | None, np.ndarray, str]:
        """Interpolation to ``max_step`` and the dense re-validation of every row:
        (rows, waypoints, "") or (None, waypoints, why).

        The rows of an edge are the points :meth:`edge_ok` checks, and the sweep between
        them is the same too; an edge that passed it is therefore not checked twice, only
        its end row is (the waypoint itself)."""
        chart = self.chart
        checker = RowChecker(self.world, self.sweep_step, self.points)
        rows = [chart.to_q(waypoints[:1])]
        why = checker.accept(rows[0])
        for a, b in zip(waypoints[:-1], waypoints[1:], strict=True):
            if why:
                break
            stretch = chart.to_q(paths.segment(a, b, self.max_step, chart.wrapped)[1:])
            if self.edge_key(a, b) in self.passed:
                why = checker.accept_end(stretch)
            else:
                why = checker.accept(stretch)
            rows.append(stretch)
        self.checks += checker.checks
        return (None if why else np.concatenate(rows)), waypoints, why

    def run(self, seed: int, direct: bool, search: bool = True) -> MotionResult:
        """Direct edge, else (with ``search``) OMPL runs, one per ``EDGE_RESOLUTIONS``,
        until one path settles and passes the dense re-validation."""
        x_start, x_goal = self.x_start, self.x_goal
        simplify_time = 0.0
        if direct and self.edge_ok(x_start, x_goal):
            t1, spent = time.perf_counter(), self.spent()
            rows, kept, why = self.finish(np.array([x_start, x_goal]))
            simplify_time = time.perf_counter() - t1
            self.simplify_checks += self.spent() - spent
            if rows is not None:
                return self.result(MotionStatus.EXACT, "", "direct", simplify_time, rows, kept)
        if not search:
            return self.result(MotionStatus.NO_SOLUTION, "the straight segment is not valid",
                               "direct", simplify_time)
        outcome = "timeout"
        a, b = self.ends()
        for attempt, resolution in enumerate(EDGE_RESOLUTIONS):
            run_seed = child_seed(seed, attempt + 1)
            found = self.ompl(a, b, resolution, run_seed)
            if found is None:
                outcome = "timeout"
                break
            outcome = found.status
            if found.waypoints is None:
                break
            t1, repair_before, spent = time.perf_counter(), self.repair_time, self.spent()
            self.repairs = 0
            settled = self.settle(paths.unwrap(found.waypoints, self.chart.wrapped, a),
                                  run_seed, final=False)
            settling = self.spent() - spent
            self.simplified += settling
            rows, why = None, "an edge of its path could not be repaired"
            if settled is not None:
                settled = self.settle(self.shorten(settled, run_seed, settling), run_seed)
            if settled is not None:  # the legs, if any, are kept as they are
                rows, kept, why = self.finish(np.array(
                    [x_start] * (a is not x_start) + list(settled) + [x_goal] * (b is not x_goal)))
            simplify_time += time.perf_counter() - t1 - (self.repair_time - repair_before)
            self.simplify_checks += self.spent() - spent
            if rows is not None:
                return self.result(MotionStatus.EXACT, "", self.planner, simplify_time, rows,
                                   kept)
            outcome = why
        status = {
            "approximate": MotionStatus.APPROXIMATE,
            "timeout": MotionStatus.TIMEOUT,
        }.get(outcome, MotionStatus.NO_SOLUTION)
        return self.result(status, f"{self.planner}: {outcome}", self.planner, simplify_time)

"""tamp_mj.motion: OMPL adapter, post-processing, statuses, determinism.

The first half runs on a stand-in world (a disc base among walls, 15-joint configurations)
so the adapter is tested without the kitchen; the second half plans in the real kitchen.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from tamp_mj.errors import UnknownNameError
from tamp_mj.geometry import Pose
from tamp_mj.ik import solve_ik
from tamp_mj.motion import PLANNERS, MotionResult, MotionStatus, path_collision, plan_motion
from tamp_mj.robot import TIAGO

N_JOINTS = 15
BASE_RADIUS = 0.2
# Wall along x = 0 from y = -1 up to y = 0.4: base moves from x < 0 to x > 0 go around it.
WALL = (-0.05, 0.05, -1.0, 0.4)


class DiscWorld:
    """Stand-in offering the World attributes motion uses: robot limits, validity, contacts."""

    def __init__(self, boxes: tuple[tuple[float, float, float, float], ...] = (WALL,)) -> None:
        lower = np.full(N_JOINTS, -1.0)
        upper = np.full(N_JOINTS, 1.0)
        lower[2], upper[2] = -np.pi, np.pi
        lower[11:13], upper[11:13] = 0.0, 0.045
        limited = np.arange(N_JOINTS) != 2
        angular = np.isin(np.arange(N_JOINTS), [2, *range(4, 11), 13, 14])
        self.robot = SimpleNamespace(lower=lower, upper=upper, limited=limited,
                                     angular=angular, joints=TIAGO.joints)
        self.boxes = boxes
        self.calls = 0

    def _hits(self, q: np.ndarray) -> bool:
        x, y = float(q[0]), float(q[1])
        for x0, x1, y0, y1 in self.boxes:
            dx = max(x0 - x, 0.0, x - x1)
            dy = max(y0 - y, 0.0, y - y1)
            if dx * dx + dy * dy < BASE_RADIUS**2:
                return True
        return False

    def is_valid(self, q: np.ndarray) -> bool:
        self.calls += 1
        return not self._hits(q)

    def collisions(self, q: np.ndarray) -> list[tuple[str, str]]:
        return [("base_link", "wall")] if self._hits(q) else []


@dataclass(frozen=True)
class LinearControls:
    """Stand-in ControlSet: control k sets joints ``groups[k]`` to lo + c (hi - lo)."""

    name: str
    controls: tuple[str, ...]
    groups: tuple[tuple[int, ...], ...]
    lo: tuple[float, ...]
    hi: tuple[float, ...]

    @property
    def dof_joints(self) -> tuple[str, ...]:
        return tuple(f"j{i}" for g in self.groups for i in g)

    @property
    def joint_indices(self) -> np.ndarray:
        return np.array([i for g in self.groups for i in g])

    def to_config(self, c: np.ndarray, q_ref: np.ndarray | None = None) -> np.ndarray:
        q = np.zeros(N_JOINTS) if q_ref is None else np.array(q_ref, dtype=float)
        for k, group in enumerate(self.groups):
            q[list(group)] = self.lo[k] + c[k] * (self.hi[k] - self.lo[k])
        return q

    @property
    def joint_motion(self) -> tuple[np.ndarray, np.ndarray]:
        mix = np.zeros((N_JOINTS, len(self.groups)))
        for k, group in enumerate(self.groups):
            mix[list(group), k] = 1.0
        return np.array([g[0] for g in self.groups]), mix

    def from_config(self, q: np.ndarray) -> np.ndarray:
        rows = zip(self.groups, self.lo, self.hi, strict=True)
        return np.array([(q[g[0]] - lo) / (hi - lo) for g, lo, hi in rows])


BASE = LinearControls("base", ("X", "Y", "RZ"), ((0,), (1,), (2,)), (-1, -1, 0), (1, 1, 2 * np.pi))
ARM = LinearControls("arm", ("A", "G"), ((4,), (11, 12)), (-1, 0), (1, 0.045))


def config(x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> np.ndarray:
    q = np.zeros(N_JOINTS)
    q[:3] = x, y, yaw
    q[11:13] = 0.045
    q[13] = 0.3  # an uncontrolled joint that must stay put
    return q


def wrap(a: np.ndarray) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def assert_good_path(world, result, start, goal, max_step: float) -> None:
    assert result.status is MotionStatus.EXACT and result.ok, result.message
    path = result.path
    assert path.shape[1] == N_JOINTS
    np.testing.assert_allclose(path[0], start)
    np.testing.assert_allclose(path[-1][[0, 1, *range(3, N_JOINTS)]], goal[[0, 1, *range(3, 15)]])
    assert abs(wrap(path[-1][2] - goal[2])) < 1e-9
    assert np.max(np.abs(np.diff(path, axis=0))) <= max_step + 1e-9
    assert all(world.is_valid(q) for q in path)


def test_base_path_goes_around_the_wall() -> None:
    world = DiscWorld()
    start, goal = config(-0.5, -0.3, 0.0), config(0.5, -0.3, np.pi / 2)
    result = plan_motion(world, BASE, start, goal, max_step=0.05)
    assert_good_path(world, result, start, goal, 0.05)
    assert result.planner == "RRTConnect"
    assert np.max(result.path[:, 1]) > WALL[3] + BASE_RADIUS  # it really went around
    assert np.all(result.path[:, 13] == 0.3)
    assert result.checks > 0 and result.plan_time > 0


def test_free_segment_takes_the_direct_path_unless_disabled() -> None:
    world = DiscWorld()
    start, goal = config(-0.5, 0.8, 0.0), config(0.5, 0.8, 0.0)
    direct = plan_motion(world, BASE, start, goal)
    assert direct.planner == "direct" and direct.waypoints == 2
    assert_good_path(world, direct, start, goal, 0.05)
    planned = plan_motion(world, BASE, start, goal, direct=False)
    assert planned.planner == "RRTConnect"
    assert_good_path(world, planned, start, goal, 0.05)


def test_base_turns_the_short_way_across_pi() -> None:
    world = DiscWorld(boxes=())
    start, goal = config(0.0, 0.0, 3.0), config(0.0, 0.0, -3.0)
    result = plan_motion(world, BASE, start, goal, max_step=0.02)
    assert_good_path(world, result, start, goal, 0.02)
    assert abs(result.path[-1, 2] - result.path[0, 2]) == pytest.approx(2 * np.pi - 6.0)


def test_coupled_fingers_move_together() -> None:
    world = DiscWorld(boxes=())
    start = config()
    goal = start.copy()
    goal[4], goal[11:13] = 0.7, 0.0
    result = plan_motion(world, ARM, start, goal, max_step=0.01)
    assert_good_path(world, result, start, goal, 0.01)
    np.testing.assert_allclose(result.path[:, 11], result.path[:, 12])
    uneven = goal.copy()
    uneven[12] = 0.02
    broken = plan_motion(world, ARM, start, uneven)
    assert broken.status is MotionStatus.INVALID_GOAL and "j12" in broken.message


def test_invalid_start_and_goal_name_the_colliding_geoms() -> None:
    world = DiscWorld()
    inside, free = config(0.0, 0.0), config(0.6, 0.0)
    bad_start = plan_motion(world, BASE, inside, free)
    assert bad_start.status is MotionStatus.INVALID_START and bad_start.path is None
    assert "base_link/wall" in bad_start.message
    bad_goal = plan_motion(world, BASE, free, inside)
    assert bad_goal.status is MotionStatus.INVALID_GOAL and "base_link/wall" in bad_goal.message
    outside = plan_motion(world, BASE, free, config(2.0, 0.0))
    assert outside.status is MotionStatus.INVALID_GOAL and "j0" in outside.message


def test_unreachable_goal_is_a_failure_without_path() -> None:
    # The goal sits in a closed pocket: every exit is blocked.
    pocket = ((-0.6, 0.6, 0.5, 0.55), (-0.6, 0.6, -0.55, -0.5), (-0.6, -0.55, -0.6, 0.6),
              (0.55, 0.6, -0.6, 0.6))
    world = DiscWorld(boxes=pocket)
    result = plan_motion(world, BASE, config(-0.9, -0.9), config(0.0, 0.0), time_limit=0.2)
    assert result.status in (MotionStatus.TIMEOUT, MotionStatus.APPROXIMATE)
    assert not result.ok and result.path is None


def test_unknown_planner_lists_the_valid_names_and_aliases_work() -> None:
    world = DiscWorld()
    with pytest.raises(UnknownNameError) as err:
        plan_motion(world, BASE, config(-0.5), config(0.5), planner="RRTFancy")
    assert "RRTConnect" in str(err.value) and "omplPRM" in str(err.value)
    start, goal = config(-0.5, -0.3), config(0.5, -0.3)
    result = plan_motion(world, BASE, start, goal, planner="omplRRT", direct=False)
    assert result.planner == "RRT"
    assert_good_path(world, result, start, goal, 0.05)


def test_planner_registry_matches_the_backend() -> None:
    from tamp_mj.motion import ompl_backend

    assert set(PLANNERS) == set(ompl_backend.PLANNER_CLASSES)


@pytest.mark.parametrize("planner", PLANNERS)
def test_every_registered_planner_solves_the_stand_in(planner: str) -> None:
    world = DiscWorld()
    start, goal = config(-0.5, -0.3), config(0.5, -0.3, 1.0)
    result = plan_motion(world, BASE, start, goal, planner=planner, direct=False,
                         time_limit=1.0)
    assert_good_path(world, result, start, goal, 0.05)


def test_optimizing_planners_use_the_time_they_are_given_unless_told_otherwise() -> None:
    from tamp_mj.motion.query import OPTIMIZING_TIME_SHARE

    world = DiscWorld()
    start, goal = config(-0.5, -0.3), config(0.5, -0.3, 1.0)
    improving = plan_motion(world, BASE, start, goal, planner="RRTstar", direct=False,
                            time_limit=1.0)
    first = plan_motion(world, BASE, start, goal, planner="RRTstar", direct=False,
                        time_limit=1.0, first_solution=True)
    assert improving.ok and first.ok
    assert improving.plan_time >= OPTIMIZING_TIME_SHARE * 1.0  # it kept improving
    assert first.plan_time < OPTIMIZING_TIME_SHARE * 1.0
    # lengths split by unit: the base goes round the wall (>= 1 m) and turns (>= 1 rad)
    r = improving
    assert r.length_m >= 1.0 - 1e-9 and r.length_rad >= 1.0 - 1e-9
    assert max(r.length_m, r.length_rad) <= r.length <= r.length_m + r.length_rad + 1e-9
    assert improving.joint_names == TIAGO.joints


def test_informed_planner_refused_on_a_compound_space() -> None:
    both = LinearControls("both", ("X", "Y", "RZ", "A"), ((0,), (1,), (2,), (4,)),
                          (-1, -1, 0, -1), (1, 1, 2 * np.pi, 1))
    with pytest.raises(UnknownNameError, match="RRTConnect"):
        plan_motion(DiscWorld(), both, config(-0.5), config(0.5), planner="BITstar")


def _stand_in_path(seed: int) -> np.ndarray:
    world = DiscWorld()
    result = plan_motion(world, BASE, config(-0.5, -0.3), config(0.5, -0.3, 1.0), seed=seed)
    assert result.ok
    return result.path


def test_same_seed_same_path_in_process() -> None:
    first, second = _stand_in_path(7), _stand_in_path(7)
    assert np.array_equal(first, second)
    assert not np.array_equal(first, _stand_in_path(8))


def test_same_seed_same_path_across_processes_without_leak_warnings() -> None:
    tests_dir = Path(__file__).resolve().parent
    code = (
        f"import sys; sys.path.insert(0, {str(tests_dir)!r}); import test_motion as t;"
        "p = t._stand_in_path(7); print(p.shape[0], repr(float(p.sum())))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "leaked" not in out.stderr and "Error" not in out.stderr
    here = _stand_in_path(7)
    assert out.stdout.split() == [str(here.shape[0]), repr(float(here.sum()))]


def test_yaw_goal_at_exactly_pi_is_inside_the_space() -> None:
    world = DiscWorld()
    start, goal = config(-0.5, -0.3, 0.0), config(0.5, -0.3, np.pi)
    result = plan_motion(world, BASE, start, goal)
    assert_good_path(world, result, start, goal, 0.05)


class ThinWallWorld(DiscWorld):
    """A wall 8 cm thick for the base centre (no disc around it): rows 5 cm apart always
    catch it, OMPL's edge checks 20 cm apart mostly miss it."""

    def __init__(self) -> None:
        super().__init__(boxes=())

    def _hits(self, q: np.ndarray) -> bool:
        return bool(abs(q[0]) < 0.04 and q[1] < 0.4)


def assert_goes_round_the_wall(world: DiscWorld, seeds: int) -> None:
    """Planned across the wall (x = 0, y < 0.4) for several seeds: every path is good and
    goes round the wall's end, never through it."""
    start, goal = config(-0.5, -0.5), config(0.5, -0.5)
    for seed in range(seeds):
        result = plan_motion(world, BASE, start, goal, seed=seed, direct=False)
        assert_good_path(world, result, start, goal, 0.05)
        assert np.max(result.path[:, 1]) > 0.4


def test_edges_that_ompl_checked_too_coarsely_are_repaired_locally(monkeypatch) -> None:
    from tamp_mj.motion import query

    repairs: list[tuple[np.ndarray, np.ndarray]] = []
    repair = query._Query.repair

    def counted(self, a, b, seed):
        repairs.append((a, b))
        return repair(self, a, b, seed)

    monkeypatch.setattr(query._Query, "repair", counted)
    assert_goes_round_the_wall(ThinWallWorld(), seeds=10)
    assert repairs  # OMPL's own paths went through the wall, some of them
    for a, b in repairs:  # each repair replaced one edge that crosses the wall
        assert np.sign(a[0]) != np.sign(b[0]) or min(abs(a[0]), abs(b[0])) < 0.04


def test_repairs_try_one_waypoint_before_a_local_planner_run(monkeypatch) -> None:
    from tamp_mj.motion import path as paths
    from tamp_mj.motion import query

    world = ThinWallWorld()
    detours: list[tuple[np.ndarray, np.ndarray, np.ndarray | None]] = []
    runs: list[float | None] = []
    detour, ompl = query._Query.detour, query._Query.ompl

    def recorded_detour(self, a, b, seed):
        found = detour(self, a, b, seed)
        detours.append((a, b, found))
        return found

    def recorded_ompl(self, a, b, factor, seed, budget=None, range_=None):
        if budget is not None:  # a repair's run
            runs.append(range_)
            assert range_ is not None and range_ < 0.5 * np.linalg.norm(b - a) + 0.11
        return ompl(self, a, b, factor, seed, budget, range_)

    monkeypatch.setattr(query._Query, "detour", recorded_detour)
    monkeypatch.setattr(query._Query, "ompl", recorded_ompl)
    assert_goes_round_the_wall(world, seeds=10)  # every path still passes the final check
    kept = [found for _, _, found in detours if found is not None]
    assert kept and runs and len(runs) == len(detours) - len(kept)  # OMPL where none did
    for a, b, found in detours:
        if found is None:
            continue
        assert np.array_equal(found[0], a) and np.array_equal(found[-1], b) and len(found) == 3
        for u, v in ((a, found[1]), (found[1], b)):  # each half is valid at its rows
            rows = paths.segment(u, v, 0.05, np.array([False, False, True]))
            assert all(world.is_valid(np.r_[x, np.zeros(12)]) for x in rows[1:])


def test_repairs_with_threaded_and_budgeted_planners_finish_without_leaks() -> None:
    # PRM checks for a solution from a second thread: a Python stop condition there would
    # deadlock on the GIL; RRT-Connect's repairs do use one, and must not leak it.
    tests_dir = Path(__file__).resolve().parent
    code = (
        f"import sys; sys.path.insert(0, {str(tests_dir)!r}); import test_motion as t\n"
        "w = t.ThinWallWorld(); a, b = t.config(-0.5, -0.5), t.config(0.5, -0.5)\n"
        "for planner in ('PRM', 'RRTConnect'):\n"
        "    for seed in range(6):\n"
        "        r = t.plan_motion(w, t.BASE, a, b, planner=planner, seed=seed, direct=False)\n"
        "        print(planner, r.ok)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "leaked" not in out.stderr
    assert out.stdout.split() == ["PRM", "True"] * 6 + ["RRTConnect", "True"] * 6


def test_repair_budget_stops_the_planner() -> None:
    from tamp_mj.motion import ompl_backend

    polls = []

    def stop() -> bool:
        polls.append(1)
        return len(polls) > 3

    world = DiscWorld(boxes=((-0.6, 0.6, 0.5, 0.55), (-0.6, 0.6, -0.55, -0.5),
                             (-0.6, -0.55, -0.6, 0.6), (0.55, 0.6, -0.6, 0.6)))
    lower, upper = np.array([-1.0, -1.0, -np.pi]), np.array([1.0, 1.0, np.pi])
    result = ompl_backend.solve(
        lower=lower, upper=upper, wrapped=np.array([False, False, True]),
        start=np.array([-0.9, -0.9, 0.0]), goal=np.zeros(3),  # the goal is walled in
        is_valid=lambda x: world.is_valid(np.r_[x, np.zeros(12)]), resolution=0.1,
        planner="RRTConnect", time_limit=5.0, range_=None, seed=0, stop=stop,
    )
    assert result.waypoints is None and result.plan_time < 1.0 and len(polls) > 3


def test_bisection_order_visits_every_inner_point_middle_first() -> None:
    from tamp_mj.motion.path import bisection_order

    for n in range(40):
        assert sorted(bisection_order(n)) == list(range(n))
    assert bisection_order(7)[:3] == (3, 1, 5)


def test_shortcut_straightens_within_its_budget() -> None:
    from tamp_mj.motion.path import length, shortcut

    zigzag = np.array([[0.0, 0.0], [0.2, 1.0], [0.4, -1.0], [0.6, 1.0], [0.8, -1.0], [1.0, 0.0]])
    wrapped = np.zeros(2, dtype=bool)
    free = shortcut(zigzag, 0.05, wrapped, lambda a, b: True, lambda p: True,
                    np.random.default_rng(0), exhausted=lambda: False)
    assert length(free, wrapped) < 0.8 * length(zigzag, wrapped)
    assert np.array_equal(free[0], zigzag[0]) and np.array_equal(free[-1], zigzag[-1])
    spent = shortcut(zigzag, 0.05, wrapped, lambda a, b: True, lambda p: True,
                     np.random.default_rng(0), exhausted=lambda: True)
    assert np.array_equal(spent, zigzag)
    walled = shortcut(zigzag, 0.05, wrapped, lambda a, b: False, lambda p: True,
                      np.random.default_rng(0), exhausted=lambda: False)
    assert length(walled, wrapped) == pytest.approx(length(zigzag, wrapped))


def test_shortcut_pieces_keep_the_rows_of_the_edges_they_cut() -> None:
    """What a shortcut leaves of an edge is divided at rows of that edge (so an edge that
    passed the final criterion needs no second check of its pieces), and ``kept`` is told
    each piece with its edge."""
    from tamp_mj.motion.path import segment, shortcut

    rng = np.random.default_rng(4)
    wrapped = np.array([False, False, True])
    told: list[tuple[np.ndarray, ...]] = []
    for _ in range(5):
        path = np.cumsum(rng.uniform(-0.7, 0.7, size=(6, 3)), axis=0)
        out = shortcut(path, 0.05, wrapped, lambda a, b: True, lambda p: True, rng,
                       exhausted=lambda: False, kept=lambda *edge: told.append(edge))
        assert len(out) < len(path) + 2 * 60
    assert told
    for a, b, c, d in told:
        rows = segment(a, b, 0.05, wrapped)
        piece = segment(c, d, 0.05, wrapped)
        gap = np.abs(piece[:, None, :] - rows[None, :, :]).max(axis=2)
        assert np.all(gap.min(axis=1) < 1e-12)  # every row of the piece is a row of a -> b


def test_unwrap_moves_wrapped_values_by_turns_and_leaves_the_rest_as_they_were() -> None:
    from tamp_mj.motion.path import difference, unwrap

    rng = np.random.default_rng(5)
    wrapped = np.array([False, True, False])
    rows = rng.uniform(-4.0, 4.0, size=(30, 3))
    out = unwrap(rows, wrapped, rows[0])
    assert np.array_equal(out[:, ~wrapped], rows[:, ~wrapped])  # bit for bit
    turns = (out[:, 1] - rows[:, 1]) / (2 * np.pi)
    assert np.allclose(turns, np.round(turns))
    steps = np.diff(out[:, 1])
    assert np.all(np.abs(steps) <= np.pi + 1e-9)
    assert np.allclose(steps, difference(rows[:-1], rows[1:], wrapped)[:, 1])


def test_sweep_along_rows_divides_each_pair_by_how_far_its_points_move() -> None:
    from tamp_mj.motion import sweep

    rows = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [1.0, 2.0]])
    tracked = np.zeros((4, 2, 3))
    tracked[1, 1, 0] = 0.0204  # one point moves 20.4 mm: 5 steps, 4 points between
    tracked[2:, 1, 0] = 0.0204 + 0.0049  # 4.9 mm: none; then no move at all
    got = sweep.along(rows, tracked, 0.005)
    assert np.allclose(got, [[0.2, 0.0], [0.4, 0.0], [0.6, 0.0], [0.8, 0.0]])
    assert np.array_equal(sweep.between(rows[0], rows[1], tracked[0], tracked[1], 0.005), got)


POST = np.array([np.cos(0.025), np.sin(0.025)])  # a thin post the 1 m boom's tip can sweep
POST_RADIUS = 0.004


class BoomWorld(DiscWorld):
    """A base with a 1 m boom along its heading and a thin post 1 m from the origin, hit by
    the boom's tip only between rows 0.05 rad apart (the tip moves 5 cm per row)."""

    def __init__(self) -> None:
        super().__init__(boxes=())

    @staticmethod
    def tip(q: np.ndarray) -> np.ndarray:
        return np.array([q[0] + np.cos(q[2]), q[1] + np.sin(q[2]), 0.0])

    def _hits(self, q: np.ndarray) -> bool:
        return bool(np.linalg.norm(self.tip(q)[:2] - POST) < POST_RADIUS)


def boom_points(world: BoomWorld):
    """The tracked points (base, tip), as ``sweep.robot_points`` gives them: (2, 3) at one
    configuration, (N, 2, 3) at N."""
    def points(q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.ndim == 2:
            return np.array([points(row) for row in q])
        return np.array([[q[0], q[1], 0.0], world.tip(q)])

    return points


def test_sweep_between_rows_catches_the_tip_cutting_through_a_post(monkeypatch) -> None:
    from tamp_mj.motion import path_collision, sweep

    world = BoomWorld()
    start, goal = config(yaw=0.0), config(yaw=0.2)
    # rows only: every row is valid, but the tip crosses the post between rows 0 and 1
    rows_only = plan_motion(world, BASE, start, goal, sweep_step=None)
    assert rows_only.planner == "direct" and all(world.is_valid(q) for q in rows_only.path)
    assert path_collision(world, rows_only.path, points=boom_points(world))[1]
    monkeypatch.setattr(sweep, "robot_points", boom_points)
    result = plan_motion(world, BASE, start, goal, seed=2)
    assert_good_path(world, result, start, goal, 0.05)
    assert result.planner != "direct"  # the straight turn was refused: the base steps aside
    # Checks at most SWEEP_STEP apart cannot miss a penetration deeper than half of it: the
    # tip, sampled every ~1.3 mm between rows, never gets that deep into the post.
    deepest = max(POST_RADIUS - float(np.linalg.norm(world.tip(a + t * (b - a))[:2] - POST))
                  for a, b in zip(result.path[:-1], result.path[1:], strict=True)
                  for t in np.linspace(0.0, 1.0, 41))
    assert deepest < sweep.SWEEP_STEP / 2


def test_sweep_checks_are_dense_enough_for_any_tracked_point(kitchen) -> None:
    from tamp_mj.motion import sweep

    points = sweep.robot_points(kitchen.world)
    assert points is not None
    a = kitchen.top
    b = a.copy()
    b[3:11] += 0.05  # one row of max_step in every arm joint: centimetres at the tool
    pa, pb = points(a), points(b)
    assert pa.shape == pb.shape and pa.shape[0] >= len(kitchen.world.robot.links)
    mids = sweep.between(a, b, pa, pb, sweep.SWEEP_STEP)
    chain = [pa, *(points(q) for q in mids), pb]
    steps = np.max(np.linalg.norm(np.diff(np.array(chain), axis=0), axis=2), axis=1)
    assert len(mids) >= 10 and max(steps) <= 1.05 * sweep.SWEEP_STEP


# ----------------------------------------------------------------------------- kitchen

TOP_GRASP_ARM = (0.315, 1.3744, 0.9045, -0.3691, 1.1742, 1.3614, -1.1027, 0.0)  # §6.1


@pytest.fixture(scope="module")
def kitchen():
    from tamp_mj.controls import shipped_control_set
    from tamp_mj.paths import KITCHEN_SCENE
    from tamp_mj.world import World

    world = World.load(KITCHEN_SCENE)
    base = shipped_control_set("tiago_base", world.robot)
    arm = shipped_control_set("tiago_torso_arm_gripper", world.robot)
    home = world.config()
    top = home.copy()
    top[3:11] = TOP_GRASP_ARM
    return SimpleNamespace(world=world, base=base, arm=arm, home=home, top=top)


def test_kitchen_base_move_counter_a_to_b(kitchen) -> None:
    goal = kitchen.home.copy()
    goal[:3] = -0.15, 0.30, np.pi
    result = plan_motion(kitchen.world, kitchen.base, kitchen.home, goal, max_step=0.05)
    assert_good_path(kitchen.world, result, kitchen.home, goal, 0.05)
    assert result.planner == "RRTConnect"  # the straight line crosses the kitchen's U


def test_kitchen_arm_to_top_grasp_same_seed_same_path(kitchen) -> None:
    runs = [
        plan_motion(kitchen.world, kitchen.arm, kitchen.home, kitchen.top, seed=3, direct=False)
        for _ in range(2)
    ]
    assert_good_path(kitchen.world, runs[0], kitchen.home, kitchen.top, 0.05)
    assert np.array_equal(runs[0].path, runs[1].path)
    # the re-validation skipped nothing it had not checked the same way before
    assert path_collision(kitchen.world, runs[0].path)[1] == ""
    assert np.all(runs[0].path[:, :3] == kitchen.home[:3])  # the base never moves


def test_kitchen_invalid_start_names_the_counter(kitchen) -> None:
    inside = kitchen.home.copy()
    inside[1] = -0.5  # base inside counter A's cabinet
    result = plan_motion(kitchen.world, kitchen.base, inside, kitchen.home)
    assert result.status is MotionStatus.INVALID_START
    assert "counter_a" in result.message


def test_kitchen_transfer_carries_the_can(kitchen) -> None:
    from tamp_mj.controls import shipped_control_set
    from tamp_mj.paths import KITCHEN_SCENE
    from tamp_mj.world import World

    world = World.load(KITCHEN_SCENE)
    arm = shipped_control_set("tiago_torso_arm_gripper", world.robot)
    world.set_config(kitchen.top)
    relative = world.attach("cokecan_2")
    start_can = world.object_pose("cokecan_2")
    # Tucked home is free for the bare robot, but the carried can would hit the torso.
    assert kitchen.world.is_valid(kitchen.home)
    blocked = plan_motion(world, arm, kitchen.top, kitchen.home)
    assert blocked.status is MotionStatus.INVALID_GOAL
    assert "cokecan_2_geom" in blocked.message and "torso" in blocked.message
    grasp_tool = world.tool_pose(kitchen.top)
    carry = solve_ik(world, arm, Pose(grasp_tool.pos + [0, -0.2, 0.15], grasp_tool.quat),
                     kitchen.top)
    assert carry is not None
    result = plan_motion(world, arm, kitchen.top, carry, seed=1, direct=False)
    assert_good_path(world, result, kitchen.top, carry, 0.05)
    for q in result.path[:: max(1, len(result.path) // 10)]:
        world.set_config(q)
        carried = world.link_pose("arm_7_link").inverse() * world.object_pose("cokecan_2")
        assert carried.distance(relative)[0] < 1e-9
    world.set_config(result.path[-1])
    assert np.linalg.norm(world.object_pose("cokecan_2").pos - start_can.pos) > 0.1
    world.detach("cokecan_2")


def test_grasp_goal_is_joined_by_a_straight_leg_along_the_tool_axis(kitchen) -> None:
    """The top grasp has the fingers around the can: OMPL plans to the point with the tool
    LEG_LENGTH back along its approach axis, and the path ends with the straight edge from
    there, checked at the final criterion like every edge."""
    from tamp_mj.motion import query

    world = kitchen.world
    result = plan_motion(world, kitchen.arm, kitchen.home, kitchen.top, seed=0, direct=False)
    assert_good_path(world, result, kitchen.home, kitchen.top, 0.05)
    assert path_collision(world, result.path)[1] == ""
    grasp = world.tool_pose(kitchen.top)
    backed = grasp.pos - query.LEG_LENGTH * grasp.matrix()[:, 2]
    gaps = [float(np.linalg.norm(world.tool_pose(q).pos - backed)) for q in result.path]
    i = int(np.argmin(gaps))
    assert gaps[i] < 2e-3 and world.tool_pose(result.path[i]).distance(grasp)[1] < 0.02
    leg = result.path[i:]
    t = (leg[:, 4] - leg[0, 4]) / (leg[-1, 4] - leg[0, 4])
    assert np.allclose(leg, leg[0] + t[:, None] * (leg[-1] - leg[0]), atol=1e-9)  # straight


def test_a_carried_object_on_its_support_is_no_reason_for_a_leg(kitchen) -> None:
    """Lifting the can from the counter: the start has the fingers 2 cm over the counter
    and the can standing on it, near contact by the raised clearances, but nothing resting
    is near, so OMPL plans from the start itself (no leg); the grasp goal of the same arm
    has its leg (the can between the fingers)."""
    from tamp_mj.controls import shipped_control_set
    from tamp_mj.motion import query
    from tamp_mj.motion.chart import joint_chart
    from tamp_mj.paths import KITCHEN_SCENE
    from tamp_mj.world import World

    world = World.load(KITCHEN_SCENE)
    arm = shipped_control_set("tiago_torso_arm_gripper", world.robot)
    chart = joint_chart(world, arm, kitchen.top)

    def near(start: np.ndarray, goal: np.ndarray) -> tuple[bool, bool]:
        q = query._Query(world, chart, "RRTConnect", 1.0, None, 0.05, None, True, False)
        q.x_start, q.x_goal = chart.from_q(start), chart.from_q(goal)
        return q.near_contact()

    assert near(kitchen.home, kitchen.top) == (False, True)
    world.set_config(kitchen.top)
    world.attach("cokecan_2")
    lifted = solve_ik(world, arm, Pose(world.tool_pose(kitchen.top).pos + [0, -0.2, 0.15],
                                       world.tool_pose(kitchen.top).quat), kitchen.top)
    assert lifted is not None
    with world.keeping(query.NEAR_CONTACT, query.NEAR_CONTACT):
        assert not world.is_valid(kitchen.top)  # what the rule without the object says
    assert near(kitchen.top, lifted) == (False, False)
    result = plan_motion(world, arm, kitchen.top, lifted, seed=1, direct=False)
    assert_good_path(world, result, kitchen.top, lifted, 0.05)
    world.detach("cokecan_2")


def test_retreats_back_the_tool_off_or_lift_it_with_its_orientation_kept(kitchen) -> None:
    from tamp_mj.motion import legs
    from tamp_mj.motion.chart import joint_chart

    world = kitchen.world
    chart = joint_chart(world, kitchen.arm, kitchen.home)
    x = chart.from_q(kitchen.top)
    grasp = world.tool_pose(kitchen.top)
    axis = grasp.matrix()[:, 2]
    ways = [-axis, np.array([0.0, 0.0, 1.0]), -0.5 * axis, np.array([0.0, 0.0, 0.5])]
    points = list(legs.retreats(world, chart, x, 0.1))
    assert points
    for point in points:
        assert np.all(point >= chart.lower) and np.all(point <= chart.upper)
        tool = world.tool_pose(chart.to_q(point))
        assert min(np.linalg.norm(tool.pos - grasp.pos - 0.1 * way) for way in ways) < 1e-3
        assert tool.distance(grasp)[1] < 0.01
    base = joint_chart(world, kitchen.base, kitchen.home)
    assert not list(legs.retreats(world, base, base.from_q(kitchen.home), 0.1))


def test_benchmark_log_converts_to_a_planner_arena_database(tmp_path: Path) -> None:
    import importlib.util

    script = Path(__file__).resolve().parents[1] / "benchmarks" / "motion.py"
    spec = importlib.util.spec_from_file_location("motion_benchmark", script)
    bench = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = bench  # dataclasses look their module up there
    spec.loader.exec_module(bench)
    world = DiscWorld()
    start, goal = config(-0.5, -0.3), config(0.5, -0.3, 1.0)
    query = bench.Query("standin", world, BASE, start, goal, False)
    results: dict[str, list[MotionResult]] = {
        p: [plan_motion(world, BASE, start, goal, planner=p, seed=s, direct=False)
            for s in range(2)]
        for p in ("RRTConnect", "RRT")
    }
    results["RRT"].append(plan_motion(world, BASE, config(0.0, 0.0), goal))  # invalid start
    log = tmp_path / "standin.log"
    bench.log_query(log, query, {"RRTConnect": results["RRTConnect"] + results["RRT"][2:],
                                 "RRT": results["RRT"]}, 5.0, 1.0)
    assert bench.planner_arena_db([log], tmp_path / "arena.db") == 6


def test_straight_only_queries_never_search() -> None:
    world = DiscWorld()
    start, goal = config(-0.5, 0.8, 0.0), config(0.5, 0.8, 0.0)
    free = plan_motion(world, BASE, start, goal, search=False)
    assert free.planner == "direct" and free.ok
    start, goal = config(-0.5, -0.5), config(0.5, -0.5)  # the wall is in between
    blocked = plan_motion(world, BASE, start, goal, search=False)
    assert blocked.status is MotionStatus.NO_SOLUTION and blocked.path is None
    assert blocked.planner == "direct"
    assert blocked.checks < 40  # the ends and the bisected segment: no planner ran


def test_shortcuts_proposed_at_the_rows_are_kept_only_at_the_final_criterion(monkeypatch
                                                                           ) -> None:
    from tamp_mj.motion import query

    proposed: list[int] = []

    def anything_goes(self, a, b):  # proposes every merge, through the wall too
        proposed.append(1)
        return True

    monkeypatch.setattr(query._Query, "rows_ok", anything_goes)
    assert_goes_round_the_wall(DiscWorld(), seeds=5)
    assert proposed


def test_kitchen_focused_checks_plan_the_same_paths(kitchen, monkeypatch) -> None:
    from contextlib import contextmanager

    from tamp_mj.world import World

    focused = [plan_motion(kitchen.world, kitchen.arm, kitchen.home, kitchen.top, seed=s,
                           direct=False) for s in (1, 2)]

    @contextmanager
    def unfocused(self, joints, q):
        yield False

    monkeypatch.setattr(World, "focused", unfocused)
    full = [plan_motion(kitchen.world, kitchen.arm, kitchen.home, kitchen.top, seed=s,
                        direct=False) for s in (1, 2)]
    for a, b in zip(focused, full, strict=True):
        assert a.ok and b.ok
        assert np.array_equal(a.path, b.path) and a.checks == b.checks

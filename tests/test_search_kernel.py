"""The compiled enforced hill-climbing against the Python one: same plans and counts."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from tamp_mj.task import PddlWarning, ground_task, parse_domain, parse_problem
from tamp_mj.task.agenda import goal_agenda
from tamp_mj.task.heuristics import HffFamily
from tamp_mj.task.search import Deadline, SearchStats, enforced_hill_climbing
from tamp_mj.task.task import Task

DATA = Path(__file__).resolve().parent / "data" / "pddl"
SHARED = Path(__file__).resolve().parents[2] / "shared"
#: small IPC problems with plateaus, dead ends, many goals, several agenda parts
IPC = ["pddl/blocks/instance-10", "pddl/blocks/instance-16", "pddl/depots/instance-1",
       "pddl/depots/instance-5", "pddl/driverlog/instance-9", "pddl/gripper/instance-5",
       "pddl/logistics/instance-1", "pddl/miconic/instance-51", "pddl/rovers/instance-10",
       "pddl/satellite/instance-10", "pddl/zenotravel/instance-10",
       "pddl2/psr-small/instance-10", "pddl2/psr-small/instance-30",
       "pddl2/pathways/instance-5", "pddl2/trucks/instance-3"]


def _task(problem: Path) -> Task:
    domain = problem.parent / problem.name.replace("instance", "domain")
    if domain == problem or not domain.exists():
        domain = problem.parent / "domain.pddl"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PddlWarning)
        d = parse_domain(domain)
        return ground_task(d, parse_problem(problem, d))


def _tasks(ipc: bool) -> list[Task]:
    tasks = [_task(p) for p in sorted(DATA.glob("*/p*.pddl"))]
    if ipc:
        if not SHARED.is_dir():
            pytest.skip("no shared/ problem sets beside the clone")
        tasks += [_task(SHARED / f"{name}.pddl") for name in IPC]
    return tasks


def _both(task: Task, goal: frozenset[int], start: frozenset[int], limit: int | None,
          block: int, capacity: int) -> tuple[tuple[list[int] | None, tuple[int, ...]], ...]:
    from tamp_mj.task import search_kernel

    family = HffFamily(task, "python")
    runs = []
    for compiled in (False, True):
        stats = SearchStats()
        if compiled:
            plan = search_kernel.enforced_hill_climbing(
                task, HffFamily(task, "numba").packed(), Deadline(None), stats, limit,
                start, goal, block=block, capacity=capacity)
        else:
            plan = enforced_hill_climbing(task, family(goal), Deadline(None), stats, limit,
                                          start, goal)
        runs.append((plan, (stats.expanded, stats.evaluated, stats.generated)))
    return runs[0], runs[1]


@pytest.mark.parametrize("ipc", [False, True])
def test_compiled_ehc_matches_the_python_one(ipc: bool) -> None:
    outcomes = set()
    most = 0
    for task in _tasks(ipc):
        # each goal set of the agenda from where EHC on the last one ended, as the planner
        # runs them, and the whole goal from the initial state
        start, parts = task.init, []
        for goal in goal_agenda(task):
            parts.append((goal, start))
            python, _ = _both(task, goal, start, None, 1000, 4096)
            if python[0] is None:
                break
            for o in python[0]:
                start = task.apply(start, o)
        parts.append((task.goal, task.init))
        for goal, start in parts:
            for limit, block, capacity in ((None, 1000, 2), (None, 1, 4096), (3, 7, 2),
                                           (50, 1000, 4096)):
                python, compiled = _both(task, goal, start, limit, block, capacity)
                assert compiled == python
                outcomes.add(python[0] is None)
                most = max(most, python[1][1])
    # plans and failures both met, and some long plateau searches among them
    assert outcomes == {False, True} and most > (200 if ipc else 10)


@pytest.mark.parametrize("ipc", [False, True])
def test_ehc_outcome_does_not_depend_on_when_h_ff_switches_to_numba(
        monkeypatch: pytest.MonkeyPatch, ipc: bool) -> None:
    """The planner's EHC along the goal agenda starts a goal set over, compiled, when
    h_FF switches to Numba within it: never, at the first evaluation or after a few (a
    clock that makes each take 10 ms, and no prediction), the same plan and counts."""
    from tamp_mj.task import heuristics
    from tamp_mj.task.planner import _ehc_along

    class Clock:
        def __init__(self) -> None:
            self.now = 0.0

        def process_time(self) -> float:
            self.now += 0.01
            return self.now

    monkeypatch.setattr(heuristics, "EVALUATIONS_PER_H", 0)
    switched = 0
    for task in _tasks(ipc):
        agenda = goal_agenda(task)
        for limit in (None, 40):
            runs = []
            for after in (1e9, -1.0, 0.025, 0.095):  # never, at once, after 3 and 10
                monkeypatch.setattr(heuristics, "SWITCH_AFTER_S", after)
                monkeypatch.setattr(heuristics, "time", Clock())
                stats = SearchStats()
                family = HffFamily(task)
                plan = _ehc_along(task, agenda, family, Deadline(None), stats, limit)
                runs.append((plan, stats.evaluated, stats.expanded, stats.generated,
                             family.compiled))
            assert [r[:4] for r in runs[1:]] == [runs[0][:4]] * 3
            assert [r[4] for r in runs] == [False, True, runs[0][1] >= 3, runs[0][1] >= 10]
            switched += runs[0][1] > 10
    assert switched >= (10 if ipc else 3)


def test_numba_is_imported_without_scipy_which_still_imports_after() -> None:
    """The kernels' Numba start leaves SciPy out (its import is most of what it would
    add) and SciPy importable; run in a fresh interpreter, where nothing has loaded it."""
    import subprocess
    import sys

    code = ("import sys, importlib.util\n"
            "from tamp_mj.task import hff_kernel\n"
            "assert 'numba' in sys.modules and 'scipy' not in sys.modules, 'scipy loaded'\n"
            "if importlib.util.find_spec('scipy') is not None:\n"
            "    import scipy.linalg.cython_blas\n"
            "print(hff_kernel.DEAD)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parents[1], check=False)
    assert done.returncode == 0 and done.stdout.strip() == "-1", done.stderr

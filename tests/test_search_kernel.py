"""The compiled enforced hill-climbing against the Python one: same plans and counts."""

from __future__ import annotations

import re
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


def test_kernel_cache_folder_is_named_after_every_kernel_source(tmp_path: Path) -> None:
    """Numba checks a cached function against its own file only, and the search kernels
    hold h_FF's: the folder they are cached in changes with any kernel module's source."""
    from numba.core.dispatcher import Dispatcher

    from tamp_mj.task import hff_kernel, jit, search_kernel

    package = Path(jit.__file__).parent
    imports_jit = re.compile(r"^\s*(from tamp_mj\.task\.jit import |from tamp_mj\.task import"
                             r" .*\bjit\b|import tamp_mj\.task\.jit\b)", re.M)
    importers = {p.name for p in package.glob("*.py") if imports_jit.search(p.read_text())}
    assert importers | {"jit.py"} == set(jit.KERNELS)
    copies = []
    for name in jit.KERNELS:
        copies.append(tmp_path / name)
        copies[-1].write_bytes((package / name).read_bytes())
    key = jit.cache_key(package / name for name in jit.KERNELS)
    assert jit.cache_key(copies) == key
    keys = {key}
    for copy in copies:
        copy.write_text(copy.read_text() + "#\n")
        keys.add(jit.cache_key(copies))
    assert len(keys) == 1 + len(copies)
    kernels = [f for module in (hff_kernel, search_kernel) for f in vars(module).values()
               if isinstance(f, Dispatcher)]
    assert len(kernels) > 20
    for kernel in kernels:
        assert Path(kernel.stats.cache_path).parent.name == f"tamp_mj-{key}"


def test_kernel_cache_folder_falls_back_to_a_writable_one(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """As Numba's own folders: the first one that can be written (a read-only install
    caches in the user's folder), and no cache at all where none can."""
    from tamp_mj.task import jit

    blocked = tmp_path / "file"
    blocked.write_text("")  # nothing can be made below a file, not even by root
    assert jit.cache_folder("k", [blocked / "a", tmp_path / "b"]) == tmp_path / "b" / "tamp_mj-k"
    assert (tmp_path / "b" / "tamp_mj-k").is_dir()
    assert jit.cache_folder("k", [blocked / "a"]) is None
    monkeypatch.setattr(jit, "_folder", lambda: None)
    uncached = jit.njit(cache=True)(lambda x: x + 1)
    assert uncached.stats.cache_path is None and uncached(1) == 2


def test_kernels_are_cached_under_the_users_numba_cache_dir(tmp_path: Path) -> None:
    """``NUMBA_CACHE_DIR`` holds the kernels' folder, and is Numba's setting again after
    they are decorated (a fresh interpreter: Numba reads it at its import)."""
    import os
    import subprocess
    import sys

    from tamp_mj.task import jit

    code = ("from tamp_mj.task import hff_kernel, jit\n"
            "print(hff_kernel.evaluate.stats.cache_path)\n"
            "print(jit.config.CACHE_DIR)\n")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parents[1], env=env, check=False)
    assert done.returncode == 0, done.stderr
    path, setting = done.stdout.split("\n")[:2]
    key = jit.cache_key(Path(jit.__file__).parent / name for name in jit.KERNELS)
    assert Path(path).parent == tmp_path / f"tamp_mj-{key}" and setting == str(tmp_path)

"""The planner's front door: ground, search (EHC then best-first), report."""

from __future__ import annotations

import time
from collections.abc import Collection
from dataclasses import dataclass, field
from enum import Enum

from tamp_mj.task.grounding import GroundAction, ground
from tamp_mj.task.heuristics import make_hff
from tamp_mj.task.parser import Domain, Problem
from tamp_mj.task.search import (
    Deadline,
    SearchStats,
    TimeLimitReached,
    best_first,
    enforced_hill_climbing,
    shorten,
)
from tamp_mj.task.task import Task, build_task


class PlanStatus(Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIME_LIMIT = "time limit"
    MEMORY_LIMIT = "memory limit"


@dataclass
class PlanStats:
    ground_time: float = 0.0
    search_time: float = 0.0
    facts: int = 0
    actions: int = 0
    expanded: int = 0
    evaluated: int = 0
    generated: int = 0
    search: str = "none"  # "ehc", "ehc+best-first" or "best-first"


@dataclass
class PlanResult:
    status: PlanStatus
    plan: list[GroundAction] | None
    reason: str
    stats: PlanStats = field(default_factory=PlanStats)

    @property
    def solved(self) -> bool:
        return self.status is PlanStatus.SOLVED


def _keys(forbidden: Collection[GroundAction | tuple[str, ...]]) -> frozenset[tuple[str, ...]]:
    return frozenset(f.key if isinstance(f, GroundAction) else tuple(x.lower() for x in f)
                     for f in forbidden)


def ground_task(domain: Domain, problem: Problem, *,
                forbidden: Collection[GroundAction | tuple[str, ...]] = frozenset(),
                deadline: Deadline | None = None) -> Task:
    """The pruned ground task (what the search sees)."""
    g = ground(domain, problem, deadline.check if deadline is not None else None)
    return build_task(g, _keys(forbidden))


def reachable_actions(domain: Domain, problem: Problem) -> list[GroundAction]:
    """Ground actions that survive relaxed-reachability pruning, in grounding order."""
    return list(ground_task(domain, problem).actions)


def plan(domain: Domain, problem: Problem, *, time_limit: float | None = None,
         forbidden: Collection[GroundAction | tuple[str, ...]] = frozenset(),
         ehc: bool = True, weight: float = 5.0,
         plateau_limit: int | None = 10000) -> PlanResult:
    """Solve ``problem``. ``forbidden`` holds GroundAction keys (or actions) to leave out.

    ``ehc=False`` skips enforced hill-climbing and runs the complete weighted A*
    (f = g + weight·h) directly; EHC also hands over to it after a plateau of
    ``plateau_limit`` evaluations (None: only when EHC fails, as FF).  Never raises for a
    search outcome: the status says it.
    """
    stats = PlanStats()
    deadline = Deadline(time_limit)
    t0 = time.perf_counter()
    try:
        task = ground_task(domain, problem, forbidden=forbidden, deadline=deadline)
        stats.ground_time = time.perf_counter() - t0
        stats.facts, stats.actions = len(task.facts), task.n_ops
        if task.unreachable_goals:
            atoms = " ".join("(" + " ".join(f) + ")" for f in task.unreachable_goals)
            return PlanResult(PlanStatus.UNSOLVABLE, None,
                              f"goal unreachable even ignoring delete effects: {atoms}", stats)
        t1 = time.perf_counter()
        ops, search_stats = _search(task, deadline, ehc, weight, plateau_limit, stats)
        stats.search_time = time.perf_counter() - t1
    except TimeLimitReached:
        stats.ground_time = stats.ground_time or time.perf_counter() - t0
        return PlanResult(PlanStatus.TIME_LIMIT, None,
                          f"time limit of {time_limit:g} s reached", stats)
    except MemoryError:
        return PlanResult(PlanStatus.MEMORY_LIMIT, None, "out of memory during search", stats)
    stats.expanded = search_stats.expanded
    stats.evaluated = search_stats.evaluated
    stats.generated = search_stats.generated
    if ops is None:
        return PlanResult(PlanStatus.UNSOLVABLE, None,
                          "search space exhausted: no plan exists", stats)
    ops = shorten(task, ops)
    return PlanResult(PlanStatus.SOLVED, [task.actions[o] for o in ops],
                      f"plan of {len(ops)} steps", stats)


def _search(task: Task, deadline: Deadline, ehc: bool, weight: float,
            plateau_limit: int | None, stats: PlanStats
            ) -> tuple[list[int] | None, SearchStats]:
    search_stats = SearchStats()
    evaluate = make_hff(task)
    try:
        if ehc:
            stats.search = "ehc"
            ops = enforced_hill_climbing(task, evaluate, deadline, search_stats, plateau_limit)
            if ops is not None:
                return ops, search_stats
            search_stats.ehc_failed = True
            stats.search = "ehc+best-first"
        else:
            stats.search = "best-first"
        search_stats.fallback_used = True
        return best_first(task, evaluate, deadline, search_stats, weight), search_stats
    finally:
        stats.expanded = search_stats.expanded
        stats.evaluated = search_stats.evaluated
        stats.generated = search_stats.generated

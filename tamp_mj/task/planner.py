"""The planner's front door: ground, search (EHC then best-first), report."""

from __future__ import annotations

import time
from collections.abc import Collection
from dataclasses import dataclass, field
from enum import Enum
from typing import Literal

from tamp_mj.task.agenda import goal_agenda
from tamp_mj.task.anytime import after_first_plan
from tamp_mj.task.grounding import MAX_ACTIONS, GroundAction, ground
from tamp_mj.task.heuristics import Evaluation, HffFamily
from tamp_mj.task.improve import improve_after_search
from tamp_mj.task.parser import Domain, Problem
from tamp_mj.task.search import (
    Deadline,
    SearchStats,
    Steps,
    TimeLimitReached,
    best_first_steps,
    enforced_hill_climbing,
    interleave,
    lazy_greedy_steps,
    run,
    shorten,
)
from tamp_mj.task.task import Task, build_task

#: the complete search after EHC: Fast Downward's lazy GBFS, FF's weighted A*, or both
#: interleaved (each is far ahead of the other on some domains)
Fallback = Literal["both", "lazy-greedy", "wastar"]
#: evaluations per turn of lazy greedy search and of weighted A* when both run: one of
#: weighted A* costs about 2.5 of lazy greedy search (it evaluates every successor, and
#: its states have fuller relaxed plans; Childsnack-1, compiled: 21 vs 8.7 us), so each
#: gets about the same time; a turn outweighs a compiled call's overhead.  Weighted A* gave
#: the shorter plans in Driverlog-9 and -12 at 1/3.5 and 1/3.9 of lazy greedy's evaluations
TURNS = (64, 24)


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
    search: str = "none"  # "ehc", "ehc+<fallback>" or "<fallback>"; ", then <search>":
    # the anytime phase's plan replaced EHC's (tamp_mj.task.anytime)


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
                deadline: Deadline | None = None, max_actions: int = MAX_ACTIONS) -> Task:
    """The pruned ground task (what the search sees)."""
    check = deadline.check if deadline is not None else None
    return build_task(ground(domain, problem, check, max_actions), _keys(forbidden), check)


def reachable_actions(domain: Domain, problem: Problem) -> list[GroundAction]:
    """Ground actions that survive relaxed-reachability pruning, in grounding order."""
    return list(ground_task(domain, problem).actions)


def plan(domain: Domain, problem: Problem, *, time_limit: float | None = None,
         forbidden: Collection[GroundAction | tuple[str, ...]] = frozenset(),
         ehc: bool = True, fallback: Fallback = "both", weight: float = 5.0,
         plateau_limit: int | None = 4000, max_actions: int = MAX_ACTIONS,
         improve: bool = True, anytime: bool = True) -> PlanResult:
    """Solve ``problem``. ``forbidden`` holds GroundAction keys (or actions) to leave out.

    Enforced hill-climbing first (``ehc=False`` skips it); when it fails, or after a
    plateau of ``plateau_limit`` evaluations (None: only when it fails, as FF; 4000: on IPC
    problems 2000 lost Depots-15 to the fallback, 10000 tripled Childsnack), the
    complete ``fallback``: lazy greedy best-first with preferred operators, or FF's own
    weighted A* (f = g + weight·h).  Never raises for a search outcome (the status says
    it); a task with more than ``max_actions`` ground actions raises TaskTooLargeError.
    The plan found is then shortened, and improved by plan neighbourhood graph search
    (:mod:`tamp_mj.task.improve`) unless ``improve`` is False, and replaced by a shorter
    one from bounded complete searches (:mod:`tamp_mj.task.anytime`) when EHC found it,
    unless ``anytime`` is False.
    """
    stats = PlanStats()
    deadline = Deadline(time_limit)
    t0 = time.perf_counter()
    t1: float | None = None  # search start
    try:
        task = ground_task(domain, problem, forbidden=forbidden, deadline=deadline,
                           max_actions=max_actions)
        t1 = time.perf_counter()
        stats.ground_time = t1 - t0
        stats.facts, stats.actions = len(task.facts), task.n_ops
        if task.unreachable_goals:
            atoms = " ".join("(" + " ".join(f) + ")" for f in task.unreachable_goals)
            return PlanResult(PlanStatus.UNSOLVABLE, None,
                              f"goal unreachable even ignoring delete effects: {atoms}", stats)
        family = HffFamily(task)
        ops = _search(task, family, deadline, ehc, fallback, weight, plateau_limit, stats)
    except TimeLimitReached:
        return PlanResult(PlanStatus.TIME_LIMIT, None,
                          f"time limit of {time_limit:g} s reached", stats)
    except MemoryError:
        return PlanResult(PlanStatus.MEMORY_LIMIT, None, "out of memory", stats)
    finally:
        end = time.perf_counter()
        if t1 is None:
            stats.ground_time = end - t0
        else:
            stats.search_time = end - t1
    if ops is None:
        return PlanResult(PlanStatus.UNSOLVABLE, None,
                          "search space exhausted: no plan exists", stats)
    ops = shorten(task, ops)
    if improve:
        ops = improve_after_search(task, ops, stats.evaluated,
                                   stats.ground_time + stats.search_time, deadline.end)
    if anytime and stats.search == "ehc":  # after a fallback they have had their turn
        ops = after_first_plan(task, family, ops, stats, deadline, weight)
    return PlanResult(PlanStatus.SOLVED, [task.actions[o] for o in ops],
                      f"plan of {len(ops)} steps", stats)


def _search(task: Task, family: HffFamily, deadline: Deadline, ehc: bool,
            fallback: Fallback, weight: float, plateau_limit: int | None,
            stats: PlanStats) -> list[int] | None:
    """EHC along the goal agenda, then the complete fallback from the initial state (as FF
    restarts); ``stats`` is filled in on every exit."""
    search_stats = SearchStats()
    try:
        if ehc:
            stats.search = "ehc"
            agenda = goal_agenda(task)
            # the agenda saves EHC most dead ends (Blocksworld, Depots) but walks into some
            # others (IPC Depots-15): then EHC on the whole goal, then the rest
            for goals in ([agenda, [task.goal]] if len(agenda) > 1 else [agenda]):
                ops = _ehc_along(task, goals, family, deadline, search_stats, plateau_limit)
                if ops is not None:
                    return ops
            search_stats.ehc_failed = True
            stats.search = f"ehc+{fallback}"
        else:
            stats.search = fallback
        search_stats.fallback_used = True
        return _fallback(task, family, fallback, weight, deadline, search_stats)
    finally:
        stats.expanded = search_stats.expanded
        stats.evaluated = search_stats.evaluated
        stats.generated = search_stats.generated


def _fallback(task: Task, family: HffFamily, fallback: Fallback, weight: float,
              deadline: Deadline, stats: SearchStats) -> list[int] | None:
    """The complete search(es) from the initial state.  Compiled once h_FF has switched to
    Numba (a search long enough for that pays for their code load too), in Python before:
    each compiled search gives the same plan and counts as its Python twin, and both
    forms take turns of :data:`TURNS` evaluations."""
    searches: list[Steps] = []
    if family.compiled:
        from tamp_mj.task import search_kernel

        lazy, wastar = TURNS if fallback == "both" else (1024, 1024)
        if fallback != "wastar":
            searches.append(search_kernel.lazy_greedy_steps(
                task, family.packed(), deadline, stats, block=lazy))
        if fallback != "lazy-greedy":
            searches.append(search_kernel.best_first_steps(
                task, family.packed(), deadline, stats, weight, wastar))
        turns = (1, 1)  # a block per turn
    else:
        evaluate = family(task.goal)
        if fallback != "wastar":
            searches.append(lazy_greedy_steps(task, evaluate, deadline, stats))
        if fallback != "lazy-greedy":
            searches.append(best_first_steps(task, evaluate, deadline, stats, weight))
        turns = TURNS
    if len(searches) == 1:
        return run(searches[0])
    return interleave(*searches, turns=turns)


def _ehc_along(task: Task, agenda: list[frozenset[int]], family: HffFamily,
               deadline: Deadline, stats: SearchStats,
               plateau_limit: int | None) -> list[int] | None:
    """EHC to each goal set of ``agenda`` in turn, each from where the last one ended."""
    state, ops = task.init, []
    for goal in agenda:
        part = _ehc(task, goal, state, family, deadline, stats, plateau_limit)
        if part is None:
            return None
        for o in part:
            state = task.apply(state, o)
        ops += part
    return ops


class _Switched(Exception):
    """h_FF has just switched to Numba: EHC starts this goal over, compiled."""


def _ehc(task: Task, goal: frozenset[int], start: frozenset[int], family: HffFamily,
         deadline: Deadline, stats: SearchStats, plateau_limit: int | None
         ) -> list[int] | None:
    """EHC from ``start`` to ``goal``: in Python until h_FF switches to Numba, then
    compiled from ``start`` again.  The compiled EHC gives the same plan and counts, so the
    outcome (counts included: they are set back) does not depend on when the switch
    comes; it costs the Python phase's evaluations once more, in Numba (Childsnack-5:
    under 200, a few ms), and saves what a state costs around its evaluation in Python
    (4,000 of them there)."""
    if not family.compiled:
        evaluate = family(goal)

        def until_switch(state: frozenset[int], achieved: frozenset[int] | None = None
                         ) -> Evaluation:
            result = evaluate(state, achieved)
            if family.compiled:
                raise _Switched
            return result

        before = stats.expanded, stats.evaluated, stats.generated
        try:
            return enforced_hill_climbing(task, until_switch, deadline, stats,
                                          plateau_limit, start, goal)
        except _Switched:
            stats.expanded, stats.evaluated, stats.generated = before
    from tamp_mj.task import search_kernel

    return search_kernel.enforced_hill_climbing(task, family.packed(), deadline, stats,
                                                plateau_limit, start, goal)

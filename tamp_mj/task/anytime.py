"""A second look after the first plan: complete searches from the initial state, bounded.

Enforced hill-climbing commits to the first better state it finds through helpful actions,
and a plan it builds that way can take a long route whose steps depend on each other:
action elimination removes none, and plan neighbourhood graph search
(:mod:`tamp_mj.task.improve`) finds nothing shorter within a few steps of it.  In
Mystery-Prime-12 EHC's plan has 11 steps and Fast Downward's 6 (whose first steps are not
helpful), in Mystery-Prime-20 10 against 7 (EHC takes the first of several better
successors).  So, as anytime planners do after their first plan (LAMA, Richter & Westphal
2010), the planner then runs the complete searches it has, Fast Downward's lazy greedy
search and weighted A*, from the initial state, one after the other, each until it
finds a plan or the phase's budget of evaluations is spent, and keeps the shortest plan
(after :func:`~tamp_mj.task.search.shorten`) when it is shorter than the first.  Lazy
greedy search goes first: its evaluations cost less than half of weighted A*'s (which
evaluates every successor), and it often ends within a few hundred (15 in
Mystery-Prime-20, 291 for the 7 steps of Mystery-Prime-12).

The budget counts evaluations, not seconds, so the outcome is the same on every machine
and in both forms of each search (Python and compiled, which give the same plans and
counts); the planner's deadline only cuts it short.  A search that stops at a plan longer
than the incumbent is not resumed: the compiled searches have no length bound to prune
with, and the Python ones keep to what their twins do.  The planner runs the phase only
after EHC's plan: after a fallback the same searches have already run from the initial
state.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

from tamp_mj.task import heuristics
from tamp_mj.task.heuristics import Evaluation, Evaluator, HffFamily
from tamp_mj.task.search import (
    Deadline,
    SearchStats,
    Steps,
    TimeLimitReached,
    best_first_steps,
    lazy_greedy_steps,
    shorten,
)
from tamp_mj.task.task import Task

if TYPE_CHECKING:
    from tamp_mj.task.planner import PlanStats

#: the phase's evaluations: ``SHARE`` of the work done before, counted in evaluations:
#: the first search's, plus the grounding's at one evaluation per ``OPS_PER_EVALUATION``
#: ground operators.  On the IPC problems grounding takes about 28 us (CPU) per operator
#: and, on the 6 with over 5,000 where it ran, a compiled evaluation of weighted A* costs as
#: much as 5-11 operators of it (it grows with the task, like the grounding); 5, the low
#: end, gives Mystery-Prime-20 (44,220 operators, 66 evaluations of EHC) 4,608, of which
#: weighted A* needs 3,557 for its 7-step plan.  Where the grounding and search were
#: quick the phase is short, and stays in Python (Numba's load is about 1.1 s)
SHARE = 0.5
OPS_PER_EVALUATION = 5
#: evaluations per step of the compiled searches; budgets are whole numbers of blocks, so
#: the Python and compiled forms stop after the same evaluation
BLOCK = 256


def budget(evaluated: int, operators: int) -> int:
    """The evaluations the phase may spend, its searches together, after a first search
    that evaluated ``evaluated`` states of a task of ``operators`` ground operators
    (rounded up to whole blocks)."""
    wanted = int(SHARE * (evaluated + operators / OPS_PER_EVALUATION))
    return max(1, -(-wanted // BLOCK)) * BLOCK


def after_first_plan(task: Task, family: HffFamily, plan: list[int], stats: PlanStats,
                     deadline: Deadline, weight: float = 5.0,
                     evaluations: int | None = None) -> list[int]:
    """``plan`` (the first search's, shortened and improved), or the shorter one that
    :func:`shorter_plan` finds within ``evaluations`` (default :func:`budget`).  That one
    is not searched around again (:mod:`tamp_mj.task.improve`): on the IPC problems this
    never made a plan of the phase shorter (4 of 4), and cost up to 0.5 s (Mystery-Prime-20,
    44,220 operators).  The phase's counts and time are added to ``stats``, and to its
    ``search`` the name of the search whose plan replaced the first
    (``"ehc, then wastar"``)."""
    t0 = time.perf_counter()
    phase = SearchStats()
    if evaluations is None:
        evaluations = budget(stats.evaluated, task.n_ops)
    found = shorter_plan(task, family, len(plan), deadline, phase, weight, evaluations)
    _add(stats, phase)
    stats.search_time += time.perf_counter() - t0
    if found is None:
        return plan
    name, shorter = found
    stats.search += f", then {name}"
    return shorter


def shorter_plan(task: Task, family: HffFamily, incumbent: int, deadline: Deadline,
                 stats: SearchStats, weight: float, evaluations: int
                 ) -> tuple[str, list[int]] | None:
    """The shortest plan that lazy greedy search, then weighted A* (``weight``), from the
    initial state find within ``evaluations`` evaluations together (each search's rounded
    down to whole blocks, its initial state's evaluation on top), shortened, if it has
    fewer than ``incumbent`` steps, with the search's name; else None.  ``family`` is h_FF
    of the first search (its switch to Numba carries over); ``stats`` gets the phase's
    counts; at the ``deadline`` the best plan found so far is returned."""
    if incumbent <= 1 or evaluations < BLOCK:
        return None
    best: tuple[str, list[int]] | None = None
    clock = _Clock()
    python = None if family.compiled else HffFamily(task, "python")(task.goal)
    left = evaluations
    for name in ("lazy-greedy", "wastar"):
        blocks = left // BLOCK
        if blocks <= 0:
            break
        before = stats.evaluated
        try:
            found = _search(task, family, python, name, deadline, stats, weight, blocks,
                            clock)
        except TimeLimitReached:
            break
        left -= stats.evaluated - before
        if found is not None:
            found = shorten(task, found)
            if len(found) < (incumbent if best is None else len(best[1])):
                best = name, found
    return best


class _Switched(Exception):
    """h_FF has just switched to Numba: the search starts over, compiled."""


@dataclass(slots=True)
class _Clock:
    """The phase's Python evaluations so far and the CPU seconds they took."""

    seconds: float = 0.0
    evaluations: int = 0


def _search(task: Task, family: HffFamily, python: Evaluator | None, name: str,
            deadline: Deadline, stats: SearchStats, weight: float, blocks: int,
            clock: _Clock) -> list[int] | None:
    """Search ``name`` for ``blocks`` blocks of evaluations, in Python (``python``, the
    phase's own h_FF evaluator, built once: 0.1 s in Mystery-Prime-20) or compiled: the
    same plan and counts either way.  Ski rental, as h_FF's own switch, but with the
    horizon known: once the phase's Python evaluations (``clock``) have taken
    :data:`~tamp_mj.task.heuristics.SWITCH_AFTER_S` CPU seconds, and the rest of the
    budget would take as long again at their pace, h_FF switches to Numba and the search
    starts over compiled (the Python start's counts are dropped).  So a short phase never
    pays the Numba load, whatever the first search spent (Grid-3: 522 evaluations of
    about 1 ms), and a long one pays at most that much Python time for it."""
    if python is not None and not family.compiled:
        own = SearchStats()
        limit = 1 + blocks * BLOCK  # evaluations, the initial state's included

        def until_switch(state: frozenset[int], achieved: frozenset[int] | None = None
                         ) -> Evaluation:
            t0 = time.process_time()
            result = python(state, achieved)
            clock.seconds += time.process_time() - t0
            clock.evaluations += 1
            switch = heuristics.SWITCH_AFTER_S
            if family.backend == "auto" and clock.seconds > switch:
                rest = (limit - own.evaluated - 1) * clock.seconds / clock.evaluations
                if rest > switch:
                    family.compiled = True
                    raise _Switched
            return result

        steps = (lazy_greedy_steps(task, until_switch, deadline, own) if name == "lazy-greedy"
                 else best_first_steps(task, until_switch, deadline, own, weight))
        try:
            return _bounded(steps, blocks * BLOCK)
        except _Switched:
            pass
        finally:
            if not family.compiled:
                _add(stats, own)
    from tamp_mj.task import search_kernel

    own = SearchStats()
    packed = family.packed()
    steps = (search_kernel.lazy_greedy_steps(task, packed, deadline, own, block=BLOCK)
             if name == "lazy-greedy"
             else search_kernel.best_first_steps(task, packed, deadline, own, weight, BLOCK))
    try:
        return _bounded(steps, blocks)
    finally:
        _add(stats, own)


def _add(total: SearchStats | PlanStats, part: SearchStats) -> None:
    total.expanded += part.expanded
    total.evaluated += part.evaluated
    total.generated += part.generated


def _bounded(steps: Steps, n: int) -> list[int] | None:
    """Run ``steps`` for ``n`` steps at most: its plan, or None when it is exhausted or
    the steps are spent (a Python search steps once per evaluation, a compiled one once
    per block, the initial state's evaluation on top of the first)."""
    for _ in range(n):
        try:
            next(steps)
        except StopIteration as stop:
            return stop.value
    return None

"""FF's search: enforced hill-climbing with helpful actions, then a complete search.

EHC (Hoffmann & Nebel 2001, sec. 4) commits to the first state, found breadth-first from
the current one through helpful actions only, whose h_FF is strictly better, pruning
successors whose relaxed plan deletes a goal just achieved (added-goal deletion).  It is
fast but incomplete (helpful actions prune, and it never undoes a step), so when a
breadth-first plateau search runs dry, FF starts over with a complete weighted-A* search
(:func:`best_first`).  We also give up on EHC after a plateau of ``plateau_limit``
evaluations, and the planner then runs that search interleaved (:func:`interleave`) with
Fast Downward's lazy greedy search with preferred operators (:func:`lazy_greedy`): on the
IPC problems where EHC gives up, lazy greedy solved Childsnack and PSR where weighted A*
did not in 60 s, and weighted A* solved Pathways-5 in 826 evaluations against 68,018 and
found Driverlog plans a quarter shorter.  Both have compiled twins with the same plans and
counts (:mod:`tamp_mj.task.search_kernel`), which the planner runs once h_FF has switched
to Numba.
"""

from __future__ import annotations

import heapq
import time
from collections import deque
from collections.abc import Callable, Generator, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from tamp_mj.errors import TampError
from tamp_mj.task.heuristics import INF, Evaluation
from tamp_mj.task.task import Task

State = frozenset[int]
#: a search that yields after every evaluation and returns its plan (None: exhausted)
Steps = Generator[None, None, "list[int] | None"]


class TimeLimitReached(TampError):
    """The search ran out of its time budget (turned into PlanStatus.TIME_LIMIT)."""


@dataclass(slots=True)
class SearchStats:
    expanded: int = 0
    evaluated: int = 0
    generated: int = 0
    ehc_failed: bool = False
    fallback_used: bool = False


class Deadline:
    """Wall-clock budget; ``check()`` raises TimeLimitReached once it is spent."""

    def __init__(self, seconds: float | None) -> None:
        self.end = None if seconds is None else time.perf_counter() + seconds

    def check(self) -> None:
        if self.end is not None and time.perf_counter() > self.end:
            raise TimeLimitReached("time limit reached")


def _path(parent: dict[State, tuple[State, int] | None], s: State) -> list[int]:
    ops: list[int] = []
    link = parent[s]
    while link is not None:
        s, o = link
        ops.append(o)
        link = parent[s]
    ops.reverse()
    return ops


def _new_successors(task: Task, s: State, ops: list[int],
                    parent: dict[State, tuple[State, int] | None],
                    stats: SearchStats) -> Iterator[tuple[int, State]]:
    """(action, successor) for the successors of ``s`` by ``ops`` not seen before; each is
    recorded in ``parent`` (and counted) as it is yielded."""
    delete, add = task.delete, task.add
    for o in ops:
        nxt = (s - delete[o]) | add[o]
        if nxt in parent:
            continue
        parent[nxt] = (s, o)
        stats.generated += 1
        yield o, nxt


def enforced_hill_climbing(task: Task, evaluate: Callable[..., Evaluation],
                           deadline: Deadline, stats: SearchStats,
                           plateau_limit: int | None = None, start: State | None = None,
                           goal: frozenset[int] | None = None) -> list[int] | None:
    """FF's EHC from ``start`` (default the initial state) to ``goal`` (default the task's;
    ``evaluate`` must be h_FF for it); None when a plateau search through helpful actions
    finds no better state, or (unlike FF) evaluates more than ``plateau_limit`` states
    without finding one: such long plateaus are where the complete search is faster."""
    add = task.add
    goal = task.goal if goal is None else goal
    s = task.init if start is None else start
    cache: dict[State, tuple[int, list[int]]] = {}
    h, helpful, _, _ = evaluate(s)
    stats.evaluated += 1
    plan: list[int] = []
    while h:
        if h >= INF:
            return None
        parent: dict[State, tuple[State, int] | None] = {s: None}
        queue: deque[tuple[State, list[int]]] = deque([(s, helpful)])
        better: State | None = None
        budget = INF if plateau_limit is None else stats.evaluated + plateau_limit
        while queue and better is None:
            if stats.evaluated > budget:
                return None
            cur, cur_helpful = queue.popleft()
            stats.expanded += 1
            for o, nxt in _new_successors(task, cur, cur_helpful, parent, stats):
                # the goals this step newly achieves (FF's added-goal deletion); the
                # verdict depends on them, so only evaluations without any are cached
                achieved = (goal & add[o]) - cur
                hit = None if achieved else cache.get(nxt)
                if hit is None:
                    deadline.check()
                    hn, hh, _, _ = evaluate(nxt, achieved)
                    stats.evaluated += 1
                    hit = (hn, hh)
                    if not achieved:
                        cache[nxt] = hit
                hn, hh = hit
                if hn < h:
                    better, h, helpful = nxt, hn, hh
                    break
                if hn < INF:
                    queue.append((nxt, hh))
        if better is None:
            return None
        plan += _path(parent, better)
        s = better
    return plan


def best_first(task: Task, evaluate: Callable[..., Evaluation], deadline: Deadline,
               stats: SearchStats, weight: float = 5.0) -> list[int] | None:
    """Weighted A* (f = g + weight·h) with duplicate detection; None when exhausted."""
    return run(best_first_steps(task, evaluate, deadline, stats, weight))


def best_first_steps(task: Task, evaluate: Callable[..., Evaluation], deadline: Deadline,
                     stats: SearchStats, weight: float = 5.0) -> Steps:
    """:func:`best_first`, yielding after each evaluation.

    Two open lists, popped in turn: all states, and those reached by a helpful action of
    their parent (Fast Downward's preferred-operator queue).  Every state is in the first,
    so the search stays complete; the second keeps FF's guidance when EHC has failed.
    """
    h, helpful, applicable, _ = evaluate(task.init)
    stats.evaluated += 1
    if h >= INF:
        return None
    if not h:
        return []
    parent: dict[State, tuple[State, int] | None] = {task.init: None}
    succ: dict[State, tuple[list[int], frozenset[int]]] = {
        task.init: (applicable, frozenset(helpful))}
    tie = 0
    start = (weight * h, h, tie, 0, task.init)
    queues: tuple[list[tuple[float, int, int, int, State]], ...] = ([start], [start])
    turn = 0
    while queues[0]:
        turn ^= 1
        queue = queues[turn] if queues[1] else queues[0]
        _, _, _, g, s = heapq.heappop(queue)
        entry = succ.pop(s, None)
        if entry is None:
            continue  # already expanded from the other queue
        stats.expanded += 1
        ng = g + 1
        ops, preferred = entry
        for o, nxt in _new_successors(task, s, ops, parent, stats):
            deadline.check()
            hn, hh, app, _ = evaluate(nxt)
            stats.evaluated += 1
            yield
            if hn >= INF:
                continue
            if not hn:
                return _path(parent, nxt)
            succ[nxt] = (app, frozenset(hh))
            tie += 1
            node = (ng + weight * hn, hn, tie, ng, nxt)
            heapq.heappush(queues[0], node)
            if o in preferred:
                heapq.heappush(queues[1], node)
    return None


def lazy_greedy(task: Task, evaluate: Callable[..., Evaluation], deadline: Deadline,
                stats: SearchStats, boost: int = 1000) -> list[int] | None:
    """Fast Downward's lazy greedy best-first search with preferred operators (Richter &
    Helmert 2009); None when exhausted."""
    return run(lazy_greedy_steps(task, evaluate, deadline, stats, boost))


def lazy_greedy_steps(task: Task, evaluate: Callable[..., Evaluation], deadline: Deadline,
                      stats: SearchStats, boost: int = 1000) -> Steps:
    """:func:`lazy_greedy`, yielding after each evaluation and the expansion it leads to.

    A successor enters the open lists with its parent's h and is evaluated only when popped
    (one evaluation per expansion, not one per successor).  Two open lists, all successors
    and those by preferred operators, alternate by pop counts; each new best h gives the
    preferred list ``boost`` extra turns.  Preferred operators are Fast Downward's: the
    relaxed plan's actions applicable in the state (FF's wider helpful set made this search
    evaluate up to 10x more states in Childsnack), both lists in operator order as in Fast
    Downward (the relaxed plan's order solved fewer).  Complete: every successor is in the
    first list.

    Successors of one state share its h and have consecutive FIFO tie numbers, so a list
    holds one entry per expanded state, ``[h, tie, state, ops, next]``, consumed in place:
    the same order as one heap entry per successor, at a fraction of the pushes.

    A state is expanded (and counted) when its successors enter the open lists, in the
    step of its evaluation, as Fast Downward's lazy search counts it: a search stopped
    after any step has expanded every state it evaluated but dead ends and a goal state,
    in Python as compiled (where the block's last evaluation is expanded before it returns).
    """
    init = task.init
    h, _, applicable, preferred = evaluate(init)
    stats.evaluated += 1
    if h >= INF:
        return None
    if not h:
        return []
    delete, add = task.delete, task.add
    parent: dict[State, tuple[State, int] | None] = {init: None}
    queues: tuple[list[list[Any]], list[list[Any]]] = ([], [])
    turns = [0, 0]  # pops so far per list, minus boosts: the list with fewer goes next
    tie = 0

    def expand(state: State, h: int, applicable: list[int], preferred: list[int]) -> None:
        nonlocal tie
        stats.expanded += 1
        tie += 1
        if applicable:
            heapq.heappush(queues[0], [h, tie, state, applicable, 0])
        if preferred:
            heapq.heappush(queues[1], [h, tie, state, preferred, 0])

    def pop_new() -> tuple[State, int, State] | None:
        while queues[0]:
            k = 1 if queues[1] and turns[1] < turns[0] else 0
            turns[k] += 1
            queue = queues[k]
            entry = queue[0]
            prev, ops, pos = entry[2], entry[3], entry[4]
            if pos + 1 < len(ops):
                entry[4] = pos + 1  # the key (h, tie) is unchanged: the heap stays valid
            else:
                heapq.heappop(queue)
            o = ops[pos]
            nxt = (prev - delete[o]) | add[o]
            if nxt not in parent:
                return prev, o, nxt
        return None  # what the preferred list still holds was reached through the first

    expand(init, h, applicable, preferred)
    best = h
    while (popped := pop_new()) is not None:
        prev, o, cur = popped
        parent[cur] = (prev, o)
        stats.generated += 1
        deadline.check()
        h, _, applicable, preferred = evaluate(cur)
        stats.evaluated += 1
        if 0 < h < INF:
            if h < best:
                best = h
                turns[1] -= boost
            expand(cur, h, applicable, preferred)
        yield
        if not h:
            return _path(parent, cur)
    return None


def run(steps: Steps) -> list[int] | None:
    """Run a stepwise search to its end."""
    while True:
        try:
            next(steps)
        except StopIteration as stop:
            return stop.value


def interleave(*searches: Steps, turns: Sequence[int] = ()) -> list[int] | None:
    """Complete searches of one task in turn, ``turns[i]`` steps of search ``i`` (default
    one each) per round: the first plan found, or None as soon as one search is exhausted
    (it is complete, so no plan exists).  A search whose step costs a tenth of the
    other's gets ten times its steps, so each gets about half the time: the pair costs at
    most about twice the quicker one, on tasks where no single search is best everywhere
    (see :mod:`tamp_mj.task.planner`)."""
    counts = list(turns) or [1] * len(searches)
    while True:
        for steps, count in zip(searches, counts, strict=True):
            for _ in range(count):
                try:
                    next(steps)
                except StopIteration as stop:
                    return stop.value


def shorten(task: Task, plan: list[int]) -> list[int]:
    """Post-process a plan: cut loops (a state visited twice), then greedy action elimination
    (Nakhost & Müller 2010): drop a step together with the later steps that become
    inapplicable whenever the goal is still reached.  EHC and weighted A* plans in e.g.
    Blocksworld carry many such detours; the result is still a valid plan."""
    delete, add, pre = task.delete, task.add, task.pre
    states = [task.init]
    for o in plan:
        states.append((states[-1] - delete[o]) | add[o])
    first: dict[State, int] = {}
    steps: list[int] = []
    for i, s in enumerate(states):
        if s in first:  # back at an earlier state: forget the loop
            del steps[first[s]:]
            for t in [t for t, j in first.items() if j > first[s]]:
                del first[t]
        else:
            first[s] = len(steps)
        if i < len(plan):
            steps.append(plan[i])
    i = 0
    prefix = task.init  # the state after steps[:i]
    while i < len(steps):
        s = prefix
        kept: list[int] = []
        for o in steps[i + 1:]:
            if all(p in s for p in pre[o]):
                s = (s - delete[o]) | add[o]
                kept.append(o)
        if task.goal <= s:
            steps = steps[:i] + kept
        else:
            prefix = (prefix - delete[steps[i]]) | add[steps[i]]
            i += 1
    return steps

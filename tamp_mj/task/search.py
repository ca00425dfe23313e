"""FF's search: enforced hill-climbing with helpful actions, then complete best-first search.

EHC (Hoffmann & Nebel 2001, sec. 4) commits to the first state, found breadth-first from
the current one through helpful actions only, whose h_FF is strictly better.  It is fast
but incomplete (helpful actions prune, and it never undoes a step), so when a
breadth-first plateau search runs dry, FF starts over with a complete weighted-A* search
(f = g + w·h, all applicable actions, duplicate detection), and so do we.  We also give
up on EHC after a plateau of ``plateau_limit`` evaluations, since Python pays dearly for
every evaluation.
"""

from __future__ import annotations

import heapq
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from tamp_mj.errors import TampError
from tamp_mj.task.heuristics import INF, Evaluation
from tamp_mj.task.task import Task

State = frozenset[int]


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
                           plateau_limit: int | None = None) -> list[int] | None:
    """FF's EHC; None when a plateau search through helpful actions finds no better state,
    or (unlike FF) evaluates more than ``plateau_limit`` states without finding one: such
    long plateaus are where the complete search is usually faster."""
    add, goal = task.add, task.goal
    s = task.init
    cache: dict[State, tuple[int, list[int]]] = {}
    h, helpful, _ = evaluate(s)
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
                    hn, hh, _ = evaluate(nxt, achieved)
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
    """Weighted A* (f = g + weight·h) with duplicate detection; None when exhausted.

    Two open lists, popped in turn: all states, and those reached by a helpful action of
    their parent (Fast Downward's preferred-operator queue).  Every state is in the first,
    so the search stays complete; the second keeps FF's guidance when EHC has failed.
    """
    h, helpful, applicable = evaluate(task.init)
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
            hn, hh, app = evaluate(nxt)
            stats.evaluated += 1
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

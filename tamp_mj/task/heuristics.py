"""h_FF (Hoffmann & Nebel 2001) with helpful actions, by counter-based relaxed exploration.

One evaluation builds the relaxed planning graph layer by layer: every operator keeps a
count of its unreached preconditions and fires when it drops to zero, so each (fact,
operator) pair is touched once and nothing is re-grounded. The relaxed plan is extracted as
FF does (top layer down, easiest achiever first, add effects marked true at i and i-1), and
the helpful actions are the operators applicable in the state that add a layer-1 subgoal,
ordered as FF orders them (fewest deleted subgoals first). The applicable operators come out
of the first layer for free and drive successor generation. Added-goal deletion (FF's EHC
pruning, sec. 4.3) is optional per call.

Two evaluators compute the same values: a pure-Python one, and a Numba-compiled one
(:mod:`tamp_mj.task.hff_kernel`, 7-20x faster per state) whose import and code load
cost about half a second.  ``backend="auto"`` starts in Python and switches to Numba once
the Python evaluations have taken :data:`SWITCH_AFTER_S`, at once when the first one
predicts that much (:data:`EVALUATIONS_PER_H`), or after a quarter of it when the
progress so far does (:data:`STALL_SHARE`): a small problem is solved before NumPy or
Numba is imported, and a long search pays the load once.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any, Literal

from tamp_mj.task.task import Task

INF = 1 << 60

#: (h, helpful operators (FF's order), applicable operators (sorted), relaxed-plan operators
#: applicable in the state (Fast Downward's preferred operators, sorted))
Evaluation = tuple[int, list[int], list[int], list[int]]
Evaluator = Callable[..., Evaluation]
#: per-fact layer (-1 unreached), per-op layer code (~layer if fired, >= 0 if not), top layer
#: (-1 when a goal is unreachable), applicable operators
_Explored = tuple[Sequence[int], Sequence[int], int, list[int]]
Backend = Literal["auto", "python", "numba"]

#: CPU seconds of pure-Python evaluation after which ``backend="auto"`` switches to Numba:
#: what the switch itself costs (importing NumPy, and Numba without SciPy
#: (:mod:`tamp_mj.task.jit`), loading the cached kernel: 0.5 s of CPU from the first
#: import to the first compiled value, against 0.63 s with SciPy), so a search never
#: takes much more than twice as long as with the better of the two (ski rental).  CPU
#: time, not wall time: on a loaded machine both sides of the bargain slow down alike,
#: and the choice stays the one a quiet machine makes (Grid-3, 396 evaluations of 1 ms,
#: stays in Python)
SWITCH_AFTER_S = 0.5
#: ... and at once when the first evaluation's time x h x this exceeds that: the Python
#: phase predicted from the plan length h estimates (our IPC searches took 2-250
#: evaluations per unit of h(init), median 15; 4 moves FreeCell, Zenotravel and Logistics,
#: 1-7 ms an evaluation and hundreds to thousands of them, at once, and keeps Grid-3).  A
#: prediction from the search's progress (evaluations per unit of h gained) switched
#: short searches with an early plateau too (Blocksworld-16, Depots-12, Mprime-12: 1-1.5 s
#: of Numba load for 0.05-0.3 s of Python)
EVALUATIONS_PER_H = 4
#: ... and once the Python evaluations have taken this share of SWITCH_AFTER_S (and
#: :data:`STALL_EVALUATIONS` of them) when the progress so far predicts more: the rest, at
#: the time per unit of h gained so far, is more than SWITCH_AFTER_S (never a gain, as on
#: a plateau, predicts no end).  On the 58 IPC problems it saves 0.26-0.36 s in seven
#: (Childsnack-1, -3 and -5, Rovers-20, Depots-15, Satellite-20, Blocksworld-28) and
#: costs 0.2-0.5 s in two whose search ends within 400 evaluations of 1-3.5 ms (Grid-3,
#: Mprime-20: EHC's h gains little until it suddenly reaches the goal); a larger margin
#: or share loses more than it saves there.  At a tenth, Mprime-12 (0.18 s of Python in
#: all) would switch too
STALL_SHARE = 0.25
STALL_EVALUATIONS = 20


def make_hff(task: Task, backend: Backend = "auto",
             goal: frozenset[int] | None = None) -> Evaluator:
    """The evaluation function of ``task`` for ``goal`` (default the task's goal):
    ``evaluate(state, achieved=None) -> Evaluation``, h = INF for a dead end."""
    return HffFamily(task, backend)(task.goal if goal is None else goal)


class HffFamily:
    """``family(goal)`` is the evaluator of ``task`` for ``goal`` (the goal agenda's growing
    goal sets); all of them share the packed arrays and the switch to Numba, so the Python
    phase is paid once per task."""

    def __init__(self, task: Task, backend: Backend = "auto") -> None:
        self.task = task
        self.backend = backend
        #: evaluations run (or will from the next call on) in the Numba kernel
        self.compiled = backend == "numba"
        self.spent = 0.0  # CPU seconds of Python evaluation, over all goals
        self.evaluations = 0  # ... and their number
        self._first_h = self._best_h = 0  # the first finite h, and the least
        self._packed: tuple[Any, ...] | None = None

    def packed(self) -> tuple[Any, ...]:
        """(facts, operators, data, offsets): the task for the kernels (imports Numba)."""
        if self._packed is None:
            self._packed = _pack(self.task)
        return self._packed

    def __call__(self, goal: frozenset[int]) -> Evaluator:
        if self.compiled:
            return _numba_evaluator(self.packed(), goal)
        python = _python_evaluator(self.task, goal)
        if self.backend == "python":
            return python
        current: Evaluator | None = None

        def evaluate(state: frozenset[int], achieved: frozenset[int] | None = None
                     ) -> Evaluation:
            nonlocal current
            if current is not None:
                return current(state, achieved)
            if self.compiled:
                current = _numba_evaluator(self.packed(), goal)
                return current(state, achieved)
            t0 = time.process_time()
            result = python(state, achieved)
            self.compiled = self._switch(time.process_time() - t0, result[0])
            return result

        return evaluate

    def _switch(self, took: float, h: int) -> bool:
        """Whether to switch to Numba after a Python evaluation of ``took`` CPU seconds
        that gave ``h``."""
        first = not self.evaluations
        self.evaluations += 1
        self.spent += took
        if h < INF:
            if first:
                self._first_h = self._best_h = h
            self._best_h = min(self._best_h, h)
        if self.spent > SWITCH_AFTER_S:
            return True
        if first:
            return took * self._first_h * EVALUATIONS_PER_H > SWITCH_AFTER_S
        gain = self._first_h - self._best_h
        return (self.spent > STALL_SHARE * SWITCH_AFTER_S
                and self.evaluations >= STALL_EVALUATIONS
                and self.spent * self._best_h > SWITCH_AFTER_S * gain)


def _pack(task: Task) -> tuple[Any, ...]:
    """(facts, operators, data, offsets): the task for :mod:`hff_kernel`."""
    from tamp_mj.task import hff_kernel

    data, offsets = hff_kernel.pack(
        (task.pre, [sorted(a) for a in task.add], [sorted(d) for d in task.delete],
         task.pre_of, task.adders), task.no_pre)
    return len(task.facts), task.n_ops, data, offsets


def _numba_evaluator(packed: tuple[Any, ...], goal_set: frozenset[int]) -> Evaluator:
    import numpy as np

    from tamp_mj.task import hff_kernel

    kernel = hff_kernel.evaluate
    n, m, data, offsets = packed
    goal = np.array(sorted(goal_set), dtype=np.int32)
    is_goal = np.zeros(n, dtype=np.bool_)
    is_goal[goal] = True
    out = np.empty(3 * m, dtype=np.int32)
    none = np.zeros(0, dtype=np.int32)
    fromiter, int32 = np.fromiter, np.int32

    def evaluate(state: frozenset[int], achieved: frozenset[int] | None = None) -> Evaluation:
        if goal_set <= state:
            return 0, [], [], []
        h, n_help, n_app, n_pref = kernel(
            fromiter(state, int32, len(state)),
            fromiter(achieved, int32, len(achieved)) if achieved else none, goal, is_goal,
            data, offsets, out)
        if h == hff_kernel.DEAD:
            return INF, [], out[m:m + n_app].tolist(), []
        return (h, out[:n_help].tolist(), out[m:m + n_app].tolist(),
                out[2 * m:2 * m + n_pref].tolist())

    return evaluate


def _python_evaluator(task: Task, goal_set: frozenset[int]) -> Evaluator:
    explore = _python_explorer(task, goal_set)
    adders = task.adders
    delete = task.delete
    pre = task.pre
    add = [tuple(sorted(a)) for a in task.add]
    goals = tuple(sorted(goal_set))

    def evaluate(state: frozenset[int], achieved: frozenset[int] | None = None) -> Evaluation:
        """h_FF of ``state``; with ``achieved`` (goals the last step added), FF's added-goal
        deletion: INF when the relaxed plan deletes one of them."""
        for g in goals:
            if g not in state:
                break
        else:
            return 0, [], [], []
        explored = explore(state)
        if explored[2] < 0:
            return INF, [], explored[3], []
        level, opl, top, applicable = explored
        # FF's relaxed plan extraction, top layer down: each open subgoal at layer i gets the
        # easiest achiever of layer i-1 (least sum of precondition levels); its add effects
        # count as true at i and i-1 (the paper's rule; FF's code only marks i, which gave
        # longer plateaus in Depots and FreeCell), its preconditions become subgoals at
        # their own layers
        stride = top + 1
        goals_at: list[list[int]] = [[] for _ in range(stride)]
        subgoals: set[int] = set()  # every (sub)goal, layer 0 included, as FF's is_goal
        for g in goals:
            if g not in subgoals:
                subgoals.add(g)
                lg = level[g]
                if lg:
                    goals_at[lg].append(g)
        true_at: set[int] = set()
        in_plan: set[int] = set()  # selected achievers of layer 0
        h = 0
        for i in range(top, 0, -1):
            below = i - 1
            for g in goals_at[i]:
                if g * stride + i in true_at:
                    continue
                best = -1
                best_d = INF
                for o in adders[g]:
                    c = opl[o]
                    if c < 0 and ~c <= below:
                        d = 0
                        for p in pre[o]:
                            d += level[p]
                        if d < best_d:
                            best, best_d = o, d
                            if not d:
                                break
                h += 1
                if achieved and not achieved.isdisjoint(delete[best]):
                    return INF, [], applicable, []
                if opl[best] == -1:
                    in_plan.add(best)
                for p in pre[best]:
                    if p not in subgoals and p * stride + below not in true_at:
                        subgoals.add(p)
                        lp = level[p]
                        if lp:
                            goals_at[lp].append(p)
                for a in add[best]:
                    true_at.add(a * stride + i)
                    true_at.add(a * stride + below)
        # helpful actions in FF's order (relax.c, collect_H_info): the layer-0 achievers of
        # layer-1 subgoals, those deleting fewer (sub)goals of the relaxed plan first, ties
        # to the later collected.  EHC commits to the first better state in this order, so
        # it decides plan quality: in op-index order EHC took 134 steps and 25k evaluations
        # on Zenotravel-20 (FF: 90 steps; this order: 90 steps, 511 evaluations)
        seen: set[int] = set()
        collected: list[int] = []
        for g in goals_at[1]:
            for o in adders[g]:
                if opl[o] == -1 and o not in seen:
                    seen.add(o)
                    collected.append(o)
        collected.reverse()
        helpful = sorted(collected, key=lambda o: len(subgoals.intersection(delete[o])))
        return h, helpful, applicable, sorted(in_plan)

    return evaluate


def _python_explorer(task: Task, goal_set: frozenset[int]
                     ) -> Callable[[frozenset[int]], _Explored]:
    n = len(task.facts)
    pre_of = task.pre_of
    add = [tuple(sorted(a)) for a in task.add]
    n_pre = [len(p) for p in task.pre]
    no_pre = list(task.no_pre)
    goal = tuple(sorted(goal_set))
    is_goal = [False] * n
    for g in goal:
        is_goal[g] = True
    blank: list[int] = [-1] * n

    def explore(state: frozenset[int]) -> _Explored:
        remaining = 0
        for g in goal:
            if g not in state:
                remaining += 1
        counter = n_pre[:]
        level = blank[:]
        for f in state:
            level[f] = 0
        facts_now: list[int] | frozenset[int] = state
        ops_now = no_pre[:]
        applicable = ops_now
        layer = 0
        while True:
            push = ops_now.append
            for f in facts_now:
                for o in pre_of[f]:
                    c = counter[o] - 1
                    counter[o] = c
                    if not c:
                        push(o)
            nxt = layer + 1
            new: list[int] = []
            for o in ops_now:
                counter[o] = ~layer  # fired: remember the operator's layer
                for a in add[o]:
                    if level[a] < 0:
                        level[a] = nxt
                        new.append(a)
                        if is_goal[a]:
                            remaining -= 1
            if not layer:
                applicable.sort()
            if not remaining:
                return level, counter, nxt, applicable
            if not new:
                return level, counter, -1, applicable
            facts_now = new
            ops_now = []
            layer = nxt

    return explore

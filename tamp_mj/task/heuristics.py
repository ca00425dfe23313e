"""h_FF (Hoffmann & Nebel 2001) with helpful actions, by counter-based relaxed exploration.

One evaluation builds the relaxed planning graph layer by layer: every operator keeps a
count of its unreached preconditions and fires when it drops to zero, so each (fact,
operator) pair is touched once and nothing is re-grounded. The relaxed plan is extracted as
FF does (top layer down, easiest achiever first, add effects marked true at i and i-1), and
the helpful actions are the operators applicable in the state that add a layer-1 subgoal,
ordered as FF orders them (fewest deleted subgoals first). The applicable operators come out
of the first layer for free and drive successor generation. Added-goal deletion (FF's EHC
pruning, sec. 4.3) is optional per call.

Large tasks (many precondition entries) explore with NumPy, one vectorised step per layer;
NumPy is imported only then, so small tasks and ``import tamp_mj.task`` stay light. Both
explorers produce the same layers, hence the same h.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from tamp_mj.task.task import Task

INF = 1 << 60

#: (h, helpful operators, applicable operators)
Evaluation = tuple[int, list[int], list[int]]
#: per-fact layer (-1 unreached), per-op layer code (~layer if fired, >= 0 if not), top layer
#: (-1 when a goal is unreachable), applicable operators
_Explored = tuple[Sequence[int], Sequence[int], int, list[int]]

#: precondition entries above which the NumPy explorer is used
NUMPY_THRESHOLD = 12000


def make_hff(task: Task, use_numpy: bool | None = None,
             goal: frozenset[int] | None = None) -> Callable[..., Evaluation]:
    """The evaluation function of ``task`` for ``goal`` (default the task's goal);
    ``use_numpy`` None decides by task size."""
    goal_set = task.goal if goal is None else goal
    if use_numpy is None:
        use_numpy = sum(len(p) for p in task.pre) > NUMPY_THRESHOLD
    explore = (_numpy_explorer if use_numpy else _python_explorer)(task, goal_set)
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
            return 0, [], []
        explored = explore(state)
        if explored[2] < 0:
            return INF, [], explored[3]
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
                    return INF, [], applicable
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
        return h, helpful, applicable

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
            if not remaining:
                applicable.sort()
                return level, counter, nxt, applicable
            if not new:
                return level, counter, -1, applicable
            facts_now = new
            ops_now = []
            layer = nxt

    return explore


def _numpy_explorer(task: Task, goal_set: frozenset[int]
                    ) -> Callable[[frozenset[int]], _Explored]:
    import numpy as np

    n, m = len(task.facts), task.n_ops

    def csr(rows: Sequence[Sequence[int]]) -> tuple[np.ndarray, np.ndarray]:
        ptr = np.zeros(len(rows) + 1, dtype=np.int64)
        ptr[1:] = np.cumsum([len(r) for r in rows])
        flat = np.fromiter((x for r in rows for x in r), dtype=np.int64, count=int(ptr[-1]))
        return ptr, flat

    pre_ptr, pre_flat = csr(task.pre_of)
    add_ptr, add_flat = csr([sorted(a) for a in task.add])
    n_pre = np.array([len(p) for p in task.pre], dtype=np.int64)
    goal = np.array(sorted(goal_set), dtype=np.int64)

    def gather(ptr: np.ndarray, flat: np.ndarray, keys: np.ndarray) -> np.ndarray:
        starts = ptr[keys]
        lens = ptr[keys + 1] - starts
        total = int(lens.sum())
        if not total:
            return flat[:0]
        ends = np.cumsum(lens)
        return flat[np.repeat(starts - ends + lens, lens) + np.arange(total)]

    def explore(state: frozenset[int]) -> _Explored:
        counter = n_pre.copy()
        level = np.full(n, -1, dtype=np.int64)
        op_layer = np.full(m, -1, dtype=np.int64)
        new = np.fromiter(state, dtype=np.int64, count=len(state))
        level[new] = 0
        layer = 0
        applicable: list[int] = []
        while True:
            ops = gather(pre_ptr, pre_flat, new)
            if ops.size:
                counter -= np.bincount(ops, minlength=m)
            fired = np.flatnonzero((counter == 0) & (op_layer < 0))
            op_layer[fired] = layer
            if not layer:
                applicable = fired.tolist()
            adds = gather(add_ptr, add_flat, fired)
            adds = adds[level[adds] < 0]
            nxt = layer + 1
            if adds.size:
                level[adds] = nxt
                new = np.flatnonzero(level == nxt)
            done = bool((level[goal] >= 0).all())
            if done or not adds.size:
                codes = np.where(op_layer >= 0, ~op_layer, 1).tolist()
                return level.tolist(), codes, nxt if done else -1, applicable
            layer = nxt

    return explore

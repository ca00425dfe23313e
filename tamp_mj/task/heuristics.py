"""h_FF (Hoffmann & Nebel 2001) with helpful actions, by counter-based relaxed exploration.

One evaluation builds the relaxed planning graph layer by layer: every operator keeps a
count of its unreached preconditions and fires when it drops to zero, so each
(fact, operator) pair is touched once and nothing is re-grounded.  Each fact remembers the
first operator that reached it (an achiever at the previous layer); the relaxed plan is
the set of achievers needed for the goals, traced backwards.  Helpful actions are, as in
FF, the operators applicable in the state that add a relaxed-plan subgoal of layer 1.
The applicable operators come out of the first layer for free and drive successor
generation.  Added-goal deletion (FF's EHC pruning, sec. 4.3) is optional per call.
"""

from __future__ import annotations

from collections.abc import Callable

from tamp_mj.task.task import Task

INF = 1 << 60

#: (h, helpful operators, applicable operators)
Evaluation = tuple[int, list[int], list[int]]


def make_hff(task: Task) -> Callable[..., Evaluation]:
    """The evaluation function of ``task``; locals are bound once for speed."""
    n = len(task.facts)
    pre_of = task.pre_of
    adders = task.adders
    delete = task.delete
    pre = task.pre
    add = [tuple(sorted(a)) for a in task.add]
    add_sets = task.add
    n_pre = [len(p) for p in pre]
    no_pre = list(task.no_pre)
    goal = tuple(sorted(task.goal))
    is_goal = [False] * n
    for g in goal:
        is_goal[g] = True
    blank: list[int] = [-1] * n

    def evaluate(state: frozenset[int], achieved: frozenset[int] | None = None) -> Evaluation:
        """h_FF of ``state``; with ``achieved`` (goals the last step added), FF's added-goal
        deletion: INF when the relaxed plan deletes one of them."""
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
        applicable: list[int] = ops_now
        layer = 0
        while True:
            for f in facts_now:
                for o in pre_of[f]:
                    c = counter[o] - 1
                    counter[o] = c
                    if not c:
                        ops_now.append(o)
            if not layer:
                applicable = ops_now
                if not remaining:
                    return 0, [], applicable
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
                break
            if not new:
                return INF, [], applicable
            facts_now = new
            ops_now = []
            layer = nxt
        # FF's relaxed plan extraction, top layer down: each open subgoal at layer i gets the
        # easiest achiever of layer i-1 (least sum of precondition levels); its add effects
        # count as true at i and i-1, its preconditions become subgoals at their own layers
        top = layer + 1
        stride = top + 1
        goals_at: list[list[int]] = [[] for _ in range(stride)]
        marked: set[int] = set()
        for g in goal:
            lg = level[g]
            if lg > 0 and g not in marked:
                marked.add(g)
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
                    c = counter[o]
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
                    lp = level[p]
                    if lp and p not in marked and p * stride + below not in true_at:
                        marked.add(p)
                        goals_at[lp].append(p)
                for a in add[best]:
                    true_at.add(a * stride + i)
                    true_at.add(a * stride + below)
        layer1 = set(goals_at[1])
        helpful = [o for o in applicable if not layer1.isdisjoint(add_sets[o])]
        return h, helpful, applicable

    return evaluate

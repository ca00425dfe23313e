"""h_FF compiled with Numba: exploration, relaxed plan extraction and helpful actions in one call.

The same computation as the pure-Python evaluator in :mod:`tamp_mj.task.heuristics`, over
flat int32 arrays (CSR adjacency lists), so one evaluation allocates a handful of arrays and
touches each (fact, operator) pair once.  Imported only for tasks whose search outlasts a
short Python phase, because importing Numba (and loading the cached machine code) costs
about half a second of process time.  ``cache=True`` keeps the compiled code on disk
(:mod:`tamp_mj.task.jit` says where), so only the first run on a machine after an edit of
the kernels pays the compilation (13 s for h_FF and lazy greedy search together).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_mj.task.jit import njit

#: the kernel's value for "a goal is unreachable" (or an added goal would be deleted)
DEAD = -1


def pack(rows: Sequence[Sequence[Sequence[int]]], no_pre: Sequence[int]
         ) -> tuple[np.ndarray, np.ndarray]:
    """The task as one int32 array and the offsets of its parts: each of ``rows`` (pre,
    add, delete, pre_of, adders) as row pointers and concatenated rows, then the operators
    without preconditions.  One array argument instead of eleven: Numba's dispatcher types
    every argument on every call."""
    parts: list[np.ndarray] = []
    for table in rows:
        ptr = np.zeros(len(table) + 1, dtype=np.int32)
        ptr[1:] = np.cumsum([len(r) for r in table])
        parts += [ptr, np.fromiter((x for r in table for x in r), dtype=np.int32,
                                   count=int(ptr[-1]))]
    parts.append(np.array(no_pre, dtype=np.int32))
    offsets = np.zeros(len(parts) + 1, dtype=np.int64)
    offsets[1:] = np.cumsum([len(p) for p in parts])
    return np.concatenate(parts), offsets


@njit(cache=True, nogil=True, inline="always")
def _enqueue(fact: int, layer: int, head: np.ndarray, tail: np.ndarray,
             link: np.ndarray) -> None:  # pragma: no cover
    """Append ``fact`` to the linked list of (sub)goals of its ``layer`` (none at 0)."""
    if layer > 0:
        if tail[layer] < 0:
            head[layer] = fact
        else:
            link[tail[layer]] = fact
        tail[layer] = fact


@njit(cache=True, nogil=True, inline="always")
def release(facts: np.ndarray, count: int, pre_of_ptr: np.ndarray, pre_of: np.ndarray,
            counter: np.ndarray, ops: np.ndarray, n_ops: int) -> int:  # pragma: no cover
    """Count the first ``count`` of ``facts`` as reached: every operator whose last
    unreached precondition that was is appended to ``ops`` (after its first ``n_ops``);
    the new number of operators in ``ops``."""
    for k in range(count):
        f = facts[k]
        for j in range(pre_of_ptr[f], pre_of_ptr[f + 1]):
            o = pre_of[j]
            counter[o] -= 1
            if counter[o] == 0:
                ops[n_ops] = o
                n_ops += 1
    return n_ops


@njit(cache=True, nogil=True)
def evaluate(state: np.ndarray, achieved: np.ndarray, goal: np.ndarray, is_goal: np.ndarray,
             data: np.ndarray, offsets: np.ndarray,
             out: np.ndarray) -> tuple[int, int, int, int]:  # pragma: no cover
    """(h or DEAD, #helpful, #applicable, #preferred); ``out`` receives the helpful
    operators in FF's order, the applicable operators sorted and the relaxed-plan operators
    of layer 0 sorted, one after the other (it needs room for 3 x #operators).

    ``goal`` and its mask ``is_goal`` (per fact) are the goal to plan for, ``achieved`` the
    goals the last step added (FF's added-goal deletion: DEAD when the relaxed
    plan deletes one of them).  Layers, achiever choice and helpful order follow
    ``heuristics._python_evaluator`` line by line; a test keeps the two equal.
    """
    pre_ptr, pre = data[offsets[0]:offsets[1]], data[offsets[1]:offsets[2]]
    add_ptr, add = data[offsets[2]:offsets[3]], data[offsets[3]:offsets[4]]
    del_ptr, dele = data[offsets[4]:offsets[5]], data[offsets[5]:offsets[6]]
    pre_of_ptr, pre_of = data[offsets[6]:offsets[7]], data[offsets[7]:offsets[8]]
    adder_ptr, adders = data[offsets[8]:offsets[9]], data[offsets[9]:offsets[10]]
    no_pre = data[offsets[10]:offsets[11]]
    n = is_goal.shape[0]
    m = pre_ptr.shape[0] - 1
    level = np.full(n, -1, np.int32)
    for f in state:
        level[f] = 0
    remaining = 0
    for g in goal:
        if level[g] < 0:
            remaining += 1
    counter = pre_ptr[1:] - pre_ptr[:-1]
    op_layer = np.full(m, -1, np.int32)
    ops = np.empty(m, np.int32)
    new = np.empty(n, np.int32)
    n_ops = len(no_pre)
    ops[:n_ops] = no_pre
    n_ops = release(state, len(state), pre_of_ptr, pre_of, counter, ops, n_ops)
    n_app = n_ops
    applicable = out[m:m + n_app]
    applicable[:] = np.sort(ops[:n_ops])
    layer = 0
    top = -1
    while True:
        nxt = layer + 1
        n_new = 0
        for k in range(n_ops):
            o = ops[k]
            op_layer[o] = layer
            for j in range(add_ptr[o], add_ptr[o + 1]):
                a = add[j]
                if level[a] < 0:
                    level[a] = nxt
                    new[n_new] = a
                    n_new += 1
                    if is_goal[a]:
                        remaining -= 1
        if remaining == 0:
            top = nxt
            break
        if n_new == 0:
            break
        n_ops = release(new, n_new, pre_of_ptr, pre_of, counter, ops, 0)
        layer = nxt
    if top < 0:
        return DEAD, 0, n_app, 0

    # goals per layer as linked lists in insertion order; mark[f] is the lowest layer below
    # a selected achiever of f (f counts as true at mark[f] and mark[f] + 1)
    head = np.full(top + 1, -1, np.int32)
    tail = np.full(top + 1, -1, np.int32)
    link = np.full(n, -1, np.int32)
    is_sub = np.zeros(n, np.bool_)
    mark = np.full(n, top + 2, np.int32)
    banned = np.zeros(n, np.bool_)
    in_plan = np.zeros(m, np.bool_)
    first = out[2 * m:2 * m + n_app]  # layer-0 achievers chosen
    n_first = 0
    for f in achieved:
        banned[f] = True
    for g in goal:
        if not is_sub[g]:
            is_sub[g] = True
            _enqueue(g, level[g], head, tail, link)
    h = 0
    for i in range(top, 0, -1):
        below = i - 1
        g = head[i]
        while g >= 0:
            if mark[g] != i and mark[g] != below:
                best = -1
                best_d = 1 << 30
                for k in range(adder_ptr[g], adder_ptr[g + 1]):
                    o = adders[k]
                    if 0 <= op_layer[o] <= below:
                        d = 0
                        for j in range(pre_ptr[o], pre_ptr[o + 1]):
                            d += level[pre[j]]
                        if d < best_d:
                            best, best_d = o, d
                            if d == 0:
                                break
                h += 1
                for j in range(del_ptr[best], del_ptr[best + 1]):
                    if banned[dele[j]]:
                        return DEAD, 0, n_app, 0
                if op_layer[best] == 0 and not in_plan[best]:
                    in_plan[best] = True
                    first[n_first] = best
                    n_first += 1
                for j in range(pre_ptr[best], pre_ptr[best + 1]):
                    p = pre[j]
                    if not is_sub[p] and mark[p] != below:
                        is_sub[p] = True
                        _enqueue(p, level[p], head, tail, link)
                for j in range(add_ptr[best], add_ptr[best + 1]):
                    a = add[j]
                    if below < mark[a]:
                        mark[a] = below
            g = link[g]

    # helpful actions: layer-0 achievers of layer-1 subgoals, reversed, then stably sorted
    # by the number of relaxed-plan (sub)goals they delete
    n_help = 0
    g = head[1] if top >= 1 else -1
    while g >= 0:
        for k in range(adder_ptr[g], adder_ptr[g + 1]):
            o = adders[k]
            if op_layer[o] == 0:
                op_layer[o] = -2  # collected
                ops[n_help] = o
                n_help += 1
        g = link[g]
    helpful = out[:n_help]
    helpful[:] = ops[:n_help][::-1]
    keys = np.zeros(n_help, np.int32)
    for k in range(n_help):
        o = helpful[k]
        for j in range(del_ptr[o], del_ptr[o + 1]):
            if is_sub[dele[j]]:
                keys[k] += 1
    for k in range(1, n_help):  # insertion sort: stable, and helpful lists are short
        o, key = helpful[k], keys[k]
        j = k - 1
        while j >= 0 and keys[j] > key:
            helpful[j + 1], keys[j + 1] = helpful[j], keys[j]
            j -= 1
        helpful[j + 1], keys[j + 1] = o, key
    first[:n_first] = np.sort(first[:n_first])
    return h, n_help, n_app, n_first

"""Lazy greedy best-first search, weighted A* and EHC compiled with Numba, over bit-packed states.

The same searches as :func:`tamp_mj.task.search.lazy_greedy_steps`,
:func:`~tamp_mj.task.search.best_first_steps` and
:func:`~tamp_mj.task.search.enforced_hill_climbing` (same open lists, pop order, boosts,
caches and counts; tests keep each pair equal), with everything a state costs in Python moved into
one compiled loop that calls the h_FF kernel directly: a state is a row of uint64 words in
a growable array, duplicate detection is an open-addressing hash table of row numbers, and
the open lists are binary heaps of entry numbers, ordered by (f, h, creation) for weighted
A* and by (h, creation) for lazy greedy search.  In Childsnack-1 the Python search
spent about 80% of its time around the evaluations (frozensets, list conversions, per-call
dispatch) and held 2.8 GB of frozensets.

The compiled loop runs for a block of evaluations and returns, so Python checks the
deadline, interleaves other searches and grows the arrays between blocks; the counts in
:class:`~tamp_mj.task.search.SearchStats` are brought up to date after every block.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from tamp_mj.task import hff_kernel
from tamp_mj.task.jit import njit
from tamp_mj.task.search import Deadline, SearchStats, Steps, run
from tamp_mj.task.task import Task

# the search's scalars, one int64 array (indices)
N_STATES, N_ENTRIES, POOL, SIZE0, SIZE1, TURNS0, TURNS1, BEST = range(8)
EXPANDED, EVALUATED, GENERATED, GOAL_STATE, STARTED, STOP = range(8, 14)
# weighted A*: whose turn, and the expansion under way (state, next and end of its
# operators, successors' g)
TURN, CUR, CUR_POS, CUR_END, CUR_G = TURNS0, 14, 15, 16, 17
# enforced hill-climbing: the plateau search under way (its number, root state, the root's
# h, the evaluation count that ends it), its queue's head and tail, the plan's length, and
# the expansion under way in CUR, CUR_POS, CUR_END
PLATEAU, ROOT, ROOT_H, LIMIT_END, HEAD = SIZE0, SIZE1, TURNS0, TURNS1, BEST
TAIL, PLAN_LEN = CUR_G, 18
N_SCALARS = 19
# what a block call returns (EXHAUSTED: also EHC's failure)
RUNNING, GROW, SOLVED, EXHAUSTED = range(4)
#: EHC: a state's cached h when it has none, and the h of a dead end (above any other)
UNCACHED, FAR = -2, 1 << 30

_ONE = np.uint64(1)


@njit(cache=True, nogil=True)
def _hash(row: np.ndarray) -> np.uint64:  # pragma: no cover
    """FNV-1a over the row's words, high bits folded in (the table masks the low ones)."""
    h = np.uint64(0xCBF29CE484222325)
    for w in row:
        h = (h ^ w) * np.uint64(0x100000001B3)
    return h ^ (h >> np.uint64(29))


@njit(cache=True, nogil=True)
def _intern(rows: np.ndarray, table: np.ndarray, i: int) -> int:  # pragma: no cover
    """The number of the state equal to row ``i``: an earlier one, or ``i`` (now entered)."""
    mask = np.uint64(table.shape[0] - 1)
    slot = _hash(rows[i]) & mask
    row = rows[i]
    while True:
        j = table[slot]
        if j < 0:
            table[slot] = i
            return i
        if _same(rows[j], row):
            return j
        slot = (slot + _ONE) & mask


@njit(cache=True, nogil=True)
def _same(a: np.ndarray, b: np.ndarray) -> bool:  # pragma: no cover
    for w in range(a.shape[0]):
        if a[w] != b[w]:
            return False
    return True


@njit(cache=True, nogil=True)
def rehash(rows: np.ndarray, n_states: int, table: np.ndarray) -> None:  # pragma: no cover
    """Enter rows ``0 .. n_states - 1`` into an empty (larger) ``table``."""
    for i in range(n_states):
        _intern(rows, table, i)


@njit(cache=True, nogil=True)
def _before(a: int, b: int, first: np.ndarray, second: np.ndarray) -> bool:  # pragma: no cover
    """Entry ``a`` comes before ``b``: lower ``first``, then lower ``second``, then created
    first (weighted A*: f, h; lazy greedy search: h, h)."""
    if first[a] != first[b]:
        return first[a] < first[b]
    if second[a] != second[b]:
        return second[a] < second[b]
    return a < b


@njit(cache=True, nogil=True)
def _push(heap: np.ndarray, size: int, e: int, first: np.ndarray,
          second: np.ndarray) -> None:  # pragma: no cover
    """Add entry ``e`` to ``heap[:size]``, ordered by :func:`_before`."""
    i = size
    while i > 0:
        up = (i - 1) >> 1
        if not _before(e, heap[up], first, second):
            break
        heap[i] = heap[up]
        i = up
    heap[i] = e


@njit(cache=True, nogil=True)
def _pop(heap: np.ndarray, size: int, first: np.ndarray,
         second: np.ndarray) -> None:  # pragma: no cover
    """Remove the first of ``heap[:size]`` (size >= 1)."""
    last = heap[size - 1]
    size -= 1
    i = 0
    while True:
        c = 2 * i + 1
        if c >= size:
            break
        if c + 1 < size and _before(heap[c + 1], heap[c], first, second):
            c += 1
        if not _before(heap[c], last, first, second):
            break
        heap[i] = heap[c]
        i = c
    if size > 0:
        heap[i] = last


@njit(cache=True, nogil=True)
def _facts(row: np.ndarray, facts: np.ndarray) -> int:  # pragma: no cover
    """Write the fact ids of ``row`` into ``facts`` (ascending); their number."""
    k = 0
    for w in range(row.shape[0]):
        x = row[w]
        b = 0
        while x:
            if x & _ONE:
                facts[k] = 64 * w + b
                k += 1
            x >>= _ONE
            b += 1
    return k


@njit(cache=True, nogil=True)
def _is_goal(row: np.ndarray, goal_row: np.ndarray) -> bool:  # pragma: no cover
    for w in range(row.shape[0]):
        if row[w] & goal_row[w] != goal_row[w]:
            return False
    return True


@njit(cache=True, nogil=True)
def _evaluate(rows: np.ndarray, i: int, goal: np.ndarray, is_goal: np.ndarray,
              goal_row: np.ndarray, data: np.ndarray, offsets: np.ndarray, out: np.ndarray,
              facts: np.ndarray, achieved: np.ndarray
              ) -> tuple[int, int, int, int]:  # pragma: no cover
    """h_FF of state ``i`` as the Python evaluator gives it: 0 for a goal state
    (``achieved``: the goals for added-goal deletion, none outside EHC)."""
    if _is_goal(rows[i], goal_row):
        return 0, 0, 0, 0
    k = _facts(rows[i], facts)
    return hff_kernel.evaluate(facts[:k], achieved, goal, is_goal, data, offsets, out)


@njit(cache=True, nogil=True)
def _first(rows: np.ndarray, table: np.ndarray, sc: np.ndarray, goal: np.ndarray,
           is_goal: np.ndarray, goal_row: np.ndarray, data: np.ndarray, offsets: np.ndarray,
           out: np.ndarray, facts: np.ndarray, none: np.ndarray
           ) -> tuple[int, int, int, int, int]:  # pragma: no cover
    """Intern and evaluate the initial state (state 0): (RUNNING, or EXHAUSTED for a dead
    end, or SOLVED for a goal state; then h, #helpful, #applicable, #preferred)."""
    sc[STARTED] = 1
    _intern(rows, table, 0)
    sc[N_STATES] = 1
    h, n_help, n_app, n_pref = _evaluate(rows, 0, goal, is_goal, goal_row, data, offsets,
                                         out, facts, none)
    sc[EVALUATED] += 1
    status = RUNNING
    if h == hff_kernel.DEAD:
        status = EXHAUSTED
    elif h == 0:
        sc[GOAL_STATE] = 0
        status = SOLVED
    return status, h, n_help, n_app, n_pref


@njit(cache=True, nogil=True)
def _reached(rows: np.ndarray, i: int, prev: int, o: int, parent: np.ndarray,
             parent_op: np.ndarray, sc: np.ndarray, goal: np.ndarray, is_goal: np.ndarray,
             goal_row: np.ndarray, data: np.ndarray, offsets: np.ndarray, out: np.ndarray,
             facts: np.ndarray, none: np.ndarray
             ) -> tuple[int, int, int, int]:  # pragma: no cover
    """Record state ``i`` (just interned) as reached from ``prev`` by ``o`` and evaluate it."""
    sc[N_STATES] = i + 1
    parent[i] = prev
    parent_op[i] = o
    sc[GENERATED] += 1
    result = _evaluate(rows, i, goal, is_goal, goal_row, data, offsets, out, facts, none)
    sc[EVALUATED] += 1
    return result


@njit(cache=True, nogil=True)
def _expand(i: int, h: int, n_app: int, n_pref: int, m: int, out: np.ndarray,
            entry_state: np.ndarray, entry_h: np.ndarray, pos: np.ndarray, end: np.ndarray,
            pool: np.ndarray, heaps: np.ndarray, sc: np.ndarray) -> None:  # pragma: no cover
    """Enter state ``i`` (value ``h``) in the open lists with its applicable operators
    (``out[m:]``) and its preferred ones (``out[2m:]``), under the next tie number."""
    e = sc[N_ENTRIES]
    sc[N_ENTRIES] = e + 1
    sc[EXPANDED] += 1
    entry_state[e], entry_h[e] = i, h
    if n_app:
        _enter(0, e, out[m:m + n_app], entry_h, pos, end, pool, heaps, sc)
    if n_pref:
        _enter(1, e, out[2 * m:2 * m + n_pref], entry_h, pos, end, pool, heaps, sc)


@njit(cache=True, nogil=True)
def _enter(q: int, e: int, ops: np.ndarray, entry_h: np.ndarray, pos: np.ndarray,
           end: np.ndarray, pool: np.ndarray, heaps: np.ndarray,
           sc: np.ndarray) -> None:  # pragma: no cover
    """Push entry ``e`` with operators ``ops`` (copied to the pool) on open list ``q``."""
    p = sc[POOL]
    pool[p:p + ops.shape[0]] = ops
    pos[q, e] = p
    end[q, e] = p + ops.shape[0]
    sc[POOL] = p + ops.shape[0]
    _push(heaps[q], sc[SIZE0 + q], e, entry_h, entry_h)
    sc[SIZE0 + q] += 1


@njit(cache=True, nogil=True)
def _successor(rows: np.ndarray, table: np.ndarray, i: int, prev: int, o: int,
               data: np.ndarray, offsets: np.ndarray) -> bool:  # pragma: no cover
    """Write state ``prev`` after operator ``o`` into row ``i``; True when it is new (it
    is then entered in ``table``)."""
    _apply(rows, i, prev, o, data, offsets)
    return _intern(rows, table, i) == i


@njit(cache=True, nogil=True)
def _apply(rows: np.ndarray, i: int, prev: int, o: int, data: np.ndarray,
           offsets: np.ndarray) -> None:  # pragma: no cover
    """Write state ``prev`` after operator ``o`` into row ``i``."""
    add_ptr, add = data[offsets[2]:offsets[3]], data[offsets[3]:offsets[4]]
    del_ptr, dele = data[offsets[4]:offsets[5]], data[offsets[5]:offsets[6]]
    rows[i] = rows[prev]
    row = rows[i]
    for j in range(del_ptr[o], del_ptr[o + 1]):
        f = dele[j]
        row[f >> 6] &= ~(_ONE << np.uint64(f & 63))
    for j in range(add_ptr[o], add_ptr[o + 1]):
        f = add[j]
        row[f >> 6] |= _ONE << np.uint64(f & 63)


@njit(cache=True, nogil=True)
def _full(sc: np.ndarray, rows: np.ndarray, table: np.ndarray, n_entries: int,
          pool: np.ndarray, m: int) -> bool:  # pragma: no cover
    """Whether one more state, entry and two operator lists might not fit."""
    i = sc[N_STATES]
    return (i + 1 >= rows.shape[0] or 2 * (i + 1) > table.shape[0]
            or sc[N_ENTRIES] + 1 > n_entries or sc[POOL] + 2 * m > pool.shape[0])


@njit(cache=True, nogil=True)
def lazy_greedy_block(rows: np.ndarray, parent: np.ndarray, parent_op: np.ndarray,
                      table: np.ndarray, entry_state: np.ndarray, entry_h: np.ndarray,
                      pos: np.ndarray, end: np.ndarray, heaps: np.ndarray, pool: np.ndarray,
                      sc: np.ndarray, goal: np.ndarray, is_goal: np.ndarray,
                      goal_row: np.ndarray, data: np.ndarray, offsets: np.ndarray,
                      out: np.ndarray, boost: int, budget: int) -> int:  # pragma: no cover
    """Run the lazy greedy search (state 0 is the initial state) until ``budget`` more
    evaluations are done (RUNNING), the arrays need room (GROW: grow them and call again),
    a goal state is evaluated (SOLVED: its number is ``sc[GOAL_STATE]``) or the lists run
    dry (EXHAUSTED)."""
    m = offsets[1] - offsets[0] - 1  # pre_ptr has m + 1 entries
    facts = np.empty(64 * rows.shape[1], np.int32)
    none = np.empty(0, np.int32)
    if not sc[STARTED]:  # the initial state's evaluation comes on top of the first block
        status, h, _, n_app, n_pref = _first(rows, table, sc, goal, is_goal, goal_row, data,
                                             offsets, out, facts, none)
        if status != RUNNING:
            return status
        _expand(0, h, n_app, n_pref, m, out, entry_state, entry_h, pos, end, pool, heaps,
                sc)
        sc[BEST] = h
    stop = sc[STOP] = sc[EVALUATED] + budget
    while sc[EVALUATED] < stop:
        if _full(sc, rows, table, entry_state.shape[0], pool, m):
            return GROW
        # the next successor not seen before, from the list with fewer pops
        i = sc[N_STATES]
        prev = -1
        o = -1
        while sc[SIZE0]:
            q = 1 if sc[SIZE1] and sc[TURNS1] < sc[TURNS0] else 0
            sc[TURNS0 + q] += 1
            heap = heaps[q]
            e = heap[0]
            p = pos[q, e]
            o = pool[p]
            if p + 1 < end[q, e]:
                pos[q, e] = p + 1
            else:
                _pop(heap, sc[SIZE0 + q], entry_h, entry_h)
                sc[SIZE0 + q] -= 1
            prev = entry_state[e]
            if _successor(rows, table, i, prev, o, data, offsets):
                break
            prev = -1
        if prev < 0:
            return EXHAUSTED
        h, _, n_app, n_pref = _reached(rows, i, prev, o, parent, parent_op, sc, goal,
                                       is_goal, goal_row, data, offsets, out, facts, none)
        if h == hff_kernel.DEAD:
            continue
        if h == 0:
            sc[GOAL_STATE] = i
            return SOLVED
        if h < sc[BEST]:
            sc[BEST] = h
            sc[TURNS1] -= boost
        _expand(i, h, n_app, n_pref, m, out, entry_state, entry_h, pos, end, pool, heaps,
                sc)
    return RUNNING


@njit(cache=True, nogil=True)
def _applicable(row: np.ndarray, facts: np.ndarray, data: np.ndarray, offsets: np.ndarray,
                ops: np.ndarray) -> int:  # pragma: no cover
    """Write the operators applicable in ``row`` into ``ops``, ascending; their number."""
    pre_ptr = data[offsets[0]:offsets[1]]
    pre_of_ptr, pre_of = data[offsets[6]:offsets[7]], data[offsets[7]:offsets[8]]
    no_pre = data[offsets[10]:offsets[11]]
    counter = pre_ptr[1:] - pre_ptr[:-1]
    n = len(no_pre)
    ops[:n] = no_pre
    n = hff_kernel.release(facts, _facts(row, facts), pre_of_ptr, pre_of, counter, ops, n)
    ops[:n] = np.sort(ops[:n])
    return n


@njit(cache=True, nogil=True)
def _open(i: int, h: int, g: int, weight: float, n_help: int, out: np.ndarray,
          succ: np.ndarray, is_open: np.ndarray, node_f: np.ndarray, node_h: np.ndarray,
          node_g: np.ndarray, node_state: np.ndarray, heaps: np.ndarray, pool: np.ndarray,
          sc: np.ndarray, preferred: bool) -> None:  # pragma: no cover
    """Keep state ``i``'s helpful operators for its expansion and push a node for it (on
    the preferred list too when ``preferred``)."""
    p = sc[POOL]
    pool[p:p + n_help] = out[:n_help]
    succ[i, 0], succ[i, 1] = p, p + n_help
    sc[POOL] = p + n_help
    is_open[i] = True
    nd = sc[N_ENTRIES]
    sc[N_ENTRIES] = nd + 1
    node_f[nd] = g + weight * h
    node_h[nd], node_g[nd], node_state[nd] = h, g, i
    for q in range(2 if preferred else 1):
        _push(heaps[q], sc[SIZE0 + q], nd, node_f, node_h)
        sc[SIZE0 + q] += 1


@njit(cache=True, nogil=True)
def wastar_block(rows: np.ndarray, parent: np.ndarray, parent_op: np.ndarray,
                 succ: np.ndarray, is_open: np.ndarray, table: np.ndarray,
                 node_f: np.ndarray, node_h: np.ndarray, node_g: np.ndarray,
                 node_state: np.ndarray, heaps: np.ndarray, pool: np.ndarray, sc: np.ndarray,
                 goal: np.ndarray, is_goal: np.ndarray, goal_row: np.ndarray,
                 data: np.ndarray, offsets: np.ndarray, out: np.ndarray, stamp: np.ndarray,
                 cur_ops: np.ndarray, weight: float, budget: int) -> int:  # pragma: no cover
    """:func:`lazy_greedy_block` for :func:`tamp_mj.task.search.best_first_steps`
    (weighted A*, f = g + weight·h, two lists: all nodes and those reached by a helpful
    operator, popped in turn).  A state's applicable operators are found again when it
    is expanded (into ``cur_ops``; keeping them from its evaluation took 13 KB a state
    in Childsnack), its helpful ones are kept, and ``stamp[o]`` is the state whose
    helpful operator ``o`` is."""
    m = offsets[1] - offsets[0] - 1
    facts = np.empty(64 * rows.shape[1], np.int32)
    none = np.empty(0, np.int32)
    if not sc[STARTED]:
        sc[CUR] = -1
        status, h, n_help, _, _ = _first(rows, table, sc, goal, is_goal, goal_row, data,
                                         offsets, out, facts, none)
        if status != RUNNING:
            return status
        _open(0, h, 0, weight, n_help, out, succ, is_open, node_f, node_h,
              node_g, node_state, heaps, pool, sc, True)
    stop = sc[STOP] = sc[EVALUATED] + budget
    while True:
        s = sc[CUR]
        if s >= 0:
            g = sc[CUR_G]
            while sc[CUR_POS] < sc[CUR_END]:
                if _full(sc, rows, table, node_f.shape[0], pool, m):
                    return GROW
                i = sc[N_STATES]
                o = cur_ops[sc[CUR_POS]]
                sc[CUR_POS] += 1
                if not _successor(rows, table, i, s, o, data, offsets):
                    continue
                h, n_help, _, _ = _reached(rows, i, s, o, parent, parent_op, sc, goal,
                                           is_goal, goal_row, data, offsets, out, facts,
                                           none)
                if h == 0:
                    sc[GOAL_STATE] = i
                    return SOLVED
                if h != hff_kernel.DEAD:
                    _open(i, h, g, weight, n_help, out, succ, is_open, node_f,
                          node_h, node_g, node_state, heaps, pool, sc, stamp[o] == s)
                if sc[EVALUATED] >= stop:
                    return RUNNING
            sc[CUR] = -1
        if not sc[SIZE0]:
            return EXHAUSTED
        sc[TURN] ^= 1
        q = sc[TURN] if sc[SIZE1] else 0
        nd = heaps[q, 0]
        _pop(heaps[q], sc[SIZE0 + q], node_f, node_h)
        sc[SIZE0 + q] -= 1
        s = node_state[nd]
        if not is_open[s]:
            continue  # already expanded from the other list
        is_open[s] = False
        sc[EXPANDED] += 1
        sc[CUR], sc[CUR_POS], sc[CUR_G] = s, 0, node_g[nd] + 1
        sc[CUR_END] = _applicable(rows[s], facts, data, offsets, cur_ops)
        for k in range(succ[s, 0], succ[s, 1]):
            stamp[pool[k]] = s


@njit(cache=True, nogil=True)
def _plateau(i: int, h: int, ops_from: int, ops_to: int, limit: int, sc: np.ndarray,
             seen: np.ndarray, queue_state: np.ndarray,
             queue_ops: np.ndarray) -> None:  # pragma: no cover
    """Start the breadth-first plateau search from state ``i`` (value ``h``, helpful
    operators ``pool[ops_from:ops_to]``), to end after ``limit`` more evaluations
    (never when negative)."""
    sc[PLATEAU] += 1
    seen[i] = sc[PLATEAU]
    sc[ROOT], sc[ROOT_H] = i, h
    queue_state[0], queue_ops[0, 0], queue_ops[1, 0] = i, ops_from, ops_to
    sc[HEAD], sc[TAIL] = 0, 1
    sc[N_ENTRIES] = sc[PLAN_LEN] + 1
    sc[LIMIT_END] = sc[EVALUATED] + limit if limit >= 0 else 1 << 62
    sc[CUR] = -1


@njit(cache=True, nogil=True)
def ehc_block(rows: np.ndarray, parent: np.ndarray, parent_op: np.ndarray,
              seen: np.ndarray, cached_h: np.ndarray, cached_ops: np.ndarray,
              table: np.ndarray, queue_state: np.ndarray, queue_ops: np.ndarray,
              plan: np.ndarray, pool: np.ndarray, sc: np.ndarray, goal: np.ndarray,
              is_goal: np.ndarray, goal_row: np.ndarray, data: np.ndarray,
              offsets: np.ndarray, out: np.ndarray, limit: int,
              budget: int) -> int:  # pragma: no cover
    """:func:`lazy_greedy_block` for :func:`tamp_mj.task.search.enforced_hill_climbing`
    (state 0 is the start; EXHAUSTED: EHC failed): plateau searches through helpful
    operators, each to the first state better than its root, with added-goal deletion,
    each evaluation without added goals cached per state as the Python search caches it.

    ``seen[s]`` is the plateau search that last generated state ``s`` (its parent link is
    that search's), so one hash table serves every plateau.  The queue holds (state,
    helpful operators in the pool) and the plan grows behind it in the same numbering
    (``sc[N_ENTRIES]`` counts both), so both fit whenever the entries do."""
    m = offsets[1] - offsets[0] - 1
    add_ptr, add = data[offsets[2]:offsets[3]], data[offsets[3]:offsets[4]]
    facts = np.empty(64 * rows.shape[1], np.int32)
    achieved = np.empty(facts.shape[0], np.int32)
    if not sc[STARTED]:
        sc[STARTED] = 1
        _intern(rows, table, 0)
        sc[N_STATES] = 1
        seen[0], cached_h[0] = 0, UNCACHED
        h, n_help, _, _ = _evaluate(rows, 0, goal, is_goal, goal_row, data, offsets, out,
                                    facts, achieved[:0])
        sc[EVALUATED] += 1
        if h == hff_kernel.DEAD:
            return EXHAUSTED
        if h == 0:
            return SOLVED
        p = sc[POOL]
        pool[p:p + n_help] = out[:n_help]
        sc[POOL] = p + n_help
        _plateau(0, h, p, p + n_help, limit, sc, seen, queue_state, queue_ops)
    stop = sc[STOP] = sc[EVALUATED] + budget
    while sc[EVALUATED] < stop:
        if sc[CUR] < 0:
            e = sc[HEAD]
            if e == sc[TAIL] or sc[EVALUATED] > sc[LIMIT_END]:
                return EXHAUSTED
            sc[HEAD] = e + 1
            sc[EXPANDED] += 1
            sc[CUR], sc[CUR_POS], sc[CUR_END] = queue_state[e], queue_ops[0, e], queue_ops[1, e]
        s = sc[CUR]
        while sc[CUR_POS] < sc[CUR_END]:
            if _full(sc, rows, table, plan.shape[0], pool, m):
                return GROW
            o = pool[sc[CUR_POS]]
            sc[CUR_POS] += 1
            i = sc[N_STATES]
            _apply(rows, i, s, o, data, offsets)
            j = _intern(rows, table, i)
            if j == i:
                sc[N_STATES] = i + 1
                seen[i], cached_h[i] = 0, UNCACHED
            elif seen[j] == sc[PLATEAU]:
                continue
            seen[j], parent[j], parent_op[j] = sc[PLATEAU], s, o
            sc[GENERATED] += 1
            k = 0  # the goals this step newly achieves
            for x in range(add_ptr[o], add_ptr[o + 1]):
                a = add[x]
                if is_goal[a] and not rows[s, a >> 6] & (_ONE << np.uint64(a & 63)):
                    achieved[k] = a
                    k += 1
            if k == 0 and cached_h[j] != UNCACHED:
                h, p, q = cached_h[j], cached_ops[j, 0], cached_ops[j, 1]
            else:
                h, n_help, _, _ = _evaluate(rows, j, goal, is_goal, goal_row, data, offsets,
                                            out, facts, achieved[:k])
                sc[EVALUATED] += 1
                if h == hff_kernel.DEAD:
                    h, n_help = FAR, 0
                p = sc[POOL]
                q = p + n_help
                pool[p:q] = out[:n_help]
                sc[POOL] = q
                if k == 0:
                    cached_h[j], cached_ops[j, 0], cached_ops[j, 1] = h, p, q
            if h < sc[ROOT_H]:  # the path root -> j joins the plan
                steps = 0
                x = j
                while x != sc[ROOT]:
                    steps += 1
                    x = parent[x]
                x = j
                for t in range(sc[PLAN_LEN] + steps - 1, sc[PLAN_LEN] - 1, -1):
                    plan[t] = parent_op[x]
                    x = parent[x]
                sc[PLAN_LEN] += steps
                if h == 0:
                    return SOLVED
                _plateau(j, h, p, q, limit, sc, seen, queue_state, queue_ops)
                break
            if h != FAR:
                e = sc[TAIL]
                queue_state[e], queue_ops[0, e], queue_ops[1, e] = j, p, q
                sc[TAIL] = e + 1
                sc[N_ENTRIES] += 1
            if sc[EVALUATED] >= stop:
                return RUNNING
        else:
            sc[CUR] = -1
    return RUNNING


def _grown(a: np.ndarray, size: int, axis: int) -> np.ndarray:
    """``a`` with room for ``size`` along ``axis`` (at least doubled), contents kept."""
    shape = list(a.shape)
    shape[axis] = max(size, 2 * shape[axis])
    b = np.empty(shape, a.dtype)
    index = tuple(slice(0, s) for s in a.shape)
    b[index] = a
    return b


def bits(facts: frozenset[int], words: int) -> np.ndarray:
    """A state (or goal) as its row of uint64 words."""
    row = np.zeros(words, np.uint64)
    for f in facts:
        row[f >> 6] |= np.uint64(1 << (f & 63))
    return row


def _path(sc: np.ndarray, by_state: list[np.ndarray], entries: list[np.ndarray]
          ) -> list[int]:
    """The plan of a best-first search: the parent links from the goal state back."""
    parent, parent_op = by_state[1], by_state[2]
    plan: list[int] = []
    i = int(sc[GOAL_STATE])
    while i:
        plan.append(int(parent_op[i]))
        i = int(parent[i])
    plan.reverse()
    return plan


def _ehc_plan(sc: np.ndarray, by_state: list[np.ndarray], entries: list[np.ndarray]
              ) -> list[int]:
    """The plan of EHC: kept behind its queue."""
    return [int(o) for o in entries[2][:sc[PLAN_LEN]]]


def _blocks(kernel: Any, task: Task, packed: tuple[Any, ...], deadline: Deadline,
            stats: SearchStats, states: list[np.ndarray], entries: list[np.ndarray],
            fixed: tuple[Any, ...], block: int, capacity: int,
            start: frozenset[int] | None = None, goal_set: frozenset[int] | None = None,
            plan_of: Callable[[np.ndarray, list[np.ndarray], list[np.ndarray]],
                              list[int]] = _path) -> Steps:
    """Drive a compiled search block by block: ``start`` (default the initial state) is
    state 0 of the rows, ``states`` are the other arrays indexed by state (first axis),
    ``entries`` those indexed by open-list entry (last axis), ``fixed`` what follows the
    scalars; ``goal_set`` defaults to the task's goal."""
    n, m, data, offsets = packed
    words = max(1, (n + 63) // 64)
    goal_set = task.goal if goal_set is None else goal_set
    rows = np.zeros((capacity, words), np.uint64)
    rows[0] = bits(task.init if start is None else start, words)
    parent = np.zeros(capacity, np.int32)
    parent_op = np.zeros(capacity, np.int32)
    by_state = [rows, parent, parent_op, *states]
    table = np.full(4 * capacity, -1, np.int32)
    pool = np.zeros(max(4 * m, 16 * capacity), np.int32)
    sc = np.zeros(N_SCALARS, np.int64)
    goal = np.array(sorted(goal_set), np.int32)
    is_goal = np.zeros(n, np.bool_)
    is_goal[goal] = True
    head = (goal, is_goal, bits(goal_set, words), data, offsets, np.empty(3 * m, np.int32))
    budget = block
    while True:
        deadline.check()
        before = sc[EXPANDED], sc[EVALUATED], sc[GENERATED]
        status = kernel(*by_state, table, *entries, pool, sc, *head, *fixed, budget)
        stats.expanded += int(sc[EXPANDED] - before[0])
        stats.evaluated += int(sc[EVALUATED] - before[1])
        stats.generated += int(sc[GENERATED] - before[2])
        if status == SOLVED:
            if sc[EVALUATED] == sc[STOP]:
                yield  # as the Python searches: a step ends after its evaluation
            return plan_of(sc, by_state, entries)
        if status == EXHAUSTED:
            return None
        if status == GROW:
            size = int(sc[N_STATES]) + 2
            if size >= by_state[0].shape[0]:
                by_state = [_grown(a, size, 0) for a in by_state]
            if 2 * size > table.shape[0]:
                table = np.full(4 * by_state[0].shape[0], -1, np.int32)
                rehash(by_state[0], int(sc[N_STATES]), table)
            if sc[N_ENTRIES] + 1 > entries[0].shape[-1]:
                entries = [_grown(a, int(sc[N_ENTRIES]) + 1, a.ndim - 1) for a in entries]
            if sc[POOL] + 2 * m > pool.shape[0]:
                pool = _grown(pool, int(sc[POOL]) + 2 * m, 0)
            budget = int(sc[STOP] - sc[EVALUATED])  # the rest of the block
            continue
        budget = block
        yield


def lazy_greedy_steps(task: Task, packed: tuple[Any, ...], deadline: Deadline,
                      stats: SearchStats, boost: int = 1000, block: int = 256,
                      capacity: int = 1 << 12) -> Steps:
    """The compiled lazy greedy search of ``task`` (``packed``: its h_FF kernel arrays,
    from :mod:`tamp_mj.task.heuristics`), yielding after every ``block`` evaluations;
    returns the plan, or None when the search space is exhausted.  ``stats`` is kept
    current after each block."""
    entries = [np.zeros(capacity, np.int32), np.zeros(capacity, np.int32)]
    entries += [np.zeros((2, capacity), np.int64) for _ in range(3)]
    return _blocks(lazy_greedy_block, task, packed, deadline, stats, [], entries, (boost,),
                   block, capacity)


def best_first_steps(task: Task, packed: tuple[Any, ...], deadline: Deadline,
                     stats: SearchStats, weight: float = 5.0, block: int = 256,
                     capacity: int = 1 << 12) -> Steps:
    """The compiled weighted A* of :func:`tamp_mj.task.search.best_first_steps`, as
    :func:`lazy_greedy_steps` runs lazy greedy search."""
    states = [np.zeros((capacity, 2), np.int64), np.zeros(capacity, np.bool_)]
    entries: list[np.ndarray] = [np.zeros(capacity, np.float64), np.zeros(capacity, np.int64),
               np.zeros(capacity, np.int64), np.zeros(capacity, np.int32),
               np.zeros((2, capacity), np.int32)]
    m = packed[1]
    return _blocks(wastar_block, task, packed, deadline, stats, states, entries,
                   (np.full(m, -1, np.int32), np.empty(m, np.int32), float(weight)), block,
                   capacity)


def enforced_hill_climbing(task: Task, packed: tuple[Any, ...], deadline: Deadline,
                           stats: SearchStats, plateau_limit: int | None = None,
                           start: frozenset[int] | None = None,
                           goal: frozenset[int] | None = None, block: int = 256,
                           capacity: int = 1 << 12) -> list[int] | None:
    """The compiled :func:`tamp_mj.task.search.enforced_hill_climbing` (same arguments,
    plan and counts), the deadline checked every ``block`` evaluations."""
    states: list[np.ndarray] = [np.zeros(capacity, np.int32), np.zeros(capacity, np.int32),
                                np.zeros((capacity, 2), np.int64)]
    entries: list[np.ndarray] = [np.zeros(capacity, np.int32),
                                 np.zeros((2, capacity), np.int64),
                                 np.zeros(capacity, np.int32)]
    limit = -1 if plateau_limit is None else plateau_limit
    return run(_blocks(ehc_block, task, packed, deadline, stats, states, entries, (limit,),
                       block, capacity, start, goal, _ehc_plan))

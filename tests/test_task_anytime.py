"""The anytime phase after EHC: a shorter plan where EHC's is long, the same plan and counts
in Python and compiled, nothing without a budget or time."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import pytest

from tamp_mj.task import ground_task, parse_domain, parse_problem, plan, validate_plan
from tamp_mj.task.anytime import BLOCK, after_first_plan, budget, shorter_plan
from tamp_mj.task.heuristics import Backend, HffFamily
from tamp_mj.task.parser import Domain, Problem
from tamp_mj.task.planner import PlanStats
from tamp_mj.task.search import Deadline, SearchStats, shorten
from tamp_mj.task.task import Task

SHARED = Path(__file__).resolve().parents[2] / "shared"

# ``prep`` is the only helpful action at the start (the relaxed plan prep, finish ignores
# that prep burns the fuel), so EHC goes prep, r1, r2, r3 (refuelling), finish: 5 steps,
# each needed by the next, so action elimination keeps them all.  alt1-alt3 take 3.
FUEL = """(define (domain fuel)
  (:predicates (start) (fuel) (m) (t1) (t2) (n1) (n2) (done))
  (:action prep :parameters () :precondition (and (start) (fuel))
    :effect (and (m) (not (start)) (not (fuel))))
  (:action finish :parameters () :precondition (and (m) (fuel)) :effect (done))
  (:action r1 :parameters () :precondition (m) :effect (and (t1) (not (m))))
  (:action r2 :parameters () :precondition (t1) :effect (and (t2) (not (t1))))
  (:action r3 :parameters () :precondition (t2) :effect (and (m) (fuel) (not (t2))))
  (:action alt1 :parameters () :precondition (start) :effect (n1))
  (:action alt2 :parameters () :precondition (n1) :effect (n2))
  (:action alt3 :parameters () :precondition (n2) :effect (done)))"""
FUEL_PROBLEM = "(define (problem p) (:domain fuel) (:init (start) (fuel)) (:goal (done)))"

#: the four-operator blocks world of the repository's PDDL test data
BLOCKS = (Path(__file__).resolve().parent / "data" / "pddl" / "blocks_untyped"
          / "domain.pddl").read_text()


def tower(n: int) -> str:
    """``n`` blocks on the table, to be stacked b0 on b1 on ... on b(n-1)."""
    blocks = [f"b{i}" for i in range(n)]
    init = " ".join(f"(clear {b}) (ontable {b})" for b in blocks)
    goal = " ".join(f"(on {a} {b})" for a, b in zip(blocks, blocks[1:], strict=False))
    return (f"(define (problem t) (:domain blocks-untyped) (:objects {' '.join(blocks)})"
            f" (:init {init} (handempty)) (:goal (and {goal})))")


def fuel() -> tuple[Domain, Problem, Task]:
    d = parse_domain(FUEL)
    p = parse_problem(FUEL_PROBLEM, d)
    return d, p, ground_task(d, p)


def optimal_length(task: Task) -> int:
    """The shortest plan's length, breadth-first over all reachable states."""
    depth = {task.init: 0}
    queue = deque([task.init])
    while queue:
        s = queue.popleft()
        if task.goal <= s:
            return depth[s]
        for o in range(task.n_ops):
            if task.applicable(s, o):
                t = task.apply(s, o)
                if t not in depth:
                    depth[t] = depth[s] + 1
                    queue.append(t)
    raise AssertionError("unsolvable")


def test_the_phase_finds_the_optimal_plan_where_ehc_takes_the_long_way() -> None:
    d, p, task = fuel()
    first = plan(d, p, improve=False, anytime=False)
    assert first.stats.search == "ehc" and first.plan is not None
    ops = [task.actions.index(a) for a in first.plan]
    assert shorten(task, ops) == ops and len(ops) > optimal_length(task)
    second = plan(d, p, improve=False)
    assert second.plan is not None and validate_plan(d, p, second.plan).valid
    assert len(second.plan) == optimal_length(task)
    assert second.stats.search.startswith("ehc, then ")
    assert second.stats.evaluated > first.stats.evaluated  # the phase's are counted


def test_no_phase_after_a_fallback() -> None:
    # without the refuelling actions prep leads to a dead end: EHC fails, and the complete
    # searches have already run from the initial state
    domain = "\n".join(line for line in FUEL.splitlines() if "action r" not in line)
    d = parse_domain(domain)
    p = parse_problem(FUEL_PROBLEM, d)
    with_phase, without = plan(d, p), plan(d, p, anytime=False)
    assert with_phase.stats.search == without.stats.search == "ehc+both"
    assert with_phase.plan == without.plan
    assert with_phase.stats.evaluated == without.stats.evaluated


def test_no_budget_or_no_time_keeps_the_first_plan() -> None:
    d, p, task = fuel()
    first = plan(d, p, improve=False, anytime=False)
    assert first.plan is not None
    ops = [task.actions.index(a) for a in first.plan]
    for evaluations, deadline in ((0, None), (BLOCK - 1, None), (BLOCK, 0.0)):
        stats = PlanStats(evaluated=first.stats.evaluated)
        kept = after_first_plan(task, HffFamily(task), ops, stats, Deadline(deadline),
                                evaluations=evaluations)
        assert kept == ops
        if deadline is None:
            assert stats.evaluated == first.stats.evaluated and stats.expanded == 0
    assert after_first_plan(task, HffFamily(task), ops, PlanStats(), Deadline(None)) != ops


def _phase(task: Task, backend: Backend, evaluations: int
           ) -> tuple[list[int] | None, int, int, int]:
    """(plan, expanded, evaluated, generated) of the phase."""
    stats = SearchStats()
    found = shorter_plan(task, HffFamily(task, backend), 10**6, Deadline(None), stats, 5.0,
                         evaluations)
    return found and found[1], stats.expanded, stats.evaluated, stats.generated


@pytest.mark.parametrize("evaluations", [BLOCK, 8 * BLOCK, 9 * BLOCK])
def test_python_compiled_and_switching_give_the_same_plan_and_counts(
        monkeypatch: pytest.MonkeyPatch, evaluations: int) -> None:
    from tamp_mj.task import heuristics

    d = parse_domain(BLOCKS)
    p = parse_problem(tower(10), d)
    task = ground_task(d, p)
    python = _phase(task, "python", evaluations)
    assert _phase(task, "numba", evaluations) == python
    for switch in (-1.0, 0.002):  # at once, and after a few Python evaluations
        monkeypatch.setattr(heuristics, "SWITCH_AFTER_S", switch)
        assert _phase(task, "auto", evaluations) == python
    # the searches share the budget, each one's initial state on top
    found, _, evaluated, _ = python
    assert evaluated <= evaluations + 2
    if found is None:
        assert evaluated == 1 + evaluations  # lazy greedy search spent it all
    else:
        assert validate_plan(d, p, [task.actions[o] for o in found]).valid


def test_the_budget_grows_with_the_work_before_in_whole_blocks() -> None:
    assert budget(0, 0) == BLOCK
    assert budget(100_000, 100) > budget(1_000, 100) >= budget(0, 100)
    assert budget(100, 100_000) > budget(100, 1_000)
    assert all(budget(e, n) % BLOCK == 0 for e in (1, 999, 12_345) for n in (7, 44_220))


@pytest.mark.skipif(not (SHARED / "pddl2" / "mprime").is_dir(), reason="shared/ absent")
def test_mystery_prime_12_gets_a_shorter_plan() -> None:
    folder = SHARED / "pddl2" / "mprime"
    d = parse_domain(folder / "domain.pddl")
    p = parse_problem(folder / "instance-12.pddl", d)
    first = plan(d, p, anytime=False)
    second = plan(d, p)
    assert first.plan is not None and second.plan is not None
    assert len(second.plan) < len(first.plan)
    assert validate_plan(d, p, second.plan).valid

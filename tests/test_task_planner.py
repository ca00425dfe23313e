"""Grounding, h_FF (Python and Numba), helpful actions, EHC and its fallbacks, outcomes."""

from __future__ import annotations

import dataclasses
import math
import warnings
from pathlib import Path

import pytest

from tamp_mj.task import (
    GroundAction,
    PddlWarning,
    PlanStatus,
    ground_task,
    parse_domain,
    parse_problem,
    plan,
    reachable_actions,
    validate_plan,
)
from tamp_mj.task.grounding import TaskTooLargeError
from tamp_mj.task.heuristics import INF, make_hff
from tamp_mj.task.search import Deadline, SearchStats, lazy_greedy, run, shorten
from tamp_mj.task.task import Task

DATA = Path(__file__).resolve().parent / "data" / "pddl"
PAPER_DOMAIN = (DATA / "paper_domain.pddl").read_text()
PAPER_PROBLEM = (DATA / "paper_problem.pddl").read_text()
KAUTHAM = Path(__file__).resolve().parents[2] / "shared" / "reference" / "kautham_examples"

# EHC trap: from s0, a and b each reach one goal (and are the only helpful actions) but
# kill the other; the real plan d, e goes through an intermediate state.
TRAP = """(define (domain trap)
  (:predicates (s0) (mid) (p) (q))
  (:action a :parameters () :precondition (s0) :effect (and (p) (not (s0))))
  (:action b :parameters () :precondition (s0) :effect (and (q) (not (s0))))
  (:action d :parameters () :precondition (s0) :effect (and (mid) (not (s0))))
  (:action e :parameters () :precondition (mid) :effect (and (p) (q) (not (mid)))))"""
TRAP_PROBLEM = "(define (problem t) (:domain trap) (:init (s0)) (:goal (and (p) (q))))"

ROOMS = """(define (domain rooms)
  (:requirements :strips :typing)
  (:types room)
  (:predicates (at ?r - room) (door ?a ?b - room) (visited ?r - room))
  (:action go :parameters (?a ?b - room)
    :precondition (and (at ?a) (door ?a ?b))
    :effect (and (at ?b) (visited ?b) (not (at ?a)))))"""


def rooms_problem(goal: str, doors: str = "(door r1 r2) (door r2 r3) (door r1 r3)") -> str:
    return (f"(define (problem p) (:domain rooms) (:objects r1 r2 r3 r4 - room)"
            f" (:init (at r1) {doors}) (:goal {goal}))")


def solve(domain_text: str, problem_text: str, **kw: object):  # noqa: ANN201
    d = parse_domain(domain_text)
    p = parse_problem(problem_text, d)
    result = plan(d, p, **kw)  # type: ignore[arg-type]
    if result.plan is not None:
        v = validate_plan(d, p, result.plan)
        assert v.valid, v.message
    return result


def test_paper_problem_gives_the_four_step_plan() -> None:
    with pytest.warns(PddlWarning):
        result = solve(PAPER_DOMAIN, PAPER_PROBLEM)
    assert result.status is PlanStatus.SOLVED
    assert [str(a) for a in result.plan or []] == [
        "(move Rob room1 room2)", "(pick Rob objA room2)", "(move Rob room2 room1)",
        "(place Rob objA room1)"]
    assert result.plan[0].key == ("move", "rob", "room1", "room2")  # type: ignore[index]


@pytest.mark.skipif(not KAUTHAM.is_dir(), reason="shared/ reference files absent")
def test_kautham_warehouse_example() -> None:
    d = parse_domain(KAUTHAM / "manipulationdomain.pddl")
    p = parse_problem(KAUTHAM / "manipulation_problem_warehouse_can", d)
    result = plan(d, p)
    assert [a.key for a in result.plan or []] == [
        ("move", "tiago", "countera", "counterb"), ("pick", "tiago", "redcan", "counterb"),
        ("move", "tiago", "counterb", "counterc"), ("place", "tiago", "redcan", "counterc")]
    assert validate_plan(d, p, result.plan or []).valid


def test_grounding_removes_statics_and_prunes_unreachable() -> None:
    d = parse_domain(ROOMS)
    # r4 has no door: nothing can reach it or leave it; r3 has no outgoing door
    p = parse_problem(rooms_problem("(visited r3)"), d)
    task = ground_task(d, p)
    names = [str(a) for a in task.actions]
    assert names == ["(go r1 r2)", "(go r1 r3)", "(go r2 r3)"]
    assert all(f[0] != "door" for f in task.facts)  # static facts are gone
    assert ("at", "r4") not in task.facts
    assert [str(a) for a in reachable_actions(d, p)] == names


def test_unreachable_goal_is_unsolvable_before_search() -> None:
    result = solve(ROOMS, rooms_problem("(visited r4)"))
    assert result.status is PlanStatus.UNSOLVABLE
    assert "(visited r4)" in result.reason
    assert result.stats.evaluated == 0


def test_hff_values_and_helpful_actions_on_a_hand_built_task() -> None:
    d = parse_domain(ROOMS)
    p = parse_problem(rooms_problem("(and (visited r2) (visited r3))",
                                    "(door r1 r2) (door r2 r3) (door r3 r4)"), d)
    task = ground_task(d, p)
    evaluate = make_hff(task)
    h, helpful, applicable, preferred = evaluate(task.init)
    assert h == 2  # go r1 r2, go r2 r3
    assert [str(task.actions[o]) for o in applicable] == ["(go r1 r2)"]
    assert [str(task.actions[o]) for o in helpful] == ["(go r1 r2)"]
    assert preferred == helpful
    go12 = [str(a) for a in task.actions].index("(go r1 r2)")
    s1 = task.apply(task.init, go12)
    assert evaluate(s1)[0] == 1


def test_hff_counts_a_shared_achiever_once() -> None:
    d = parse_domain(TRAP)
    p = parse_problem(TRAP_PROBLEM, d)
    task = ground_task(d, p)
    evaluate = make_hff(task)
    h, helpful, applicable, preferred = evaluate(task.init)
    assert h == 2
    assert sorted(str(task.actions[o]) for o in helpful) == ["(a)", "(b)"]
    assert sorted(str(task.actions[o]) for o in preferred) == ["(a)", "(b)"]
    assert len(applicable) == 3
    e_state = task.apply(task.init, [str(a) for a in task.actions].index("(d)"))
    assert evaluate(e_state)[0] == 1  # e adds both goals
    dead = task.apply(task.init, [str(a) for a in task.actions].index("(a)"))
    assert evaluate(dead)[0] == INF


# a and b are both helpful (they add c's layer-1 preconditions p and q), but a deletes r,
# a layer-0 subgoal of the relaxed plan: FF tries b first although a comes first in the task
ORDER = """(define (domain order)
  (:predicates (s) (r) (p) (q) (g))
  (:action a :parameters () :precondition (s) :effect (and (p) (not (r))))
  (:action b :parameters () :precondition (s) :effect (q))
  (:action c :parameters () :precondition (and (r) (p) (q)) :effect (g)))"""
ORDER_PROBLEM = "(define (problem o) (:domain order) (:init (s) (r)) (:goal (g)))"


def test_helpful_actions_deleting_fewer_subgoals_come_first() -> None:
    d = parse_domain(ORDER)
    task = ground_task(d, parse_problem(ORDER_PROBLEM, d))
    for backend in ("python", "numba"):
        h, helpful, applicable, preferred = make_hff(task, backend)(task.init)
        assert h == 3
        assert [str(task.actions[o]) for o in applicable] == ["(a)", "(b)"]
        assert [str(task.actions[o]) for o in helpful] == ["(b)", "(a)"]
        assert [str(task.actions[o]) for o in preferred] == ["(a)", "(b)"]  # operator order


def test_ehc_dead_end_falls_back_to_best_first() -> None:
    result = solve(TRAP, TRAP_PROBLEM)
    assert result.status is PlanStatus.SOLVED
    assert [str(a) for a in result.plan or []] == ["(d)", "(e)"]
    assert result.stats.search == "ehc+both"
    for fallback in ("wastar", "lazy-greedy"):
        alone = solve(TRAP, TRAP_PROBLEM, fallback=fallback)
        assert [str(a) for a in alone.plan or []] == ["(d)", "(e)"]
        assert alone.stats.search == f"ehc+{fallback}"


def test_ehc_alone_when_it_succeeds() -> None:
    result = solve(ROOMS, rooms_problem("(and (visited r2) (visited r3))"))
    assert result.stats.search == "ehc"
    assert [str(a) for a in result.plan or []] == ["(go r1 r2)", "(go r2 r3)"]


def test_unsolvable_after_exhausting_the_search() -> None:
    without_d = "\n".join(line for line in TRAP.splitlines() if "action d " not in line)
    result = solve(without_d, TRAP_PROBLEM)
    assert result.status is PlanStatus.UNSOLVABLE
    assert "exhausted" in result.reason
    assert result.stats.search == "ehc+both"


def test_forbidden_actions_force_another_plan() -> None:
    problem = rooms_problem("(visited r3)")
    direct = solve(ROOMS, problem)
    assert [str(a) for a in direct.plan or []] == ["(go r1 r3)"]
    detour = solve(ROOMS, problem, forbidden={("go", "r1", "r3")})
    assert [str(a) for a in detour.plan or []] == ["(go r1 r2)", "(go r2 r3)"]
    blocked = solve(ROOMS, problem, forbidden={GroundAction("GO", ("R1", "R3")),
                                               ("go", "r2", "r3")})
    assert blocked.status is PlanStatus.UNSOLVABLE


def test_negative_preconditions_and_goals() -> None:
    domain = """(define (domain sw) (:requirements :negative-preconditions)
      (:constants a b)
      (:predicates (on ?x) (lit))
      (:action flip-on :parameters (?x) :precondition (not (on ?x)) :effect (on ?x))
      (:action flip-off :parameters (?x) :precondition (on ?x) :effect (not (on ?x)))
      (:action light :parameters () :precondition (and (on a) (not (on b))) :effect (lit)))"""
    problem = ("(define (problem p) (:domain sw)"
               " (:init (on b)) (:goal (and (lit) (not (on a)))))")
    result = solve(domain, problem)
    assert result.status is PlanStatus.SOLVED
    assert len(result.plan or []) == 4  # on a, off b, light, off a


def test_time_limit() -> None:
    # 9 rooms in a ring: quick to solve, but no time at all is allowed
    rooms = [f"r{i}" for i in range(9)]
    doors = " ".join(f"(door {a} {b})" for a, b in zip(rooms, rooms[1:] + rooms[:1], strict=True))
    problem = (f"(define (problem p) (:domain rooms) (:objects {' '.join(rooms)} - room)"
               f" (:init (at r0) {doors}) (:goal (and (visited r5) (visited r8))))")
    result = solve(ROOMS, problem, time_limit=0.0)
    assert result.status is PlanStatus.TIME_LIMIT
    assert result.plan is None
    assert result.stats.ground_time > 0  # the time spent until the stop is reported
    assert len(solve(ROOMS, problem).plan or []) == 8


def test_validator_reports_the_failing_step() -> None:
    d = parse_domain(ROOMS)
    p = parse_problem(rooms_problem("(visited r3)"), d)
    bad = validate_plan(d, p, [GroundAction("go", ("r2", "r3"))])
    assert not bad.valid and bad.failed_step == 0 and "(at ?a)" in bad.message
    short = validate_plan(d, p, [GroundAction("go", ("r1", "r2"))])
    assert not short.valid and "goal (visited r3)" in short.message


def ring_task(n: int, goals: str):  # noqa: ANN201
    rooms = [f"r{i}" for i in range(n)]
    doors = " ".join(f"(door {a} {b}) (door {b} {a})"
                     for a, b in zip(rooms, rooms[1:] + rooms[:1], strict=True))
    d = parse_domain(ROOMS)
    p = parse_problem(f"(define (problem p) (:domain rooms) (:objects {' '.join(rooms)} - room)"
                      f" (:init (at r0) {doors}) (:goal {goals}))", d)
    return ground_task(d, p)


def test_numba_kernel_matches_the_python_evaluator() -> None:
    task = ring_task(12, "(and (visited r5) (visited r9) (visited r0))")
    py, jit = make_hff(task, "python"), make_hff(task, "numba")
    # relaxed: 5 steps r0 -> r5, 3 steps r0 -> r9 the other way, 1 step back into r0
    assert py(task.init)[0] == 9
    visited = {f: i for i, f in enumerate(task.facts)}
    state = task.init
    for step in range(8):
        expected = py(state)
        assert jit(state) == expected
        achieved = frozenset(i for f, i in visited.items() if f[0] == "visited") & state
        assert jit(state, achieved) == py(state, achieved)
        state = task.apply(state, expected[2][step % len(expected[2])])


def test_auto_backend_switches_to_numba_with_the_same_values(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from tamp_mj.task import heuristics

    task = ring_task(12, "(and (visited r5) (visited r9))")
    monkeypatch.setattr(heuristics, "SWITCH_AFTER_S", 0.0)
    calls: list[str] = []
    numba_evaluator = heuristics._numba_evaluator

    def spy(*args: object) -> heuristics.Evaluator:
        calls.append("numba")
        return numba_evaluator(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(heuristics, "_numba_evaluator", spy)
    auto, py = make_hff(task), make_hff(task, "python")
    assert auto(task.init) == py(task.init) and not calls  # the first call is Python's
    state = task.apply(task.init, auto(task.init)[2][0])
    assert auto(state) == py(state) and calls == ["numba"]
    assert auto(task.init) == py(task.init) and calls == ["numba"]  # made once


@pytest.mark.parametrize("case", ["long first", "progress", "plateau", "slow progress"])
def test_auto_backend_switches_when_python_evaluation_predicts_a_long_search(
        monkeypatch: pytest.MonkeyPatch, case: str) -> None:
    """The switch to Numba: at once when the first evaluation's time x h predicts a long
    search, early when the progress so far does, else after SWITCH_AFTER_S of Python."""
    from tamp_mj.task import heuristics

    seconds = 0.1 if case == "long first" else 0.007  # per evaluation
    first_h = 3 if case == "long first" else 17  # 7 ms x 17 x 4 predicts 0.48 s
    calls = 0

    class Clock:
        def __init__(self) -> None:
            self.now = 0.0

        def process_time(self) -> float:
            self.now += seconds  # from one call to the next: an evaluation's time
            return self.now

    def scripted(task: Task, goal: frozenset[int]) -> heuristics.Evaluator:
        def evaluate(state: frozenset[int], achieved: frozenset[int] | None = None
                     ) -> heuristics.Evaluation:
            # h falls by one per evaluation (down to 1) or per ten, or stays on a plateau
            step = {"plateau": 0, "slow progress": calls // 10}.get(case, calls)
            return max(first_h - step, 1), [], [], []
        return evaluate

    monkeypatch.setattr(heuristics, "time", Clock())
    monkeypatch.setattr(heuristics, "_python_evaluator", scripted)
    task = ring_task(12, "(visited r9)")
    family = heuristics.HffFamily(task)
    evaluate = family(task.goal)
    while not family.compiled:
        evaluate(task.init)
        calls += 1
    limit, per_h = heuristics.SWITCH_AFTER_S, heuristics.EVALUATIONS_PER_H
    early = max(heuristics.STALL_EVALUATIONS,
                math.floor(heuristics.STALL_SHARE * limit / seconds) + 1)
    expected = {
        "long first": 1,  # 0.1 s x h 3 x 4 predicts 1.2 s of Python
        # a unit of h per 7 ms: what is left never predicts more than 0.12 s
        "progress": math.floor(limit / seconds) + 1,
        "plateau": early,  # no gain: no end in sight
        "slow progress": early,  # 15 units to go at 70 ms each
    }[case]
    assert (seconds * first_h * per_h > limit) == (case == "long first")
    assert calls == expected


def test_lazy_greedy_finds_a_plan_and_reports_exhaustion() -> None:
    task = ring_task(9, "(and (visited r4) (visited r6))")
    stats = SearchStats()
    ops = lazy_greedy(task, make_hff(task), Deadline(None), stats)
    assert ops is not None
    state = task.init
    for o in ops:
        assert task.applicable(state, o)
        state = task.apply(state, o)
    assert task.goal <= state
    assert stats.evaluated == stats.generated + 1  # lazy: one evaluation per new state
    without_d = "\n".join(line for line in TRAP.splitlines() if "action d " not in line)
    d = parse_domain(without_d)
    dead = ground_task(d, parse_problem(TRAP_PROBLEM, d))
    assert lazy_greedy(dead, make_hff(dead), Deadline(None), SearchStats()) is None


def _both_ways(task: Task, name: str, block: int
               ) -> tuple[tuple[list[int] | None, SearchStats], ...]:
    """(plan, stats) of a Python search (``name``: lazy_greedy_steps or best_first_steps)
    and of its compiled twin, whose arrays start tiny so that they grow many times."""
    from tamp_mj.task import search, search_kernel
    from tamp_mj.task.heuristics import HffFamily

    py_stats, jit_stats = SearchStats(), SearchStats()
    py = run(getattr(search, name)(task, make_hff(task, "python"), Deadline(None),
                                     py_stats))
    jit = run(getattr(search_kernel, name)(task, HffFamily(task, "numba").packed(),
                                             Deadline(None), jit_stats, block=block,
                                             capacity=2))
    return (py, py_stats), (jit, jit_stats)


@pytest.mark.parametrize("name", ["lazy_greedy_steps", "best_first_steps"])
def test_compiled_search_matches_the_python_one(name: str) -> None:
    tasks = [ring_task(9, "(and (visited r4) (visited r6))"),
             ring_task(70, "(and (visited r30) (visited r45) (visited r69))")]  # 2 words
    for problem in sorted(DATA.glob("*/p*.pddl")):  # solvable and unsolvable ones
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PddlWarning)
            d = parse_domain(problem.parent / "domain.pddl")
            tasks.append(ground_task(d, parse_problem(problem, d)))
    d = parse_domain(BLOCKS)
    tasks.append(ground_task(d, parse_problem(TOWER, d)))
    evaluated, plans = [], []
    for task in tasks:
        for block in (1, 5, 1000):
            python, compiled = _both_ways(task, name, block)
            assert compiled == python
        evaluated.append(python[1].evaluated)
        plans.append(python[0])
    assert max(evaluated) > 20 and None in plans
    # a step is one block of evaluations (the initial state's on top of the first), also
    # when the arrays grow within it: the compiled search takes turns as its Python twin
    from tamp_mj.task import search_kernel
    from tamp_mj.task.heuristics import HffFamily

    task = tasks[evaluated.index(max(evaluated))]
    stats = SearchStats()
    steps = getattr(search_kernel, name)(task, HffFamily(task, "numba").packed(),
                                         Deadline(None), stats, block=3, capacity=2)
    counts = [stats.evaluated for _ in steps]
    assert counts == list(range(4, 3 * len(counts) + 2, 3))


@pytest.mark.parametrize("fallback", ["both", "lazy-greedy"])
def test_fallback_gives_the_same_plan_with_or_without_numba(
        monkeypatch: pytest.MonkeyPatch, fallback: str) -> None:
    from tamp_mj.task import heuristics

    runs = []
    for switch in (1e9, -1.0):  # never / at once after the first Python evaluation
        monkeypatch.setattr(heuristics, "SWITCH_AFTER_S", switch)
        result = solve(BLOCKS, TOWER, ehc=False, fallback=fallback)
        runs.append(([str(a) for a in result.plan or []], result.stats.evaluated,
                     result.stats.expanded, result.stats.generated))
    assert runs[0] == runs[1] and runs[0][0]


def test_interleave_takes_turns_and_stops_at_the_first_answer() -> None:
    from tamp_mj.task.search import Steps, interleave

    trace: list[str] = []

    def search(name: str, steps: int, answer: list[int] | None) -> Steps:
        for _ in range(steps):
            trace.append(name)
            yield
        return answer

    assert interleave(search("a", 3, [1]), search("b", 9, [2])) == [1]
    assert trace == ["a", "b", "a", "b", "a", "b"]
    trace.clear()
    assert interleave(search("a", 9, [1]), search("b", 4, [2]), turns=(3, 1)) == [1]
    assert trace == ["a"] * 3 + ["b"] + ["a"] * 3 + ["b"] + ["a"] * 3 + ["b"]
    trace.clear()
    # an exhausted complete search proves there is no plan: the other is not waited for
    assert interleave(search("a", 5, [1]), search("b", 1, None)) is None
    assert trace == ["a", "b", "a"]


def test_duplicate_parameter_is_one_variable_in_grounding() -> None:
    # the parser rejects (?x ?x); grounding must not crash on a schema that has it anyway
    domain = """(define (domain dup) (:requirements :typing) (:types thing)
      (:predicates (ok ?x - thing) (done ?x - thing))
      (:action same :parameters (?x - thing ?y - thing)
        :precondition (ok ?x) :effect (done ?x)))"""
    d = parse_domain(domain)
    schema = d.actions["same"]
    d.actions["same"] = dataclasses.replace(schema, parameters=(("?x", "thing"),) * 2)
    p = parse_problem("(define (problem p) (:domain dup) (:objects a b - thing)"
                      " (:init (ok b)) (:goal (done b)))", d)
    result = plan(d, p)
    assert [str(a) for a in result.plan or []] == ["(same b b)"]
    assert validate_plan(d, p, result.plan or []).valid


def test_too_many_ground_actions_is_a_clear_error() -> None:
    d = parse_domain(ROOMS)
    p = parse_problem(rooms_problem("(visited r3)"), d)
    assert plan(d, p, max_actions=3).solved  # exactly 3 ground actions
    with pytest.raises(TaskTooLargeError, match="task too large: more than 2 ground actions"):
        plan(d, p, max_actions=2)


def test_grounding_checks_the_deadline_inside_one_join() -> None:
    # one schema, one join over 60 x 60 x 60 bindings: the deadline must stop it inside
    objs = " ".join(f"o{i}" for i in range(60))
    domain = """(define (domain big) (:predicates (p ?x) (q ?x) (r ?x) (g ?x ?y ?z))
      (:action make :parameters (?x ?y ?z) :precondition (and (p ?x) (q ?y) (r ?z))
        :effect (g ?x ?y ?z)))"""
    init = " ".join(f"(p o{i}) (q o{i}) (r o{i})" for i in range(60))
    problem = (f"(define (problem b) (:domain big) (:objects {objs}) (:init {init})"
               " (:goal (g o1 o2 o3)))")
    d = parse_domain(domain)
    p = parse_problem(problem, d)
    checks: list[int] = []

    def check() -> None:
        checks.append(1)
        if len(checks) == 3:
            raise TimeoutError

    from tamp_mj.task.grounding import ground

    with pytest.raises(TimeoutError):
        ground(d, p, check)
    assert len(checks) == 3  # called while the one join ran, not only between facts


def test_negative_goal_on_a_static_fact_is_unsolvable() -> None:
    result = solve(ROOMS, rooms_problem("(and (visited r2) (not (door r1 r2)))"))
    assert result.status is PlanStatus.UNSOLVABLE
    assert "(not-door r1 r2)" in result.reason


def test_shorten_cuts_loops_and_useless_steps() -> None:
    d = parse_domain(ROOMS)
    p = parse_problem(rooms_problem("(visited r3)", "(door r1 r2) (door r2 r1) (door r2 r3)"
                                    " (door r1 r3)"), d)
    task = ground_task(d, p)
    op = {str(a): i for i, a in enumerate(task.actions)}
    detour = [op["(go r1 r2)"], op["(go r2 r1)"], op["(go r1 r2)"], op["(go r2 r3)"]]
    assert [str(task.actions[o]) for o in shorten(task, detour)] == ["(go r1 r2)", "(go r2 r3)"]
    # no loop, but the first step is useless once the direct door is used
    assert shorten(task, [op["(go r1 r2)"], op["(go r2 r1)"], op["(go r1 r3)"]]) == [
        op["(go r1 r3)"]]


def test_time_limit_in_search_reports_the_search_time(monkeypatch: pytest.MonkeyPatch) -> None:
    import time

    from tamp_mj.task import planner
    from tamp_mj.task.search import TimeLimitReached

    def slow_ehc(task: object, evaluate: object, deadline: object, stats: SearchStats,
                 *rest: object) -> None:
        stats.evaluated = 7
        time.sleep(0.05)
        raise TimeLimitReached("time limit reached")

    monkeypatch.setattr(planner, "enforced_hill_climbing", slow_ehc)
    result = solve(ROOMS, rooms_problem("(visited r3)"), time_limit=10.0)
    assert result.status is PlanStatus.TIME_LIMIT
    assert result.stats.search_time >= 0.05  # the bug was 0.000 s on this exit
    assert result.stats.evaluated == 7 and result.stats.search == "ehc"


def test_compiled_search_counts_stay_right_at_a_time_limit() -> None:
    from tamp_mj.task import search_kernel
    from tamp_mj.task.heuristics import HffFamily
    from tamp_mj.task.search import TimeLimitReached

    class AfterChecks(Deadline):
        """Expires at the ``n``-th check."""

        def __init__(self, n: int) -> None:
            super().__init__(None)
            self.left = n

        def check(self) -> None:
            self.left -= 1
            if not self.left:
                raise TimeLimitReached("time limit reached")

    task = ring_task(60, "(and (visited r20) (visited r40) (visited r59))")
    packed = HffFamily(task, "numba").packed()
    for name in ("lazy_greedy_steps", "best_first_steps"):
        stats = SearchStats()
        with pytest.raises(TimeLimitReached):
            run(getattr(search_kernel, name)(task, packed, AfterChecks(4), stats, block=2))
        assert stats.evaluated == 1 + 3 * 2  # the initial state, then three blocks
        assert stats.expanded >= 1 and stats.generated == stats.evaluated - 1


#: the four-operator blocks world of the repository's PDDL test data
BLOCKS = (Path(__file__).resolve().parent / "data" / "pddl" / "blocks_untyped"
          / "domain.pddl").read_text()
TOWER = """(define (problem tower) (:domain blocks-untyped) (:objects a b c d)
  (:init (clear a) (clear b) (clear c) (clear d) (ontable a) (ontable b) (ontable c)
         (ontable d) (handempty))
  (:goal (and (on a b) (on b c) (on c d))))"""


def test_goal_agenda_builds_the_tower_from_the_bottom() -> None:
    from tamp_mj.task.agenda import goal_agenda

    d = parse_domain(BLOCKS)
    task = ground_task(d, parse_problem(TOWER, d))
    agenda = goal_agenda(task)
    assert [{task.facts[g] for g in goals} for goals in agenda] == [
        {("on", "c", "d")}, {("on", "c", "d"), ("on", "b", "c")},
        {("on", "c", "d"), ("on", "b", "c"), ("on", "a", "b")}]
    assert agenda[-1] == task.goal
    result = solve(BLOCKS, TOWER)
    assert result.stats.search == "ehc"
    assert [str(a) for a in result.plan or []] == [
        "(pick-up c)", "(stack c d)", "(pick-up b)", "(stack b c)", "(pick-up a)",
        "(stack a b)"]

"""Grounding, h_FF, helpful actions, EHC and its best-first fallback, planner outcomes."""

from __future__ import annotations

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
from tamp_mj.task.heuristics import INF, make_hff
from tamp_mj.task.search import shorten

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
    h, helpful, applicable = evaluate(task.init)
    assert h == 2  # go r1 r2, go r2 r3
    assert [str(task.actions[o]) for o in applicable] == ["(go r1 r2)"]
    assert [str(task.actions[o]) for o in helpful] == ["(go r1 r2)"]
    go12 = [str(a) for a in task.actions].index("(go r1 r2)")
    s1 = task.apply(task.init, go12)
    assert evaluate(s1)[0] == 1


def test_hff_counts_a_shared_achiever_once() -> None:
    d = parse_domain(TRAP)
    p = parse_problem(TRAP_PROBLEM, d)
    task = ground_task(d, p)
    evaluate = make_hff(task)
    h, helpful, applicable = evaluate(task.init)
    assert h == 2
    assert sorted(str(task.actions[o]) for o in helpful) == ["(a)", "(b)"]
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
    h, helpful, applicable = make_hff(task)(task.init)
    assert h == 3
    assert [str(task.actions[o]) for o in applicable] == ["(a)", "(b)"]
    assert [str(task.actions[o]) for o in helpful] == ["(b)", "(a)"]


def test_ehc_dead_end_falls_back_to_best_first() -> None:
    result = solve(TRAP, TRAP_PROBLEM)
    assert result.status is PlanStatus.SOLVED
    assert [str(a) for a in result.plan or []] == ["(d)", "(e)"]
    assert result.stats.search == "ehc+best-first"


def test_ehc_alone_when_it_succeeds() -> None:
    result = solve(ROOMS, rooms_problem("(and (visited r2) (visited r3))"))
    assert result.stats.search == "ehc"
    assert [str(a) for a in result.plan or []] == ["(go r1 r2)", "(go r2 r3)"]


def test_unsolvable_after_exhausting_the_search() -> None:
    without_d = "\n".join(line for line in TRAP.splitlines() if "action d " not in line)
    result = solve(without_d, TRAP_PROBLEM)
    assert result.status is PlanStatus.UNSOLVABLE
    assert "exhausted" in result.reason
    assert result.stats.search == "ehc+best-first"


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
    assert len(solve(ROOMS, problem).plan or []) == 8


def test_validator_reports_the_failing_step() -> None:
    d = parse_domain(ROOMS)
    p = parse_problem(rooms_problem("(visited r3)"), d)
    bad = validate_plan(d, p, [GroundAction("go", ("r2", "r3"))])
    assert not bad.valid and bad.failed_step == 0 and "(at ?a)" in bad.message
    short = validate_plan(d, p, [GroundAction("go", ("r1", "r2"))])
    assert not short.valid and "goal (visited r3)" in short.message


def test_numpy_explorer_matches_the_python_one() -> None:
    rooms = [f"r{i}" for i in range(12)]
    doors = " ".join(f"(door {a} {b}) (door {b} {a})"
                     for a, b in zip(rooms, rooms[1:] + rooms[:1], strict=True))
    d = parse_domain(ROOMS)
    p = parse_problem(f"(define (problem p) (:domain rooms) (:objects {' '.join(rooms)} - room)"
                      f" (:init (at r0) {doors}) (:goal (and (visited r5) (visited r9)"
                      " (visited r0))))", d)
    task = ground_task(d, p)
    py, vec = make_hff(task, use_numpy=False), make_hff(task, use_numpy=True)
    # relaxed: 5 steps r0 -> r5, 3 steps r0 -> r9 the other way, 1 step back into r0
    assert py(task.init)[0] == 9
    state = task.init
    for step in range(8):
        expected = py(state)
        assert vec(state) == expected
        state = task.apply(state, expected[2][step % len(expected[2])])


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

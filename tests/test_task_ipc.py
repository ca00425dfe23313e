"""Sweep over the small IPC problems in ../shared/pddl (skipped when absent)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp_mj.task import PlanStatus, parse_domain, parse_problem, plan, validate_plan

PDDL = Path(__file__).resolve().parents[2] / "shared" / "pddl"
DOMAINS = ["blocks", "depots", "driverlog", "freecell", "gripper", "logistics", "miconic",
           "rovers", "satellite", "zenotravel"]
EXTRA = [("blocks", 10), ("gripper", 5), ("logistics", 40), ("miconic", 51), ("rovers", 10),
         ("satellite", 10), ("zenotravel", 10), ("driverlog", 9)]
CASES = [(d, 1) for d in DOMAINS] + EXTRA


@pytest.mark.skipif(not PDDL.is_dir(), reason="shared/pddl absent")
@pytest.mark.parametrize(("domain", "instance"), CASES)
def test_ipc_problem_is_solved_with_a_valid_plan(domain: str, instance: int) -> None:
    d = parse_domain(PDDL / domain / "domain.pddl")
    p = parse_problem(PDDL / domain / f"instance-{instance}.pddl", d)
    result = plan(d, p, time_limit=30)
    assert result.status is PlanStatus.SOLVED, result.reason
    check = validate_plan(d, p, result.plan or [])
    assert check.valid, check.message

"""`tamp-mj plan` as a process: output format, exit codes 0/1/2, plan file handling."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

DATA = Path(__file__).resolve().parent / "data" / "pddl"
DOMAIN = DATA / "paper_domain.pddl"
PROBLEM = DATA / "paper_problem.pddl"
PLAN = ("(move Rob room1 room2)\n(pick Rob objA room2)\n(move Rob room2 room1)\n"
        "(place Rob objA room1)\n")


def tamp_plan(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "tamp_mj", "plan", *map(str, args)],
                          capture_output=True, text=True, timeout=60)


def test_plan_found_exit_0_with_timings_and_warning() -> None:
    proc = tamp_plan(DOMAIN, PROBLEM, "--time-limit", "10")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(PLAN)
    for label in ("; parse:", "; ground:", "; search:"):
        assert label in proc.stdout
    assert re.search(r"^; expanded: \d+, evaluated: \d+$", proc.stdout, re.MULTILINE)
    assert "warning:" in proc.stderr and "inferred types" in proc.stderr


def test_no_plan_exit_1(tmp_path: Path) -> None:
    problem = tmp_path / "p.pddl"
    problem.write_text(PROBLEM.read_text().replace("(in objA room2)", ""))
    proc = tamp_plan(DOMAIN, problem)
    assert proc.returncode == 1
    assert "; status: unsolvable" in proc.stdout
    assert "(in obja room1)" in proc.stdout


def test_bad_input_exit_2_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.pddl"
    bad.write_text(PROBLEM.read_text().replace("(at Rob room1)", "(at Rob room9)"))
    proc = tamp_plan(DOMAIN, bad)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert f"{bad}:1:" in proc.stderr and "undeclared object 'room9'" in proc.stderr
    missing = tamp_plan(DOMAIN, tmp_path / "nope.pddl")
    assert missing.returncode == 2 and "cannot read PDDL file" in missing.stderr


def test_plan_file_is_written_and_not_overwritten(tmp_path: Path) -> None:
    out = tmp_path / "plan.txt"
    assert tamp_plan(DOMAIN, PROBLEM, "-o", out).returncode == 0
    assert out.read_text() == PLAN
    out.write_text("mine")
    proc = tamp_plan(DOMAIN, PROBLEM, "-o", out)
    assert proc.returncode == 2 and "--force" in proc.stderr
    assert out.read_text() == "mine"
    assert tamp_plan(DOMAIN, PROBLEM, "-o", out, "--force").returncode == 0
    assert out.read_text() == PLAN


def test_plan_command_does_not_import_heavy_modules() -> None:
    code = (f"import sys; from tamp_mj.cli import main; main(['plan', {str(DOMAIN)!r}, "
            f"{str(PROBLEM)!r}]); print(sorted(m for m in ('mujoco', 'ompl', 'numpy') "
            "if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.stdout.strip().endswith("[]"), proc.stdout + proc.stderr


def test_time_limit_must_be_finite_and_positive() -> None:
    for bad in ("nan", "inf", "-1", "0", "soon"):
        proc = tamp_plan(DOMAIN, PROBLEM, "--time-limit", bad)
        assert proc.returncode == 2, bad
        assert len(proc.stderr.strip().splitlines()) == 1 and "--time-limit" in proc.stderr


def test_plan_ends_the_process_after_its_output_but_not_under_a_profiler() -> None:
    """``tamp-mj plan`` skips the interpreter's teardown (the tests above read its whole
    output and exit codes that way), except where something waits for the exit: a
    profiler's report comes after the plan, and main() called in-process returns."""
    proc = subprocess.run([sys.executable, "-m", "cProfile", "-m", "tamp_mj", "plan",
                           str(DOMAIN), str(PROBLEM)], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(PLAN) and "function calls" in proc.stdout
    code = (f"from tamp_mj.cli import main; print(main(['plan', {str(DOMAIN)!r}, "
            f"{str(PROBLEM)!r}]), 'returned')")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.stdout.endswith("0 returned\n"), proc.stdout + proc.stderr

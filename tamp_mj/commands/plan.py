"""`tamp-mj plan DOMAIN PROBLEM`: solve a PDDL task with the FF planner, print the plan.

Exit codes: 0 plan found, 1 no plan (unsolvable, time or memory limit), 2 bad input.
The planner is imported inside :func:`run` so that building the CLI stays cheap.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tamp_mj.commands.arguments import seconds


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain", type=Path, help="PDDL domain file")
    parser.add_argument("problem", type=Path, help="PDDL problem file")
    parser.add_argument("--time-limit", type=seconds, default=None, metavar="S",
                        help="give up after S seconds (grounding + search)")
    parser.add_argument("-o", "--output", type=Path, default=None, metavar="PLANFILE",
                        help="also write the plan (IPC format) to PLANFILE")
    parser.add_argument("--force", action="store_true", help="overwrite an existing PLANFILE")


def run(args: argparse.Namespace) -> int:
    import time

    from tamp_mj.outputs import Staging, check_file
    from tamp_mj.task import parse_domain, parse_problem, plan

    if args.output is not None:  # refused now, not after the search
        check_file(args.output, force=args.force, suffixes=None, what="-o")
    t0 = time.perf_counter()
    domain = parse_domain(args.domain, warn=False)
    problem = parse_problem(args.problem, domain, warn=False)
    for line in domain.warnings + problem.warnings:
        print(f"warning: {line}", file=sys.stderr)
    parse_time = time.perf_counter() - t0
    result = plan(domain, problem, time_limit=args.time_limit)
    s = result.stats
    if result.plan is not None:
        text = "".join(f"{step}\n" for step in result.plan)
        print(text, end="")  # not sys.stdout.write: None when started without stdout
        if args.output is not None:
            with Staging(files=(args.output,)) as staged:
                staged.file(args.output).write_text(text, encoding="utf-8")
                staged.commit()
    print(f"; status: {result.status.value} ({result.reason})")
    print(f"; parse: {parse_time:.3f} s")
    print(f"; ground: {s.ground_time:.3f} s ({s.facts} facts, {s.actions} actions)")
    print(f"; search: {s.search_time:.3f} s ({s.search})")
    print(f"; expanded: {s.expanded}, evaluated: {s.evaluated}")
    return 0 if result.solved else 1

"""`tamp-mj check CONFIG`: validate a TAMP configuration against its PDDL files and scene.

Prints every problem, one per line (``file:line: <element>: message``). Exit 0 when the
configuration is valid, 2 when it is not.
"""

from __future__ import annotations

import argparse
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", help="TAMP configuration XML")


def run(args: argparse.Namespace) -> int:
    from tamp_mj.config import check_config, parse_config

    config = parse_config(args.config)
    problems = check_config(config)
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        print(f"{config.path}: {len(problems)} problem(s)", file=sys.stderr)
        return 2
    print(f"{config.path}: valid ({config.dialect} dialect, {config.orientation} poses, "
          f"{len(config.actions)} actions)")
    return 0

"""`tamp-mj simulate` (filled in by its issue)."""

from __future__ import annotations

import argparse

from tamp_mj.errors import TampError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("inputs", nargs="*")


def run(args: argparse.Namespace) -> int:
    raise TampError("'simulate' is not implemented yet")

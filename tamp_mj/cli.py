"""The ``tamp-mj`` command line: one subcommand per stage, errors as one line.

Each subcommand lives in :mod:`tamp_mj.commands` and is imported only when it runs, so
``tamp-mj plan`` never pays for importing MuJoCo or OMPL (whole-process planning time
is one of our benchmarks).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from tamp_mj import __version__
from tamp_mj.errors import TampError

#: subcommand -> (module under tamp_mj.commands, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "plan": ("plan", "solve a PDDL domain + problem with the FF task planner"),
    "check": ("check", "validate a TAMP configuration against its PDDL files and scene"),
    "show": ("show", "show a TAMP configuration: regions, objects and a picture (no planning)"),
    "solve": ("solve", "solve a TAMP configuration (task + motion), optionally simulate it"),
    "simulate": ("simulate", "replay a task file under MuJoCo dynamics and check it"),
    "batch": ("batch", "run a campaign: instances x seeds x planners on every core or Ray"),
    "new": ("new", "write a short-form configuration and PDDL problem to start from"),
}


class _Parser(argparse.ArgumentParser):
    """argparse that exits with code 2 and one line (no usage dump) on bad arguments."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="tamp-mj", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"tamp-mj {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (module_name, help_text) in COMMANDS.items():
        module = importlib.import_module(f"tamp_mj.commands.{module_name}")
        cmd = sub.add_parser(name, help=help_text, description=help_text)
        cmd.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                         help=argparse.SUPPRESS)
        module.add_arguments(cmd)
        cmd.set_defaults(_run=module.run)
    return parser


#: subcommands whose process ends at once after its output (:func:`_exit_now`)
EXIT_AT_ONCE = frozenset({"plan"})


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``): its exit code.  From the
    real command line (``argv`` None), a ``plan`` ends the process itself."""
    parser = build_parser()
    args = parser.parse_args(argv)
    code = _run(args)
    if argv is None and args.command in EXIT_AT_ONCE:
        _exit_now(code)
    return code


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args._run(args))
    except TampError as exc:
        if args.debug:
            raise
        print(f"tamp-mj {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"tamp-mj {args.command}: interrupted", file=sys.stderr)
        return 130


def _exit_now(code: int) -> None:
    """End the process with ``code`` after flushing its output, without the interpreter's
    teardown: 7-10 ms of a plan's wall time, 33-43 ms once Numba is loaded (Childsnack-5;
    whole-process planning time is a benchmark).  Skipped with it are the exit handlers,
    which in a ``plan`` only release memory (Numba's and llvmlite's: Numba writes its
    cache when it compiles) and flush ``logging`` (no handlers of ours); the plan file is
    closed before.  The usual exit is kept where a profiler, tracer or coverage waits for
    it, and where the output cannot be flushed (a closed pipe: the usual exit reports it)."""
    if sys.getprofile() is not None or sys.gettrace() is not None or "coverage" in sys.modules:
        return
    try:
        for stream in (sys.stdout, sys.stderr):
            if stream is not None:  # None: started without it
                stream.flush()
    except (OSError, ValueError):
        return
    os._exit(code)


if __name__ == "__main__":
    sys.exit(main())

"""``artiplan`` entry point: an explicit table of subcommands, one module each.

Each subcommand module exposes ``add_parser(subparsers)``, which registers its options and
sets ``func`` to a ``run(args) -> int``. Heavy imports stay inside ``run`` so that
``artiplan --help`` stays fast and optional extras stay optional.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
import time
from collections.abc import Sequence
from typing import NoReturn

from artiplan import __version__
from artiplan.errors import ArtiplanError
from artiplan.pddl.sexpr import RECURSION_LIMIT

#: Subcommand name -> module. Explicit, so nothing is discovered by scanning.
COMMANDS: dict[str, str] = {
    "bench": "artiplan.cli.bench",
    "demo": "artiplan.cli.demo",
    "draw": "artiplan.cli.draw",
    "fuzz": "artiplan.cli.fuzz",
    "generate": "artiplan.cli.generate",
    "kb": "artiplan.cli.kb",
    "planners": "artiplan.cli.planners",
    "ros": "artiplan.cli.ros",
    "run": "artiplan.cli.run",
    "solve": "artiplan.cli.solve",
    "validate": "artiplan.cli.validate",
}


class _Parser(argparse.ArgumentParser):
    """A parser whose usage errors are one line (a bad value names its allowed range), not
    argparse's usage block; sub-command parsers are of this class too."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The full argument parser, with every subcommand registered (or only ``only``: a
    command line that names its subcommand needs no other module imported)."""
    parser = _Parser(
        prog="artiplan",
        description="Plan robot manipulation of articulated objects with PDDL planners.",
    )
    parser.add_argument("--version", action="version", version=f"artiplan {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module_name in COMMANDS.items():
        if only is None or name == only:
            importlib.import_module(module_name).add_parser(subparsers)
    return parser


class Terminated(BaseException):
    """SIGTERM, raised where the program is, so that every ``finally`` and every staged
    output's clean-up runs as it does for Ctrl-C (no ``.stage.*`` directory is left)."""


def _terminate(signum: int, frame: object) -> None:
    del signum, frame
    raise Terminated


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code (docs/reference/exit-codes.md)."""
    given = list(sys.argv[1:] if argv is None else argv)
    # Where the command's CPU time starts: at the process's start when the command is the
    # process (the interpreter's start and imports count, as RLIMIT_CPU counts them for an
    # external planner), at this call when a Python program calls it (its own CPU is not
    # the command's: a test worker or notebook that has used a minute would otherwise
    # leave a one-minute --timeout nothing).
    cpu_started = 0.0 if argv is None else time.process_time()
    # Formula passes walk trees recursively, a few frames per level: lists may nest
    # MAX_DEPTH deep, which needs more than Python's default of 1000 frames.
    sys.setrecursionlimit(max(sys.getrecursionlimit(), RECURSION_LIMIT))
    # Every run of a subcommand would otherwise import every subcommand's module (bench
    # suites, formulations, robot backends) just to build its parser.
    parser = build_parser(given[0] if given and given[0] in COMMANDS else None)
    args = parser.parse_args(given)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    args.cpu_started = cpu_started
    if threading.current_thread() is not threading.main_thread():
        return _run(args)  # only the main thread may set signal handlers
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        code = _run(args)
    finally:
        signal.signal(signal.SIGTERM, previous)
    if argv is None and getattr(args, "end_without_teardown", False):
        _end_process(code)
    return code


def _end_process(code: int) -> NoReturn:
    """End a ROS command's process once its work is done and its nodes, middleware and
    children are shut down: the middleware's own destructors at interpreter exit can
    crash (SIGSEGV: ``ros up`` ended -11 after a clean SIGTERM in one of several CI runs;
    ros2/rmw_fastrtps#761, whose workaround this is), which would turn a clean stop's
    exit 0 into a crash. Only when the command is the process (``main()`` from the
    console script), never when a Python program calls :func:`main`."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _run(args: argparse.Namespace) -> int:
    """Run the chosen subcommand and map what it raises to one line and an exit code."""
    try:
        code: int = args.func(args)
    except ArtiplanError as exc:
        print(f"artiplan: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("artiplan: interrupted", file=sys.stderr)
        return 130
    except Terminated:
        print("artiplan: terminated", file=sys.stderr)
        return 143
    except MemoryError:
        # Exit 5 is the memory limit's code everywhere (docs/reference/solving.md); nothing was
        # written, as every output is staged or atomic.
        print("artiplan: error: out of memory (--memory or the machine's limit)",
              file=sys.stderr)
        return 5
    except BrokenPipeError:
        return 141
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"artiplan: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except Exception as exc:
        if os.environ.get("ARTIPLAN_DEBUG"):
            raise
        print(
            f"artiplan: internal error: {type(exc).__name__}: {exc} "
            "(set ARTIPLAN_DEBUG=1 for a traceback)",
            file=sys.stderr,
        )
        return 70
    return code


if __name__ == "__main__":
    sys.exit(main())

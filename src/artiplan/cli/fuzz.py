"""``artiplan fuzz``: mutate a seed corpus, run the real ``validate`` and ``solve`` on every
case, report the failures (docs/how-to/fuzz.md).

Exit codes: 0 no case failed, 1 some case failed (listed on stdout, and with their files
under ``-o DIR/failures/``), 2 bad input.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path
from typing import Any

from artiplan.cli.values import MEGABYTES, SECONDS, argtype


def add_parser(subparsers: Any) -> None:
    """Register ``fuzz``."""
    from artiplan import values

    parser = subparsers.add_parser(
        "fuzz", help="fuzz validate and solve with mutated tasks (needs the dev extra)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", type=argtype(values.count), default=200,
                        help="cases to run (default 200)")
    parser.add_argument("--seed", type=argtype(values.whole), default=0,
                        help="hypothesis seed: the same seed gives the same cases (default 0)")
    parser.add_argument("--jobs", type=argtype(values.jobs), default=2,
                        help="cases run at once (default 2)")
    parser.add_argument("--timeout", type=SECONDS, default=10.0,
                        help="solve --timeout (CPU seconds) of each case (default 10)")
    parser.add_argument("--memory", type=MEGABYTES, default=2000,
                        help="address-space cap of every process, MB (default 2000)")
    parser.add_argument("--budget", type=SECONDS, metavar="S",
                        help="start no case after S seconds of wall time (default: no limit)")
    parser.add_argument("--corpus", type=Path, action="append", default=[], metavar="DIR",
                        help="a directory of NAME/domain.pddl tasks to add (repeatable)")
    parser.add_argument("--teriyaki", type=Path, metavar="DIR",
                        help="the authors' data set, to add its gripper problems")
    parser.add_argument("-o", "--output", type=Path, metavar="DIR",
                        help="write summary.md and failures/NNNNN/ here")
    parser.set_defaults(func=run)


def _hypothesis_home(directory: str) -> None:
    try:
        from hypothesis.configuration import set_hypothesis_home_dir
    except ImportError:
        return  # draw_cases says that hypothesis is missing
    set_hypothesis_home_dir(directory)


def run(args: argparse.Namespace) -> int:
    """Run the cases; print the summary."""
    from artiplan.errors import InputError
    from artiplan.fileio import write_output
    from artiplan.fuzz.corpus import load_corpus
    from artiplan.fuzz.oracle import Limits
    from artiplan.fuzz.runner import FuzzConfig, run_fuzz

    for directory in [*args.corpus, *([args.teriyaki] if args.teriyaki else [])]:
        if not directory.is_dir():
            raise InputError("not a directory", file=str(directory))
    if args.output is not None:
        args.output.mkdir(parents=True, exist_ok=True)
    corpus = load_corpus(args.corpus, args.teriyaki)
    config = FuzzConfig(args.cases, args.seed, args.jobs,
                        Limits(args.timeout, args.memory), args.output, args.budget)
    with tempfile.TemporaryDirectory(prefix="artiplan-hypothesis-") as home:
        _hypothesis_home(home)  # its caches go there, not into the caller's directory
        report = run_fuzz(config, corpus, sys.stderr)
    summary = report.summary()
    if args.output is not None:
        write_output(args.output / "summary.md", summary)
    sys.stdout.write(summary)
    return 1 if report.failures else 0

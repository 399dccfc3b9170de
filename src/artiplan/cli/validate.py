"""``artiplan validate DOMAIN PROBLEM PLAN [--json]``: check a plan with VAL's semantics.

Exit codes: 0 the plan is valid, 1 the plan is invalid, 2 bad input (missing file,
malformed PDDL or plan file: one ``file:line: cause`` line on stderr).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register ``validate``."""
    parser = subparsers.add_parser(
        "validate",
        help="validate a plan against a domain and problem (exit 0 valid, 1 invalid, 2 bad input)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("domain", help="PDDL domain file")
    parser.add_argument("problem", help="PDDL problem file")
    parser.add_argument("plan", help="plan file (IPC format; timestamps and comments allowed)")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Validate and print the report; errors propagate to the CLI's one-line handler."""
    from artiplan.validate import validate_files

    report = validate_files(args.domain, args.problem, args.plan)
    if args.json:
        sys.stdout.write(json.dumps(report.to_dict(), indent=2) + "\n")
    else:
        sys.stdout.write(report.to_text())
    return 0 if report.valid else 1

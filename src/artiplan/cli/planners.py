"""``artiplan planners [--json]``: list every planner, whether it is usable here, and why not.

Exit code 0 always (an unusable planner is information, not an error).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register ``planners``."""
    parser = subparsers.add_parser(
        "planners",
        help="list the planners and whether each is usable on this machine",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--json", action="store_true", help="print a JSON object instead")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print one line per registered planner: name, usable or not, reason."""
    from artiplan.engines.availability import all_availability

    table = all_availability()
    if args.json:
        data = {
            name: {"usable": item.usable, "reason": item.reason} for name, item in table.items()
        }
        sys.stdout.write(json.dumps(data, indent=2) + "\n")
        return 0
    width = max((len(name) for name in table), default=7)
    sys.stdout.write(f"{'planner':<{width}}  usable  why\n")
    for name, item in table.items():
        mark = "yes" if item.usable else "no"
        sys.stdout.write(f"{name:<{width}}  {mark:<6}  {item.reason}\n")
    return 0

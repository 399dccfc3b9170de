"""``artiplan bench NAME …``: one subcommand per benchmark, from an explicit table.

Each benchmark module exposes ``add_arguments(parser)`` and ``run(args) -> int``.
"""

from __future__ import annotations

import importlib
from typing import Any

#: Benchmark name -> (module, one-line help). Add one line per benchmark.
BENCHMARKS: dict[str, tuple[str, str]] = {
    "paper": ("artiplan.bench.paper", "the paper's experiments E1-E4: results, report, figures"),
    "cap": ("artiplan.bench.cap", "the 3..14 links x 2..36 orientations capability grid"),
    "teriyaki": ("artiplan.bench.teriyaki", "our planners on the authors' data set, vs Probe"),
    "exact": (
        "artiplan.bench.exact",
        "the exact solver's DP at up to 5000 joints, vs plain Python",
    ),
    "validator": ("artiplan.bench.validator", "our validator vs VAL, our parser vs pddl"),
    "planner": ("artiplan.bench.planner", "builtin planner vs FD lama-first: grids, grounding"),
    "planners": ("artiplan.bench.planner_ratios", "every usable planner, ratios to one, same run"),
}


def add_parser(subparsers: Any) -> None:
    """Register ``bench`` and its benchmarks."""
    parser = subparsers.add_parser("bench", help="run a benchmark and report ratios")
    benches = parser.add_subparsers(dest="benchmark", metavar="BENCHMARK", required=True)
    for name, (module_name, help_text) in BENCHMARKS.items():
        sub = benches.add_parser(name, help=help_text)
        module = importlib.import_module(module_name)
        module.add_arguments(sub)
        sub.set_defaults(func=module.run)

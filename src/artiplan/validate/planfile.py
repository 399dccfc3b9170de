"""Plan files as planners write them: IPC ``(action args)`` lines, with what planners add.

Tolerated, because real planners write it: ``;`` comments (FD's ``; cost = …``, LPG's
header), blank lines, a timestamp ``0.001:``/``0.00100:``/``0:`` (LPG, Probe, the LLM
plans, temporal planners), a duration ``[1]``/``[1.000]`` (LPG), any letter case
(Probe writes upper case). Anything else on a line is a PlanFileError naming the line:
a plan is a sequence of steps, and a line we cannot read must not be skipped silently.
Steps are taken in file order; equal timestamps (LPG writes ``0:`` for every step of a
parallel plan) do not reorder them.
"""

from __future__ import annotations

import re
from pathlib import Path

from artiplan.errors import PlanFileError
from artiplan.fileio import read_text
from artiplan.plan import Plan, PlanStep

_NUMBER = r"\d+(?:\.\d*)?|\.\d+"
_STEP = re.compile(
    rf"(?:(?P<time>{_NUMBER})\s*:\s*)?"
    r"\(\s*(?P<body>[^()]*?)\s*\)"
    rf"\s*(?:\[\s*(?P<duration>{_NUMBER})\s*\])?\s*$"
)


def _cause(line: str) -> str:
    if "(" not in line:
        return f"expected '(action args ...)' but found {line.strip()[:40]!r}"
    if line.count("(") != line.count(")"):
        return "unbalanced parentheses: expected one '(action args ...)' per line"
    if line.count("(") > 1:
        return "expected one flat '(action args ...)' per line (no nested parentheses)"
    if line.strip().startswith("("):
        return "unexpected text after ')': only a duration '[1]' or a ';' comment may follow"
    return "unexpected text before '(': only a timestamp such as '0.001:' may come first"


def parse_plan(text: str, source: str = "<string>") -> Plan:
    """Parse a sequential plan; PlanFileError with the line number on a malformed line."""
    steps: list[PlanStep] = []
    for number, raw in enumerate(text.splitlines(), 1):
        cut = raw.find(";")
        line = (raw if cut < 0 else raw[:cut]).strip().lower()
        if not line:
            continue
        match = _STEP.match(line)
        if match is None:
            raise PlanFileError(_cause(line), file=source, line=number)
        words = match.group("body").split()
        if not words:
            raise PlanFileError(
                "empty step '()': expected an action name", file=source, line=number
            )
        # A word is any symbol the PDDL reader takes as a name (``λ1``, ``1x``), so that
        # every plan ``solve`` prints reads back; one the task does not declare is the
        # validator's "unknown object" at its step.
        steps.append(PlanStep(words[0], tuple(words[1:]), number))
    return Plan(tuple(steps))


def load_plan(path: str | Path) -> Plan:
    """Read and parse a plan file."""
    text = read_text(path, "plan file", PlanFileError)
    return parse_plan(text, str(path))

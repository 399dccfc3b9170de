"""Shared by the VAL agreement tests: run VAL and our validator on one plan, plan with FD.

VAL's verdict is "valid" only when it prints ``Plan valid``; every other outcome counts as
a rejection (see ``test_validator_agrees_with_val.py``). For a valid plan VAL's "Final
value" (total-cost under a metric, else the plan length) must equal our report's cost.
"""

from __future__ import annotations

import random
import re
import subprocess
import sys
from pathlib import Path

from artiplan import binaries
from artiplan.errors import PlanFileError
from artiplan.plan import Plan, PlanStep
from artiplan.validate import validate_files
from artiplan.validate.planfile import load_plan
from artiplan.validate.report import ValidationReport
from artiplan.validate.val import Verdict, run_val

_FINAL_VALUE = re.compile(r"Final value: (\S+)")


def ours_accepts(domain: Path, problem: Path, plan: Path) -> tuple[bool, str]:
    report = our_report(domain, problem, plan)
    if report is None:
        return False, "plan file rejected"
    return report.valid, report.to_text()


def our_report(domain: Path, problem: Path, plan: Path) -> ValidationReport | None:
    """Our report, or None when the plan file itself is malformed (a rejection)."""
    try:
        return validate_files(domain, problem, plan)
    except PlanFileError:
        return None


def assert_agree(domain: Path, problem: Path, plan: Path) -> bool:
    """Run both validators; fail with both outputs on disagreement; return the verdict.

    On a valid plan VAL's final value must be our cost.
    """
    val = run_val(domain, problem, plan)
    report = our_report(domain, problem, plan)
    ours = report is not None and report.valid
    text = report.to_text() if report is not None else "plan file rejected"
    assert (val.verdict is Verdict.VALID) == ours, (
        f"{plan}: VAL says {val.verdict.value}, we say {'valid' if ours else 'invalid'}\n"
        f"--- ours:\n{text}--- VAL (tail):\n{val.output[-1500:]}"
    )
    if ours and report is not None:
        found = _FINAL_VALUE.search(val.output)
        assert found is not None, val.output[-1500:]
        assert float(found.group(1)) == report.cost, (plan, found.group(1), report.cost)
    return ours


def fd_plan(domain: Path, problem: Path, workdir: Path) -> Plan:
    driver = binaries.fast_downward_driver()
    assert driver is not None, "up-fast-downward is installed by the setup"
    subprocess.run(
        [sys.executable, str(driver), "--alias", "lama-first", str(domain), str(problem)],
        cwd=workdir,
        capture_output=True,
        timeout=120,
        check=True,
    )
    return load_plan(workdir / "sas_plan")


def mutations(plan: Plan, objects: list[str], rng: random.Random) -> dict[str, Plan]:
    steps = list(plan.steps)
    result: dict[str, Plan] = {}
    if steps:
        k = rng.randrange(len(steps))
        result["dropped"] = Plan(tuple(steps[:k] + steps[k + 1 :]))
    if len(steps) >= 2:
        i = rng.randrange(len(steps) - 1)
        swapped = steps[:]
        swapped[i], swapped[i + 1] = swapped[i + 1], swapped[i]
        result["swapped"] = Plan(tuple(swapped))
    if steps:
        k = rng.randrange(len(steps))
        step = steps[k]
        if step.args:
            a = rng.randrange(len(step.args))
            others = [o for o in objects if o != step.args[a]]
            same_kind = [o for o in others if o[0] == step.args[a][0]] or others
            args = list(step.args)
            args[a] = rng.choice(same_kind)
            changed = steps[:]
            changed[k] = PlanStep(step.action, tuple(args))
            result["argument"] = Plan(tuple(changed))
    return result



"""RHW landmarks against Fast Downward's ``lm_rhw`` on the fixtures: the same fact landmarks.

Fast Downward's landmarks are values of its SAS+ variables; a ``NegatedAtom`` value (a fact
being false) has no counterpart among the ground task's facts, so only its landmarks made
of ``Atom`` values are compared, by name. Its translator removes facts that never change;
the fixtures here have none that are landmarks.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from artiplan.binaries import fast_downward_driver
from artiplan.grounding.ground import ground
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.search.landmarks.reasonable import lama_landmarks

FIXTURES = Path(__file__).parents[1] / "fixtures" / "pddl"
DRIVER = fast_downward_driver()
LABEL = re.compile(r'lm\d+ \[label="([^"]*)"')
Landmarks = set[frozenset[tuple[str, ...]]]

pytestmark = pytest.mark.skipif(DRIVER is None, reason="Fast Downward (up-fast-downward) absent")


def _atom(text: str) -> tuple[str, ...]:
    """``Atom at(truck1, depot0)`` -> ``("at", "truck1", "depot0")``."""
    predicate, _, args = text.removeprefix("Atom ").partition("(")
    return (predicate, *(a.strip() for a in args.rstrip(")").split(",") if a.strip()))


def fast_downward_landmarks(domain: Path, problem: Path, scratch: Path) -> Landmarks:
    """The landmarks of Fast Downward's debug dump of ``lm_rhw`` made of Atom values only."""
    assert DRIVER is not None
    command = [sys.executable, str(DRIVER), "--search-time-limit", "5s", str(domain),
               str(problem), "--search", "lazy_greedy([landmark_sum(lm_rhw(verbosity=debug))])"]
    out = subprocess.run(command, cwd=scratch, capture_output=True, text=True, timeout=120,
                         check=False).stdout
    found: Landmarks = set()
    for label in LABEL.findall(out):
        parts = label.split(" | ")
        if all(p.startswith("Atom ") for p in parts):
            found.add(frozenset(_atom(p) for p in parts))
    assert found, out[-2000:]
    return found


def our_landmarks(domain: Path, problem: Path) -> Landmarks:
    parsed = load_domain(domain)
    task = ground(parsed, load_problem(problem, parsed))
    return {frozenset(task.facts[f] for f in lm.facts)
            for lm in lama_landmarks(task, reasonable=False)}


@pytest.mark.slow
@pytest.mark.parametrize("fixture,problem", [
    ("depot-typed", "p01"), ("courier-costs", "p01"), ("courier-costs", "p02"),
    ("one-operator", "p01"), ("relay-placeholders", "p01"), ("arm-basic", "p01"),
    ("circuit-derived", "p02"),
])
def test_same_fact_landmarks_as_fast_downward(fixture: str, problem: str,
                                              tmp_path: Path) -> None:
    domain, task = FIXTURES / fixture / "domain.pddl", FIXTURES / fixture / f"{problem}.pddl"
    assert our_landmarks(domain, task) == fast_downward_landmarks(domain, task, tmp_path)

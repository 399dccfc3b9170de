"""Time and memory limits hold while grounding: the fixpoint and the instantiation alike."""

from __future__ import annotations

import time

import pytest

from artiplan.grounding.ground import ground
from artiplan.grounding.reachability import GroundingTimeout
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.pddl.syntax import Domain, Problem
from search_tasks import FIXTURES


def _parsed(name: str) -> tuple[Domain, Problem]:
    domain = load_domain(FIXTURES / name / "domain.pddl")
    return domain, load_problem(FIXTURES / name / "p01.pddl", domain)


def test_a_passed_cpu_deadline_stops_grounding() -> None:
    domain, problem = _parsed("cap-simplified")  # 288 operators: past one check interval
    with pytest.raises(GroundingTimeout):
        ground(domain, problem, time.process_time() - 1.0, time.process_time)


def test_a_memory_limit_stops_grounding() -> None:
    domain, problem = _parsed("cap-simplified")
    with pytest.raises(MemoryError):
        ground(domain, problem, memory_mb=1.0)


def test_limits_far_away_change_nothing() -> None:
    domain, problem = _parsed("cap-simplified")
    free = ground(domain, problem)
    limited = ground(domain, problem, time.process_time() + 600, time.process_time, 1e6)
    assert limited.operators == free.operators and limited.init == free.init

"""The CPU backstop of in-process planners: SIGXCPU becomes an exception, then all is restored."""

from __future__ import annotations

import resource
import signal
import time

import pytest

from artiplan.cli.cpu_guard import SANDBOX_MARGIN, CpuLimitReached, cpu_guard, planner_budget


def test_busy_loop_past_the_budget_is_stopped_and_limits_restored() -> None:
    before_limit = resource.getrlimit(resource.RLIMIT_CPU)
    before_handler = signal.getsignal(signal.SIGXCPU)
    spins = 0
    with pytest.raises(CpuLimitReached), cpu_guard(0.05, grace=0.0):
        while True:  # the soft limit is a whole second away at most
            spins += 1
    assert spins > 0
    assert resource.getrlimit(resource.RLIMIT_CPU) == before_limit
    # A sandbox's soft limit, once passed, keeps signalling: ignored from then on.
    assert signal.getsignal(signal.SIGXCPU) == signal.SIG_IGN
    signal.signal(signal.SIGXCPU, before_handler)


def test_without_a_budget_nothing_changes() -> None:
    before = resource.getrlimit(resource.RLIMIT_CPU)
    with cpu_guard(None):
        assert resource.getrlimit(resource.RLIMIT_CPU) == before


def test_a_block_ending_in_time_restores_everything() -> None:
    before_limit = resource.getrlimit(resource.RLIMIT_CPU)
    before_handler = signal.getsignal(signal.SIGXCPU)
    with cpu_guard(60.0):
        assert resource.getrlimit(resource.RLIMIT_CPU)[0] != before_limit[0]
    assert resource.getrlimit(resource.RLIMIT_CPU) == before_limit
    assert signal.getsignal(signal.SIGXCPU) == before_handler


def test_the_planner_budget_ends_before_a_sandbox_soft_limit() -> None:
    before = resource.getrlimit(resource.RLIMIT_CPU)
    soft = int(time.process_time()) + 50
    hard = before[1]
    if hard != resource.RLIM_INFINITY and hard < soft:
        pytest.skip("the hard RLIMIT_CPU is below the soft limit this test sets")
    try:
        resource.setrlimit(resource.RLIMIT_CPU, (soft, hard))
        budget = planner_budget(1000.0)
        assert 0 < budget <= soft - time.process_time() - SANDBOX_MARGIN + 0.01
        assert planner_budget(1.0) == 1.0  # a sooner budget of its own is kept
    finally:
        resource.setrlimit(resource.RLIMIT_CPU, before)

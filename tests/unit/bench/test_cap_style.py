"""The CAP-style chains of ``bench exact`` are the test fixture's task."""

from __future__ import annotations

import pytest

from artiplan.bench.cap_style import CAP_DOMAIN, cap_problem, cap_sizes
from artiplan.errors import InputError
from artiplan.exact.solve import solve_task
from commutative_tasks import FIXTURES, parse


def test_the_bench_domain_is_the_fixture() -> None:
    assert (FIXTURES / "cap-simplified" / "domain.pddl").read_text() == CAP_DOMAIN


def test_a_written_problem_has_the_fixture_optimum() -> None:
    # p01 in steps of 10°: upper 0 → 4, fore 35 → 30, hand 9 → 15, finger 12 → 1.
    fixture = (FIXTURES / "cap-simplified" / "p01.pddl").read_text()
    written = cap_problem(4, 10, [0, 35, 9, 12], [4, 30, 15, 1])
    assert solve_task(*parse(CAP_DOMAIN, written)).cost == solve_task(
        *parse(CAP_DOMAIN, fixture)).cost


def test_sizes_are_read_or_refused() -> None:
    assert cap_sizes("3x10, 12x90") == [(3, 10), (12, 90)]
    assert cap_sizes("none") == []
    for bad, why in [("3x7", "divide 360"), ("0x10", "at least 1"), ("x10", "at least 1"),
                     ("3", "NxSTEP pairs"), ("3x10,", "NxSTEP pairs")]:
        with pytest.raises(InputError, match=f"^--cap: .*{why}"):
            cap_sizes(bad)

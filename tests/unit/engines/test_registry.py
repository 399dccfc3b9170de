from __future__ import annotations

import pytest

from artiplan.engines import registry
from artiplan.errors import InputError


def test_unknown_planner_names_the_known_ones() -> None:
    with pytest.raises(InputError, match=r"unknown planner 'nope'.*builtin"):
        registry.create("nope")


def test_an_option_the_planner_does_not_take_is_a_clear_error() -> None:
    expected = r"planner 'builtin' does not take these options \(bogus\)"
    with pytest.raises(InputError, match=expected):
        registry.create("builtin", bogus=1)


def test_options_reach_the_planner() -> None:
    assert registry.create("builtin", search="astar").name == "builtin-astar"

from __future__ import annotations

import pytest

from artiplan.engines import registry
from artiplan.engines.protocol import Planner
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


def test_an_unknown_option_is_a_user_error_naming_what_the_planner_takes() -> None:
    expected = r"planner .siw. does not take.*it takes: iw_bound, log_dir"
    with pytest.raises(InputError, match=expected):
        registry.create("siw", mode="quality")


def test_a_type_error_inside_a_planner_is_a_bug_not_a_user_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def broken(*, search: str = "default") -> Planner:
        # A bug in a planner's constructor, with options the factory does take.
        return len(search) + search  # type: ignore[operator, return-value]

    monkeypatch.setitem(registry.PLANNERS, "broken", broken)
    with pytest.raises(TypeError):
        registry.create("broken", search="astar")
    with pytest.raises(InputError, match="does not take"):
        registry.create("broken", bogus=1)


def test_unset_options_are_dropped_and_cli_names_are_aliases() -> None:
    planner = registry.create("command", planner_cmd="no-such-planner-xyz {plan}", plan_glob=None)
    assert planner.name == "command"
    assert planner.availability().reason == "program 'no-such-planner-xyz' not found"

"""bench physics' options: the loop's models by name."""

from __future__ import annotations

import io

import pytest

from artiplan.bench.suites.physics import PhysicsOptions, run
from artiplan.errors import InputError


def test_an_unknown_loop_model_is_refused_before_any_run() -> None:
    options = PhysicsOptions(parts=("loop",), presets=("three-loose",), models=("relative",))
    log = io.StringIO()
    with pytest.raises(InputError, match="--models: relative"):
        run(options, log)
    assert "seed" not in log.getvalue()  # not one run was made

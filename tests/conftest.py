"""Shared test fixtures: where the shared data lives, and skipping when it is absent."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SHARED = REPO.parent / "shared"
TERIYAKI = SHARED / "external" / "teriyaki"


@pytest.fixture(scope="session")
def teriyaki() -> Path:
    """The paper authors' data set, as ../shared/external/teriyaki from the repo root."""
    if not TERIYAKI.is_dir():
        pytest.skip("../shared/external/teriyaki is absent: the authors' data set is not here")
    return TERIYAKI


@pytest.fixture(scope="session")
def teriyaki_if_present() -> Path | None:
    """The authors' data set when it is here, else None (for tests that only add it)."""
    return TERIYAKI if TERIYAKI.is_dir() else None

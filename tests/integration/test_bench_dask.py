"""The Dask path: a sweep on a loopback LocalCluster gives the same complete, valid results."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from artiplan.cli.main import main

pytestmark = [pytest.mark.integration, pytest.mark.slow]


def test_sweep_on_a_local_dask_cluster(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "dask"
    # A real TCP scheduler on the loopback interface, its worker threads in this process.
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  protocol="tcp://", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        code = main(["bench", "paper", "-o", str(out), "--dask", cluster.scheduler_address,
                     "--experiments", "E1,E2", "--joints", "3,4", "--seeds", "1",
                     "--planners", "exact,fd-lama-first", "--timeout", "20"])
    assert code == 0
    with open(out / "results.csv", encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2 * 2 * 2
    assert all(r["status"] == "solved" and r["valid"] == "true" for r in rows)
    assert all(int(r["optimum"]) <= int(r["length"]) for r in rows)
    assert "dask" in (out / "report.md").read_text(encoding="utf-8")

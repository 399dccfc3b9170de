"""Issue 11, defect 7: ``bench planners`` wanted ``--out`` where every other command takes
``-o``, and a rerun of ``bench paper`` without ``--resume`` silently overwrote an earlier
sweep. Now ``-o`` works everywhere, and the rerun is refused naming ``--resume`` and
``--force``."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.bench.suites.paper import PaperOptions
from artiplan.bench.sweep import check_sweep
from artiplan.cli.main import main
from artiplan.errors import InputError


def test_bench_planners_takes_dash_o(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "planners.md"
    argv = ["bench", "planners", "--planners", "exact", "--reference", "exact",
            "--joints", "2", "--seeds", "1", "-o", str(out)]
    assert main(argv) == 0
    assert out.read_text() == capsys.readouterr().out
    assert "| exact | 1/1 |" in out.read_text()


@pytest.mark.parametrize("suite", ["paper", "cap", "teriyaki"])
def test_a_rerun_over_earlier_results_is_refused(
    suite: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "results"
    out.mkdir()
    earlier = "experiment,model\nE1,basic\n"
    (out / "results.csv").write_text(earlier)
    assert main(["bench", suite, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"artiplan: error: {out}: holds an earlier sweep's results.csv: add "
                   "--resume to keep its runs and do only the missing ones, or --force to "
                   "start over")
    assert (out / "results.csv").read_text() == earlier
    assert sorted(p.name for p in out.iterdir()) == ["results.csv"]


def test_force_starts_over_and_excludes_resume(tmp_path: Path) -> None:
    (tmp_path / "optima.csv").write_text("")
    assert check_sweep(PaperOptions(output=tmp_path, force=True, jobs=1)) == 1
    with pytest.raises(InputError, match="give one"):
        check_sweep(PaperOptions(output=tmp_path, force=True, resume=True, jobs=1))

"""Issue 11, defect 2: ``-o`` replaced symlinks, FIFOs and devices with regular files, and
made files 0600. Now (README, *Output files*): a regular file is replaced atomically with
the user's umask, a symlink's target is written, a device, FIFO or ``-`` is written
directly, a directory is a clean error. Devices are made inside ``tmp_path`` (``mknod``), so
that a broken rule could never touch ``/dev``.
"""

from __future__ import annotations

import os
import stat
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.fileio import output_path, staged_directory, write_output
from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, write_instance_files

# Linux device numbers of /dev/null and /dev/full.
NULL, FULL = os.makedev(1, 3), os.makedev(1, 7)


@pytest.fixture
def task(tmp_path: Path) -> tuple[str, str]:
    directory = write_instance_files(
        generate_instance(Model.CONDITIONAL, 3, 90, 1, Variant.EXACT), tmp_path / "task"
    )
    return str(directory / "domain.pddl"), str(directory / "problem.pddl")


@pytest.fixture
def umask_022() -> Iterator[None]:
    old = os.umask(0o022)
    try:
        yield
    finally:
        os.umask(old)


def _device(path: Path, number: int) -> Path:
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, number)
    except PermissionError:
        pytest.skip("making a character device needs root (CAP_MKNOD)")
    return path


def _solve(task: tuple[str, str], output: Path | str) -> int:
    return main(["solve", *task, "--quiet", "-o", str(output)])


def test_a_new_plan_file_gets_the_umask_mode(
    task: tuple[str, str], tmp_path: Path, umask_022: None
) -> None:
    out = tmp_path / "plan.ipc"
    assert _solve(task, out) == 0
    assert stat.S_IMODE(out.stat().st_mode) == 0o644
    assert "; cost = " in out.read_text()


def test_a_regular_file_is_replaced_and_nothing_else_is_left(
    task: tuple[str, str], tmp_path: Path, umask_022: None
) -> None:
    out = tmp_path / "plan.ipc"
    out.write_text("old")
    assert _solve(task, out) == 0
    assert out.read_text().startswith("(")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.ipc", "task"]


def test_a_symlink_is_kept_and_its_target_written(task: tuple[str, str], tmp_path: Path) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    target = elsewhere / "real.plan"
    target.write_text("old")
    link = tmp_path / "plan.ipc"
    link.symlink_to(target)
    assert _solve(task, link) == 0
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().startswith("(")


def test_a_dangling_symlink_creates_its_target(task: tuple[str, str], tmp_path: Path) -> None:
    link = tmp_path / "plan.ipc"
    link.symlink_to(tmp_path / "made.plan")
    assert _solve(task, link) == 0
    assert link.is_symlink() and (tmp_path / "made.plan").read_text().startswith("(")


def test_a_fifo_is_written_and_stays_a_fifo(task: tuple[str, str], tmp_path: Path) -> None:
    fifo = tmp_path / "plan.fifo"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    assert _solve(task, fifo) == 0
    reader.join(timeout=30)
    assert stat.S_ISFIFO(fifo.stat().st_mode)
    assert received and received[0].startswith(b"(")


def test_a_null_device_is_written_not_replaced(task: tuple[str, str], tmp_path: Path) -> None:
    null = _device(tmp_path / "null", NULL)
    assert _solve(task, null) == 0
    assert stat.S_ISCHR(null.stat().st_mode)


def test_a_full_device_is_one_line_exit_2(
    task: tuple[str, str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    full = _device(tmp_path / "full", FULL)
    assert _solve(task, full) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines[-1] == f"artiplan: error: {full}: cannot write: No space left on device"
    assert stat.S_ISCHR(full.stat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full", "task"]


def test_a_directory_is_a_clean_error(
    task: tuple[str, str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "out"
    folder.mkdir()
    assert _solve(task, folder) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == f"artiplan: error: {folder}: is a directory, not a file"
    assert list(folder.iterdir()) == []


def test_dash_is_standard_output(capsysbinary: pytest.CaptureFixture[bytes]) -> None:
    write_output("-", "hello\n")
    assert capsysbinary.readouterr().out == b"hello\n"


def test_figures_follow_the_same_rules(tmp_path: Path, umask_022: None) -> None:
    from artiplan.bench.plots import pyplot

    plt = pyplot()
    figure = plt.figure()
    target = tmp_path / "real.png"
    link = tmp_path / "fig.png"
    link.symlink_to(target)
    with output_path(link) as tmp:
        figure.savefig(tmp)
    plt.close(figure)
    assert link.is_symlink()
    assert target.read_bytes().startswith(b"\x89PNG")
    assert stat.S_IMODE(target.stat().st_mode) == 0o644


def test_a_failed_writer_leaves_nothing(tmp_path: Path) -> None:
    out = tmp_path / "fig.png"
    with pytest.raises(RuntimeError), output_path(out) as tmp:
        tmp.write_bytes(b"half")
        raise RuntimeError("the writer failed")
    assert list(tmp_path.iterdir()) == []


def test_staged_files_keep_symlinks_in_the_output_directory(
    tmp_path: Path, umask_022: None
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    target = tmp_path / "trace-target.json"
    (out / "trace.json").symlink_to(target)
    with staged_directory(out) as stage:
        (stage / "trace.json").write_text("{}")
        (stage / "other.txt").write_text("x")
    assert (out / "trace.json").is_symlink() and target.read_text() == "{}"
    assert stat.S_IMODE((out / "other.txt").stat().st_mode) == 0o644


def test_generate_into_a_fifo_is_refused(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    fifo = tmp_path / "task"
    os.mkfifo(fifo)
    argv = ["generate", "basic", "--joints", "3", "--step", "90", "-o", str(fifo)]
    assert main(argv) == 2
    assert "exists and is not a directory" in capsys.readouterr().err
    assert stat.S_ISFIFO(fifo.stat().st_mode)


def test_the_execution_video_follows_the_same_rules(tmp_path: Path) -> None:
    pytest.importorskip("imageio", reason="the 'physics' extra (imageio-ffmpeg) is not here")
    from artiplan.physics.video import decoded
    from artiplan.render.video import execution_mp4
    from artiplan.robot.backend import Frame

    cv2 = pytest.importorskip("cv2")
    import numpy as np

    ok, png = cv2.imencode(".png", np.zeros((48, 64, 3), dtype=np.uint8))
    assert ok
    from artiplan.robot.scene import Pose

    frames = [Frame(Pose((0.0, 0.0), (0.0,)), f"frame {k}", picture=png.tobytes())
              for k in range(3)]
    target = tmp_path / "real.mp4"
    video, final = tmp_path / "execution.mp4", tmp_path / "final.png"
    video.symlink_to(target)
    execution_mp4(frames, video, final)
    assert video.is_symlink() and target.stat().st_size > 0
    assert decoded(final.read_bytes()).shape == (48, 64, 3)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["execution.mp4", "final.png",
                                                           "real.mp4"]

"""The execution as a video: camera pictures a backend rendered → ``execution.mp4``.

The physics backend (docs/explanation/physics.md) renders captioned frames from its front camera;
this writes them with ``imageio-ffmpeg`` (extra ``physics``), and the last one, the final
state, as ``final.png``. A frame that stands alone — a snapshot between actions: the
initial state, a replan, the end — is held for two seconds so that its caption can be read.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from artiplan.fileio import output_path
from artiplan.robot.backend import Frame

HOLD_SECONDS = 2.0


def execution_mp4(frames: Sequence[Frame], video: Path, final: Path) -> None:
    """Write the frames' pictures as ``video`` (H.264) and the last one as ``final`` (PNG)."""
    import imageio.v2 as imageio

    from artiplan.physics.video import FPS, decoded, write_video

    shown = [(f.caption, picture) for f in frames if (picture := f.picture) is not None]
    if not shown:
        raise ValueError("no pictures to write")
    pictures: list[bytes] = []
    for k, (caption, picture) in enumerate(shown):
        before = shown[k - 1][0] if k > 0 else None
        after = shown[k + 1][0] if k + 1 < len(shown) else None
        alone = caption not in (before, after)
        pictures += [picture] * (round(HOLD_SECONDS * FPS) if alone else 1)
    # By the output-file rules (docs/reference/output-files.md): no half-written video is left, and
    # a symlink or device is written, not replaced.
    with output_path(video) as tmp:
        write_video(pictures, tmp)
    with output_path(final) as tmp:
        imageio.imwrite(tmp, decoded(shown[-1][1]))

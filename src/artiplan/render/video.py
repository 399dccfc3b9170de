"""The execution as a video: camera pictures a backend rendered → ``execution.mp4``.

The physics backend (README "Physics") renders captioned frames from its front camera;
this writes them with ``imageio-ffmpeg`` (extra ``physics``), and the last one, the final
state, as ``final.png``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path


def execution_mp4(pictures: Sequence[bytes], video: Path, final: Path) -> None:
    """Write encoded frames as ``video`` (H.264) and the last one as ``final`` (PNG)."""
    import imageio.v2 as imageio

    from artiplan.physics.video import decoded, write_video

    if not pictures:
        raise ValueError("no pictures to write")
    write_video(pictures, video)
    imageio.imwrite(final, decoded(pictures[-1]))

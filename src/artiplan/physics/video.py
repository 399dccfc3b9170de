"""Pictures of the execution: captioned front-camera frames, ``execution.mp4``.

Frames are rendered by MuJoCo from the scene's ``front`` camera, which shows both arms and
the object, stamped with a caption (what is being done, and how it ended when it did not
go as planned), and kept JPEG-encoded: a run of a few hundred frames then holds tens of
megabytes, not gigabytes. The video is written with ``imageio`` through its
``imageio-ffmpeg`` plugin (the ffmpeg binary ships inside that wheel).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import cv2
import imageio.v2 as imageio
import numpy as np

VIDEO_PIXELS = (640, 480)
FPS = 5  # frames are 0.4 simulated seconds apart: the video plays at twice real time
_BAND = 48  # caption band height for up to two lines, pixels
_LINES = 3  # caption lines at most; the band grows to hold them
#: OpenCV's fonts are ASCII: the notation the captions borrow from the docs, spelled out.
_ASCII = {"δ": "d", "−": "-", "≠": "!=", "°": " deg", "▶": ">>", "—": "-", "→": "->", "θ": "th"}


def _ascii(text: str) -> str:
    for symbol, spelled in _ASCII.items():
        text = text.replace(symbol, spelled)
    return text.encode("ascii", "replace").decode("ascii")


def captioned(image: np.ndarray, caption: str, *, alert: bool = False) -> bytes:
    """``image`` (RGB) with ``caption`` on a dark band at the top (``alert``: in red, for a
    slip, a mismatch or a replan), JPEG-encoded."""
    out = cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
    lines = _wrapped(_ascii(caption), 62)
    if len(lines) > _LINES:  # a blocked run's reason can be long: say it was cut
        lines = [*lines[: _LINES - 1], lines[_LINES - 1][:58] + " ..."]
    band = max(_BAND, 8 + 20 * len(lines))
    out[:band] = (out[:band] * 0.25).astype(np.uint8)
    colour = (60, 60, 255) if alert else (255, 255, 255)
    for row, line in enumerate(lines):
        cv2.putText(
            out, line, (10, 19 + 20 * row), cv2.FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv2.LINE_AA
        )
    ok, encoded = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, 90])
    if not ok:
        raise RuntimeError("OpenCV could not encode a video frame")
    return bytes(encoded.tobytes())


def _wrapped(text: str, width: int) -> list[str]:
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}".strip()
    return [*lines, line] if line else lines


def decoded(picture: bytes) -> np.ndarray:
    """The RGB image of an encoded frame."""
    image = cv2.imdecode(np.frombuffer(picture, dtype=np.uint8), cv2.IMREAD_COLOR)
    if image is None:
        raise ValueError("not an encoded image")
    return np.asarray(cv2.cvtColor(image, cv2.COLOR_BGR2RGB))


def write_video(pictures: Sequence[bytes], path: Path) -> None:
    """Write encoded frames as an H.264 ``.mp4`` at :data:`FPS`."""
    with imageio.get_writer(path, fps=FPS, macro_block_size=8) as writer:
        for picture in pictures:
            writer.append_data(decoded(picture))  # type: ignore[attr-defined]

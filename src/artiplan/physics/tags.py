"""ArUco tags: the textures glued on the links and their detection in a camera image.

Link ``l_i`` carries the marker with id ``i`` of OpenCV's 4×4 dictionary (250 ids), the
modern form of the paper's QR tags (section 3). The texture is the marker plus a white
margin of one cell, so the tag's black border stands out from the wood.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import cv2
import numpy as np

_DICTIONARY = cv2.aruco.DICT_4X4_250
_CELLS = 6  # 4×4 data cells and a one-cell black border
_CELL_PIXELS = 16
_MARGIN_CELLS = 1
TAG_TEXTURE_PIXELS = (_CELLS + 2 * _MARGIN_CELLS) * _CELL_PIXELS
#: The side of the black square as a fraction of the whole tag (its margin excluded).
MARKER_FRACTION = _CELLS / (_CELLS + 2 * _MARGIN_CELLS)
MAX_TAGS = 250


@cache
def _dictionary() -> cv2.aruco.Dictionary:
    return cv2.aruco.getPredefinedDictionary(_DICTIONARY)


def tag_image(link: int) -> np.ndarray:
    """The grey-level texture of the tag on link ``l_link``: marker and white margin."""
    if not 1 <= link < MAX_TAGS:
        raise ValueError(f"no tag for link l{link} (ids 1–{MAX_TAGS - 1})")
    marker = cv2.aruco.generateImageMarker(_dictionary(), link, _CELLS * _CELL_PIXELS)
    margin = _MARGIN_CELLS * _CELL_PIXELS
    return np.pad(marker, margin, constant_values=255)


def tag_pixels(link: int) -> list[int]:
    """The tag texture as raw RGB values, rows from the top, for ``MjSpec.add_texture``."""
    grey = tag_image(link)
    return [int(v) for v in np.repeat(grey[:, :, None], 3, axis=2).ravel()]


@dataclass(frozen=True, slots=True)
class TagDetection:
    """One marker found in an image: the link it names and its four corners in pixels
    (x right, y down), in the marker's own order: top-left, top-right, bottom-right,
    bottom-left."""

    link: int
    corners: tuple[tuple[float, float], ...]


def detect_tags(image: np.ndarray) -> list[TagDetection]:
    """Every marker OpenCV finds in an RGB ``image``, corners refined to sub-pixel."""
    grey = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    parameters = cv2.aruco.DetectorParameters()
    parameters.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    detector = cv2.aruco.ArucoDetector(_dictionary(), parameters)
    corners, ids, _ = detector.detectMarkers(grey)
    if ids is None:
        return []
    found = []
    for quad, marker_id in zip(corners, ids.ravel(), strict=True):
        points = tuple((float(x), float(y)) for x, y in quad.reshape(4, 2))
        found.append(TagDetection(int(marker_id), points))
    return sorted(found, key=lambda d: d.link)

"""The robot loop's world in physics: MuJoCo, two published arms, camera and ArUco tags.

Importing this package selects EGL for MuJoCo's offscreen rendering (``MUJOCO_GL=egl``)
unless the variable is already set: MuJoCo reads it once, when it is first imported, so
it must be set before any physics module imports :mod:`mujoco` (docs/explanation/physics.md).
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

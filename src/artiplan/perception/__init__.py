"""Perception from point clouds: depth images to points, planes, and articulated chains.

Plain numpy/scipy, no simulator: :mod:`artiplan.perception.cloud` turns a depth image and
a pinhole camera model into points in any frame and fits planes; :mod:`artiplan.perception.grid`
puts a thin object's points on a grid (pieces, ends, centreline); :mod:`artiplan.perception.chain`
fits a chain of known link lengths to the points of an object lying on a plane. The
physics world renders the images (:mod:`artiplan.physics.depth`); the robot loop and the
ROS node call :func:`artiplan.perception.chain.perceive_chain` on them.
"""

"""The robot loop on a dual-arm manipulator (paper sections 2.1 and 3).

``backend`` (the :class:`~artiplan.robot.backend.RobotBackend` interface: true state,
tag sensing, reach, execution, frames) with ``registry`` (backends by name) and its first
implementation ``kinematic`` (``scene``, ``execute``: the world simulated here) →
``perception`` (looks → belief) → ``knowledge`` (belief, problem regeneration) → planner →
``dispatch`` (the one dispatcher: primitive sequences, arm choice, contact check) →
``loop`` (monitor, replanning; ``events`` for the trace); ``trials`` for robustness. The
ROS 2 nodes around them are :mod:`artiplan.ros`.
"""

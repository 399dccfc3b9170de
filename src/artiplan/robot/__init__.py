"""The robot loop on a simulated dual-arm manipulator (paper sections 2.1 and 3).

``scene`` (object, presets, arms' reach, true pose) → ``perception`` (noisy QR tags) →
``knowledge`` (belief, problem regeneration) → planner → ``dispatch`` (primitive
sequences, arm choice) → ``execute`` (faults, self-contact) → ``loop`` (monitor,
replanning); ``trials`` for robustness, ``ros_node`` for ROS 2.
"""

"""The paper's architecture as ROS 2 nodes (optional extra ``ros``; docs/ros.md).

One module per node — :mod:`~artiplan.ros.world` (MuJoCo or the kinematic world, camera,
arms), :mod:`~artiplan.ros.perception`, :mod:`~artiplan.ros.knowledge`,
:mod:`~artiplan.ros.planner` and :mod:`~artiplan.ros.executive` — each a lifecycle node
in its own process, speaking the typed interfaces of ``ros/artiplan_interfaces``;
:mod:`~artiplan.ros.up` brings them up in dependency order and restarts one that dies,
:mod:`~artiplan.ros.client` drives a task. The logic stays in :mod:`artiplan.robot` and
:mod:`artiplan.physics`, which never import rclpy.
"""

cmake_minimum_required(VERSION 3.16)
project(artiplan_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/LinkState.msg"
  "msg/ObjectState.msg"
  "msg/PlanStep.msg"
  "msg/QueryCell.msg"
  "msg/QueryRow.msg"
  "msg/KnowledgeRecord.msg"
  "srv/Plan.srv"
  "srv/Capture.srv"
  "srv/Reach.srv"
  "srv/KnowledgeUpdate.srv"
  "srv/KnowledgeQuery.srv"
  "srv/GetProblem.srv"
  "srv/GetHistory.srv"
  "action/Manipulate.action"
  "action/ExecuteTask.action"
  "action/Slide.action"
  DEPENDENCIES builtin_interfaces std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

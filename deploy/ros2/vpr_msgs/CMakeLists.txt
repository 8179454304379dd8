# ROS 2 interface package of the vpr wire (not built by the vpr build: build it in a ROS 2 workspace,
# `colcon build --packages-select vpr_msgs`). The .msg files describe exactly the types of
# idl/vpr_msgs/msg/*.idl (docs/dds.md, "ROS 2").
cmake_minimum_required(VERSION 3.8)
project(vpr_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/RegionSignature.msg"
  "msg/Descriptor.msg"
  "msg/Command.msg"
  "msg/Match.msg"
  "msg/Answer.msg"
  "msg/MatcherStatus.msg"
  "msg/InputStatus.msg"
  "msg/ExtractorStatus.msg"
  DEPENDENCIES builtin_interfaces std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

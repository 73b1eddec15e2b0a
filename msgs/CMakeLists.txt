# Builds the snn_msgs interfaces for ROS 2 users (colcon build --packages-select snn_msgs).
# The Rust crate in this folder does not use this file; cargo ignores it.
cmake_minimum_required(VERSION 3.8)
project(snn_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/SensorFrame.msg"
  "msg/WheelCommand.msg"
  "msg/Bumper.msg"
  "msg/TrialStatus.msg"
  "msg/NetworkActivity.msg"
  "srv/SetGenome.srv"
  "srv/StartTrial.srv"
  DEPENDENCIES std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

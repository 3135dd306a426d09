<?xml version="1.0"?>
<package format="2">
  <name>omniwbc_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of the omniwbc ROS nodes: the controller state, stiffness and push services.</description>
  <maintainer email="omniwbc@example.org">omniwbc</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>

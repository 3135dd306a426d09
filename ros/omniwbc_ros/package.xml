<?xml version="1.0"?>
<package format="2">
  <name>omniwbc_ros</name>
  <version>0.1.0</version>
  <description>ROS 1 nodes of omniwbc: the whole-body impedance controller and a simulated RB-KAIROS+ (docs/ros.md).</description>
  <maintainer email="omniwbc@example.org">omniwbc</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>omniwbc_msgs</depend>
  <depend>spencer_tracking_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
</package>

# In a catkin workspace without SPENCER's own spencer_tracking_msgs (docs/ros.md).
cmake_minimum_required(VERSION 3.10)
project(spencer_tracking_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)
add_message_files(FILES TrackedPerson.msg TrackedPersons.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)

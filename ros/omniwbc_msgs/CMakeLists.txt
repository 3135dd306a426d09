# In a catkin workspace: catkin builds the messages. From omniwbc's own CMake,
# ros/CMakeLists.txt generates them with gencpp/genpy directly.
cmake_minimum_required(VERSION 3.10)
project(omniwbc_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)
add_message_files(FILES ControllerState.msg SafetyState.msg TrajectoryGoal.msg PointOfInterest.msg)
add_service_files(FILES SetStiffness.srv ApplyWrench.srv CheckSafety.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)

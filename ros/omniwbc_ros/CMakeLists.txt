# In a catkin workspace (docs/ros.md, "In a catkin workspace"): the nodes built
# against an installed omniwbc (find_package(omniwbc COMPONENTS core io), e.g.
# CMAKE_PREFIX_PATH=/usr/local) and the workspace's omniwbc_msgs and
# spencer_tracking_msgs (ours, or SPENCER's own). From
# omniwbc's own CMake, ros/CMakeLists.txt builds the same sources instead.
cmake_minimum_required(VERSION 3.10)
project(omniwbc_ros)
set(CMAKE_CXX_STANDARD 17)  # Debian's ROS message headers do not compile as C++20
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(catkin REQUIRED COMPONENTS roscpp tf2_ros dynamic_reconfigure omniwbc_msgs spencer_tracking_msgs std_msgs std_srvs
                                        geometry_msgs sensor_msgs nav_msgs rosgraph_msgs visualization_msgs
                                        diagnostic_msgs)
find_package(omniwbc REQUIRED COMPONENTS core io)
generate_dynamic_reconfigure_options(cfg/Impedance.cfg)
catkin_package(CATKIN_DEPENDS roscpp tf2_ros dynamic_reconfigure omniwbc_msgs spencer_tracking_msgs)

include_directories(src ${catkin_INCLUDE_DIRS})
function(omniwbc_catkin_node name)
  add_executable(${name} ${ARGN} src/ros_conversions.cpp)
  add_dependencies(${name} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_gencfg)
  target_link_libraries(${name} omniwbc::core omniwbc::io ${catkin_LIBRARIES})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()
omniwbc_catkin_node(omniwbc_controller src/controller_node.cpp src/controller_adapter.cpp src/controller_outputs.cpp)
omniwbc_catkin_node(omniwbc_sim src/sim_node.cpp src/sim_engine.cpp)
omniwbc_catkin_node(omniwbc_safety src/safety_node.cpp src/safety_markers.cpp)
install(DIRECTORY launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/move_tool.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

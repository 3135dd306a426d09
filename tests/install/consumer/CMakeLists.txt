cmake_minimum_required(VERSION 3.25)
project(omniwbc_consumer LANGUAGES CXX)
# The core's public headers are C++17 (the ROS layer's standard).
set(CMAKE_CXX_STANDARD 17)
find_package(omniwbc REQUIRED COMPONENTS core io mujoco)
# One program per component, each linking only what it names.
add_executable(consumer_core main_core.cpp)
target_link_libraries(consumer_core PRIVATE omniwbc::core)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE omniwbc::io)
add_executable(consumer_mujoco main_mujoco.cpp)
target_link_libraries(consumer_mujoco PRIVATE omniwbc::mujoco omniwbc::io)
set_target_properties(consumer_mujoco PROPERTIES CXX_STANDARD 20)

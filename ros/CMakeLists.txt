# The ROS 1 layer (docs/ros.md), built by omniwbc's own CMake from Debian's
# ROS packages without a catkin workspace:
#   - omniwbc_msgs and spencer_tracking_msgs (SPENCER's two people-tracker
#     messages): C++ headers (gencpp) and Python modules (genpy);
#   - omniwbc_ros: the nodes, linked with omniwbc::core and omniwbc::io, at C++17
#     (Debian's ROS message headers do not compile as C++20);
#   - both laid out as ROS packages under build/ros/share, so that
#     ROS_PACKAGE_PATH=build/ros/share finds them (roslaunch, rostest, rosrun);
#     build/ros/setup.sh sets the environment.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROSCPP REQUIRED IMPORTED_TARGET roscpp tf2_ros dynamic_reconfigure)

set(OMNIWBC_ROS_SHARE ${PROJECT_BINARY_DIR}/ros/share)
set(OMNIWBC_ROS_PY ${PROJECT_BINARY_DIR}/ros/python)
set(MSG_INCLUDE ${PROJECT_BINARY_DIR}/ros/include)
set(ROS_PY /usr/bin/python3)
set(MSG_SEARCH -Iomniwbc_msgs:${CMAKE_CURRENT_SOURCE_DIR}/omniwbc_msgs/msg
               -Ispencer_tracking_msgs:${CMAKE_CURRENT_SOURCE_DIR}/spencer_tracking_msgs/msg
               -Istd_msgs:/usr/share/std_msgs/msg -Igeometry_msgs:/usr/share/geometry_msgs/msg)

# A package's messages: C++ headers (gencpp, one command per definition) and
# Python modules (genpy: every definition, then each kind's __init__ once, in
# one command so a parallel build cannot write an __init__ that misses a
# module). Appends the outputs to msg_outputs.
function(omniwbc_ros_messages pkg)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${pkg})
  set(outputs "")
  set(py_outputs "")
  set(py_commands "")
  set(defs_all "")
  foreach(kind msg srv)
    file(GLOB defs ${dir}/${kind}/*.${kind})
    if(NOT defs)
      continue()
    endif()
    if(kind STREQUAL "msg")
      set(gen /usr/lib/genpy/genmsg_py.py)
    else()
      set(gen /usr/lib/genpy/gensrv_py.py)
    endif()
    foreach(def ${defs})
      get_filename_component(name ${def} NAME_WE)
      set(h ${MSG_INCLUDE}/${pkg}/${name}.h)
      add_custom_command(OUTPUT ${h}
        COMMAND ${ROS_PY} /usr/lib/gencpp/gen_cpp.py ${def} ${MSG_SEARCH} -p ${pkg} -o ${MSG_INCLUDE}/${pkg} -e /usr/share/gencpp
        DEPENDS ${def} VERBATIM)
      list(APPEND outputs ${h})
      list(APPEND py_outputs ${OMNIWBC_ROS_PY}/${pkg}/${kind}/_${name}.py)
      list(APPEND py_commands COMMAND ${ROS_PY} ${gen} ${def} ${MSG_SEARCH} -p ${pkg} -o ${OMNIWBC_ROS_PY}/${pkg}/${kind})
      list(APPEND defs_all ${def})
    endforeach()
    list(APPEND py_outputs ${OMNIWBC_ROS_PY}/${pkg}/${kind}/__init__.py)
    list(APPEND py_commands COMMAND ${ROS_PY} ${gen} --initpy -p ${pkg} -o ${OMNIWBC_ROS_PY}/${pkg}/${kind})
  endforeach()
  add_custom_command(OUTPUT ${py_outputs} ${py_commands} DEPENDS ${defs_all} VERBATIM)
  file(WRITE ${OMNIWBC_ROS_PY}/${pkg}/__init__.py "")
  set(msg_outputs ${msg_outputs} ${outputs} ${py_outputs} PARENT_SCOPE)
endfunction()
set(msg_outputs "")
omniwbc_ros_messages(omniwbc_msgs)
omniwbc_ros_messages(spencer_tracking_msgs)  # SPENCER's definitions (docs/ros.md, omniwbc_safety)

# dynamic_reconfigure: the .cfg is its own generator (a Python script) that
# writes the C++ header and the Python description.
set(cfg ${CMAKE_CURRENT_SOURCE_DIR}/omniwbc_ros/cfg/Impedance.cfg)
set(cfg_header ${MSG_INCLUDE}/omniwbc_ros/ImpedanceConfig.h)
add_custom_command(OUTPUT ${cfg_header} ${OMNIWBC_ROS_PY}/omniwbc_ros/cfg/ImpedanceConfig.py
  COMMAND ${ROS_PY} ${cfg} /usr/share/dynamic_reconfigure ${OMNIWBC_ROS_SHARE}/omniwbc_ros
          ${MSG_INCLUDE}/omniwbc_ros ${OMNIWBC_ROS_PY}/omniwbc_ros
  DEPENDS ${cfg} VERBATIM)
file(WRITE ${OMNIWBC_ROS_PY}/omniwbc_ros/__init__.py "")
add_custom_target(omniwbc_msgs ALL DEPENDS ${msg_outputs} ${cfg_header})

# The nodes.
function(omniwbc_ros_node name)
  add_executable(${name} ${ARGN})
  add_dependencies(${name} omniwbc_msgs)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
    RUNTIME_OUTPUT_DIRECTORY ${OMNIWBC_ROS_SHARE}/omniwbc_ros/bin)
  target_include_directories(${name} PRIVATE ${MSG_INCLUDE} ${CMAKE_CURRENT_SOURCE_DIR}/omniwbc_ros/src)
  target_link_libraries(${name} PRIVATE omniwbc_core omniwbc_io PkgConfig::ROSCPP)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()
omniwbc_ros_node(omniwbc_controller omniwbc_ros/src/controller_node.cpp omniwbc_ros/src/controller_adapter.cpp
                 omniwbc_ros/src/controller_outputs.cpp omniwbc_ros/src/ros_conversions.cpp)
omniwbc_ros_node(omniwbc_sim omniwbc_ros/src/sim_node.cpp omniwbc_ros/src/sim_engine.cpp omniwbc_ros/src/ros_conversions.cpp)
if(TARGET omniwbc_mujoco)  # ~engine mujoco (OMNIWBC_HAS_MUJOCO comes with the target)
  target_link_libraries(omniwbc_sim PRIVATE omniwbc_mujoco)
endif()
omniwbc_ros_node(omniwbc_ros_latency omniwbc_ros/bench/latency_client.cpp omniwbc_ros/src/ros_conversions.cpp)
omniwbc_ros_node(omniwbc_rate_probe omniwbc_ros/test/rate_probe.cpp)  # ros.sim_rate's hztest in C++
omniwbc_ros_node(omniwbc_safety omniwbc_ros/src/safety_node.cpp omniwbc_ros/src/safety_markers.cpp
                 omniwbc_ros/src/ros_conversions.cpp)
# The CLI next to the nodes: sim.launch's robot_description is
# `$(find omniwbc_ros)/bin/omniwbc export urdf --floating-base --scenario ...`.
add_custom_target(omniwbc_ros_cli ALL
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:omniwbc_cli> ${OMNIWBC_ROS_SHARE}/omniwbc_ros/bin/omniwbc
  VERBATIM)
add_dependencies(omniwbc_ros_cli omniwbc_cli)

# The packages as ROS finds them: package.xml, launch and test files, the
# nodes in bin/, and the Python messages on PYTHONPATH (setup.sh).
foreach(pkg omniwbc_msgs spencer_tracking_msgs omniwbc_ros)
  configure_file(${pkg}/package.xml ${OMNIWBC_ROS_SHARE}/${pkg}/package.xml COPYONLY)
endforeach()
foreach(dir launch test rviz scripts)
  file(GLOB files LIST_DIRECTORIES false RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/omniwbc_ros/${dir}
       ${CMAKE_CURRENT_SOURCE_DIR}/omniwbc_ros/${dir}/*)  # files only (not a __pycache__)
  foreach(f ${files})
    configure_file(omniwbc_ros/${dir}/${f} ${OMNIWBC_ROS_SHARE}/omniwbc_ros/${dir}/${f} COPYONLY)
  endforeach()
endforeach()
configure_file(setup.sh.in ${PROJECT_BINARY_DIR}/ros/setup.sh @ONLY)

if(OMNIWBC_BUILD_TESTS)
  # The controller node's cycle without a master: allocation-free, bad input refused.
  find_package(GTest REQUIRED)
  add_executable(test_controller_adapter omniwbc_ros/test/test_controller_adapter.cpp
    omniwbc_ros/src/controller_adapter.cpp omniwbc_ros/src/controller_outputs.cpp omniwbc_ros/src/ros_conversions.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp)
  add_dependencies(test_controller_adapter omniwbc_msgs)
  set_target_properties(test_controller_adapter PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_include_directories(test_controller_adapter PRIVATE ${MSG_INCLUDE} ${CMAKE_CURRENT_SOURCE_DIR}/omniwbc_ros/src
                                                             ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_controller_adapter PRIVATE omniwbc_core omniwbc_io PkgConfig::ROSCPP GTest::gtest_main)
  target_compile_definitions(test_controller_adapter PRIVATE OMNIWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_controller_adapter TEST_PREFIX ros. DISCOVERY_TIMEOUT 60)
  # The publish thread's triple buffer under ThreadSanitizer (a header without ROS: built alone).
  add_executable(test_publish_thread_tsan omniwbc_ros/test/test_publish_thread_tsan.cpp)
  set_target_properties(test_publish_thread_tsan PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_include_directories(test_publish_thread_tsan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/omniwbc_ros/src)
  target_compile_options(test_publish_thread_tsan PRIVATE -fsanitize=thread -g -O1 -Wall -Wextra)
  target_link_options(test_publish_thread_tsan PRIVATE -fsanitize=thread)
  target_link_libraries(test_publish_thread_tsan PRIVATE -pthread)
  add_test(NAME ros.PublishThreadTsan COMMAND test_publish_thread_tsan)
  set_tests_properties(ros.PublishThreadTsan PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")

  # The catkin way: the three packages in a workspace against an installed omniwbc.
  add_test(NAME ros.catkin_workspace
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/catkin_build.sh ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/ros/catkin_check)
  set_tests_properties(ros.catkin_workspace PROPERTIES TIMEOUT 900)

  # End-to-end tests on loopback (rostest starts its own master on a free port).
  set(mujoco_tests "")
  if(TARGET omniwbc_mujoco)
    set(mujoco_tests sim_mujoco_equilibrium sim_mujoco_push sim_mujoco_fault sim_mujoco_ur5e sim_mujoco_ur5e_collision)
  endif()
  foreach(t sim_equilibrium sim_push sim_push_100n sim_watchdog sim_safety sim_modes sim_robot_description sim_rate sim_tf
            sim_collision ${mujoco_tests})
    set(tries 1)
    if(t STREQUAL "sim_rate")
      set(tries 3)  # wall-clock rate on a shared machine: up to three tries (docs/ros.md)
    endif()
    add_test(NAME ros.${t}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_rostest.sh ${PROJECT_BINARY_DIR}/ros/setup.sh ${t}.test ${tries})
    set_tests_properties(ros.${t} PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
  endforeach()
endif()

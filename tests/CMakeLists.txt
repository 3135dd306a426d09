find_package(GTest REQUIRED)
find_package(mujoco REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

add_library(omniwbc_test_support STATIC support/alloc_counter.cpp support/test_robots.cpp)
target_include_directories(omniwbc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(omniwbc_test_support PUBLIC omniwbc GTest::gtest)
target_compile_definitions(omniwbc_test_support PUBLIC
  OMNIWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNIWBC_CLI="$<TARGET_FILE:omniwbc_cli>")

add_library(omniwbc_peers STATIC peers/peers.cpp)
target_include_directories(omniwbc_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(omniwbc_peers PUBLIC omniwbc mujoco::mujoco ${orocos_kdl_LIBRARIES})

function(omniwbc_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE omniwbc_test_support GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

omniwbc_test(test_kinematics kinematics/test_jacobian.cpp kinematics/test_dh_reference.cpp
  kinematics/test_realtime.cpp)
omniwbc_test(test_dynamics dynamics/test_dynamics_properties.cpp dynamics/test_task_space.cpp
  dynamics/test_realtime_dynamics.cpp dynamics/test_coriolis_product.cpp)
omniwbc_test(test_mecanum kinematics/test_mecanum.cpp)
omniwbc_test(test_description description/test_yaml_errors.cpp description/test_urdf.cpp)
omniwbc_test(test_identification identification/test_com_from_wheel_loads.cpp
  identification/test_inertial_identification.cpp)
omniwbc_test(test_control control/test_pose_error.cpp control/test_damping_design.cpp
  control/test_impedance_closed_loop.cpp control/test_trajectory.cpp control/test_controller.cpp)
omniwbc_test(test_sim sim/test_simulator.cpp sim/test_thesis_scenarios.cpp)
omniwbc_test(test_safety safety/test_safe_motion_unit.cpp)
omniwbc_test(test_cli apps/test_cli.cpp apps/test_sim_cli.cpp apps/test_safety_cli.cpp apps/test_mujoco_cli.cpp)
omniwbc_test(test_crosscheck crosscheck/test_peers.cpp)
target_link_libraries(test_crosscheck PRIVATE omniwbc_peers)
omniwbc_test(test_wheel_joints dynamics/test_wheel_joints.cpp)
target_link_libraries(test_wheel_joints PRIVATE omniwbc_peers)
add_dependencies(test_cli omniwbc_cli)

add_test(NAME install.find_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_check)

# The report in a real browser (headless Chromium from Debian).
add_test(NAME report.browser_headless_chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_test.sh $<TARGET_FILE:omniwbc_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/browser_check)
set_tests_properties(report.browser_headless_chromium PROPERTIES TIMEOUT 300)

# The MuJoCo engine (issue 8).
omniwbc_test(test_mujoco mujoco/test_mujoco_engine.cpp)
target_link_libraries(test_mujoco PRIVATE omniwbc_mujoco)

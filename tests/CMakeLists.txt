find_package(GTest REQUIRED)
if(OMNIWBC_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
endif()
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

add_library(omniwbc_test_support STATIC support/alloc_counter.cpp support/test_robots.cpp)
target_include_directories(omniwbc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(omniwbc_test_support PUBLIC omniwbc GTest::gtest)
target_compile_definitions(omniwbc_test_support PUBLIC
  OMNIWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMNIWBC_CLI="$<TARGET_FILE:omniwbc_cli>")

# The peer libraries (KDL, MuJoCo) of the cross-checks and benchmarks.
if(OMNIWBC_WITH_MUJOCO)
  add_library(omniwbc_peers STATIC peers/peers.cpp)
  target_include_directories(omniwbc_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(omniwbc_peers PUBLIC omniwbc mujoco::mujoco ${orocos_kdl_LIBRARIES})
endif()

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
omniwbc_test(test_io io/test_yaml_errors.cpp io/test_urdf.cpp io/test_export_urdf.cpp io/test_robot_size.cpp)
omniwbc_test(test_identification identification/test_com_from_wheel_loads.cpp
  identification/test_inertial_identification.cpp)
omniwbc_test(test_control control/test_pose_error.cpp control/test_damping_design.cpp
  control/test_impedance_closed_loop.cpp control/test_trajectory.cpp control/test_controller.cpp
  control/test_admittance.cpp control/test_mode_switch.cpp control/test_momentum_observer.cpp
  control/test_collision_detector.cpp control/test_collision_reaction.cpp)
omniwbc_test(test_sim sim/test_simulator.cpp sim/test_thesis_scenarios.cpp sim/test_sweep.cpp sim/test_collision.cpp
             sim/test_long_runs.cpp)
omniwbc_test(test_safety safety/test_safe_motion_unit.cpp)
# The Safe Motion Unit on the achieved speeds of every safety scenario (both engines with MuJoCo).
omniwbc_test(test_safety_scenarios sim/test_safety_scenarios.cpp)
if(OMNIWBC_WITH_MUJOCO)
  target_link_libraries(test_safety_scenarios PRIVATE omniwbc_mujoco)
  target_compile_definitions(test_safety_scenarios PRIVATE OMNIWBC_TEST_MUJOCO=1)
endif()
# Faults in the loop (docs/reliability.md) and the 10^6-cycle soak of the controller and the safety unit.
omniwbc_test(test_sim_faults sim/test_faults.cpp)
omniwbc_test(test_control_soak control/test_controller_soak.cpp)
if(OMNIWBC_WITH_MUJOCO)
  omniwbc_test(test_cli apps/test_cli.cpp apps/test_sim_cli.cpp apps/test_safety_cli.cpp apps/test_mujoco_cli.cpp
    apps/test_sweep_cli.cpp apps/test_output_cli.cpp)
  omniwbc_test(test_crosscheck crosscheck/test_peers.cpp)
  target_link_libraries(test_crosscheck PRIVATE omniwbc_peers)
  omniwbc_test(test_wheel_joints dynamics/test_wheel_joints.cpp)
  target_link_libraries(test_wheel_joints PRIVATE omniwbc_peers)
else()
  omniwbc_test(test_cli apps/test_cli.cpp apps/test_sim_cli.cpp apps/test_safety_cli.cpp apps/test_sweep_cli.cpp
    apps/test_output_cli.cpp)
endif()
add_dependencies(test_cli omniwbc_cli)
# A sharded sweep as a Slurm array job on a single-node cluster the test starts
# (Debian's slurmctld/slurmd and munge, loopback only): merged = one machine.
add_test(NAME sweep.slurm_array
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/slurm_array_test.sh $<TARGET_FILE:omniwbc_cli>
          ${PROJECT_SOURCE_DIR}/tests/data/sweep_small.yaml)
set_tests_properties(sweep.slurm_array PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)

add_test(NAME install.find_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_check)
if(NOT OMNIWBC_WITH_MUJOCO)
  set_tests_properties(install.find_package_consumer PROPERTIES ENVIRONMENT OMNIWBC_EXPECT_MUJOCO=0)
endif()

if(OMNIWBC_WITH_MUJOCO)  # its second half is the two-engine report
  # The report in a real browser (headless Chromium from Debian).
  add_test(NAME report.browser_headless_chromium
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_test.sh $<TARGET_FILE:omniwbc_cli> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/browser_check)
  set_tests_properties(report.browser_headless_chromium PROPERTIES TIMEOUT 300)
endif()

# The MuJoCo engine: its generated model against omniwbc's, the rollers, the error routing.
if(OMNIWBC_WITH_MUJOCO)
  omniwbc_test(test_mujoco mujoco/test_mujoco_engine.cpp mujoco/test_collision_contacts.cpp mujoco/test_mujoco_faults.cpp)
  target_link_libraries(test_mujoco PRIVATE omniwbc_mujoco)
endif()

# The public headers of omniwbc::core and omniwbc::io compile as C++17 (the
# ROS layer's standard: Debian's ROS message headers do not compile as C++20).
file(GLOB_RECURSE OMNIWBC_CXX17_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/include/omniwbc/*.hpp)
list(FILTER OMNIWBC_CXX17_HEADERS EXCLUDE REGEX "^omniwbc/mujoco/")
set(OMNIWBC_CXX17_TU "// Generated: every core and io public header, compiled as C++17.\n")
foreach(h IN LISTS OMNIWBC_CXX17_HEADERS)
  string(APPEND OMNIWBC_CXX17_TU "#include <${h}>\n")
endforeach()
string(APPEND OMNIWBC_CXX17_TU "int main() { return 0; }\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cxx17_headers.cpp CONTENT "${OMNIWBC_CXX17_TU}")
add_executable(test_cxx17_headers ${CMAKE_CURRENT_BINARY_DIR}/cxx17_headers.cpp)
target_link_libraries(test_cxx17_headers PRIVATE omniwbc_core omniwbc_io)
set_target_properties(test_cxx17_headers PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(test_cxx17_headers PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME architecture.headers_compile_as_cxx17 COMMAND test_cxx17_headers)

# The layers depend one way (docs/architecture.md), checked on the sources and
# on the build's targets.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.layers
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_architecture.py
          --source ${PROJECT_SOURCE_DIR} --targets ${PROJECT_BINARY_DIR}/architecture/targets.txt)

# The sanitizer build (OMNIWBC_SANITIZE, scripts/test_sanitizers.sh): ASan owns
# malloc, so the allocation counter counts through ASan's allocation hooks
# instead of replacing malloc (support/alloc_counter_asan.cpp).
if(OMNIWBC_SANITIZE)
  set_property(TARGET omniwbc_test_support PROPERTY SOURCES support/alloc_counter_asan.cpp support/test_robots.cpp)
endif()

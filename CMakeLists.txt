cmake_minimum_required(VERSION 3.25)
project(omniwbc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(OMNIWBC_BUILD_TESTS "Build the test suite" ON)
option(OMNIWBC_BUILD_BENCHMARKS "Build omniwbc_bench" ON)

# Sanitizer and fuzzing builds (docs/reliability.md), each in a tree of its own
# (scripts/test_sanitizers.sh: build-asan/ with g++; scripts/test_fuzz.sh:
# build-fuzz/ with clang-19): the libraries, the CLI and the unit tests (or the
# fuzz targets of fuzz/), without the benchmarks, ROS, Python and LTO.
option(OMNIWBC_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer build (no benchmarks, ROS, Python)" OFF)
option(OMNIWBC_FUZZ "libFuzzer targets of fuzz/ (clang; no tests, benchmarks, ROS, Python)" OFF)
if(OMNIWBC_SANITIZE OR OMNIWBC_FUZZ)
  set(OMNIWBC_BUILD_BENCHMARKS OFF)
  set(OMNIWBC_WITH_ROS OFF)
  set(OMNIWBC_WITH_PYTHON OFF)
  set(OMNIWBC_LTO OFF)
  # Every UB report is an error (no recovery), and leaks are reported (ASAN_OPTIONS=detect_leaks=1).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(OMNIWBC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OMNIWBC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-19")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(OMNIWBC_BUILD_TESTS OFF)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# The default robot is embedded in the library.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/robots/rbkairos_panda.yaml OMNIWBC_DEFAULT_ROBOT_YAML)
configure_file(cmake/default_robot.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_robot.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS robots/rbkairos_panda.yaml)

# Three libraries, one package (docs/architecture.md):
#   omniwbc::core   spatial, model, kinematics, dynamics, control, safety,
#                   identification, the built-in simulator: Eigen only
#   omniwbc::io     every file reader and writer: yaml-cpp, urdfdom, fmt, nlohmann-json
#   omniwbc::mujoco the MuJoCo engine (OMNIWBC_WITH_MUJOCO)
# omniwbc::omniwbc links all that were built.
option(OMNIWBC_WITH_MUJOCO "Build the MuJoCo engine (omniwbc::mujoco)" ON)

add_library(omniwbc_core
  src/core/status.cpp
  src/spatial/se3.cpp
  src/spatial/jacobi_eigen.cpp
  src/model/model.cpp
  src/model/model_builder.cpp
  src/model/inertia_check.cpp
  src/model/point_of_interest.cpp
  src/model/arm_only.cpp
  src/model/wheel_joints.cpp
  src/kinematics/forward_kinematics.cpp
  src/kinematics/jacobian.cpp
  src/kinematics/mecanum.cpp
  src/dynamics/spatial_kinematics.cpp
  src/dynamics/rigid_body_dynamics.cpp
  src/dynamics/coriolis_matrix.cpp
  src/dynamics/sub_bodies.cpp
  src/dynamics/task_space.cpp
  src/identification/com_from_wheel_loads.cpp
  src/identification/inertial_identification.cpp
  src/control/pose_error.cpp
  src/control/damping_design.cpp
  src/control/impedance_law.cpp
  src/control/admittance.cpp
  src/control/trajectory.cpp
  src/control/controller_config.cpp
  src/control/controller.cpp
  src/control/mode_switch.cpp
  src/control/collision_reaction.cpp
  src/estimation/momentum_observer.cpp
  src/estimation/collision_detector.cpp
  src/estimation/base_collision_detector.cpp
  src/safety/safety_curves.cpp
  src/safety/safe_motion_unit.cpp
  src/safety/safety_setup.cpp
  src/sim/plant.cpp
  src/sim/scenario.cpp
  src/sim/scenario_trajectory.cpp
  src/sim/wrench_profile.cpp
  src/sim/sensor.cpp
  src/sim/sim_log.cpp
  src/sim/simulator.cpp
  src/sim/metrics.cpp
  src/sim/metrics_accumulator.cpp
  src/sim/sweep.cpp
  src/sim/sweep_runner.cpp
)
add_library(omniwbc::core ALIAS omniwbc_core)
set_target_properties(omniwbc_core PROPERTIES EXPORT_NAME core)
target_include_directories(omniwbc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# (std::thread in the sweep runner needs no library: glibc >= 2.34 holds pthreads.)
target_link_libraries(omniwbc_core PUBLIC Eigen3::Eigen)
# No errno from math functions: lets the compiler fuse sin/cos and inline sqrt.
target_compile_options(omniwbc_core PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)

add_library(omniwbc_io
  src/io/yaml_reader.cpp
  src/io/yaml_robot_loader.cpp
  src/io/poi_reader.cpp
  src/io/urdf_robot_loader.cpp
  src/io/mjcf_writer.cpp
  src/io/export_mjcf.cpp
  src/io/export_mjcf_mecanum.cpp
  src/io/export_urdf.cpp
  src/io/scenario_loader.cpp
  src/io/safety_curve_file.cpp
  src/io/safety_reader.cpp
  src/io/wheel_load_file.cpp
  src/io/motion_log.cpp
  src/io/run_files.cpp
  src/io/csv_log.cpp
  src/io/sweep_reader.cpp
  src/io/sweep_study.cpp
  src/io/sweep_table.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/default_robot.cpp
)
add_library(omniwbc::io ALIAS omniwbc_io)
set_target_properties(omniwbc_io PROPERTIES EXPORT_NAME io)
target_link_libraries(omniwbc_io PUBLIC omniwbc_core nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt ${urdfdom_LIBRARIES})
target_include_directories(omniwbc_io SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_options(omniwbc_io PRIVATE -Wall -Wextra -Wpedantic)

# The layers link one way (core <- io <- mujoco): checked here and by the
# architecture.layers test (scripts/check_architecture.py).
get_target_property(OMNIWBC_CORE_LINKS omniwbc_core LINK_LIBRARIES)
if(NOT OMNIWBC_CORE_LINKS STREQUAL "Eigen3::Eigen")
  message(FATAL_ERROR "omniwbc::core must link Eigen only, links: ${OMNIWBC_CORE_LINKS}")
endif()

# Link-time optimisation lets the dynamics inline the kinematics across files.
# Fat LTO objects keep the installed static library usable without LTO.
option(OMNIWBC_LTO "Link-time optimisation of Release builds" ON)
include(CheckIPOSupported)
check_ipo_supported(RESULT OMNIWBC_IPO OUTPUT OMNIWBC_IPO_MESSAGE LANGUAGES CXX)
function(omniwbc_enable_ipo target)
  if(OMNIWBC_LTO AND OMNIWBC_IPO AND CMAKE_BUILD_TYPE STREQUAL "Release")
    set_property(TARGET ${target} PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
    target_compile_options(${target} PRIVATE -ffat-lto-objects)
  endif()
endfunction()
omniwbc_enable_ipo(omniwbc_core)

# The MuJoCo engine (docs/mujoco.md): its own library, so the core needs no MuJoCo.
set(OMNIWBC_COMPONENTS core io)
if(OMNIWBC_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
  find_package(PNG REQUIRED)
  find_package(OpenGL REQUIRED COMPONENTS EGL)
  add_library(omniwbc_mujoco
    src/mujoco/mujoco_messages.cpp
    src/mujoco/mujoco_engine.cpp
    src/mujoco/offscreen_renderer.cpp
    src/mujoco/png_file.cpp)
  add_library(omniwbc::mujoco ALIAS omniwbc_mujoco)
  set_target_properties(omniwbc_mujoco PROPERTIES EXPORT_NAME mujoco)
  target_link_libraries(omniwbc_mujoco PUBLIC omniwbc_core mujoco::mujoco PRIVATE omniwbc_io fmt::fmt PNG::PNG OpenGL::EGL)
  target_compile_options(omniwbc_mujoco PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(omniwbc_mujoco PUBLIC OMNIWBC_HAS_MUJOCO=1)
  list(APPEND OMNIWBC_COMPONENTS mujoco)
endif()

# Everything that was built, under one name.
add_library(omniwbc INTERFACE)
add_library(omniwbc::omniwbc ALIAS omniwbc)
target_link_libraries(omniwbc INTERFACE omniwbc_core omniwbc_io)
if(OMNIWBC_WITH_MUJOCO)
  target_link_libraries(omniwbc INTERFACE omniwbc_mujoco)
endif()

# The report's replay script is embedded in the tool.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/apps/omniwbc/report/viewer.js OMNIWBC_VIEWER_JS)
configure_file(cmake/report_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS apps/omniwbc/report/viewer.js)

add_executable(omniwbc_cli apps/omniwbc/main.cpp apps/omniwbc/cli_common.cpp apps/omniwbc/out_folder.cpp
  apps/omniwbc/cmd_kin.cpp
  apps/omniwbc/cmd_info.cpp apps/omniwbc/cmd_dyn.cpp apps/omniwbc/cmd_export.cpp
  apps/omniwbc/cmd_identify.cpp apps/omniwbc/cmd_sim.cpp apps/omniwbc/cmd_sweep.cpp apps/omniwbc/interrupt.cpp apps/omniwbc/cmd_safety.cpp
  apps/omniwbc/report/plots.cpp apps/omniwbc/report/report_html.cpp apps/omniwbc/report/sweep_report.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp)
target_compile_definitions(omniwbc_cli PRIVATE
  OMNIWBC_DEMO_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/scenarios/thesis/whole_body_push.yaml")
set_target_properties(omniwbc_cli PROPERTIES OUTPUT_NAME omniwbc RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(omniwbc_cli PRIVATE omniwbc_core omniwbc_io nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
if(OMNIWBC_WITH_MUJOCO)
  target_sources(omniwbc_cli PRIVATE apps/omniwbc/report/scene_frames.cpp)
  target_link_libraries(omniwbc_cli PRIVATE omniwbc_mujoco)
endif()
target_compile_options(omniwbc_cli PRIVATE -Wall -Wextra)
omniwbc_enable_ipo(omniwbc_cli)

if(OMNIWBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMNIWBC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The ROS 1 nodes (docs/ros.md), from Debian's ROS packages: on when roscpp
# is installed (scripts/install_deps.sh installs it), C++17 like ROS itself.
find_package(PkgConfig QUIET)
set(OMNIWBC_ROS_FOUND OFF)
if(PkgConfig_FOUND)
  pkg_check_modules(OMNIWBC_ROSCPP QUIET roscpp tf2_ros)
  if(OMNIWBC_ROSCPP_FOUND AND EXISTS /usr/lib/gencpp/gen_cpp.py AND EXISTS /usr/lib/genpy/genmsg_py.py)
    set(OMNIWBC_ROS_FOUND ON)
  endif()
endif()
option(OMNIWBC_WITH_ROS "Build the ROS 1 nodes (ros/)" ${OMNIWBC_ROS_FOUND})
if(OMNIWBC_WITH_ROS)
  add_subdirectory(ros)
endif()

# The Python bindings (docs/python.md), for Debian's /usr/bin/python3.
option(OMNIWBC_WITH_PYTHON "Build the Python module omniwbc (pybind11)" ON)
if(OMNIWBC_WITH_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
  endif()
  add_subdirectory(python)
endif()

# What each library links, for the architecture.layers test (scripts/check_architecture.py).
set(OMNIWBC_TARGET_LINKS "")
foreach(t omniwbc_core omniwbc_io omniwbc_mujoco)
  if(TARGET ${t})
    get_target_property(_links ${t} LINK_LIBRARIES)
    string(REPLACE ";" " " _links "${_links}")
    string(APPEND OMNIWBC_TARGET_LINKS "${t}: ${_links}\n")
  endif()
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/architecture/targets.txt "${OMNIWBC_TARGET_LINKS}")

# Installation and find_package(omniwbc [COMPONENTS core io mujoco]).
include(CMakePackageConfigHelpers)
set(OMNIWBC_INSTALL_TARGETS omniwbc_core omniwbc_io omniwbc)
if(OMNIWBC_WITH_MUJOCO)
  list(APPEND OMNIWBC_INSTALL_TARGETS omniwbc_mujoco)
endif()
install(TARGETS ${OMNIWBC_INSTALL_TARGETS} EXPORT omniwbcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS omniwbc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/omniwbc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN mujoco EXCLUDE)
if(OMNIWBC_WITH_MUJOCO)
  install(DIRECTORY include/omniwbc/mujoco DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/omniwbc)
endif()
install(DIRECTORY robots DESTINATION ${CMAKE_INSTALL_DATADIR}/omniwbc)
install(EXPORT omniwbcTargets NAMESPACE omniwbc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omniwbc)
configure_package_config_file(cmake/omniwbcConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/omniwbcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omniwbc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/omniwbcConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/omniwbcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/omniwbcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omniwbc)

# The libFuzzer targets (fuzz/, OMNIWBC_FUZZ).
if(OMNIWBC_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

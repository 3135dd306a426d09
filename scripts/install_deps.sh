#!/usr/bin/env bash
# Installs every Debian 12 package omniwbc needs to build, test and benchmark.
# Run as root (or with sudo). Idempotent.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
PKGS=(
  build-essential cmake pkg-config git
  libtsan2               # ThreadSanitizer runtime (ros.PublishThreadTsan; g++ pulls it in too)
  libeigen3-dev          # linear algebra (Eigen 3.4)
  libyaml-cpp-dev        # robot and scenario files
  nlohmann-json3-dev     # JSON output
  libcli11-dev           # command-line parsing
  libfmt-dev             # formatting
  libgtest-dev libgmock-dev  # unit tests
  libbenchmark-dev       # benchmarks
  liburdfdom-dev         # URDF import
  libmujoco-dev          # cross-check and physics simulation (MuJoCo 2.2.2)
  libqhull-dev           # libmujoco-dev's CMake config names its headers
  liborocos-kdl-dev      # cross-check of the arm chain (KDL)
  gnuplot-nox            # the simulator's report plots (omniwbc sim)
  fonts-dejavu-core      # the plots' font
  chromium               # the report's headless browser test
  libegl-dev libegl-mesa0 libgl1-mesa-dri  # MuJoCo's offscreen rendering (EGL, Mesa's software renderer)
  libpng-dev             # the MuJoCo frames as PNG
  ffmpeg                 # the MuJoCo frames as a video in the report
  python3-dev pybind11-dev   # the Python bindings (for Debian's /usr/bin/python3)
  python3-numpy python3-pytest python3-matplotlib  # their arrays, tests and examples
  # ROS 1 (Debian's own packages, docs/ros.md): roscpp, rospy, roslaunch, rostest,
  # message generation, the standard messages for C++ and Python, tf2
  ros-base catkin ros-message-generation libroscpp-dev python3-rostest libtf2-ros-dev
  libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev libstd-srvs-dev libvisualization-msgs-dev
  ros-std-msgs ros-geometry-msgs ros-sensor-msgs ros-nav-msgs ros-std-srvs ros-visualization-msgs
  python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-nav-msgs python3-std-srvs
  # live reconfiguration (dynamic_reconfigure 1.7.3: C++ server, its Python client for the tests),
  # /diagnostics, rviz markers from Python
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  libdiagnostic-msgs-dev ros-diagnostic-msgs python3-diagnostic-msgs python3-visualization-msgs
  # rviz (sim.launch rviz:=true), the links' TF from the exported URDF, tf2 in the
  # Python tests (ros.sim_tf), and the screenshot's virtual display (scripts/ros_screenshot.sh)
  rviz ros-robot-state-publisher python3-tf2-ros xvfb xauth
  # sweeps on a batch system (docs/sweeps.md): Slurm 22.05 and its MUNGE authentication,
  # for the single-node test cluster of scripts/slurm/local_cluster.sh (no systemd units used)
  slurmctld slurmd slurm-client munge
  # fuzzing (scripts/test_fuzz.sh, docs/reliability.md "Fuzzing"): clang 19 and its libFuzzer
  # (the fuzz targets build with -fsanitize=fuzzer,address,undefined)
  clang-19 libfuzzer-19-dev libclang-rt-19-dev   # libclang-rt: its sanitizer and libFuzzer runtimes
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "omniwbc: all build dependencies are installed"

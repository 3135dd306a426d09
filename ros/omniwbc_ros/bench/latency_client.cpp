// omniwbc_ros_latency: the controller node's reaction time on loopback (docs/ros.md,
// "Latency"). Publishes joint_states and odom at ~rate (a still robot at the
// scenario's start state) to an omniwbc_controller running with
// ~trigger:=joint_states ~state_every:=1 (one cycle per joint state, as under a
// hardware loop) and times, per joint state, (a) the round trip from publishing
// it to receiving the ~state of the cycle that used it (matched by
// ControllerState.input_stamp; the state is published right after the commands)
// and (b) the node's own cycle time (ControllerState.cycle_time: the joint
// state's callback to the commands handed to the publish thread): median, 99th and 99.9th
// percentile, maximum, and the cycles missed (no state back, or a round trip
// longer than one period). Not a test: a benchmark.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <omniwbc_msgs/ControllerState.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include "omniwbc/core/error.hpp"
#include "ros_conversions.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  std::mutex mutex;
  std::vector<std::pair<ros::Time, Clock::time_point>> sent;  // per joint state: its stamp, when published
  std::vector<double> round_trip, cycle;                     // s, per state back
  std::size_t commands = 0;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "omniwbc_ros_latency");
  ros::NodeHandle nh, pnh("~");
  double seconds = 60.0, rate = 1000.0, warmup = 2.0;
  pnh.param("duration", seconds, seconds);
  pnh.param("rate", rate, rate);
  pnh.param("warmup", warmup, warmup);
  omniwbc::Scenario sc;
  try {
    sc = omniwbc::ros_adapter::loadScenarioParam(pnh);
  } catch (const omniwbc::Error& e) {
    ROS_FATAL("omniwbc_ros_latency: %s", e.what());
    return 2;
  }
  const omniwbc::Model& m = *sc.model;
  sensor_msgs::JointState js;
  js.name.assign(m.joint_names.begin() + m.n_base, m.joint_names.end());
  for (int j = 0; j < m.armDofs(); ++j) {
    js.position.push_back(sc.q0[m.n_base + j]);
    js.velocity.push_back(0.0);
  }
  nav_msgs::Odometry odom;
  odom.header.frame_id = "odom";
  odom.pose.pose.position.x = sc.q0[0];
  odom.pose.pose.position.y = sc.q0[1];
  odom.pose.pose.orientation.z = std::sin(sc.q0[2] / 2);
  odom.pose.pose.orientation.w = std::cos(sc.q0[2] / 2);

  Timing timing;
  const std::size_t n = static_cast<std::size_t>((seconds + warmup) * rate);
  timing.sent.reserve(n + 16);
  timing.round_trip.reserve(n + 16);
  timing.cycle.reserve(n + 16);
  ros::Subscriber sub = nh.subscribe<std_msgs::Float64MultiArray>(
      "arm_effort_command", 100,
      [&timing](const std_msgs::Float64MultiArray::ConstPtr&) {
        std::lock_guard<std::mutex> lock(timing.mutex);
        ++timing.commands;
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Subscriber state_sub = nh.subscribe<omniwbc_msgs::ControllerState>(
      "controller_state", 100,
      [&timing](const omniwbc_msgs::ControllerState::ConstPtr& s) {
        const Clock::time_point now = Clock::now();
        std::lock_guard<std::mutex> lock(timing.mutex);
        const auto it = std::lower_bound(timing.sent.begin(), timing.sent.end(), s->input_stamp,
                                         [](const auto& e, const ros::Time& t) { return e.first < t; });
        if (it == timing.sent.end() || it->first != s->input_stamp) return;  // a state from before
        timing.round_trip.push_back(std::chrono::duration<double>(now - it->second).count());
        timing.cycle.push_back(s->cycle_time);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Publisher js_pub = nh.advertise<sensor_msgs::JointState>("joint_states", 100);
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("odom", 100);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const auto t_wait = Clock::now();
  while (ros::ok() && (js_pub.getNumSubscribers() == 0 || state_sub.getNumPublishers() == 0)) {
    if (Clock::now() - t_wait > std::chrono::seconds(30)) {
      ROS_FATAL("omniwbc_ros_latency: no omniwbc_controller on joint_states / arm_effort_command after 30 s");
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  Clock::time_point next = Clock::now();
  for (std::size_t k = 0; k < n && ros::ok(); ++k) {
    std::this_thread::sleep_until(next);
    next += period;
    odom.header.stamp = js.header.stamp = ros::Time::now();
    odom_pub.publish(odom);  // first: the controller cycles on the joint state
    {
      std::lock_guard<std::mutex> lock(timing.mutex);
      timing.sent.emplace_back(js.header.stamp, Clock::now());
    }
    js_pub.publish(js);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  spinner.stop();
  std::lock_guard<std::mutex> lock(timing.mutex);
  const std::size_t skip = static_cast<std::size_t>(warmup * rate);
  auto tail = [skip](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + static_cast<long>(std::min(skip, v.size())), v.end());
  };
  const std::vector<double> rt = tail(timing.round_trip), cyc = tail(timing.cycle);
  const double p = 1.0 / rate;
  const std::size_t sent = timing.sent.size() - std::min(skip, timing.sent.size());
  const std::size_t late = static_cast<std::size_t>(std::count_if(rt.begin(), rt.end(), [p](double x) { return x > p; }));
  const std::size_t lost = sent > rt.size() ? sent - rt.size() : 0;
  auto row = [](const char* what, const std::vector<double>& v, const std::string& missed) {
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %s |\n", what, 1e6 * percentile(v, 0.5), 1e6 * percentile(v, 0.99),
                1e6 * percentile(v, 0.999), v.empty() ? 0.0 : 1e6 * *std::max_element(v.begin(), v.end()),
                missed.c_str());
  };
  std::printf("omniwbc_ros_latency: %zu joint states at %.0f Hz over %.0f s (after %.0f s warm-up); %zu commands, "
              "%zu states back\n",
              sent, rate, seconds, warmup, timing.commands, rt.size());
  std::printf("| %s | median (us) | p99 (us) | p99.9 (us) | max (us) | missed |\n", "on loopback");
  std::printf("|---|---|---|---|---|---|\n");
  row("joint state published -> its cycle's ~state received", rt,
      std::to_string(late) + " over " + std::to_string(static_cast<int>(1e3 * p)) + " ms, " + std::to_string(lost) +
          " lost");
  row("in the node: joint state callback -> commands handed to the publish thread", cyc, "");
  return 0;
}

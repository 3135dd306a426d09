#pragma once
// The controller node's outputs (docs/ros.md, "The 1 kHz path"): the cycle
// copies its commands, ~state and the TF of frame D into preallocated buffers
// and a PublishThread publishes them, so that the control thread allocates
// nothing (roscpp's publish() does: it is called on the publish thread only).
// The sinks are the node's publishers, or a test's recorders.
#include <functional>

#include <geometry_msgs/TransformStamped.h>

#include "controller_adapter.hpp"
#include "publish_thread.hpp"

namespace omniwbc::ros_adapter {

struct OutputSinks {
  std::function<void(const std_msgs::Float64MultiArray&)> effort, wheel_speeds;
  std::function<void(const geometry_msgs::Twist&)> cmd_vel;
  std::function<void(const omniwbc_msgs::ControllerState&)> state;
  std::function<void(const geometry_msgs::TransformStamped&)> desired_tf;  ///< world -> omniwbc_desired
};

class ControllerOutputs {
 public:
  /// Buffers sized from the adapter's messages; then start().
  ControllerOutputs(const ControllerAdapter& adapter, OutputSinks sinks);
  void start() { thread_.start(); }
  void stop() { thread_.stop(); }

  /// Control thread, after a cycle: the arm effort, cmd_vel and the wheel speeds.
  void commands(const ControllerAdapter& adapter) noexcept;
  /// Control thread, after fillState: ~state and the TF of D (tf2 refuses a
  /// second transform with the same stamp: with use_sim_time the clock can
  /// stand still for a few cycles when the simulator runs slow).
  void state(const ControllerAdapter& adapter) noexcept;

  /// Messages overwritten before the publish thread took them.
  unsigned long overwritten() const noexcept { return thread_.overwritten(); }

 private:
  PublishThread thread_;
  LatestMessage<std_msgs::Float64MultiArray>* effort_;
  LatestMessage<geometry_msgs::Twist>* cmd_vel_;
  LatestMessage<std_msgs::Float64MultiArray>* wheels_;
  LatestMessage<omniwbc_msgs::ControllerState>* state_;
  LatestMessage<geometry_msgs::TransformStamped>* tf_;
  ros::Time last_tf_stamp_;
};

}  // namespace omniwbc::ros_adapter

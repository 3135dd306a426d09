#include "controller_outputs.hpp"

namespace omniwbc::ros_adapter {

ControllerOutputs::ControllerOutputs(const ControllerAdapter& a, OutputSinks s) {
  // In the order a robot needs them: the arm, the base, then what is for people.
  effort_ = &thread_.add(a.effort(), std::move(s.effort));
  cmd_vel_ = &thread_.add(a.cmdVel(), std::move(s.cmd_vel));
  wheels_ = &thread_.add(a.wheelSpeeds(), std::move(s.wheel_speeds));
  state_ = &thread_.add(a.state(), std::move(s.state));
  const omniwbc_msgs::ControllerState& proto = a.state();
  state_->forEachBuffer([&proto](omniwbc_msgs::ControllerState& m) {  // as the adapter reserves them
    m.status.reserve(proto.status.capacity());
    m.fault.reserve(proto.fault.capacity());
    m.mode.reserve(proto.mode.capacity());
    m.collision_joint.reserve(proto.collision_joint.capacity());
    m.reaction.reserve(proto.reaction.capacity());
  });
  geometry_msgs::TransformStamped t;
  t.header = a.state().header;
  t.child_frame_id = "omniwbc_desired";
  tf_ = &thread_.add(t, std::move(s.desired_tf));
}

void ControllerOutputs::commands(const ControllerAdapter& a) noexcept {
  effort_->back() = a.effort();  // same sizes as the buffers: copies, no allocation
  effort_->commit();
  cmd_vel_->back() = a.cmdVel();
  cmd_vel_->commit();
  wheels_->back() = a.wheelSpeeds();
  wheels_->commit();
  thread_.notify();
}

void ControllerOutputs::state(const ControllerAdapter& a) noexcept {
  state_->back() = a.state();
  state_->commit();
  // A clock that jumped back (a bag looping, a simulator restarted): start again from it.
  if (a.state().header.stamp < last_tf_stamp_) last_tf_stamp_ = ros::Time();
  if (a.state().header.stamp > last_tf_stamp_) {
    last_tf_stamp_ = a.state().header.stamp;
    geometry_msgs::TransformStamped& t = tf_->back();
    t.header.stamp = a.state().header.stamp;
    t.transform = a.desiredTransform();
    tf_->commit();
  }
  thread_.notify();
}

}  // namespace omniwbc::ros_adapter

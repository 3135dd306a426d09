// omniwbc_controller: the whole-body impedance controller as a ROS 1 node
// (docs/ros.md). A thin adapter: the law is omniwbc::ModeSwitchingController
// inside ControllerAdapter (messages in and out, allocation-free cycle); this
// file is the plumbing, named the way franka_ros' Cartesian impedance example
// and Robotnik's base interface name things.
//
// in:  joint_states (sensor_msgs/JointState, arm joints by name), odom
//      (nav_msgs/Odometry: x, y, yaw and the base twist in V), ~equilibrium_pose
//      (geometry_msgs/PoseStamped), ~trajectory (omniwbc_msgs/TrajectoryGoal: a goal
//      with a duration and a time law), ~path (nav_msgs/Path: the poses in turn), ~speed_scaling and ~speed_limit
//      (std_msgs/Float64, from the safety node), ~external_wrench (WrenchStamped),
//      ~expected_interaction (std_msgs/Bool: no collision detection while true and
//      repeated within ~expected_interaction_timeout)
// out: ~arm_effort_command (std_msgs/Float64MultiArray, ros_control's
//      JointGroupEffortController convention), ~cmd_vel (geometry_msgs/Twist in V),
//      ~wheel_speeds, ~state (omniwbc_msgs/ControllerState), /diagnostics, TF of D
// srv: ~set_stiffness (the full 6 x 6 K), ~clear_collision (std_srvs/Trigger: end a
//      detection's reaction); dynamic_reconfigure (cfg/Impedance.cfg):
//      translational/rotational/nullspace stiffness, damping ratio, mode
// ~trigger: timer (a steady timer at ~rate) or joint_states (one cycle per
//      joint state, like a hardware loop).
#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/TransformStamped.h>
#include <omniwbc_msgs/SetStiffness.h>
#include <omniwbc_ros/ImpedanceConfig.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "controller_adapter.hpp"
#include "controller_outputs.hpp"
#include "omniwbc/core/error.hpp"

namespace omniwbc::ros_adapter {
namespace {

ControllerParams readParams(const ros::NodeHandle& pnh) {
  ControllerParams p;
  pnh.param("rate", p.rate, p.rate);
  pnh.param("state_timeout", p.state_timeout, p.state_timeout);
  pnh.param("expected_interaction_timeout", p.expected_interaction_timeout, p.expected_interaction_timeout);
  pnh.param("speed_scaling_timeout", p.scaling_timeout, p.scaling_timeout);
  pnh.param("wrench_timeout", p.wrench_timeout, p.wrench_timeout);
  pnh.param("mode_blend_time", p.blend_time, p.blend_time);
  pnh.param("state_every", p.state_every, p.state_every);
  pnh.param("world_frame", p.world_frame, p.world_frame);
  pnh.param("path_v_max", p.limits.v_max, p.limits.v_max);
  pnh.param("path_a_max", p.limits.a_max, p.limits.a_max);
  pnh.param("path_w_max", p.limits.w_max, p.limits.w_max);
  pnh.param("path_alpha_max", p.limits.alpha_max, p.limits.alpha_max);
  std::string policy = "refuse";
  pnh.param("duration_policy", policy, policy);
  if (policy == "refuse")
    p.duration_policy = DurationPolicy::Refuse;
  else if (policy == "stretch")
    p.duration_policy = DurationPolicy::Stretch;
  else if (policy == "keep")
    p.duration_policy = DurationPolicy::Keep;
  else
    throw Error("~duration_policy", "'" + policy + "' is not one of: refuse, stretch, keep");
  pnh.param("translational_stiffness", p.translational_stiffness, -1.0);  // franka_ros' names; < 0: the scenario's
  pnh.param("rotational_stiffness", p.rotational_stiffness, -1.0);
  pnh.param("subtract_gravity", p.subtract_gravity, p.subtract_gravity);
  pnh.param("measured_torque", p.measured_torque, p.measured_torque);
  return p;
}

/// The latest transform from `frame` to `world` in the TF buffer, without waiting.
bool lookup(const tf2_ros::Buffer& tf, const std::string& world, const std::string& frame,
            geometry_msgs::TransformStamped& t, std::string& why) {
  try {
    t = tf.lookupTransform(world, frame, ros::Time(0));
    return true;
  } catch (const std::exception& e) {
    why = "no transform from '" + frame + "' to '" + world + "': " + e.what();
    return false;
  }
}

/// p (in the transform's child frame) in its parent frame.
void applyTransform(const geometry_msgs::TransformStamped& t, geometry_msgs::Pose& p) {
  const Eigen::Quaterniond qt = toQuaternion(t.transform.rotation);
  const Vec3 pt(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
  p = toPose(pt + qt * toVec3(p.position), qt * toQuaternion(p.orientation));
}

/// The pose p (in frame h.frame_id) in `world` from the TF buffer, without waiting.
bool toWorld(const tf2_ros::Buffer& tf, const std::string& world, const std_msgs::Header& h, geometry_msgs::Pose& p,
             std::string& why) {
  geometry_msgs::TransformStamped t;
  if (!lookup(tf, world, h.frame_id, t, why)) return false;
  applyTransform(t, p);
  return true;
}

/// The scenario of ~scenario, its robot replaced by ~robot_description's if set.
Scenario scenarioOf(const ros::NodeHandle& pnh) {
  Scenario sc = loadScenarioParam(pnh);
  applyRobotDescriptionParam(pnh, sc);
  return sc;
}

/// ~realtime_priority > 0: every thread of the node (the spinner that runs the
/// cycle and roscpp's timer thread, all started by now) under SCHED_FIFO at that
/// priority, as franka_ros' control loop runs; needs root or CAP_SYS_NICE (a
/// refusal is a warning: the node runs on). The text for the start-up line.
std::string realtimeScheduling(int priority) {
  if (priority <= 0) return "";
  sched_param sp{};
  sp.sched_priority = std::min(priority, sched_get_priority_max(SCHED_FIFO));
  int threads = 0;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    if (sched_setscheduler(tid, SCHED_FIFO, &sp) != 0) {
      ROS_WARN("omniwbc_controller: ~realtime_priority %d refused (%s): running without real-time scheduling",
               priority, std::strerror(errno));
      return "";
    }
    ++threads;
  }
  return ", SCHED_FIFO " + std::to_string(sp.sched_priority) + " on " + std::to_string(threads) + " threads";
}

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), adapter_(scenarioOf(pnh), readParams(pnh)),
        effort_pub_(pnh_.advertise<std_msgs::Float64MultiArray>("arm_effort_command", 1)),
        cmd_vel_pub_(pnh_.advertise<geometry_msgs::Twist>("cmd_vel", 1)),
        wheel_pub_(pnh_.advertise<std_msgs::Float64MultiArray>("wheel_speeds", 1)),
        state_pub_(pnh_.advertise<omniwbc_msgs::ControllerState>("state", 10)),
        outputs_(adapter_, sinks()) {
    const ControllerParams& p = adapter_.params();
    std::string trigger = "timer";
    pnh_.param<std::string>("trigger", trigger, trigger);
    if (trigger != "timer" && trigger != "joint_states")
      throw Error("omniwbc_controller", "~trigger '" + trigger + "' is not one of: timer, joint_states");
    on_joint_states_ = trigger == "joint_states";
    js_sub_ = nh_.subscribe("joint_states", 10, &ControllerNode::jointStates, this, ros::TransportHints().tcpNoDelay());
    odom_sub_ = nh_.subscribe("odom", 10, &ControllerNode::odometry, this, ros::TransportHints().tcpNoDelay());
    goal_sub_ = pnh_.subscribe("equilibrium_pose", 1, &ControllerNode::equilibrium, this);
    traj_sub_ = pnh_.subscribe("trajectory", 1, &ControllerNode::trajectory, this);
    path_sub_ = pnh_.subscribe("path", 1, &ControllerNode::path, this);
    scale_sub_ = pnh_.subscribe("speed_scaling", 1, &ControllerNode::speedScaling, this);
    limit_sub_ = pnh_.subscribe("speed_limit", 1, &ControllerNode::speedLimit, this);
    wrench_sub_ = pnh_.subscribe("external_wrench", 1, &ControllerNode::externalWrench, this);
    expected_sub_ = pnh_.subscribe("expected_interaction", 1, &ControllerNode::expectedInteraction, this);
    clear_srv_ = pnh_.advertiseService("clear_collision", &ControllerNode::clearCollision, this);
    diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1);
    stiffness_srv_ = pnh_.advertiseService("set_stiffness", &ControllerNode::setStiffness, this);
    // The server starts from the parameters (franka's names, as launch files set
    // them) and the cfg's defaults; the mode from the scenario unless ~mode is given.
    last_mode_ = adapter_.controller().mode();
    if (!pnh_.hasParam("mode")) pnh_.setParam("mode", static_cast<int>(last_mode_));
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<omniwbc_ros::ImpedanceConfig>>(pnh_);
    reconfigure_->setCallback([this](omniwbc_ros::ImpedanceConfig& c, std::uint32_t) { reconfigure(c); });
    period_ = 1.0 / p.rate;
    // With ~trigger joint_states the timer is the watchdog: no joint state for
    // ~state_timeout, and it runs the cycle itself, which gives the safe output.
    timer_ = nh_.createSteadyTimer(ros::WallDuration(period_), &ControllerNode::tick, this);
    diag_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &ControllerNode::diagnostics, this);
    retry_timer_ = nh_.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) { retryPending(); });
    int priority = 0;
    pnh_.param("realtime_priority", priority, priority);
    const std::string scheduling = realtimeScheduling(priority);
    outputs_.start();  // after the scheduling: the publish thread runs at normal priority
    ROS_INFO("omniwbc_controller: mode %s, %.0f Hz (%s), state timeout %.3f s%s", modeName(adapter_.controller().mode()),
             p.rate, trigger.c_str(), p.state_timeout, scheduling.c_str());
  }
  // The thread stops before the publishers go. (At that point roscpp has shut
  // down: what is left in the buffers is not sent. A robot's own driver holds
  // the arm when the command stream stops, as franka's does.)
  ~ControllerNode() { outputs_.stop(); }

 private:
  OutputSinks sinks() {
    OutputSinks s;
    s.effort = [this](const std_msgs::Float64MultiArray& m) { effort_pub_.publish(m); };
    s.cmd_vel = [this](const geometry_msgs::Twist& m) { cmd_vel_pub_.publish(m); };
    s.wheel_speeds = [this](const std_msgs::Float64MultiArray& m) { wheel_pub_.publish(m); };
    s.state = [this](const omniwbc_msgs::ControllerState& m) { state_pub_.publish(m); };
    s.desired_tf = [this](const geometry_msgs::TransformStamped& t) { tf_.sendTransform(t); };
    return s;
  }

  void jointStates(const sensor_msgs::JointState& js) {
    const ros::WallTime received = ros::WallTime::now();
    adapter_.jointStates(js);
    if (on_joint_states_) cycle(received);
  }
  void odometry(const nav_msgs::Odometry& o) { adapter_.odometry(o); }

  void equilibrium(const geometry_msgs::PoseStamped& p) {
    omniwbc_msgs::TrajectoryGoal g;  // duration 0: the shortest path under ~path_*_max
    g.header = p.header;
    g.pose = p.pose;
    goal(g, "equilibrium_pose");
  }
  void trajectory(const omniwbc_msgs::TrajectoryGoal& g) { goal(g, "trajectory"); }

  void path(const nav_msgs::Path& p) {
    pending_goal_.reset();
    if (inWorld(p.header)) {
      pending_path_.reset();
      report("path", adapter_.path(p));
      return;
    }
    pending_path_ = p;
    waitForTransform("path");
  }

  /// A goal in S is taken at once. In another frame it goes through TF: the
  /// listener starts with the first such goal (it costs a thread and every /tf
  /// message), and a goal whose transform is not known yet is retried for 1 s.
  void goal(const omniwbc_msgs::TrajectoryGoal& g, const char* topic) {
    pending_path_.reset();
    if (inWorld(g.header)) {
      pending_goal_.reset();
      report(topic, adapter_.trajectory(g));
      return;
    }
    pending_goal_ = g;
    waitForTransform(topic);
  }

  bool inWorld(const std_msgs::Header& h) const {
    return h.frame_id.empty() || h.frame_id == adapter_.params().world_frame;
  }
  void waitForTransform(const char* topic) {
    if (!tf_listener_) tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);
    pending_topic_ = topic;
    pending_since_ = ros::WallTime::now();
    retryPending();
  }

  void retryPending() {
    if (!pending_goal_ && !pending_path_) return;
    const std::string& world = adapter_.params().world_frame;
    std::string why;
    bool ok = true;
    if (pending_goal_) {
      omniwbc_msgs::TrajectoryGoal w = *pending_goal_;
      ok = toWorld(tf_buffer_, world, w.header, w.pose, why);
      if (ok) report(pending_topic_, adapter_.trajectory(w));
    } else {
      nav_msgs::Path w = *pending_path_;
      for (std::size_t i = 0; i < w.poses.size(); ++i)
        if (!sameFrame(w.poses[i].header.frame_id, w.header.frame_id, world)) {  // before they become S
          report(pending_topic_, "pose " + std::to_string(i) + ": frame '" + w.poses[i].header.frame_id +
                                     "' is not the path's '" + w.header.frame_id + "'");
          pending_path_.reset();
          return;
        }
      geometry_msgs::TransformStamped t;
      ok = lookup(tf_buffer_, world, w.header.frame_id, t, why);  // one transform for every pose
      if (ok) {
        for (geometry_msgs::PoseStamped& ps : w.poses) {
          applyTransform(t, ps.pose);
          ps.header.frame_id.clear();  // now in S, as the path
        }
        w.header.frame_id = world;
        report(pending_topic_, adapter_.path(w));
      }
    }
    if (ok || (ros::WallTime::now() - pending_since_).toSec() > 1.0) {
      if (!ok) report(pending_topic_, why);
      pending_goal_.reset();
      pending_path_.reset();
    }
  }

  void report(const char* topic, const std::string& why) {
    if (!why.empty()) ROS_ERROR("omniwbc_controller: %s refused: %s", topic, why.c_str());
  }

  void speedScaling(const std_msgs::Float64& s) { adapter_.speedScaling(s.data, ros::WallTime::now()); }
  void speedLimit(const std_msgs::Float64& s) { adapter_.speedLimit(s.data); }
  void externalWrench(const geometry_msgs::WrenchStamped& w) {
    const std::string why = adapter_.externalWrench(w, ros::WallTime::now());
    if (!why.empty()) ROS_WARN_THROTTLE(1.0, "omniwbc_controller: external_wrench dropped: %s", why.c_str());
  }

  void expectedInteraction(const std_msgs::Bool& b) { adapter_.expectedInteraction(b.data, ros::WallTime::now()); }
  bool clearCollision(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    const bool had = adapter_.state().collision;
    adapter_.clearCollision();
    res.success = true;
    res.message = had ? "collision cleared; the set point holds" : "no collision";
    ROS_INFO("omniwbc_controller: ~clear_collision: %s", res.message.c_str());
    return true;
  }

  bool setStiffness(omniwbc_msgs::SetStiffness::Request& req, omniwbc_msgs::SetStiffness::Response& res) {
    Mat6 K;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) K(r, c) = req.stiffness[static_cast<std::size_t>(6 * r + c)];
    if (K.isZero(0.0))  // the diagonal form
      for (int i = 0; i < 6; ++i) K(i, i) = req.diagonal[static_cast<std::size_t>(i)];
    const std::string why = adapter_.setStiffness(K);
    res.success = why.empty();
    res.message = why.empty() ? "ok" : why;
    return true;
  }

  void reconfigure(omniwbc_ros::ImpedanceConfig& c) {
    LiveGains g;
    g.translational_stiffness = c.translational_stiffness;
    g.rotational_stiffness = c.rotational_stiffness;
    g.nullspace_stiffness = c.nullspace_stiffness;
    g.damping_ratio = c.damping_ratio;
    // Only a change of the gains touches them (a mode change keeps a K set by ~set_stiffness).
    std::string why;
    if (!have_gains_ || g.translational_stiffness != gains_.translational_stiffness ||
        g.rotational_stiffness != gains_.rotational_stiffness || g.nullspace_stiffness != gains_.nullspace_stiffness ||
        g.damping_ratio != gains_.damping_ratio) {
      why = adapter_.setGains(g);
      if (!why.empty()) ROS_ERROR("omniwbc_controller: gains refused: %s", why.c_str());
      gains_ = g;
      have_gains_ = true;
    }
    const auto mode = static_cast<Bodies>(std::clamp(c.mode, 0, 2));
    why = adapter_.setMode(mode);
    if (!why.empty()) {
      ROS_ERROR("omniwbc_controller: mode %s refused: %s", modeName(mode), why.c_str());
      c.mode = static_cast<int>(adapter_.controller().mode());  // the server shows the mode in force
    } else if (mode != last_mode_) {
      ROS_INFO("omniwbc_controller: mode %s (blending %.2f s)", modeName(mode), adapter_.controller().blendTime());
    }
    last_mode_ = adapter_.controller().mode();
  }

  void tick(const ros::SteadyTimerEvent& e) {
    if (on_joint_states_) {
      const ros::WallTime now = ros::WallTime::now();
      if ((now - last_cycle_).toSec() > adapter_.params().state_timeout) cycle(now);
      return;
    }
    // Missed: the periods in which no cycle ran. roscpp's timer skips the
    // deadlines it is more than a period late for (its next expected time jumps
    // to now), so they are counted from the gap between two expected times;
    // every period is then either run or reported.
    if (!e.last_expected.isZero()) {
      const double periods = (e.current_expected - e.last_expected).toSec() / period_;
      if (periods > 1.5) adapter_.countMissedCycles(static_cast<unsigned long>(periods + 0.5) - 1);
    }
    cycle(ros::WallTime::now());
  }

  /// The 1 kHz path: the cycle, then its messages handed to the publish thread
  /// (ControllerOutputs): nothing here allocates.
  void cycle(ros::WallTime start) {
    last_cycle_ = start;
    if (!adapter_.cycle(start)) return;  // before the robot's first state
    outputs_.commands(adapter_);
    adapter_.setCycleTime((ros::WallTime::now() - start).toSec());
    if (!adapter_.stateDue()) return;
    adapter_.fillState(ros::Time::now());
    outputs_.state(adapter_);
  }

  /// /diagnostics at 1 Hz: OK, WARN (a limit clipped, the safe output after bad
  /// input) or ERROR (stale inputs), with the fault named.
  void diagnostics(const ros::WallTimerEvent&) {
    const omniwbc_msgs::ControllerState& s = adapter_.state();
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus d;
    d.name = "omniwbc_controller";
    d.hardware_id = adapter_.controller().active().model().name;
    if (!adapter_.started()) {
      d.level = diagnostic_msgs::DiagnosticStatus::WARN;
      d.message = "waiting for joint_states and odom";
    } else if (s.safe_output) {
      d.level = s.fault.rfind("stale", 0) == 0 ? diagnostic_msgs::DiagnosticStatus::ERROR
                                               : diagnostic_msgs::DiagnosticStatus::WARN;
      d.message = "safe output: " + s.fault;
    } else if (s.expected_interaction && !s.collision) {
      d.level = diagnostic_msgs::DiagnosticStatus::WARN;
      d.message = "running, collision detection off: ~expected_interaction is true";
    } else if (adapter_.expectedInteractionTimedOut() && !s.collision) {
      d.level = diagnostic_msgs::DiagnosticStatus::WARN;
      d.message = "~expected_interaction timed out (not repeated within ~expected_interaction_timeout): "
                  "collision detection on again";
    } else if (s.collision) {
      d.level = diagnostic_msgs::DiagnosticStatus::WARN;
      d.message = "collision detected (" + (s.collision_joint.empty() ? std::string("link unknown") : s.collision_joint) +
                  "), reaction " + (s.reaction.empty() ? std::string("none") : s.reaction) + ": ~clear_collision to go on";
    } else {
      d.level = s.limits ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
      d.message = s.limits ? "running, a limit clipped" : "running";
    }
    auto kv = [&d](const char* k, const std::string& v) {
      diagnostic_msgs::KeyValue x;
      x.key = k;
      x.value = v;
      d.values.push_back(x);
    };
    kv("mode", s.mode);
    kv("status", s.status);
    kv("fault", s.fault);
    kv("cycles", std::to_string(s.cycles));
    kv("missed cycles", std::to_string(s.missed_cycles));
    kv("messages overwritten before publishing", std::to_string(outputs_.overwritten()));
    kv("speed scaling", std::to_string(s.speed_scaling));
    a.status.push_back(d);
    diag_pub_.publish(a);
  }

  ros::NodeHandle nh_, pnh_;
  ControllerAdapter adapter_;
  std::unique_ptr<dynamic_reconfigure::Server<omniwbc_ros::ImpedanceConfig>> reconfigure_;
  Bodies last_mode_ = Bodies::Whole;
  LiveGains gains_;
  bool have_gains_ = false;
  bool on_joint_states_ = false;
  double period_ = 1e-3;
  ros::Subscriber js_sub_, odom_sub_, goal_sub_, traj_sub_, path_sub_, scale_sub_, limit_sub_, wrench_sub_, expected_sub_;
  ros::Publisher effort_pub_, cmd_vel_pub_, wheel_pub_, state_pub_;
  ControllerOutputs outputs_;
  ros::Publisher diag_pub_;
  ros::ServiceServer stiffness_srv_, clear_srv_;
  ros::SteadyTimer timer_;
  ros::WallTimer diag_timer_, retry_timer_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::optional<omniwbc_msgs::TrajectoryGoal> pending_goal_;
  std::optional<nav_msgs::Path> pending_path_;
  const char* pending_topic_ = "";
  ros::WallTime pending_since_;
  ros::WallTime last_cycle_;
};

}  // namespace
}  // namespace omniwbc::ros_adapter

int main(int argc, char** argv) {
  return omniwbc::ros_adapter::runNode<omniwbc::ros_adapter::ControllerNode>(argc, argv, "omniwbc_controller");
}

// omniwbc_safety: the generalized Safe Motion Unit as a ROS 1 node (docs/ros.md),
// the thesis' service made general: Algorithm 1 of omniwbc::SafeMotionUnit.
// in:  joint_states, odom (the robot's state), ~persons (geometry_msgs/PoseArray
//      in S), the controller's ~state (its nominal desired twist)
// out: ~speed_scaling (std_msgs/Float64, for the controller's time law)
// srv: ~check (omniwbc_msgs/CheckSafety: one request, answered per POI)
// People older than ~persons_timeout are forgotten; no state or a bad one
// gives scaling 0 (stop), the unit's documented answer to bad input.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/Odometry.h>
#include <omniwbc_msgs/CheckSafety.h>
#include <omniwbc_msgs/ControllerState.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "omniwbc/safety/safety_setup.hpp"
#include "ros_conversions.hpp"

namespace omniwbc::ros_adapter {
namespace {

class SafetyNode {
 public:
  SafetyNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
    const Scenario sc = loadScenarioParam(pnh_);
    model_ = sc.model;
    const Model& m = *model_;
    SafetySetup setup;
    if (sc.safety.enabled) {
      setup = sc.safety.setup;
    } else {
      setup.pois = m.points_of_interest;
      setup.curves = isoTs15066Curves();
    }
    if (setup.pois.empty()) throw Error(sc.source, "the robot declares no points of interest for the safety unit");
    setup.config.reference_frame = sc.controller.frame;  // the controller's task frame
    moving_ = sc.controller.mode;
    unit_ = std::make_unique<SafeMotionUnit>(model_, setup.pois, setup.curves, setup.config);
    response_ = unit_->makeResponse();
    robot_.emplace(m, "omniwbc_safety");
    pnh_.param("persons_timeout", persons_timeout_, 1.0);
    js_sub_ = nh_.subscribe("joint_states", 10, &SafetyNode::jointStates, this);
    odom_sub_ = nh_.subscribe("odom", 10, &SafetyNode::odometry, this);
    persons_sub_ = pnh_.subscribe("persons", 1, &SafetyNode::persons, this);
    state_sub_ = nh_.subscribe("controller_state", 1, &SafetyNode::controllerState, this);
    scaling_pub_ = pnh_.advertise<std_msgs::Float64>("speed_scaling", 1);
    check_srv_ = pnh_.advertiseService("check", &SafetyNode::check, this);
    ROS_INFO("omniwbc_safety: %zu points of interest, threshold %.2f m, look-ahead %.2f m", setup.pois.size(),
             setup.config.distance_threshold, setup.config.lookahead());
  }

 private:
  void jointStates(const sensor_msgs::JointState& js) { (void)robot_->jointStates(js); }
  void odometry(const nav_msgs::Odometry& o) { (void)robot_->odometry(o); }

  void persons(const geometry_msgs::PoseArray& p) {
    humans_.resize(3, static_cast<Eigen::Index>(p.poses.size()));
    for (std::size_t i = 0; i < p.poses.size(); ++i)
      humans_.col(static_cast<Eigen::Index>(i)) = toVec3(p.poses[i].position);
    last_persons_ = ros::WallTime::now();
  }

  /// Every controller state: Algorithm 1 on its nominal twist, s to the controller.
  void controllerState(const omniwbc_msgs::ControllerState& s) {
    std_msgs::Float64 out;
    out.data = 0.0;  // no robot state yet, a bad last message, or bad input: stop
    if (robot_->valid()) {
      request_.q = robot_->q();
      for (int i = 0; i < 6; ++i) request_.twist[i] = s.desired_twist[static_cast<std::size_t>(i)];
      request_.moving = moving_;
      const bool fresh = (ros::WallTime::now() - last_persons_).toSec() <= persons_timeout_;
      request_.humans = fresh ? humans_ : Eigen::Matrix3Xd(3, 0);
      if (unit_->evaluate(request_, response_) == Status::Ok) out.data = response_.scaling;
    }
    scaling_pub_.publish(out);
  }

  bool check(omniwbc_msgs::CheckSafety::Request& req, omniwbc_msgs::CheckSafety::Response& res) {
    const Model& m = *model_;
    SafetyRequest r;
    if (static_cast<int>(req.q.size()) != m.nv) {
      res.success = false;
      res.message = "q has " + std::to_string(req.q.size()) + " entries, the robot " + std::to_string(m.nv);
      return true;
    }
    r.q = Eigen::Map<const Eigen::VectorXd>(req.q.data(), m.nv);
    for (int i = 0; i < 6; ++i) r.twist[i] = req.twist[static_cast<std::size_t>(i)];
    const std::optional<Bodies> b = movingBodiesFromName(req.moving.empty() ? "both" : req.moving);
    if (!b) {
      res.success = false;
      res.message = "moving '" + req.moving + "' is not one of: " + kMovingBodiesNames;
      return true;
    }
    r.moving = *b;
    r.humans.resize(3, static_cast<Eigen::Index>(req.humans.size()));
    for (std::size_t i = 0; i < req.humans.size(); ++i) r.humans.col(static_cast<Eigen::Index>(i)) = toVec3(req.humans[i]);
    SafetyResponse out = unit_->makeResponse();
    const Status s = unit_->evaluate(r, out);
    res.success = s == Status::Ok;
    res.message = toString(s);
    res.scaling = out.scaling;
    for (int i = 0; i < 6; ++i) res.safe_twist[static_cast<std::size_t>(i)] = out.safe_twist[i];
    for (std::size_t i = 0; i < out.pois.size(); ++i) {
      res.poi_names.push_back(unit_->pois()[i].name);
      res.reflected_mass.push_back(out.pois[i].reflected_mass);
      res.v_safe.push_back(std::isfinite(out.pois[i].v_safe) ? out.pois[i].v_safe : -1.0);
      res.v_desired.push_back(out.pois[i].v_u);
      res.distance.push_back(std::isfinite(out.pois[i].distance) ? out.pois[i].distance : -1.0);
      res.active.push_back(out.pois[i].active);
    }
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  ModelPtr model_;
  std::unique_ptr<SafeMotionUnit> unit_;
  SafetyRequest request_;
  SafetyResponse response_;
  Bodies moving_ = Bodies::Whole;
  Eigen::Matrix3Xd humans_ = Eigen::Matrix3Xd(3, 0);
  ros::WallTime last_persons_;
  double persons_timeout_ = 1.0;
  std::optional<RobotStateInput> robot_;
  ros::Subscriber js_sub_, odom_sub_, persons_sub_, state_sub_;
  ros::Publisher scaling_pub_;
  ros::ServiceServer check_srv_;
};

}  // namespace
}  // namespace omniwbc::ros_adapter

int main(int argc, char** argv) {
  ros::init(argc, argv, "omniwbc_safety");
  try {
    omniwbc::ros_adapter::SafetyNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const omniwbc::Error& e) {
    ROS_FATAL("omniwbc_safety: %s", e.what());
    return 2;
  }
  return 0;
}

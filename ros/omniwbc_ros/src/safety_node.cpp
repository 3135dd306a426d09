// omniwbc_safety: the generalized Safe Motion Unit as a ROS 1 node (docs/ros.md),
// the thesis' service made general: Algorithm 1 of omniwbc::SafeMotionUnit.
// in:  joint_states, odom (the robot's state), ~persons (geometry_msgs/PoseArray
//      in S) and ~tracked_persons (spencer_tracking_msgs/TrackedPersons in S, the
//      SPENCER people tracker's output), the controller's ~state (its nominal desired twist)
// out: ~speed_scaling (std_msgs/Float64, for the controller's time law),
//      ~speed_limit (std_msgs/Float64, the hard cap while a person is within a
//      POI's threshold), ~state (omniwbc_msgs/SafetyState: per POI the limits
//      and the speed the robot reached), ~markers (visualization_msgs/MarkerArray)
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
#include <spencer_tracking_msgs/TrackedPersons.h>
#include <omniwbc_msgs/SafetyState.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <visualization_msgs/MarkerArray.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "omniwbc/safety/safety_setup.hpp"
#include "ros_conversions.hpp"
#include "safety_markers.hpp"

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
    unit_ = std::make_unique<SafeMotionUnit>(model_, setup.pois, setup.curves, setup.config);
    curves_ = setup.curves;
    config_ = setup.config;
    response_ = unit_->makeResponse();
    robot_.emplace(m, "omniwbc_safety");
    data_ = std::make_unique<Data>(m);
    J_ = Matrix6X::Zero(6, m.nv);
    pnh_.param("persons_timeout", persons_timeout_, 1.0);
    pnh_.param("markers_every", markers_every_, 10);
    pnh_.param<std::string>("world_frame", world_frame_, "odom");
    sizeState(unit_->pois().size());
    if (!(persons_timeout_ > 0) || markers_every_ < 1)
      throw Error("omniwbc_safety", "~persons_timeout must be positive and ~markers_every at least 1");
    js_sub_ = nh_.subscribe("joint_states", 10, &SafetyNode::jointStates, this);
    odom_sub_ = nh_.subscribe("odom", 10, &SafetyNode::odometry, this);
    persons_sub_ = pnh_.subscribe("persons", 1, &SafetyNode::persons, this);
    tracked_sub_ = pnh_.subscribe("tracked_persons", 1, &SafetyNode::trackedPersons, this);
    state_sub_ = nh_.subscribe("controller_state", 1, &SafetyNode::controllerState, this);
    scaling_pub_ = pnh_.advertise<std_msgs::Float64>("speed_scaling", 1);
    limit_pub_ = pnh_.advertise<std_msgs::Float64>("speed_limit", 1);
    state_pub_ = pnh_.advertise<omniwbc_msgs::SafetyState>("state", 10);
    markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1);
    check_srv_ = pnh_.advertiseService("check", &SafetyNode::check, this);
    ROS_INFO("omniwbc_safety: %zu points of interest, threshold %.2f m, look-ahead %.2f m", setup.pois.size(),
             setup.config.distance_threshold, setup.config.lookahead());
  }

 private:
  void jointStates(const sensor_msgs::JointState& js) { (void)robot_->jointStates(js); }
  void odometry(const nav_msgs::Odometry& o) { (void)robot_->odometry(o); }

  void persons(const geometry_msgs::PoseArray& p) {
    std::vector<Vec3> at;
    for (const geometry_msgs::Pose& q : p.poses) at.push_back(toVec3(q.position));
    takePersons(from_pose_array_, p.header, at, "persons");
  }
  /// SPENCER's tracker output, as the thesis used it: every track, occluded
  /// ones too (a person the tracker lost sight of is still there).
  void trackedPersons(const spencer_tracking_msgs::TrackedPersons& p) {
    std::vector<Vec3> at;
    for (const spencer_tracking_msgs::TrackedPerson& t : p.tracks) at.push_back(toVec3(t.pose.pose.position));
    takePersons(from_tracker_, p.header, at, "tracked_persons");
  }
  struct PersonSource {
    Eigen::Matrix3Xd at = Eigen::Matrix3Xd(3, 0);
    ros::WallTime last;
    bool fresh(double timeout) const { return !last.isZero() && (ros::WallTime::now() - last).toSec() <= timeout; }
  };
  void takePersons(PersonSource& source, const std_msgs::Header& h, const std::vector<Vec3>& at, const char* topic) {
    if (!h.frame_id.empty() && h.frame_id != world_frame_) {
      ROS_WARN_THROTTLE(1.0, "omniwbc_safety: %s in '%s' dropped: give them in '%s' (S)", topic, h.frame_id.c_str(),
                        world_frame_.c_str());
      return;
    }
    for (std::size_t i = 0; i < at.size(); ++i)
      if (!at[i].allFinite()) {
        ROS_WARN_THROTTLE(1.0, "omniwbc_safety: %s dropped: person %zu has a non-finite position", topic, i);
        return;
      }
    source.at.resize(3, static_cast<Eigen::Index>(at.size()));
    for (std::size_t i = 0; i < at.size(); ++i) source.at.col(static_cast<Eigen::Index>(i)) = at[i];
    source.last = ros::WallTime::now();
  }
  /// The people of every source heard from within ~persons_timeout.
  Eigen::Matrix3Xd freshPersons() const {
    const bool a = from_pose_array_.fresh(persons_timeout_), b = from_tracker_.fresh(persons_timeout_);
    Eigen::Matrix3Xd all(3, (a ? from_pose_array_.at.cols() : 0) + (b ? from_tracker_.at.cols() : 0));
    if (a) all.leftCols(from_pose_array_.at.cols()) = from_pose_array_.at;
    if (b) all.rightCols(from_tracker_.at.cols()) = from_tracker_.at;
    return all;
  }

  /// Every controller state: Algorithm 1 on its nominal twist; s (and the hard
  /// cap within a threshold) to the controller, the state and the markers out.
  void controllerState(const omniwbc_msgs::ControllerState& s) {
    std_msgs::Float64 scaling, limit;
    scaling.data = 0.0;  // no robot state yet, a bad last message, or bad input: stop
    limit.data = 0.0;
    bool evaluated = false;
    if (robot_->valid()) {
      request_.q = robot_->q();
      for (int i = 0; i < 6; ++i) request_.twist[i] = s.desired_twist[static_cast<std::size_t>(i)];
      // With a posture that moves the base along: the base rates it asks for (NaN: none).
      for (int i = 0; i < 3; ++i) request_.base_rates[i] = s.base_reference_rate[static_cast<std::size_t>(i)];
      // The conservative bound: the measured joint rates, at the path clock's present rate (docs/safety.md).
      request_.measured_rates = robot_->qd();
      request_.time_rate = s.time_rate;
      // The bodies the controller moves now (its mode can switch at run time).
      request_.moving = s.mode == "base" ? Bodies::Base : s.mode == "arm" ? Bodies::Arm : Bodies::Whole;
      request_.humans = freshPersons();
      evaluated = unit_->evaluate(request_, response_) == Status::Ok;
      if (evaluated) {
        scaling.data = response_.scaling;
        limit.data = hardLimit();
      }
    }
    scaling_pub_.publish(scaling);
    limit_pub_.publish(limit);
    if (!evaluated) {
      state_.status = robot_->valid() ? toString(response_.status) : "no valid robot state";
      state_.scaling = scaling.data;
      state_.speed_limit = limit.data;
      state_.header.stamp = ros::Time::now();
      state_pub_.publish(state_);
      return;
    }
    publishState(scaling.data, limit.data);
    if (++evaluations_ % markers_every_ == 0) publishMarkers();
  }

  /// Within the threshold the limit is hard (the simulator's clampWithinThreshold):
  /// the clock may not run faster than s while a person is that near a limiting POI.
  double hardLimit() const {
    for (const PoiReport& r : response_.pois)
      if (r.within_threshold && r.scaling < 1.0) return response_.scaling;
    return 1.0;
  }

  void sizeState(std::size_t n) {
    state_.header.frame_id = world_frame_;
    state_.poi_names.clear();
    for (const PointOfInterest& p : unit_->pois()) state_.poi_names.push_back(p.name);
    state_.reflected_mass.assign(n, 0.0);
    state_.v_safe.assign(n, 0.0);
    state_.v_desired.assign(n, 0.0);
    state_.v_achieved.assign(n, 0.0);
    state_.distance.assign(n, 0.0);
    state_.active.assign(n, false);
    state_.within_threshold.assign(n, false);
    state_.position.assign(n, geometry_msgs::Point());
    state_.velocity.assign(n, geometry_msgs::Vector3());
    state_.direction.assign(n, geometry_msgs::Vector3());
  }

  /// The unit's answer and, per POI, the speed along u the measured state gives.
  void publishState(double scaling, double limit) {
    const Model& m = *model_;
    const bool kin = forwardKinematics(m, *data_, robot_->q()) == Status::Ok;
    state_.header.stamp = ros::Time::now();
    state_.header.frame_id = world_frame_;
    state_.scaling = scaling;
    state_.speed_limit = limit;
    state_.protective_stop = response_.protective_stop;
    state_.status = toString(response_.status);
    state_.limiting_poi = response_.limiting_poi;
    state_.persons = static_cast<std::uint32_t>(request_.humans.cols());
    for (std::size_t i = 0; i < response_.pois.size(); ++i) {
      const PoiReport& r = response_.pois[i];
      const PointOfInterest& p = unit_->pois()[i];
      Vec3 v = Vec3::Zero();
      if (kin && pointJacobian(m, *data_, p.body, p.point, J_) == Status::Ok) v = J_.topRows<3>() * robot_->qd();
      if (!v.allFinite()) v.setZero();
      state_.reflected_mass[i] = r.reflected_mass;
      state_.v_safe[i] = std::isfinite(r.v_safe) ? r.v_safe : -1.0;
      state_.v_desired[i] = r.v_u;
      state_.v_achieved[i] = std::abs(v.dot(r.direction));
      state_.distance[i] = std::isfinite(r.distance) ? r.distance : -1.0;
      state_.active[i] = r.active;
      state_.within_threshold[i] = r.within_threshold;
      state_.position[i] = toPoint(r.position);
      state_.velocity[i] = toVector3(v);
      state_.direction[i] = toVector3(r.direction);
    }
    state_pub_.publish(state_);
  }

  void publishMarkers() {
    MarkerInput in;
    in.frame = world_frame_;
    in.stamp = state_.header.stamp;
    in.threshold = unit_->config().distance_threshold;
    in.lookahead = unit_->config().lookahead();
    in.state = &state_;
    in.humans = &request_.humans;
    markers_pub_.publish(safetyMarkers(in));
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
    // Optional POIs of the request: a unit of their own, with the node's curves and settings.
    std::unique_ptr<SafeMotionUnit> own;
    if (!req.pois.empty()) {
      std::string why;
      own = unitFor(req.pois, why);
      if (!own) {
        res.success = false;
        res.message = why;
        return true;
      }
    }
    SafeMotionUnit& unit = own ? *own : *unit_;
    SafetyResponse out = unit.makeResponse();
    const Status s = unit.evaluate(r, out);
    res.success = s == Status::Ok;
    res.message = toString(s);
    res.scaling = out.scaling;
    for (int i = 0; i < 6; ++i) res.safe_twist[static_cast<std::size_t>(i)] = out.safe_twist[i];
    for (std::size_t i = 0; i < out.pois.size(); ++i) {
      res.poi_names.push_back(unit.pois()[i].name);
      res.reflected_mass.push_back(out.pois[i].reflected_mass);
      res.v_safe.push_back(std::isfinite(out.pois[i].v_safe) ? out.pois[i].v_safe : -1.0);
      res.v_desired.push_back(out.pois[i].v_u);
      res.distance.push_back(std::isfinite(out.pois[i].distance) ? out.pois[i].distance : -1.0);
      res.active.push_back(out.pois[i].active);
    }
    return true;
  }

  /// A unit for the POIs of a request; null with `why` naming the POI and the problem.
  std::unique_ptr<SafeMotionUnit> unitFor(const std::vector<omniwbc_msgs::PointOfInterest>& in, std::string& why) {
    const Model& m = *model_;
    std::vector<PointOfInterest> pois;
    for (std::size_t k = 0; k < in.size(); ++k) {
      const omniwbc_msgs::PointOfInterest& q = in[k];
      const std::string where = "pois[" + std::to_string(k) + "] '" + q.name + "': ";
      PointOfInterest p;
      p.name = q.name;
      for (std::size_t b = 0; b < m.body_names.size(); ++b)
        if (m.body_names[b] == q.link) p.body = static_cast<int>(b);
      if (p.body < 0) {
        why = where + "no link '" + q.link + "' in " + m.name;
        return nullptr;
      }
      p.point = Vec3(q.point.x, q.point.y, q.point.z);
      p.direction = Vec3(q.direction.x, q.direction.y, q.direction.z);
      p.along_motion = q.along_motion;
      const auto prim = contactPrimitiveFromName(q.primitive.empty() ? "sphere" : q.primitive);
      const auto region = bodyRegionFromName(q.region.empty() ? "chest" : q.region);
      if (!prim) {
        why = where + "primitive '" + q.primitive + "' is not one of: " + kContactPrimitiveNames;
        return nullptr;
      }
      if (!region) {
        why = where + "region '" + q.region + "' is not one of: " + bodyRegionNames();
        return nullptr;
      }
      if (!p.point.allFinite() || !p.direction.allFinite() || (!p.along_motion && !(p.direction.norm() > 0))) {
        why = where + "a non-finite point or a zero direction";
        return nullptr;
      }
      if (!p.along_motion) p.direction.normalize();
      p.primitive = *prim;
      p.region = *region;
      p.size = q.size;
      pois.push_back(p);
    }
    try {
      return std::make_unique<SafeMotionUnit>(model_, std::move(pois), curves_, config_);
    } catch (const Error& e) {
      why = e.what();
      return nullptr;
    }
  }

  ros::NodeHandle nh_, pnh_;
  SafetyCurveSet curves_;
  SafetyConfig config_;
  ModelPtr model_;
  std::unique_ptr<SafeMotionUnit> unit_;
  SafetyRequest request_;
  SafetyResponse response_;
  PersonSource from_pose_array_, from_tracker_;
  double persons_timeout_ = 1.0;
  std::optional<RobotStateInput> robot_;
  std::unique_ptr<Data> data_;
  Matrix6X J_;
  omniwbc_msgs::SafetyState state_;
  int markers_every_ = 10;
  long evaluations_ = 0;
  std::string world_frame_;
  ros::Subscriber js_sub_, odom_sub_, persons_sub_, tracked_sub_, state_sub_;
  ros::Publisher scaling_pub_, limit_pub_, state_pub_, markers_pub_;
  ros::ServiceServer check_srv_;
};

}  // namespace
}  // namespace omniwbc::ros_adapter

int main(int argc, char** argv) {
  return omniwbc::ros_adapter::runNode<omniwbc::ros_adapter::SafetyNode>(argc, argv, "omniwbc_safety");
}

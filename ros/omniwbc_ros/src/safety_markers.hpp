#pragma once
// The safety node's rviz markers (docs/ros.md): every POI as a sphere coloured
// by its speed ratio, the people, and around each person the two activation
// circles of the Safe Motion Unit (the threshold, and threshold + look-ahead).
#include <string>

#include <omniwbc_msgs/SafetyState.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "omniwbc/spatial/se3.hpp"

namespace omniwbc::ros_adapter {

struct MarkerInput {
  std::string frame;
  ros::Time stamp;
  double threshold = 1.0, lookahead = 0.0;          ///< m (SafetyConfig)
  const omniwbc_msgs::SafetyState* state = nullptr;  ///< per POI: position, speeds, flags
  const Eigen::Matrix3Xd* humans = nullptr;          ///< people in S
};

/// The ratio that colours a POI: its reached speed, or the speed the scaled set
/// point asks for if larger, over its safe speed (0 without a curve).
double poiSpeedRatio(const omniwbc_msgs::SafetyState& s, std::size_t i);

/// Green below 0.8 of the curve, yellow up to 1, red above (inactive POIs grey).
visualization_msgs::MarkerArray safetyMarkers(const MarkerInput& in);

}  // namespace omniwbc::ros_adapter

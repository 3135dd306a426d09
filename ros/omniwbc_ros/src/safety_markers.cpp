#include "safety_markers.hpp"

#include <algorithm>
#include <cmath>

namespace omniwbc::ros_adapter {
namespace {

constexpr double kPersonHeight = 1.7, kPersonRadius = 0.2, kPoiDiameter = 0.06;
constexpr int kCircleSegments = 48;

std_msgs::ColorRGBA rgba(double r, double g, double b, double a = 1.0) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = static_cast<float>(a);
  return c;
}

visualization_msgs::Marker base(const MarkerInput& in, const char* ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header.frame_id = in.frame;
  m.header.stamp = in.stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.lifetime = ros::Duration(1.0);  // gone when the node stops
  return m;
}

visualization_msgs::Marker circle(const MarkerInput& in, const char* ns, int id, double x, double y, double radius,
                                  const std_msgs::ColorRGBA& colour) {
  visualization_msgs::Marker m = base(in, ns, id, visualization_msgs::Marker::LINE_STRIP);
  m.scale.x = 0.02;
  m.color = colour;
  for (int k = 0; k <= kCircleSegments; ++k) {
    const double a = 2.0 * M_PI * k / kCircleSegments;
    geometry_msgs::Point p;
    p.x = x + radius * std::cos(a);
    p.y = y + radius * std::sin(a);
    p.z = 0.01;
    m.points.push_back(p);
  }
  return m;
}

}  // namespace

double poiSpeedRatio(const omniwbc_msgs::SafetyState& s, std::size_t i) {
  if (!(s.v_safe[i] > 0)) return 0.0;
  return std::max(s.v_achieved[i], s.v_desired[i] * s.scaling) / s.v_safe[i];
}

visualization_msgs::MarkerArray safetyMarkers(const MarkerInput& in) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;  // people come and go
  out.markers.push_back(clear);
  const omniwbc_msgs::SafetyState& s = *in.state;
  for (std::size_t i = 0; i < s.poi_names.size(); ++i) {
    visualization_msgs::Marker m = base(in, "poi", static_cast<int>(i), visualization_msgs::Marker::SPHERE);
    m.pose.position = s.position[i];
    m.scale.x = m.scale.y = m.scale.z = kPoiDiameter;
    const double r = poiSpeedRatio(s, i);
    m.color = !s.active[i] ? rgba(0.6, 0.6, 0.6, 0.8) : r < 0.8 ? rgba(0.1, 0.8, 0.1) : r <= 1.0 ? rgba(0.95, 0.8, 0.1)
                                                                                      : rgba(0.9, 0.1, 0.1);
    m.text = s.poi_names[i];
    out.markers.push_back(m);
  }
  const Eigen::Matrix3Xd& h = *in.humans;
  for (Eigen::Index k = 0; k < h.cols(); ++k) {
    const int id = static_cast<int>(k);
    visualization_msgs::Marker p = base(in, "person", id, visualization_msgs::Marker::CYLINDER);
    p.pose.position.x = h(0, k);
    p.pose.position.y = h(1, k);
    p.pose.position.z = kPersonHeight / 2;
    p.scale.x = p.scale.y = 2 * kPersonRadius;
    p.scale.z = kPersonHeight;
    p.color = rgba(0.2, 0.4, 0.9, 0.8);
    out.markers.push_back(p);
    out.markers.push_back(circle(in, "threshold", id, h(0, k), h(1, k), in.threshold, rgba(0.9, 0.1, 0.1)));
    out.markers.push_back(
        circle(in, "lookahead", id, h(0, k), h(1, k), in.threshold + in.lookahead, rgba(0.95, 0.6, 0.1)));
  }
  return out;
}

}  // namespace omniwbc::ros_adapter

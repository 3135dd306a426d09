#include "omniwbc/sim/scenario_trajectory.hpp"

namespace omniwbc {

ScenarioTrajectory::ScenarioTrajectory(const Scenario& scenario, const Vec3& p_start,
                                       const Eigen::Quaterniond& q_start)
    : p_final_(p_start), q_final_(q_start.normalized()) {
  start_.p = p_start;
  start_.q = q_final_;
  double t = scenario.trajectory_start;
  for (const TrajectorySegment& seg : scenario.trajectory) {
    PoseTrajectorySpec spec;
    spec.p0 = p_final_;
    spec.q0 = q_final_;
    spec.p1 = p_final_ + seg.offset;
    spec.q1 = (Eigen::Quaterniond(Eigen::AngleAxisd(seg.angle, seg.axis)) * q_final_).normalized();
    spec.law = seg.law == TrajectorySegment::Law::Quintic ? TimeLaw::Quintic : TimeLaw::Trapezoid;
    spec.duration = seg.law == TrajectorySegment::Law::Step ? 0.0 : seg.duration;
    spec.accel_fraction = seg.accel_fraction;
    spec.limits = seg.limits;
    const bool step = seg.law == TrajectorySegment::Law::Step;
    Leg leg{t, t, step, PoseTrajectory(spec)};
    leg.t1 = step ? t : t + leg.path.duration();
    t = leg.t1 + seg.pause;
    p_final_ = spec.p1;
    q_final_ = spec.q1;
    legs_.push_back(std::move(leg));
  }
  end_time_ = legs_.empty() ? 0.0 : legs_.back().t1;
}

DesiredPose ScenarioTrajectory::at(double t) const noexcept {
  // The last leg that has started; before the first one, the start pose.
  const Leg* current = nullptr;
  for (const Leg& leg : legs_)
    if (t >= leg.t0) current = &leg;
  if (current == nullptr) return start_;
  if (current->step) return current->path.at(current->path.duration());
  return current->path.at(t - current->t0);
}

DesiredPose ScenarioTrajectory::atScaled(double tau, double rate, double rate_dot) const noexcept {
  DesiredPose d = at(tau);
  d.a = d.a * rate * rate + d.v * rate_dot;
  d.alpha = d.alpha * rate * rate + d.w * rate_dot;
  d.v *= rate;
  d.w *= rate;
  return d;
}

}  // namespace omniwbc

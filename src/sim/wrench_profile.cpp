// Time shapes of the simulated external wrenches, and the people's paths.
#include <algorithm>

#include "omniwbc/sim/scenario.hpp"

namespace omniwbc {

Vec6 WrenchProfile::at(double t) const noexcept {
  switch (shape) {
    case Shape::Constant:
    case Shape::Impulse:  // a rectangular pulse of width end - start
      return (t >= start && t < end) ? wrench : Vec6::Zero();
    case Shape::Trapezoid: {
      if (t < start || t >= end) return Vec6::Zero();
      if (ramp <= 0) return wrench;
      const double k = std::min({1.0, (t - start) / ramp, (end - t) / ramp});
      return k * wrench;
    }
    case Shape::Sampled: {
      if (times.size() < 2 || t < times.front() || t > times.back()) return Vec6::Zero();
      const auto hi = std::upper_bound(times.begin(), times.end(), t);
      const std::size_t i = hi == times.end() ? times.size() - 1 : static_cast<std::size_t>(hi - times.begin());
      const double t0 = times[i - 1], t1 = times[i];
      const double a = (t - t0) / (t1 - t0);
      return (1 - a) * samples[i - 1] + a * samples[i];
    }
  }
  return Vec6::Zero();
}

Vec3 HumanPath::at(double t) const noexcept {
  if (times.empty()) return Vec3::Zero();
  if (t <= times.front()) return positions.front();
  if (t >= times.back()) return positions.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  const double a = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return (1 - a) * positions[i - 1] + a * positions[i];
}

}  // namespace omniwbc

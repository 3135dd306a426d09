#include "omniwbc/safety/safety_curves.hpp"

#include <algorithm>
#include <cmath>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"

namespace omniwbc {

const std::vector<BodyRegionLimits>& isoTs15066Regions() {
  // ISO/TS 15066:2016 Annex A, quasi-static F_max, effective spring constant
  // k (N/mm in the table -> N/m here) and effective mass of the region
  // (../shared/reference/robot-facts.md).
  static const std::vector<BodyRegionLimits> table = {
      {BodyRegion::Skull, 130, 150e3, 4.4},    {BodyRegion::Face, 65, 75e3, 4.4},
      {BodyRegion::Neck, 150, 50e3, 1.2},      {BodyRegion::Back, 210, 35e3, 40},
      {BodyRegion::Chest, 140, 25e3, 40},      {BodyRegion::Abdomen, 110, 10e3, 40},
      {BodyRegion::Pelvis, 180, 25e3, 40},     {BodyRegion::UpperArm, 150, 30e3, 3},
      {BodyRegion::LowerArm, 160, 40e3, 2},    {BodyRegion::Hand, 140, 75e3, 0.6},
      {BodyRegion::Thigh, 220, 50e3, 75},      {BodyRegion::LowerLeg, 130, 60e3, 75},
  };
  return table;
}

SafetyCurve SafetyCurve::iso(BodyRegion region, double transient_factor) {
  for (const auto& r : isoTs15066Regions())
    if (region == r.region) {
      if (!(transient_factor >= 1.0 && transient_factor <= 2.0))
        throw Error(cat("safety curve iso/", toString(region)), "transient_factor must be in [1, 2]");
      SafetyCurve c;
      c.name = cat("iso_ts_15066/", toString(region));
      c.region = region;
      c.source = transient_factor == 1.0 ? "ISO/TS 15066 Annex A, quasi-static" : "ISO/TS 15066 Annex A, transient";
      c.F_ = transient_factor * r.F_max;
      c.k_ = r.k;
      c.m_H_ = r.m_H;
      return c;
    }
  throw Error("safety curve", cat("no ISO/TS 15066 row for body region ", static_cast<int>(region)));
}

SafetyCurve SafetyCurve::table(std::vector<double> masses, std::vector<double> speeds, const std::string& where) {
  if (masses.size() < 2 || masses.size() != speeds.size())
    throw Error(where, "needs at least 2 points, one speed per mass");
  for (std::size_t i = 0; i < masses.size(); ++i) {
    if (!std::isfinite(masses[i]) || !(masses[i] > 0) || !std::isfinite(speeds[i]) || !(speeds[i] > 0))
      throw Error(where, cat("point ", i, ": mass and speed must be positive and finite"));
    if (i > 0 && !(masses[i] > masses[i - 1]))
      throw Error(where, cat("point ", i, ": masses must increase strictly (sorted)"));
    if (i > 0 && speeds[i] > speeds[i - 1])
      throw Error(where, cat("point ", i, ": the speed increases with the mass (", speeds[i], " > ", speeds[i - 1], " m/s); a safety curve must not increase"));
  }
  SafetyCurve c;
  c.is_iso_ = false;
  c.m_ = std::move(masses);
  c.v_ = std::move(speeds);
  // Fritsch-Carlson slopes: monotone data give a monotone cubic.
  const std::size_t n = c.m_.size();
  std::vector<double> d(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) d[i] = (c.v_[i + 1] - c.v_[i]) / (c.m_[i + 1] - c.m_[i]);
  c.slope_.assign(n, 0.0);
  c.slope_[0] = d[0];
  c.slope_[n - 1] = d[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) c.slope_[i] = (d[i - 1] * d[i] <= 0) ? 0.0 : 0.5 * (d[i - 1] + d[i]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (d[i] == 0.0) {
      c.slope_[i] = c.slope_[i + 1] = 0.0;
      continue;
    }
    const double a = c.slope_[i] / d[i], b = c.slope_[i + 1] / d[i], r = a * a + b * b;
    if (r > 9.0) {
      const double t = 3.0 / std::sqrt(r);
      c.slope_[i] = t * a * d[i];
      c.slope_[i + 1] = t * b * d[i];
    }
  }
  return c;
}

double SafetyCurve::speed(double m) const noexcept {
  if (!(m > 0)) return 0.0;
  if (is_iso_) {
    const double mu = 1.0 / (1.0 / m_H_ + 1.0 / m);  // reduced mass of the region and the robot
    return F_ / std::sqrt(mu * k_);
  }
  if (m <= m_.front()) return v_.front();
  if (m >= m_.back()) return v_.back() * std::sqrt(m_.back() / m);
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(m_.begin(), m_.end(), m) - m_.begin()) - 1;
  const double h = m_[i + 1] - m_[i], t = (m - m_[i]) / h;
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t), h01 = t * t * (3 - 2 * t),
               h11 = t * t * (t - 1);
  return h00 * v_[i] + h10 * h * slope_[i] + h01 * v_[i + 1] + h11 * h * slope_[i + 1];
}

const SafetyCurve* SafetyCurveSet::find(ContactPrimitive primitive, BodyRegion region) const noexcept {
  for (const SafetyCurve& c : curves_)
    if (c.primitive == primitive && c.region == region) return &c;
  for (const SafetyCurve& c : curves_)
    if (c.primitive == ContactPrimitive::Any && c.region == region) return &c;
  return nullptr;
}

SafetyCurveSet isoTs15066Curves(double transient_factor) {
  SafetyCurveSet set;
  for (const auto& r : isoTs15066Regions()) set.add(SafetyCurve::iso(r.region, transient_factor));
  return set;
}

}  // namespace omniwbc

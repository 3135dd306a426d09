#include "omniwbc/identification/com_from_wheel_loads.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include "omniwbc/core/text.hpp"

#include "omniwbc/core/error.hpp"

namespace omniwbc {

namespace {

using Vec3 = Eigen::Vector3d;

/// The inputs the estimate depends on, flattened for the propagations.
struct Inputs {
  std::vector<Eigen::VectorXd> loads;  ///< mean load per wheel, per phase
  std::vector<double> elevation;       ///< per phase (0 if the tilt is an angle)
  std::vector<double> fixture_mass;
};

Inputs meanInputs(const WheelLoadExperiment& e) {
  Inputs in;
  for (const auto& ph : e.phases) {
    Eigen::VectorXd f(ph.readings.size());
    for (std::size_t w = 0; w < ph.readings.size(); ++w) {
      double s = 0;
      for (double r : ph.readings[w]) s += r;
      f[static_cast<Eigen::Index>(w)] = s / static_cast<double>(ph.readings[w].size());
    }
    in.loads.push_back(f);
    in.elevation.push_back(ph.elevation);
  }
  for (const auto& fx : e.subtract) in.fixture_mass.push_back(fx.mass);
  return in;
}

/// The tilt axis (through the contacts left on the ground, horizontal, oriented
/// so that a positive rotation lifts the raised wheels), a point on it, and the
/// world vertical u in chassis axes. alpha = asin(elevation / span) (section
/// 3.2.1); for round wheels the elevation is also the axles' height difference
/// and the span their distance.
struct Tilt {
  Vec3 axis = Vec3::UnitY(), point = Vec3::Zero(), u = Vec3::UnitZ();
};

Tilt tiltOf(const WheelLoadExperiment& e, const WheelLoadPhase& ph, double elevation) {
  Tilt t;
  if (ph.raised.empty()) return t;
  const double alpha = ph.span > 0 ? std::asin(elevation / ph.span) : ph.tilt_angle;
  std::vector<int> ground;
  for (int w = 0; w < static_cast<int>(e.contacts.size()); ++w)
    if (std::find(ph.raised.begin(), ph.raised.end(), w) == ph.raised.end()) ground.push_back(w);
  t.point = e.contacts[ground.front()];
  t.axis = e.contacts[ground.back()] - t.point;
  t.axis.z() = 0;
  t.axis.normalize();
  if (t.axis.cross(e.contacts[ph.raised.front()] - t.point).z() < 0) t.axis = -t.axis;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(alpha, t.axis).toRotationMatrix();  // chassis -> world
  t.u = R.transpose() * Vec3::UnitZ();
  return t;
}

Vec3 axleOf(const WheelLoadExperiment& e, std::size_t w) { return e.axles.empty() ? Vec3::UnitY() : e.axles[w]; }

/// For a round wheel and the world vertical u (chassis axes): u projected on the
/// wheel plane (normal to the axle direction), normalised. The rim's lowest
/// point is axle_centre - radius * rimDirection(u).
Vec3 rimDirection(const WheelLoadExperiment& e, std::size_t w, const Vec3& u) {
  const Vec3 a = axleOf(e, w).normalized();
  const Vec3 n = u - u.dot(a) * a;
  if (!(n.norm() > 1e-9))
    throw Error(e.source + ": wheel '" + e.wheel_names[w] + "'", "its axle is vertical in this phase (the wheel would lie flat)");
  return n.normalized();
}

/// Where each wheel's vertical reaction acts, in the chassis frame, when the
/// world vertical is u in chassis axes. Fixed contacts: the given points. Round
/// wheels: the axle centre c_w = p_w + r n(e_z) (p_w: the contact on a level
/// support) and the rim's lowest point c_w - r n(u). For a tilt about a line
/// parallel to the axles n(u) = u: the point lies on the vertical through the
/// axle, so the lever arm of the reaction is the axle's.
std::vector<Vec3> reactionPoints(const WheelLoadExperiment& e, const Vec3& u) {
  if (e.contact_model == WheelContactModel::FixedContact) return e.contacts;
  std::vector<Vec3> p(e.contacts.size());
  for (std::size_t w = 0; w < p.size(); ++w)
    p[w] = e.contacts[w] + e.radii[w] * (rimDirection(e, w, Vec3::UnitZ()) - rimDirection(e, w, u));
  return p;
}

ComEstimate evaluate(const WheelLoadExperiment& e, const Inputs& in) {
  // Level phases: c_x, c_y (eq. 2.56) and the mass (eq. 2.58).
  double level_mass = 0;
  Eigen::Vector2d cxy = Eigen::Vector2d::Zero();
  int level_phases = 0;
  std::vector<Vec3> m(e.phases.size());
  std::vector<Tilt> tilt(e.phases.size());
  for (std::size_t k = 0; k < e.phases.size(); ++k) {
    const auto& f = in.loads[k];
    // Each phase is normalised by its own total: its loads balance the weight
    // by construction, so the moment balance does not depend on the point it is
    // taken about, and a common scale factor on a phase's readings cancels.
    const double W = f.sum();
    tilt[k] = tiltOf(e, e.phases[k], in.elevation[k]);
    const std::vector<Vec3> p = reactionPoints(e, tilt[k].u);
    m[k].setZero();
    for (Eigen::Index w = 0; w < f.size(); ++w) m[k] += f[w] * p[static_cast<std::size_t>(w)];
    m[k] /= W;
    if (e.phases[k].raised.empty()) {
      level_mass += W;
      cxy += m[k].head<2>();
      ++level_phases;
    }
  }
  cxy /= level_phases;
  // Tilted phases: the moment balance about each tilt axis a (eq. 2.55 taken
  // along a, in place of eq. 2.57), with v = u x a: (c - p0) . v = (m - p0) . v,
  // one equation for c_z; least squares over phases.
  double num = 0, den = 0;
  for (std::size_t k = 0; k < e.phases.size(); ++k) {
    if (e.phases[k].raised.empty()) continue;
    const Tilt& t = tilt[k];
    const Vec3 v = t.u.cross(t.axis);
    const double rhs = m[k].dot(v) - cxy.x() * v.x() - cxy.y() * v.y();
    num += v.z() * rhs;
    den += v.z() * v.z();
  }
  ComEstimate out;
  out.raw_mass = level_mass / level_phases;
  out.raw_com = Vec3(cxy.x(), cxy.y(), num / den);
  out.mass = out.raw_mass;
  Vec3 moment = out.raw_mass * out.raw_com;
  for (std::size_t i = 0; i < e.subtract.size(); ++i) {
    out.mass -= in.fixture_mass[i];
    if (e.subtract[i].com)
      moment -= in.fixture_mass[i] * *e.subtract[i].com;
    else
      out.com_corrected = false;
  }
  out.com = out.com_corrected ? Vec3(moment / out.mass) : out.raw_com;
  return out;
}

Eigen::Vector4d outputs(const ComEstimate& c) { return {c.mass, c.com.x(), c.com.y(), c.com.z()}; }

void checkExperiment(const WheelLoadExperiment& e) {
  const std::size_t nw = e.contacts.size();
  if (nw < 3) throw Error(e.source + ": wheels", "at least three wheels are needed");
  if (e.wheel_names.size() != nw)
    throw Error(e.source + ": wheels", cat(e.wheel_names.size(), " wheel names for ", nw, " contacts"));
  if (e.contact_model == WheelContactModel::RoundWheel) {
    if (e.radii.size() != nw)
      throw Error(e.source + ": wheels",
                  cat("the round-wheel model needs a radius for every wheel (", e.radii.size(), " for ", nw,
                      "); the fixed-contact model does not"));
    if (!e.axles.empty() && e.axles.size() != nw)
      throw Error(e.source + ": wheels", cat(e.axles.size(), " axle directions for ", nw, " wheels"));
    for (std::size_t w = 0; w < nw; ++w) {
      const std::string where = e.source + ": wheel '" + e.wheel_names[w] + "'";
      if (!std::isfinite(e.radii[w]) || e.radii[w] < 0) throw Error(where + " radius", "must be finite and >= 0");
      const Vec3 a = axleOf(e, w);
      if (!a.allFinite() || !(a.norm() > 1e-12)) throw Error(where + " axle", "must be a non-zero direction");
      if (!(a.normalized().head<2>().norm() > 1e-6)) throw Error(where + " axle", "must not be vertical");
    }
  }
  int level = 0, tilted = 0;
  double weighed = 0;  // kg, the sum over the level phases of their mean totals
  for (const auto& ph : e.phases) {
    const std::string where = e.source + ": phase '" + ph.name + "'";
    if (ph.readings.size() != nw) throw Error(where, cat("loads for ", ph.readings.size(), " wheels, expected ", nw));
    int loaded = 0;
    for (std::size_t w = 0; w < nw; ++w) {
      if (ph.readings[w].empty()) throw Error(where + " wheel '" + e.wheel_names[w] + "'", "no reading");
      double s = 0;
      for (double r : ph.readings[w]) {
        if (!std::isfinite(r) || r < 0) throw Error(where + " wheel '" + e.wheel_names[w] + "'", "negative or non-finite load");
        s += r;
      }
      loaded += s > 0;
      if (ph.raised.empty()) weighed += s / static_cast<double>(ph.readings[w].size());
    }
    if (loaded < 3) throw Error(where, "fewer than three wheels carry load");
    if (ph.raised.empty()) ++level;
    else {
      ++tilted;
      const double alpha = ph.span > 0 ? std::asin(std::clamp(ph.elevation / ph.span, -1.0, 1.0)) : ph.tilt_angle;
      if (!(std::abs(alpha) > 1e-9)) throw Error(where, "a tilted phase needs a non-zero tilt");
      if (ph.raised.size() >= nw - 1) throw Error(where, "at least two wheels must stay on the ground");
    }
  }
  if (level == 0) throw Error(e.source + ": phases", "a level phase is needed (x, y and the mass come from it)");
  if (tilted == 0) throw Error(e.source + ": phases", "a tilted phase is needed (z comes from it)");
  // The fixtures are part of what the scales weigh: together they must weigh less than it.
  double fixtures = 0;
  for (const Fixture& f : e.subtract) {
    if (!std::isfinite(f.mass) || f.mass < 0)
      throw Error(e.source + ": fixture '" + f.name + "' mass", "must be finite and >= 0 (kg)");
    fixtures += f.mass;
  }
  weighed /= level;  // the robot with its fixtures, as the estimate's raw mass
  if (!e.subtract.empty()) {
    if (!(fixtures < weighed))
      throw Error(e.source + ": subtract",
                  cat("the fixtures weigh ", fixtures, " kg, the robot with them on the scales ", weighed,
                      " kg: the chassis would weigh ", weighed - fixtures, " kg (a fixture's mass or a reading is wrong)"));
  }
}

}  // namespace

ComEstimate estimateCom(const WheelLoadExperiment& e) {
  checkExperiment(e);
  return evaluate(e, meanInputs(e));
}

ComResult identifyCom(const WheelLoadExperiment& e) {
  checkExperiment(e);
  const Inputs mean = meanInputs(e);
  ComResult res;
  res.estimate = evaluate(e, mean);
  const Eigen::Vector4d y0 = outputs(res.estimate);

  // Every scalar input with its worst-case bound, its standard uncertainty and a sampler.
  struct Param {
    double* value;
    double worst, standard;
    double half_res, dev;  // Monte Carlo: mean of n readings of U(-half_res, half_res) + U(-dev, dev)
    int n;
  };
  Inputs work = mean;
  std::vector<Param> params;
  const double u_reading =
      std::sqrt(e.scale_resolution * e.scale_resolution / 12.0 + e.scale_deviation * e.scale_deviation / 3.0);
  for (std::size_t k = 0; k < e.phases.size(); ++k) {
    for (Eigen::Index w = 0; w < work.loads[k].size(); ++w) {
      const int n = static_cast<int>(e.phases[k].readings[static_cast<std::size_t>(w)].size());
      params.push_back({&work.loads[k][w], e.scale_resolution + e.scale_deviation, u_reading / std::sqrt(n),
                        e.scale_resolution / 2, e.scale_deviation, n});
    }
    if (e.phases[k].span > 0) {
      const double r = e.phases[k].elevation_resolution;
      params.push_back({&work.elevation[k], r, r / std::sqrt(12.0), r / 2, 0.0, 1});
    }
  }
  for (std::size_t i = 0; i < e.subtract.size(); ++i)
    params.push_back({&work.fixture_mass[i], e.scale_resolution, e.scale_resolution / std::sqrt(12.0),
                      e.scale_resolution / 2, 0.0, 1});

  // Sensitivities by central differences (the model is smooth).
  ComUncertainty worst{"worst_case"}, gum{"gum"};
  for (auto& p : params) {
    const double x = *p.value, h = 1e-6 * std::max(1.0, std::abs(x));
    *p.value = x + h;
    const Eigen::Vector4d yp = outputs(evaluate(e, work));
    *p.value = x - h;
    const Eigen::Vector4d ym = outputs(evaluate(e, work));
    *p.value = x;
    const Eigen::Vector4d d = (yp - ym) / (2 * h);
    worst.value += d.cwiseAbs() * p.worst;                       // (a) linear worst case
    gum.value += (d * p.standard).cwiseAbs2();                   // (b) GUM, uncorrelated inputs
    gum.covariance += (d * p.standard) * (d * p.standard).transpose();
  }
  gum.value = gum.value.cwiseSqrt();
  worst.low = y0 - worst.value;
  worst.high = y0 + worst.value;
  gum.low = y0 - 2 * gum.value;
  gum.high = y0 + 2 * gum.value;

  // (c) Monte Carlo with the same input distributions.
  ComUncertainty mc{"monte_carlo"};
  std::mt19937_64 rng(e.mc_seed);
  std::uniform_real_distribution<double> u01(-1.0, 1.0);
  std::vector<Eigen::Vector4d> samples;
  samples.reserve(static_cast<std::size_t>(e.mc_samples));
  std::vector<double> base;
  for (const auto& p : params) base.push_back(*p.value);
  for (int s = 0; s < e.mc_samples; ++s) {
    for (std::size_t i = 0; i < params.size(); ++i) {
      double err = 0;
      for (int r = 0; r < params[i].n; ++r) err += params[i].half_res * u01(rng) + params[i].dev * u01(rng);
      *params[i].value = base[i] + err / params[i].n;
    }
    samples.push_back(outputs(evaluate(e, work)));
  }
  for (std::size_t i = 0; i < params.size(); ++i) *params[i].value = base[i];
  Eigen::Vector4d mean_s = Eigen::Vector4d::Zero();
  for (const auto& s : samples) mean_s += s;
  mean_s /= static_cast<double>(samples.size());
  for (const auto& s : samples) {
    mc.value += (s - mean_s).cwiseAbs2();
    mc.covariance += (s - mean_s) * (s - mean_s).transpose();
  }
  mc.covariance /= static_cast<double>(samples.size() - 1);
  mc.value = (mc.value / static_cast<double>(samples.size() - 1)).cwiseSqrt();
  for (int c = 0; c < 4; ++c) {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s[c]);
    std::sort(v.begin(), v.end());
    mc.low[c] = v[static_cast<std::size_t>(0.025 * (v.size() - 1))];
    mc.high[c] = v[static_cast<std::size_t>(0.975 * (v.size() - 1))];
  }
  res.uncertainty = {worst, gum, mc};
  return res;
}

}  // namespace omniwbc

#include "omniwbc/safety/safety_curves.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "../description/yaml_reader.hpp"
#include "omniwbc/core/error.hpp"

namespace omniwbc {

const char* toString(ContactPrimitive p) noexcept {
  switch (p) {
    case ContactPrimitive::Any: return "any";
    case ContactPrimitive::Sphere: return "sphere";
    case ContactPrimitive::Edge: return "edge";
    case ContactPrimitive::Wedge: return "wedge";
    case ContactPrimitive::Flat: return "flat";
  }
  return "?";
}

const std::vector<BodyRegionLimits>& isoTs15066Regions() {
  // ISO/TS 15066:2016 Annex A, quasi-static F_max, effective spring constant
  // k (N/mm in the table -> N/m here) and effective mass of the region
  // (../shared/reference/robot-facts.md).
  static const std::vector<BodyRegionLimits> table = {
      {"skull", 130, 150e3, 4.4},     {"face", 65, 75e3, 4.4},         {"neck", 150, 50e3, 1.2},
      {"back", 210, 35e3, 40},        {"chest", 140, 25e3, 40},        {"abdomen", 110, 10e3, 40},
      {"pelvis", 180, 25e3, 40},      {"upper_arm", 150, 30e3, 3},     {"lower_arm", 160, 40e3, 2},
      {"hand", 140, 75e3, 0.6},       {"thigh", 220, 50e3, 75},        {"lower_leg", 130, 60e3, 75},
  };
  return table;
}

bool isBodyRegion(const std::string& name) {
  for (const auto& r : isoTs15066Regions())
    if (name == r.name) return true;
  return false;
}

std::string bodyRegionNames() {
  std::string s;
  for (const auto& r : isoTs15066Regions()) s += (s.empty() ? "" : ", ") + std::string(r.name);
  return s;
}

SafetyCurve SafetyCurve::iso(const std::string& region, double transient_factor) {
  for (const auto& r : isoTs15066Regions())
    if (region == r.name) {
      if (!(transient_factor >= 1.0 && transient_factor <= 2.0))
        throw Error("safety curve iso/" + region, "transient_factor must be in [1, 2]");
      SafetyCurve c;
      c.name = "iso_ts_15066/" + region;
      c.region = region;
      c.source = transient_factor == 1.0 ? "ISO/TS 15066 Annex A, quasi-static" : "ISO/TS 15066 Annex A, transient";
      c.F_ = transient_factor * r.F_max;
      c.k_ = r.k;
      c.m_H_ = r.m_H;
      return c;
    }
  throw Error("safety curve", "unknown body region '" + region + "' (" + bodyRegionNames() + ")");
}

SafetyCurve SafetyCurve::table(std::vector<double> masses, std::vector<double> speeds, const std::string& where) {
  if (masses.size() < 2 || masses.size() != speeds.size())
    throw Error(where, "needs at least 2 points, one speed per mass");
  for (std::size_t i = 0; i < masses.size(); ++i) {
    if (!std::isfinite(masses[i]) || !(masses[i] > 0) || !std::isfinite(speeds[i]) || !(speeds[i] > 0))
      throw Error(where, fmt::format("point {}: mass and speed must be positive and finite", i));
    if (i > 0 && !(masses[i] > masses[i - 1]))
      throw Error(where, fmt::format("point {}: masses must increase strictly (sorted)", i));
    if (i > 0 && speeds[i] > speeds[i - 1])
      throw Error(where, fmt::format("point {}: the speed increases with the mass ({} > {} m/s); a safety curve "
                                     "must not increase", i, speeds[i], speeds[i - 1]));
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

const SafetyCurve* SafetyCurveSet::find(ContactPrimitive primitive, const std::string& region) const noexcept {
  for (const SafetyCurve& c : curves_)
    if (c.primitive == primitive && c.region == region) return &c;
  for (const SafetyCurve& c : curves_)
    if (c.primitive == ContactPrimitive::Any && c.region == region) return &c;
  return nullptr;
}

SafetyCurveSet isoTs15066Curves(double transient_factor) {
  SafetyCurveSet set;
  for (const auto& r : isoTs15066Regions()) set.add(SafetyCurve::iso(r.name, transient_factor));
  return set;
}

SafetyCurveSet loadSafetyCurvesYaml(const std::string& text, const std::string& source) {
  const detail::YamlReader r(source);
  const YAML::Node root = r.parse(text);
  r.allowOnly(root, "", {"format", "iso_default", "transient_factor", "curves"});
  if (root["format"] && r.text(root["format"], "format") != "omniwbc-safety-curves/1")
    r.fail(root["format"], "format", "expected 'omniwbc-safety-curves/1'");
  SafetyCurveSet set;
  const YAML::Node curves = r.require(root, "curves", "");
  r.requireSequence(curves, "curves");
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const std::string p = fmt::format("curves[{}]", i);
    const YAML::Node c = curves[i];
    r.allowOnly(c, p, {"name", "primitive", "region", "source", "points"});
    std::vector<double> m, v;
    const YAML::Node pts = r.require(c, "points", p);
    r.requireSequence(pts, p + ".points");
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const std::string pp = fmt::format("{}.points[{}]", p, k);
      if (!pts[k].IsSequence() || pts[k].size() != 2) r.fail(pts[k], pp, "must be [mass_kg, v_max_m_s]");
      m.push_back(r.number(pts[k][0], pp + "[0]"));
      v.push_back(r.number(pts[k][1], pp + "[1]"));
    }
    SafetyCurve curve = [&] {
      try {
        return SafetyCurve::table(m, v, "");
      } catch (const Error& e) {
        r.fail(pts, p + ".points", e.problem());
      }
    }();
    curve.name = r.text(r.require(c, "name", p), p + ".name");
    curve.region = r.text(r.require(c, "region", p), p + ".region");
    if (!isBodyRegion(curve.region))
      r.fail(c["region"], p + ".region", "unknown body region '" + curve.region + "' (" + bodyRegionNames() + ")");
    curve.primitive = c["primitive"] ? r.primitive(c["primitive"], p + ".primitive") : ContactPrimitive::Any;
    if (c["source"]) curve.source = r.text(c["source"], p + ".source");
    set.add(std::move(curve));
  }
  const bool iso = root["iso_default"] && r.boolean(root["iso_default"], "iso_default");
  const double factor = root["transient_factor"] ? r.number(root["transient_factor"], "transient_factor") : 1.0;
  if (factor < 1.0 || factor > 2.0) r.fail(root["transient_factor"], "transient_factor", "must be in [1, 2]");
  if (iso) {
    const SafetyCurveSet defaults = isoTs15066Curves(factor);
    for (const SafetyCurve& c : defaults.curves()) set.add(c);
  }
  return set;
}

SafetyCurveSet loadSafetyCurves(const std::string& path) {
  return loadSafetyCurvesYaml(detail::readTextFile(path, "safety curve file"), path);
}

}  // namespace omniwbc

// Reading tabulated safety curves (docs/safety.md, format omniwbc-safety-curves/1).
#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/safety_files.hpp"
#include "yaml_reader.hpp"

namespace omniwbc {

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
    curve.region = r.region(r.require(c, "region", p), p + ".region");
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

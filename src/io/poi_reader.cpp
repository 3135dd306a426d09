// Points of interest of the Safe Motion Unit, in robot and safety files.
#include <cmath>

#include <fmt/format.h>

#include "yaml_reader.hpp"

namespace omniwbc::detail {

std::vector<PointOfInterest> readPointsOfInterest(const YamlReader& r, const YAML::Node& list, const std::string& path,
                                                  const Model& model) {
  r.requireSequence(list, path);
  std::vector<PointOfInterest> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string p = fmt::format("{}[{}]", path, i);
    const YAML::Node n = list[i];
    r.allowOnly(n, p, {"name", "frame", "point", "direction", "along_motion", "primitive", "size", "region"});
    PointOfInterest poi;
    poi.name = r.text(r.require(n, "name", p), p + ".name");
    for (const PointOfInterest& other : out)
      if (other.name == poi.name) r.fail(n["name"], p + ".name", "'" + poi.name + "' is used twice");
    const std::string frame = r.text(r.require(n, "frame", p), p + ".frame");
    const int f = model.frameId(frame);
    if (f < 0) r.fail(n["frame"], p + ".frame", "unknown link or frame '" + frame + "' (the robot has: " + model.frameNames() + ")");
    const Frame& fr = model.frames[f];
    poi.body = fr.body;
    poi.point = fr.placement.act(n["point"] ? r.position(n["point"], p + ".point") : Vec3::Zero());
    if (n["along_motion"]) poi.along_motion = r.boolean(n["along_motion"], p + ".along_motion");
    if (n["direction"] && poi.along_motion) r.fail(n["direction"], p + ".direction", "give a direction or along_motion: true, not both");
    if (!poi.along_motion) {
      const Vec3 u = r.vec3(r.require(n, "direction", p), p + ".direction");
      if (!(u.norm() > 1e-9)) r.fail(n["direction"], p + ".direction", "must not be zero");
      poi.direction = fr.placement.R * u.normalized();
    }
    if (n["primitive"]) poi.primitive = r.primitive(n["primitive"], p + ".primitive");
    if (n["size"]) {
      poi.size = r.length(n["size"], p + ".size");
      if (poi.size < 0) r.fail(n["size"], p + ".size", "must not be negative");
    }
    if (n["region"]) poi.region = r.region(n["region"], p + ".region");
    out.push_back(poi);
  }
  return out;
}

}  // namespace omniwbc::detail

#pragma once
// A point of interest (POI) of the Safe Motion Unit (section 2.6.2): a point on
// a link where a contact with a person could hurt, the direction in which a
// hit there is most harmful, the contact's shape and the body region it may hit.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

/// Contact primitives of the injury data (Haddadin et al.); Any matches every curve.
enum class ContactPrimitive : std::uint8_t { Any, Sphere, Edge, Wedge, Flat };

/// The body regions of ISO/TS 15066 Annex A (Table A.2), in the table's order.
enum class BodyRegion : std::uint8_t {
  Skull, Face, Neck, Back, Chest, Abdomen, Pelvis, UpperArm, LowerArm, Hand, Thigh, LowerLeg,
};
inline constexpr int kBodyRegionCount = 12;

struct PointOfInterest {
  std::string name;
  int body = -1;                     ///< the link it is fixed to
  Vec3 point = Vec3::Zero();         ///< in the body frame
  Vec3 direction = Vec3::UnitX();    ///< unit, in the body frame (the most harmful direction u)
  bool along_motion = false;         ///< u = the direction of the POI's own velocity instead
  ContactPrimitive primitive = ContactPrimitive::Sphere;
  double size = 0.0;                 ///< sphere or edge radius, m (documentation; curves are per primitive)
  BodyRegion region = BodyRegion::Chest;  ///< ISO/TS 15066 body region it may hit
};

/// "any", "sphere", "edge", "wedge", "flat".
const char* toString(ContactPrimitive p) noexcept;
std::optional<ContactPrimitive> contactPrimitiveFromName(std::string_view name) noexcept;
inline constexpr const char* kContactPrimitiveNames = "any, sphere, edge, wedge, flat";

/// The file names of the regions: "skull", ..., "upper_arm", ..., "lower_leg".
const char* toString(BodyRegion r) noexcept;
std::optional<BodyRegion> bodyRegionFromName(std::string_view name) noexcept;
std::string bodyRegionNames();  ///< comma separated

}  // namespace omniwbc

#pragma once
// A point of interest (POI) of the Safe Motion Unit (section 2.6.2): a point on
// a link where a contact with a person could hurt, the direction in which a
// hit there is most harmful, the contact's shape and the body region it may hit.
#include <string>

#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

/// Contact primitives of the injury data (Haddadin et al.); Any matches every curve.
enum class ContactPrimitive { Any, Sphere, Edge, Wedge, Flat };

struct PointOfInterest {
  std::string name;
  int body = -1;                     ///< the link it is fixed to
  Vec3 point = Vec3::Zero();         ///< in the body frame
  Vec3 direction = Vec3::UnitX();    ///< unit, in the body frame (the most harmful direction u)
  bool along_motion = false;         ///< u = the direction of the POI's own velocity instead
  ContactPrimitive primitive = ContactPrimitive::Sphere;
  double size = 0.0;                 ///< sphere or edge radius, m (documentation; curves are per primitive)
  std::string region = "chest";      ///< ISO/TS 15066 body region it may hit
};

const char* toString(ContactPrimitive p) noexcept;

}  // namespace omniwbc

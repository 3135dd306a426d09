#include "omniwbc/core/status.hpp"

namespace omniwbc {

const char* toString(Status s) noexcept {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::InvalidSize: return "invalid size";
    case Status::NonFinite: return "non-finite value";
    case Status::UnknownIndex: return "unknown index";
    case Status::Singular: return "singular";
    case Status::NotAvailable: return "not available";
    case Status::NotUnitQuaternion: return "quaternion not of unit norm";
    case Status::OutOfRange: return "value out of its physical range";
  }
  return "unknown status";
}

}  // namespace omniwbc

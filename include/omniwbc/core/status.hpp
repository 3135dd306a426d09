#pragma once
// Status codes returned by the real-time path (no exceptions there).
#include <cstdint>

namespace omniwbc {

enum class [[nodiscard]] Status : std::uint8_t {
  Ok = 0,
  InvalidSize,        ///< a vector or matrix argument has the wrong dimension
  NonFinite,          ///< a NaN or Inf in an input
  UnknownIndex,       ///< a body, frame or joint index out of range
  Singular,           ///< a matrix that must be invertible is (numerically) singular
  NotAvailable,       ///< the robot lacks the feature (e.g. no mecanum wheels)
  NotUnitQuaternion,  ///< a quaternion whose norm is not 1 (within 1e-6)
  OutOfRange,         ///< a finite value beyond any physical range (e.g. a twist of 1e155 m/s)
};

/// Human-readable name of a status, e.g. "non-finite value".
const char* toString(Status s) noexcept;

}  // namespace omniwbc

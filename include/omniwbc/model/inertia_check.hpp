#pragma once
// Physical validity checks of inertial parameters, shared by all readers.
#include <string>

#include "omniwbc/spatial/inertia.hpp"

namespace omniwbc {

/// Throws omniwbc::Error(where, ...) unless: mass finite and >= 0, COM finite,
/// inertia symmetric, positive definite (or zero for a massless body) and its
/// principal moments satisfy the triangle inequality.
void checkInertia(const Inertia& inertia, const std::string& where);

}  // namespace omniwbc

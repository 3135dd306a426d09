#include "omniwbc/safety/safety_setup.hpp"

namespace omniwbc {

std::optional<Bodies> movingBodiesFromName(std::string_view name) noexcept {
  if (name == "base") return Bodies::Base;
  if (name == "arm") return Bodies::Arm;
  if (name == "both") return Bodies::Whole;
  return std::nullopt;
}

}  // namespace omniwbc

#include "omniwbc/model/point_of_interest.hpp"

#include <array>

namespace omniwbc {
namespace {
constexpr std::array<const char*, kBodyRegionCount> kRegionNames = {
    "skull", "face", "neck", "back", "chest", "abdomen", "pelvis", "upper_arm", "lower_arm", "hand", "thigh", "lower_leg",
};
constexpr std::array<const char*, 5> kPrimitiveNames = {"any", "sphere", "edge", "wedge", "flat"};
}  // namespace

const char* toString(ContactPrimitive p) noexcept {
  const auto i = static_cast<std::size_t>(p);
  return i < kPrimitiveNames.size() ? kPrimitiveNames[i] : "?";
}

std::optional<ContactPrimitive> contactPrimitiveFromName(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kPrimitiveNames.size(); ++i)
    if (name == kPrimitiveNames[i]) return static_cast<ContactPrimitive>(i);
  return std::nullopt;
}

const char* toString(BodyRegion r) noexcept {
  const auto i = static_cast<std::size_t>(r);
  return i < kRegionNames.size() ? kRegionNames[i] : "?";
}

std::optional<BodyRegion> bodyRegionFromName(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kRegionNames.size(); ++i)
    if (name == kRegionNames[i]) return static_cast<BodyRegion>(i);
  return std::nullopt;
}

std::string bodyRegionNames() {
  std::string s;
  for (const char* n : kRegionNames) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

}  // namespace omniwbc

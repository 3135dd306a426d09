#pragma once
// Text inside XML attribute values (the URDF and MJCF writers).
#include <string>
#include <string_view>

namespace omniwbc::detail {

/// & < > " ' as entities, so any robot, link or joint name gives well-formed XML.
inline std::string xmlEscape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace omniwbc::detail

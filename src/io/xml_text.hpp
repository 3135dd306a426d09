#pragma once
// Text inside XML attribute values (the URDF and MJCF writers).
#include <string>
#include <string_view>

namespace omniwbc::detail {

/// & < > " ' as entities and tab, line feed, carriage return as character
/// references, so any robot, link or joint name (ModelBuilder refuses other
/// control characters) gives well-formed XML that reads back as the name.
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
      case '\t': out += "&#9;"; break;  // kept as themselves, not folded into spaces by a parser
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace omniwbc::detail

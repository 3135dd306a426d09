#pragma once
// Message text for errors of the set-up path without a formatting library:
// cat("point ", 3, ": ", 0.25) == "point 3: 0.25". Numbers are written as the
// shortest text that reads back to the same value (std::to_chars).
#include <charconv>
#include <string>
#include <string_view>
#include <type_traits>

namespace omniwbc {

/// A number with a given precision: fixed(0.1234, 3) -> "0.123", general(x, 6) as printf's %.6g.
struct FormattedNumber {
  double value;
  int precision;
  std::chars_format format;
};
inline FormattedNumber fixed(double v, int digits) { return {v, digits, std::chars_format::fixed}; }
inline FormattedNumber general(double v, int digits) { return {v, digits, std::chars_format::general}; }

namespace detail {

inline void appendText(std::string& out, const FormattedNumber& n) {
  char buf[400];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, n.value, n.format, n.precision);
  out.append(buf, r.ec == std::errc() ? r.ptr : buf);
}

inline void appendText(std::string& out, std::string_view s) { out.append(s.data(), s.size()); }
inline void appendText(std::string& out, const char* s) { out.append(s); }
inline void appendText(std::string& out, const std::string& s) { out.append(s); }
inline void appendText(std::string& out, char c) { out.push_back(c); }
inline void appendText(std::string& out, bool b) { out.append(b ? "true" : "false"); }
template <typename T, typename = std::enable_if_t<std::is_arithmetic_v<T>>>
void appendText(std::string& out, T value) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

}  // namespace detail

/// Concatenates strings and numbers into one message.
template <typename... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (detail::appendText(out, parts), ...);
  return out;
}

}  // namespace omniwbc

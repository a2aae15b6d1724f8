#pragma once
// Text helpers shared by the delimited-log reader and its column mappings (estimators/src only).

#include <cstdlib>
#include <limits>
#include <string>

namespace wayguide::estimators::detail {

/// `s` without leading and trailing blanks (space, tab, CR, LF).
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// A field as a number: NaN when empty or not a number as a whole.
inline double parse_field(const std::string& field) {
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end == field.c_str() || *end != '\0') return std::numeric_limits<double>::quiet_NaN();
  return v;
}

/// The axes' names, as mapped columns spell them.
inline constexpr const char* kAxis[3] = {"x", "y", "z"};

}  // namespace wayguide::estimators::detail

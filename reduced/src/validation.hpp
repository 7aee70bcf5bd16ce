// Input checks shared by the reduced model: every error names the key, the value and the range.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace reduced {

inline std::string format_value(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

inline std::string with_unit(const std::string& unit) { return unit.empty() ? "" : " " + unit; }

inline void require_positive(const std::string& key, double value, const std::string& unit) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(key + " = " + format_value(value) + with_unit(unit) +
                                " is out of range: must be finite and > 0");
}

inline void require_non_negative(const std::string& key, double value, const std::string& unit) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw std::invalid_argument(key + " = " + format_value(value) + with_unit(unit) +
                                " is out of range: must be finite and >= 0");
}

inline void require_open_unit(const std::string& key, double value) {
  if (!(value > 0.0 && value < 1.0))
    throw std::invalid_argument(key + " = " + format_value(value) +
                                " is out of range: must lie in the open interval (0, 1)");
}

inline void require_finite(const std::string& key, double value) {
  if (!std::isfinite(value))
    throw std::invalid_argument(key + " = " + format_value(value) + " must be finite");
}

// A plain decimal number as a person or printf("%g") writes it: an optional sign, digits with at
// most one '.', an optional exponent (1e-05). strtod also takes hexadecimal (0x1p3), inf, nan and
// leading blanks; a table of measured drift has none of those, so they are refused before strtod.
inline bool plain_decimal(std::string_view s) {
  std::size_t i = 0;
  auto digits = [&] {
    const std::size_t from = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - from;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

}  // namespace reduced

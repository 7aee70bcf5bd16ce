// Input checks shared by the reduced model: every error names the key, the value and the range.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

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

}  // namespace reduced

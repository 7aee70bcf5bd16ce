// A number for the pipeline's reports and tables: printf-formatted, "n/a" when not finite.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace pipeline {

inline std::string formatted(const char* fmt, double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

}  // namespace pipeline

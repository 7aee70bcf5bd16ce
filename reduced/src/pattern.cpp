#include "reduced/pattern.hpp"

#include <cmath>

namespace reduced {

std::string to_string(Pattern p) {
  switch (p) {
    case Pattern::none: return "none";
    case Pattern::SLS: return "SLS";
    case Pattern::LSL: return "LSL";
    case Pattern::multi_band: return "multi-band";
  }
  return "?";
}

int count_bands(const std::vector<double>& c, double large_fraction) {
  int bands = 0, last = 0;
  for (double ci : c) {
    const int kind = ci - large_fraction > kBandContrast ? 1
                     : ci - large_fraction < -kBandContrast ? -1
                                                             : 0;
    if (kind != 0 && kind != last) ++bands, last = kind;
  }
  return bands;
}

Pattern classify(double index, int bands) {
  if (bands > 3) return Pattern::multi_band;  // I of many symmetric bands can be near 0
  if (std::fabs(index) < kNoPatternIndex) return Pattern::none;
  return index > 0.0 ? Pattern::LSL : Pattern::SLS;
}

}  // namespace reduced

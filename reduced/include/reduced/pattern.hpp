// The band pattern of a profile (docs/reduced-model.md §8). Thresholds are fixed in advance:
// a cell counts as large-rich (small-rich) when c − φ > kBandContrast (< −kBandContrast); runs of
// equal kind are bands, neutral cells are skipped. More than three bands is "multi-band" (checked
// first: many symmetric bands can have I ≈ 0); else |I| < kNoPatternIndex is "none"; else the sign
// of I decides SLS (I < 0) or LSL (I > 0).
#pragma once

#include <string>
#include <vector>

namespace reduced {

enum class Pattern { none, SLS, LSL, multi_band };
std::string to_string(Pattern p);

inline constexpr double kNoPatternIndex = 0.05;  // an eighth of I_max ≈ 0.41 at f = 1/2
inline constexpr double kBandContrast = 0.10;

int count_bands(const std::vector<double>& c, double large_fraction);
Pattern classify(double index, int bands);

}  // namespace reduced

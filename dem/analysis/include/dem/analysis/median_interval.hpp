// A distribution-free confidence interval for the median of independent measurements (the
// benchmarks' rounds): the k-th smallest and k-th largest of n values hold the true median
// between them with probability 1 - 2 P(Bin(n, 1/2) <= k - 1), whatever the distribution.
#pragma once

#include <cstddef>
#include <vector>

namespace dem {

struct MedianInterval {
  bool valid = false;       // false: too few values for the confidence asked (fewer than 6 at 95 %)
  std::size_t k = 0;        // the bounds are the k-th smallest and the k-th largest value
  double lo = 0.0, hi = 0.0;
  double confidence = 0.0;  // the interval's exact coverage, at least the one asked
};

// The narrowest such interval whose coverage is at least `confidence` (in (0, 1)).
MedianInterval median_interval(std::vector<double> values, double confidence = 0.95);

// 1 - 2 P(Bin(n, 1/2) <= k - 1): the coverage of the k-th order statistics' interval.
double order_interval_coverage(std::size_t n, std::size_t k);

}  // namespace dem

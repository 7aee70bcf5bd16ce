#include "dem/analysis/median_interval.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

double order_interval_coverage(std::size_t n, std::size_t k) {
  if (k == 0 || 2 * k > n + 1) throw std::invalid_argument("order_interval_coverage: need 1 <= k <= (n + 1) / 2");
  // P(Bin(n, 1/2) <= k - 1), term by term in logs (no overflow of C(n, i), no underflow of 2^-n).
  const double nd = static_cast<double>(n);
  double below = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    const double id = static_cast<double>(i);
    below += std::exp(std::lgamma(nd + 1) - std::lgamma(id + 1) - std::lgamma(nd - id + 1) - nd * std::log(2.0));
  }
  return 1.0 - 2.0 * below;
}

MedianInterval median_interval(std::vector<double> values, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("median_interval: confidence must be in (0, 1)");
  MedianInterval out;
  const std::size_t n = values.size();
  // Coverage falls as k grows: take the largest k that still reaches the confidence.
  for (std::size_t k = 1; 2 * k <= n + 1 && order_interval_coverage(n, k) >= confidence; ++k) out.k = k;
  if (out.k == 0) return out;
  std::sort(values.begin(), values.end());
  out.valid = true;
  out.lo = values[out.k - 1];
  out.hi = values[n - out.k];
  out.confidence = order_interval_coverage(n, out.k);
  return out;
}

}  // namespace dem

// The benchmarks' interval for a median: exact coverages, the choice of k, and the coverage
// itself checked by drawing (the `--thread-study` interval of docs/performance.md, "How to
// reproduce each number").
#include "dem/analysis/median_interval.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace {

TEST(MedianInterval, FifteenRoundsTakeTheFourthAndTwelfth) {
  std::vector<double> v(15);
  std::iota(v.begin(), v.end(), 1.0);
  std::shuffle(v.begin(), v.end(), std::mt19937(7));
  const auto m = dem::median_interval(v);
  ASSERT_TRUE(m.valid);
  EXPECT_EQ(m.k, 4u);
  EXPECT_EQ(m.lo, 4.0);
  EXPECT_EQ(m.hi, 12.0);
  // 1 - 2 (C(15,0) + C(15,1) + C(15,2) + C(15,3)) / 2^15 = 1 - 2 * 576 / 32768.
  EXPECT_NEAR(m.confidence, 1.0 - 2.0 * 576.0 / 32768.0, 1e-12);
}

TEST(MedianInterval, TooFewValuesHaveNoInterval) {
  EXPECT_FALSE(dem::median_interval({1, 2, 3, 4, 5}).valid);  // best coverage 1 - 2/32 = 0.9375
  const auto six = dem::median_interval({6, 5, 4, 3, 2, 1});
  ASSERT_TRUE(six.valid);
  EXPECT_EQ(six.k, 1u);
  EXPECT_NEAR(six.confidence, 1.0 - 2.0 / 64.0, 1e-12);
  EXPECT_EQ(six.lo, 1.0);
  EXPECT_EQ(six.hi, 6.0);
}

TEST(MedianInterval, BadConfidenceIsRefused) {
  EXPECT_THROW(dem::median_interval({1, 2, 3, 4, 5, 6, 7}, 1.0), std::invalid_argument);
  EXPECT_THROW(dem::median_interval({1, 2, 3, 4, 5, 6, 7}, 0.0), std::invalid_argument);
  EXPECT_THROW(dem::order_interval_coverage(7, 0), std::invalid_argument);
  EXPECT_THROW(dem::order_interval_coverage(7, 5), std::invalid_argument);
}

// For every n: the coverage reaches 95 %, one step narrower would not, and the interval holds
// the sample median.
RC_GTEST_PROP(MedianInterval, TheNarrowestIntervalThatReachesTheConfidence, ()) {
  const auto n = static_cast<std::size_t>(*rc::gen::inRange(6, 400));
  const auto seed = *rc::gen::arbitrary<unsigned>();
  std::mt19937 rng(seed);
  std::lognormal_distribution<double> draw(0.0, 1.0);
  std::vector<double> v(n);
  for (auto& x : v) x = draw(rng);
  const auto m = dem::median_interval(v);
  RC_ASSERT(m.valid);
  RC_ASSERT(m.confidence >= 0.95);
  if (2 * (m.k + 1) <= n + 1) RC_ASSERT(dem::order_interval_coverage(n, m.k + 1) < 0.95);
  std::sort(v.begin(), v.end());
  RC_ASSERT(m.lo <= v[n / 2]);
  RC_ASSERT(v[(n - 1) / 2] <= m.hi);
}

// The coverage by drawing: 15 rounds from a skewed distribution whose median is known (the
// exponential's, ln 2); the share of intervals that hold it is the stated coverage within 4σ.
TEST(MedianInterval, CoverageHoldsWhenDrawn) {
  for (const std::size_t n : {15u, 16u, 40u}) {
    std::mt19937_64 rng(2026 + n);
    std::exponential_distribution<double> draw(1.0);
    const int trials = 20000;
    int held = 0;
    double stated = 0.0;
    std::vector<double> v(n);
    for (int t = 0; t < trials; ++t) {
      for (auto& x : v) x = draw(rng);
      const auto m = dem::median_interval(v);
      stated = m.confidence;
      held += m.lo <= std::log(2.0) && std::log(2.0) <= m.hi;
    }
    const double share = static_cast<double>(held) / trials;
    const double sigma = std::sqrt(stated * (1 - stated) / trials);
    EXPECT_NEAR(share, stated, 4 * sigma) << "n = " << n;
  }
}

}  // namespace

// The campaign's statistics against closed forms computed here: the Wilson
// interval as the roots of its defining quadratic, percentiles of small
// samples by hand, Spearman's rho against 1 - 6 sum d^2 / (n (n^2 - 1)) (no
// ties) and hand-ranked ties.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "campaign/campaign_summary.hpp"

namespace srw {
namespace {

// The Wilson interval is the set of p with (k/n - p)^2 <= z^2 p (1 - p) / n:
// the roots of (1 + z^2/n) p^2 - (2 k/n + z^2/n) p + (k/n)^2 = 0.
Interval wilsonByQuadratic(int k, int n, double z) {
  const double phat = static_cast<double>(k) / n, z2n = z * z / n;
  const double a = 1.0 + z2n, b = -(2.0 * phat + z2n), c = phat * phat;
  const double root = std::sqrt(b * b - 4.0 * a * c);
  return {(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)};
}

TEST(WilsonInterval, IsTheRootsOfItsQuadratic) {
  const double z = 1.959963984540054;
  for (const auto& [k, n] : std::vector<std::pair<int, int>>{{0, 10}, {1, 10}, {8, 10}, {10, 10}, {37, 50}, {999, 1000}}) {
    const Interval expected = wilsonByQuadratic(k, n, z);
    const Interval got = wilsonInterval(k, n, z);
    EXPECT_NEAR(got.lower, expected.lower, 1e-12) << k << "/" << n;
    EXPECT_NEAR(got.upper, expected.upper, 1e-12) << k << "/" << n;
  }
  // No success: [0, z^2 / (n + z^2)].
  EXPECT_NEAR(wilsonInterval(0, 20, z).upper, z * z / (20.0 + z * z), 1e-12);
  EXPECT_DOUBLE_EQ(wilsonInterval(0, 20, z).lower, 0.0);
  const Interval none = wilsonInterval(0, 0);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_EQ(none.upper, 1.0);
}

TEST(Percentile, InterpolatesBetweenOrderStatistics) {
  // Sorted 1, 2, 3, 4: position (n - 1) q.
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(percentile({7.0}, 0.95), 7.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(Spearman, MatchesTheNoTiesFormula) {
  std::mt19937_64 random(12345);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 30;
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      x[i] = normal(random);
      y[i] = 0.5 * x[i] + normal(random);
    }
    // Ranks by counting (no ties with continuous draws).
    double d2 = 0.0;
    for (int i = 0; i < n; ++i) {
      int rx = 1, ry = 1;
      for (int j = 0; j < n; ++j) {
        rx += x[j] < x[i];
        ry += y[j] < y[i];
      }
      d2 += static_cast<double>((rx - ry) * (rx - ry));
    }
    const double expected = 1.0 - 6.0 * d2 / (n * (static_cast<double>(n) * n - 1.0));
    EXPECT_NEAR(spearmanCorrelation(x, y), expected, 1e-12);
  }
}

TEST(Spearman, MonotoneTiesAndConstants) {
  const std::vector<double> x{1, 2, 3, 4, 5};
  EXPECT_NEAR(spearmanCorrelation(x, {1, 8, 27, 64, 125}), 1.0, 1e-15);
  EXPECT_NEAR(spearmanCorrelation(x, {5, 4, 3, 2, 1}), -1.0, 1e-15);
  // y = 0 0 1 1 1 (a failure indicator): ranks 1.5 1.5 4 4 4 against 1..5.
  // Pearson of the ranks (means 3): sxy = 3 + 1.5 + 0 + 1 + 2 = 7.5, sxx = 10,
  // syy = 2 (1.5^2) + 3 = 7.5 -> 7.5 / sqrt(75).
  EXPECT_NEAR(spearmanCorrelation(x, {0, 0, 1, 1, 1}), 7.5 / std::sqrt(75.0), 1e-14);
  EXPECT_TRUE(std::isnan(spearmanCorrelation(x, {1, 1, 1, 1, 1})));
  EXPECT_TRUE(std::isnan(spearmanCorrelation({1.0}, {2.0})));
}

}  // namespace
}  // namespace srw

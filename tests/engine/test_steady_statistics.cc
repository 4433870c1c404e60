// Steady-state statistics: Student t quantiles, MSER-m truncation, batch-means intervals.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/Errors.h"
#include "engine/SteadyStatistics.h"

using namespace hfdib::stats;

namespace {

/// x_t = mean + phi (x_{t-1} - mean) + e_t, e_t ~ N(0, sigma^2), started in the stationary law.
std::vector<double> ar1(size_t n, double mean, double phi, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  std::vector<double> x(n);
  double deviation = noise(rng) / std::sqrt(1 - phi * phi);
  for (size_t t = 0; t < n; ++t) {
    x[t] = mean + deviation;
    deviation = phi * deviation + noise(rng);
  }
  return x;
}

}  // namespace

TEST(SteadyStatistics, StudentTMatchesPublishedTable) {
  // Two-sided quantiles t_{(1+c)/2, dof}. dof = 1 and 2 have closed forms (Cauchy:
  // tan(pi p - pi/2); dof 2: (2p - 1) / sqrt(2 p (1 - p))), checked to 1e-9. The others are the
  // usual 6-decimal table values (the NIST/SEMATECH e-Handbook table 1.3.6.7.2 lists them to 3
  // decimals: 2.262, 2.093, 4.604, 1.697), checked to one unit of the 6th decimal. For dof -> inf
  // t tends to z_0.975 = 1.959964; t - z ~ (z^3 + z) / (4 dof) = 2.4e-6 at dof = 1e6, so 1e-5.
  struct Row {
    double confidence;
    int dof;
    double table;
    double tolerance;
  };
  const double pi = std::acos(-1.0), p = 0.975;
  const Row rows[] = {{0.95, 1, std::tan(pi * p - pi / 2), 1e-9},
                      {0.95, 2, (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-9},
                      {0.95, 9, 2.262157, 1e-6},
                      {0.95, 19, 2.093024, 1e-6},
                      {0.99, 4, 4.604095, 1e-6},
                      {0.90, 30, 1.697261, 1e-6},
                      {0.95, 1000000, 1.959964, 1e-5}};
  for (const Row& r : rows) {
    const double t = studentT(r.confidence, r.dof);
    fmt::print("t(c = {}, dof = {}) = {:.7f} (table {:.6f})\n", r.confidence, r.dof, t, r.table);
    EXPECT_NEAR(t, r.table, r.tolerance);
  }
  EXPECT_THROW(studentT(1.0, 5), hfdib::InputError);
  EXPECT_THROW(studentT(0.95, 0), hfdib::InputError);
}

TEST(SteadyStatistics, TransientIsTruncatedAndMeanIsCovered) {
  // x_t = 1 + 3 exp(-t / tau) + N(0, sigma^2): the transient falls below the noise level sigma at
  // t_sigma = tau ln(3 / sigma) = 170 samples. MSER drops a batch of m samples while its bias
  // exceeds about sigma / sqrt(m), which happens later than t_sigma, so start >= t_sigma; and it
  // must not discard the steady part: start <= t_sigma + 3 tau = 320 (bias 0.005 sigma by then).
  const size_t n = 4000;
  const double tau = 50, sigma = 0.1;
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> noise(0, sigma);
  std::vector<double> x(n);
  for (size_t t = 0; t < n; ++t) x[t] = 1 + 3 * std::exp(-double(t) / tau) + noise(rng);
  const SteadyEstimate e = steadyMean(x);
  const double tSigma = tau * std::log(3 / sigma);
  fmt::print("transient: start {} (t_sigma {:.0f}), mean {:.5f} +- {:.5f}, {} batches, {}\n",
             e.start, tSigma, e.mean, e.halfWidth, e.batches, e.reason);
  ASSERT_TRUE(e.steady) << e.reason;
  EXPECT_GE(double(e.start), tSigma);
  EXPECT_LE(double(e.start), tSigma + 3 * tau);
  EXPECT_EQ(e.start + e.samples, n);
  EXPECT_EQ(e.batches, 20);
  // A 95 % interval; with this fixed seed the single draw must contain the true mean.
  EXPECT_LE(std::abs(e.mean - 1), e.halfWidth);
  // The half width is the white-noise standard error sigma / sqrt(samples) times t_{0.975,19},
  // up to the chi-square scatter of s_b with 19 dof (relative std 1/sqrt(38) = 16 %; 3 std = 50 %).
  const double expected = studentT(0.95, 19) * sigma / std::sqrt(double(e.samples));
  EXPECT_NEAR(e.halfWidth / expected, 1, 0.5);
}

TEST(SteadyStatistics, CoverageOfAr1SeriesIsNominal) {
  // AR(1) with phi = 0.5: integrated correlation time (1 + phi) / (1 - phi) = 3 samples, batches
  // of ~100 samples, so the batch means are nearly independent (lag-1 correlation ~ 1 %) and the
  // 95 % interval should cover the mean in 95 % of the series. Out of N = 400 the count is
  // binomial with std sqrt(N 0.95 0.05) = 4.4; 3 std gives 367..393 covered (0.917..0.983).
  // MSER on a stationary series should rarely truncate at its limit: at most 5 % flagged.
  const int series = 400;
  const double trueMean = 2.5;
  int covered = 0, steady = 0;
  double widthSum = 0;
  for (int s = 0; s < series; ++s) {
    const SteadyEstimate e = steadyMean(ar1(2000, trueMean, 0.5, 1.0, 1000 + s));
    if (!e.steady) continue;
    ++steady;
    widthSum += e.halfWidth;
    if (std::abs(e.mean - trueMean) <= e.halfWidth) ++covered;
  }
  const double coverage = double(covered) / steady;
  // Expected half width: t_{0.975,19} c4(20) sqrt(Var(batch mean) / 20) with the AR(1) batch-mean
  // variance (sigma_x^2 / L) [tau_int - 2 phi (1 - phi^L) / (L (1 - phi)^2)], sigma_x^2 =
  // 1 / (1 - phi^2), L = 100, c4(20) = 0.9869 (E s_b / sigma). Each s_b scatters by
  // 1/sqrt(2 * 19) = 16 %, the average over 400 series by 0.8 %: 3 std = 2.4 %.
  const double phi = 0.5, length = 100, tauInt = (1 + phi) / (1 - phi);
  const double batchVariance =
      (tauInt - 2 * phi * (1 - std::pow(phi, length)) / (length * (1 - phi) * (1 - phi))) /
      (1 - phi * phi) / length;
  const double expectedWidth = studentT(0.95, 19) * 0.9869 * std::sqrt(batchVariance / 20);
  const double meanWidth = widthSum / steady;
  fmt::print("AR(1): {} of {} steady, coverage {:.4f} ({} of {}), mean half width {:.4f} "
             "(expected {:.4f})\n",
             steady, series, coverage, covered, steady, meanWidth, expectedWidth);
  EXPECT_GE(steady, int(0.95 * series));
  EXPECT_GE(coverage, 0.917);
  EXPECT_LE(coverage, 0.983);
  EXPECT_NEAR(meanWidth / expectedWidth, 1, 0.024);
}

TEST(SteadyStatistics, DriftingSeriesIsNotSteady) {
  // A ramp 0 -> 1 over the whole series with noise 0.1: every truncation leaves a trend, MSER falls
  // up to its search limit, so the series must be reported still drifting, never steady.
  const size_t n = 2000;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<double> ramp(n), late(n);
  for (size_t t = 0; t < n; ++t) ramp[t] = double(t) / n + noise(rng);
  const SteadyEstimate r = steadyMean(ramp);
  fmt::print("ramp: steady {}, start {}, reason '{}'\n", r.steady, r.start, r.reason);
  EXPECT_FALSE(r.steady);
  EXPECT_NE(r.reason.find("drifting"), std::string::npos) << r.reason;
  // A transient that settles only at 70 % of the series (steady part shorter than the allowed
  // window) is not steady either.
  for (size_t t = 0; t < n; ++t)
    late[t] = 1 + std::max(0.0, 0.7 - double(t) / n) + noise(rng);
  const SteadyEstimate l = steadyMean(late);
  fmt::print("late settling: steady {}, start {}, reason '{}'\n", l.steady, l.start, l.reason);
  EXPECT_FALSE(l.steady);
  EXPECT_NE(l.reason.find("drifting"), std::string::npos) << l.reason;
  // The limit of the method: a drift of 0.1 sigma over the run (1/10 of the noise) is below what
  // the batch means resolve and is reported steady; the interval then estimates the average of
  // the signal over the window, 1 + 0.01 (n + start) / (2 n), which it must contain.
  std::vector<double> weak(n);
  for (size_t t = 0; t < n; ++t) weak[t] = 1 + 0.01 * double(t) / n + noise(rng);
  const SteadyEstimate w = steadyMean(weak);
  const double windowMean = 1 + 0.01 * double(n - 1 + w.start) / (2.0 * n);
  fmt::print("weak ramp: steady {}, start {}, mean {:.5f} +- {:.5f} (window signal {:.5f})\n",
             w.steady, w.start, w.mean, w.halfWidth, windowMean);
  EXPECT_TRUE(w.steady) << w.reason;
  EXPECT_LE(std::abs(w.mean - windowMean), w.halfWidth);
}

TEST(SteadyStatistics, ShortAndConstantSeries) {
  const SteadyEstimate shortOne = steadyMean(std::vector<double>(8, 1.0));
  fmt::print("8 samples: steady {}, reason '{}'\n", shortOne.steady, shortOne.reason);
  EXPECT_FALSE(shortOne.steady);
  EXPECT_NE(shortOne.reason.find("only 8 samples"), std::string::npos) << shortOne.reason;
  // Identical values: no spread, an exact zero half width; the mean carries the round-off of a
  // 25-term sum (a few ulp of 0.1, ~1e-17 each).
  const SteadyEstimate flat = steadyMean(std::vector<double>(500, 0.1));
  fmt::print("constant 0.1: steady {}, start {}, mean {}, half width {}\n", flat.steady,
             flat.start, flat.mean, flat.halfWidth);
  EXPECT_TRUE(flat.steady);
  EXPECT_EQ(flat.start, 0u);
  EXPECT_EQ(flat.halfWidth, 0.0);
  EXPECT_NEAR(flat.mean, 0.1, 1e-15);
  std::vector<double> withNan(100, 1.0);
  withNan[42] = std::nan("");
  EXPECT_FALSE(steadyMean(withNan).steady);
  EXPECT_THROW(steadyMean(withNan, SteadyOptions{.batches = 3}), hfdib::InputError);
}

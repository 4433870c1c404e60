#include "engine/SteadyStatistics.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>

#include "engine/Errors.h"

namespace hfdib::stats {

namespace {

constexpr int kMinBatches = 5;          // batch means need at least this many batches
constexpr size_t kMinBatchSamples = 2;  // ... of at least this many samples each
constexpr size_t kMinTail = 5;          // MSER keeps at least max(kMinTail, k / 10) batches

struct Truncation {
  size_t batchSize = 1;  // m, samples
  size_t batchCount = 0; // k
  size_t dStar = 0;      // chosen truncation, batches
  size_t dMax = 0;       // last candidate, batches
};

void checkOptions(const SteadyOptions& o) {
  if (o.batches < kMinBatches)
    throw InputError(fmt::format("steady statistics: batches = {} must be at least {}", o.batches,
                                 kMinBatches));
  if (o.mserBatch < 1)
    throw InputError(
        fmt::format("steady statistics: mserBatch = {} must be at least 1", o.mserBatch));
  if (!(o.maxTruncation > 0 && o.maxTruncation < 1))
    throw InputError(fmt::format("steady statistics: maxTruncation = {} must lie in (0, 1)",
                                 o.maxTruncation));
  if (!(o.confidence > 0 && o.confidence < 1))
    throw InputError(
        fmt::format("steady statistics: confidence = {} must lie in (0, 1)", o.confidence));
}

// MSER-m: batch means Z_j of m samples; d* = argmin_d M2(Z_{>=d}) / (k - d)^2, where M2 is
// the sum of squared deviations from the tail mean (White, Cobb & Spratt 2000). The search runs
// past maxTruncation, to d = k - max(kMinTail, k / 10), so that "d* beyond maxTruncation" can be
// seen; the last batches are no candidates because a few batches can agree by chance. The tail
// sums are accumulated backwards with Welford's update, which stays accurate when the mean is
// large against the fluctuations.
Truncation mserTruncation(const std::vector<double>& x, int mserBatch) {
  Truncation t;
  t.batchSize = size_t(mserBatch);
  t.batchCount = x.size() / t.batchSize;
  const size_t k = t.batchCount;
  const size_t tail = std::max(kMinTail, k / 10);
  if (k <= tail) return t;
  t.dMax = k - tail;
  std::vector<double> z(k);
  for (size_t j = 0; j < k; ++j) {
    double sum = 0;
    for (size_t i = j * t.batchSize; i < (j + 1) * t.batchSize; ++i) sum += x[i];
    z[j] = sum / double(t.batchSize);
  }
  std::vector<double> statistic(t.dMax + 1);
  double tailMean = 0, tailM2 = 0;
  for (size_t j = k; j-- > 0;) {
    const double count = double(k - j);
    const double delta = z[j] - tailMean;
    tailMean += delta / count;
    tailM2 += delta * (z[j] - tailMean);
    if (j <= t.dMax) statistic[j] = tailM2 / (count * count);
  }
  for (size_t d = 1; d <= t.dMax; ++d)
    if (statistic[d] < statistic[t.dStar]) t.dStar = d;
  return t;
}

// Batch means over x[first, n): b equal batches, the remainder dropped at the front.
void batchMeans(const std::vector<double>& x, size_t first, int batches, double confidence,
                SteadyEstimate& e) {
  const size_t window = x.size() - first;
  const size_t b = std::min(size_t(batches), window / kMinBatchSamples);
  if (b < size_t(kMinBatches)) {
    e.start = first;
    e.samples = window;
    double sum = 0;
    for (size_t i = first; i < x.size(); ++i) sum += x[i];
    e.mean = window > 0 ? sum / double(window) : 0;
    e.reason = fmt::format("only {} samples after truncation at {}; batch means need {} batches "
                           "of {} samples",
                           window, first, kMinBatches, kMinBatchSamples);
    return;
  }
  const size_t length = window / b;
  e.start = first + (window - b * length);
  e.samples = b * length;
  e.batches = int(b);
  std::vector<double> y(b);
  for (size_t i = 0; i < b; ++i) {
    double sum = 0;
    for (size_t s = e.start + i * length; s < e.start + (i + 1) * length; ++s) sum += x[s];
    y[i] = sum / double(length);
  }
  // Shifted by y[0]: exact zero spread for a constant series, no cancellation for a large mean.
  double shiftSum = 0;
  for (double v : y) shiftSum += v - y[0];
  const double shiftMean = shiftSum / double(b);
  double m2 = 0;
  for (double v : y) m2 += (v - y[0] - shiftMean) * (v - y[0] - shiftMean);
  e.mean = y[0] + shiftMean;
  e.batchStdDev = std::sqrt(m2 / double(b - 1));
  e.halfWidth = studentT(confidence, int(b) - 1) * e.batchStdDev / std::sqrt(double(b));
}

}  // namespace

double studentT(double confidence, int dof) {
  if (!(confidence > 0 && confidence < 1) || dof < 1)
    throw InputError(fmt::format("Student t quantile: confidence = {} must lie in (0, 1) and "
                                 "dof = {} be at least 1",
                                 confidence, dof));
  const boost::math::students_t distribution(dof);
  return boost::math::quantile(distribution, 0.5 * (1 + confidence));
}

SteadyEstimate steadyMean(const std::vector<double>& series, const SteadyOptions& options) {
  checkOptions(options);
  SteadyEstimate e;
  const size_t n = series.size();
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(series[i])) {
      e.reason = fmt::format("sample {} is not finite ({})", i, series[i]);
      return e;
    }
  const size_t minSamples = size_t(kMinBatches) * kMinBatchSamples;
  if (n < minSamples) {
    e.samples = n;
    double sum = 0;
    for (double x : series) sum += x;
    e.mean = n > 0 ? sum / double(n) : 0;  // what can be said: the plain mean
    e.reason = fmt::format("only {} samples; at least {} ({} batches of {}) are needed", n,
                           minSamples, kMinBatches, kMinBatchSamples);
    return e;
  }
  const Truncation t = mserTruncation(series, options.mserBatch);
  batchMeans(series, t.dStar * t.batchSize, options.batches, options.confidence, e);
  if (double(t.dStar) > options.maxTruncation * double(t.batchCount)) {
    e.reason = fmt::format("not steady yet: MSER-{} truncates {} of {} batches, beyond "
                           "maxTruncation = {}; the series is still drifting",
                           t.batchSize, t.dStar, t.batchCount, options.maxTruncation);
    return e;
  }
  if (!e.reason.empty()) return e;
  e.steady = true;
  return e;
}

}  // namespace hfdib::stats

#pragma once
// Steady-state mean of a simulation time series with a confidence interval (e.g. the wall shear
// stress of a virtual rheometer, from which the suspension viscosity follows).
//
// Method, in two steps:
//  1. Start-up truncation by MSER-m (White 1997; White, Cobb & Spratt 2000). The series
//     x_0..x_{n-1} is averaged in k = floor(n/m) non-overlapping batches Z_1..Z_k of m samples
//     (the < m trailing samples are left out of this step only). For each candidate truncation d
//     (in batches) the statistic
//         MSER(d) = sum_{j>d} (Z_j - Zbar_{>d})^2 / (k - d)^2
//     is computed for 0 <= d <= k - max(5, k/10) and d* minimises it (the first minimum).
//     MSER(d) is the squared standard error of the truncated mean, so d* balances the bias of
//     the start-up transient against the loss of data; a batch is dropped roughly while its bias
//     exceeds the noise of one batch mean, sigma/sqrt(m). The last max(5, k/10) batches are no
//     candidates: the statistic of a few batches can be small by chance. As in White (1997), a
//     truncation beyond maxTruncation (default half the run) is rejected: the series is still
//     drifting, "not steady yet".
//  2. Batch means on the window [d* m, n): it is cut into b = min(batches, samples/2) equal
//     contiguous batches of L samples (b >= 5 and L >= 2 required); the remainder (< b samples)
//     is dropped at the window's start so the latest data are kept. With the batch means Y_i,
//         mean = Ybar,   s_b^2 = sum (Y_i - Ybar)^2 / (b - 1),
//         halfWidth = t_{(1+c)/2, b-1} s_b / sqrt(b)   (Student t, confidence c).
//     This assumes nearly independent, normal batch means, which holds when L is much longer
//     than the integrated correlation time of the series (Law, batch means).
//
// Limits: a drift much slower than the noise of the batch means is invisible to MSER and is
// reported steady; its CI is then too narrow. Check long runs by eye (or by comparing the means
// of the two halves of the window) before quoting a figure. Batches no longer than a few
// correlation times give too narrow intervals (AR(1) with phi = 0.9, 100 samples: 53 % coverage
// of a nominal 95 %). Series shorter than ~40 MSER batches are often (~10 %) flagged not steady
// by chance.
//
// References: K. P. White, "An effective truncation heuristic for bias reduction in simulation
// output", Simulation 69(6), 323-334 (1997); K. P. White, M. J. Cobb, S. C. Spratt, "A comparison
// of five steady-state truncation heuristics for simulation", Proc. Winter Simulation Conference
// 2000, 755-760; A. M. Law, "Simulation Modeling and Analysis", batch means.
#include <cstddef>
#include <string>
#include <vector>

namespace hfdib::stats {

struct SteadyOptions {
  int batches = 20;            ///< batch means count (>= 5; fewer, not under 5, if few samples)
  int mserBatch = 5;           ///< MSER-m batch size for the truncation rule, in samples
  double maxTruncation = 0.5;  ///< truncating more than this fraction means "not steady yet"
  double confidence = 0.95;    ///< two-sided confidence level of the interval, in (0, 1)
};

struct SteadyEstimate {
  bool steady = false;     ///< truncation <= maxTruncation and enough samples left
  size_t start = 0;        ///< first sample of the window (MSER-m point + the dropped remainder)
  size_t samples = 0;      ///< samples in the window [start, n)
  int batches = 0;         ///< batches used
  double mean = 0;         ///< mean over the window, in the units of the series
  double halfWidth = 0;    ///< confidence-interval half width of the mean (batch means, Student t)
  double batchStdDev = 0;  ///< standard deviation of the batch means
  std::string reason;      ///< why not steady (empty when steady)
};

/// Steady mean of `series` (samples equally spaced in time) with its confidence interval, by
/// MSER-m truncation and batch means (see the file comment). When `steady` is false the fields
/// hold what could be computed (start from MSER, mean over the rest) and `reason` says why.
/// Throws InputError for options outside their ranges (batches < 5, mserBatch < 1,
/// maxTruncation or confidence outside (0, 1)).
SteadyEstimate steadyMean(const std::vector<double>& series, const SteadyOptions& options = {});

/// Two-sided Student t quantile: t_{(1+confidence)/2, dof} (Boost.Math students_t), dof >= 1.
double studentT(double confidence, int dof);

}  // namespace hfdib::stats

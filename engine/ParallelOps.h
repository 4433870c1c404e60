#pragma once
// Small parallel vector kernels over leaf-blocked arrays. Reductions use TBB's deterministic
// reduce with a fixed grain, so sums are bitwise identical for any thread count.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cstddef>
#include <functional>
#include <vector>

#include "engine/Topology.h"

namespace hfdib {

inline constexpr size_t kLeafGrain = 8;  ///< leaves per TBB task

/// Calls body(leaf) for every leaf, in parallel.
template <typename Body>
void forEachLeaf(size_t leafCount, Body&& body) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leafCount, kLeafGrain),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t l = r.begin(); l != r.end(); ++l) body(l);
                    });
}

/// Deterministic parallel sum of f(i) over i in [0, n) (fixed split tree).
template <typename F>
double deterministicSum(size_t n, F&& f) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, n, 4096), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double acc) {
        for (size_t i = r.begin(); i != r.end(); ++i) acc += f(i);
        return acc;
      },
      std::plus<double>());
}

/// Deterministic parallel maximum of f(i) over i in [0, n).
template <typename F>
double parallelMax(size_t n, F&& f) {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, n, 4096), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double acc) {
        for (size_t i = r.begin(); i != r.end(); ++i) acc = std::max(acc, f(i));
        return acc;
      },
      [](double a, double b) { return std::max(a, b); });
}

/// Deterministic dot product; four interleaved partial sums per chunk so the loop pipelines.
inline double dot(const std::vector<double>& a, const std::vector<double>& b) {
  const double* x = a.data();
  const double* y = b.data();
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, a.size(), 4096), 0.0,
      [&](const tbb::blocked_range<size_t>& r, double acc) {
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        size_t i = r.begin();
        for (; i + 4 <= r.end(); i += 4) {
          s0 += x[i] * y[i];
          s1 += x[i + 1] * y[i + 1];
          s2 += x[i + 2] * y[i + 2];
          s3 += x[i + 3] * y[i + 3];
        }
        for (; i < r.end(); ++i) s0 += x[i] * y[i];
        return acc + ((s0 + s1) + (s2 + s3));
      },
      std::plus<double>());
}

/// Calls body(i) for i in [0, n) in parallel chunks.
template <typename Body>
void forEachIndex(size_t n, Body&& body) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
}

}  // namespace hfdib

// Overlap volume, centroid, normal and contact area of two level sets on a local sample grid.
#include "geometry/Overlap.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/Errors.h"
#include "geometry/MassProperties.h"

namespace hfdib {
namespace {

/// World-space bounding box of a body's narrow band.
Aabb worldBounds(const LevelSet& ls, const RigidPose& pose) {
  return mappedBounds(ls.bounds(), [&](const Vec3& p) { return pose.toWorld(p); });
}

/// Partial sums of one slab of samples (weights in samples; scaled by spacing^3 at the end).
struct OverlapSums {
  double volume = 0;
  Vec3 first = Vec3::Zero();     // sum w x
  Vec3 surfaceA = Vec3::Zero();  // sum delta(phi_A) inside(phi_B) n_A
  Vec3 surfaceB = Vec3::Zero();
  double minInside = 1e300;  // min max(phi_A, phi_B)
  Aabb support;              // bounds of the samples with max(phi_A, phi_B) < epsilon
  OverlapSums() {
    support.min = Vec3::Constant(1e300);
    support.max = Vec3::Constant(-1e300);
  }
  void add(const OverlapSums& o) {
    volume += o.volume;
    first += o.first;
    surfaceA += o.surfaceA;
    surfaceB += o.surfaceB;
    minInside = std::min(minInside, o.minInside);
    support.min = support.min.cwiseMin(o.support.min);
    support.max = support.max.cwiseMax(o.support.max);
  }
};

/// One pass over the sample grid lo + spacing * (i, j, k) covering [lo, hi]: the kernel per sample
/// is w = inside(phi_A) inside(phi_B) for the volume and delta(phi_A) inside(phi_B) n_A (and the
/// same for B) for the vector areas. Slabs in parallel, summed in slab order.
OverlapSums samplePass(const LevelSet& a, const RigidPose& poseA, const LevelSet& b,
                       const RigidPose& poseB, const Vec3& lo, const Vec3& hi, double spacing,
                       double epsilon) {
  Eigen::Vector3i count;
  for (int d = 0; d < 3; ++d) count[d] = int(std::ceil((hi[d] - lo[d]) / spacing)) + 1;
  if (double(count[0]) * count[1] * count[2] > double(1 << 27))
    throw InputError(fmt::format("overlap: sample spacing {} m needs {}x{}x{} samples (max 2^27)",
                                 spacing, count[0], count[1], count[2]));
  std::vector<OverlapSums> slabs(count[0]);
  tbb::parallel_for(0, count[0], [&](int i) {
    LevelSetSampler sampleA(a), sampleB(b);
    OverlapSums sums;
    for (int j = 0; j < count[1]; ++j) {
      for (int k = 0; k < count[2]; ++k) {
        const Vec3 x = lo + spacing * Vec3(i, j, k);
        const Vec3 pa = poseA.toBody(x);
        const double phiA = sampleA.distance(pa);
        if (phiA >= epsilon) continue;
        const Vec3 pb = poseB.toBody(x);
        const double phiB = sampleB.distance(pb);
        if (phiB >= epsilon) continue;
        const double inside = std::max(phiA, phiB);
        sums.minInside = std::min(sums.minInside, inside);
        sums.support.min = sums.support.min.cwiseMin(x);
        sums.support.max = sums.support.max.cwiseMax(x);
        // Product of the two inside fractions: smooth (max(phi_A, phi_B) has a kink on the
        // bisector of the lens, which biases the midpoint rule when it is grid-aligned), and as
        // exact at the rim, where the product's error g_A(s) g_B(t) integrates to (int g)^2 = 0.
        const double w = insideFraction(phiA, epsilon) * insideFraction(phiB, epsilon);
        sums.volume += w;
        sums.first += w * x;
        const double deltaA = smearedDelta(phiA, epsilon), deltaB = smearedDelta(phiB, epsilon);
        if (deltaA != 0)
          sums.surfaceA += deltaA * insideFraction(phiB, epsilon) *
                           (poseA.rotation * sampleA.gradient(pa)).normalized();
        if (deltaB != 0)
          sums.surfaceB += deltaB * insideFraction(phiA, epsilon) *
                           (poseB.rotation * sampleB.gradient(pb)).normalized();
      }
    }
    slabs[i] = sums;
  });
  OverlapSums total;
  for (const OverlapSums& s : slabs) total.add(s);
  return total;
}

}  // namespace

OverlapResult computeOverlap(const LevelSet& a, const RigidPose& poseA, const LevelSet& b,
                             const RigidPose& poseB, const OverlapOptions& options) {
  const double coarse = options.sampleSpacing_m > 0 ? options.sampleSpacing_m
                                                    : 0.5 * std::min(a.voxelSize(), b.voxelSize());
  const double widthSamples = options.smearingWidthSamples;
  const double band = std::min(a.halfWidth(), b.halfWidth());
  if (!(widthSamples >= 1) || widthSamples * coarse > band)
    throw InputError(
        fmt::format("overlap: smearing width {} samples of {} m must be >= 1 sample "
                    "and within both narrow bands ({} m)",
                    widthSamples, coarse, band));
  const Aabb boxA = worldBounds(a, poseA), boxB = worldBounds(b, poseB);
  Vec3 lo = boxA.min.cwiseMax(boxB.min), hi = boxA.max.cwiseMin(boxB.max);
  OverlapResult result;
  if ((hi.array() < lo.array()).any()) return result;
  // Refine until the kernel half width is at most a quarter of the overlap depth (the smeared
  // integral is exact only while the intersection's level sets exist across the kernel), on the
  // shrinking box where max(phi_A, phi_B) < epsilon.
  double spacing = coarse;
  OverlapSums sums;
  constexpr int kMaxPasses = 10;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    const double epsilon = widthSamples * spacing;
    sums = samplePass(a, poseA, b, poseB, lo, hi, spacing, epsilon);
    if (sums.support.empty()) return result;
    const double depth = -2.0 * sums.minInside;
    const double wanted = depth > 0 ? std::min(coarse, depth / (4 * widthSamples)) : 0.25 * spacing;
    if (wanted >= 0.999 * spacing || pass == kMaxPasses - 1) break;
    // At most a factor 3 per pass, so the support box shrinks with the kernel before the grid
    // gets fine (a shallow contact then costs a few 1e5 samples, not 1e8).
    lo = sums.support.min - Vec3::Constant(spacing);
    hi = sums.support.max + Vec3::Constant(spacing);
    spacing = std::max({wanted, spacing / 3, 1e-6 * coarse});
  }
  if (sums.volume <= 0 || sums.minInside >= 0) return result;
  const double cell = spacing * spacing * spacing;
  result.volume_m3 = sums.volume * cell;
  result.centroid_m = sums.first / sums.volume;
  const Vec3 between = sums.surfaceA - sums.surfaceB;
  result.normal = between.norm() > 0 ? Vec3(between.normalized()) : Vec3::Zero();
  result.contactArea_m2 = 0.5 * (sums.surfaceA.norm() + sums.surfaceB.norm()) * cell;
  result.depth_m = -2.0 * sums.minInside;
  return result;
}

}  // namespace hfdib

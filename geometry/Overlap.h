#pragma once
// Overlap of two bodies given as level sets with poses: volume, centroid, normal, contact area.
#include "geometry/LevelSet.h"

namespace hfdib {

struct OverlapResult {
  double volume_m3 = 0;
  Vec3 centroid_m = Vec3::Zero();  // world frame
  /// Unit contact normal pointing from A to B: normalize(S_A - S_B), S_A = integral of n_A over
  /// the part of A's surface inside B (and S_B likewise).
  Vec3 normal = Vec3::Zero();
  /// Contact area (|S_A| + |S_B|) / 2: the area of the overlap projected on the contact plane
  /// (exact for a lens or a cap: a surface patch and the disk it spans have equal vector areas).
  double contactArea_m2 = 0;
  /// Penetration depth estimate -2 min(max(phi_A, phi_B)) over the samples (exact for sphere-sphere
  /// and sphere-plane up to the sample spacing), m.
  double depth_m = 0;
  bool overlapping() const { return volume_m3 > 0; }
};

struct OverlapOptions {
  /// Spacing of the first (coarsest) sample grid, m; 0 = half the finer voxel size of the two level
  /// sets. Refined automatically for shallow overlaps.
  double sampleSpacing_m = 0;
  /// Half width of the smeared Heaviside, in samples (3: a grid-aligned face is integrated to
  /// ~1e-3 of a sample; 2 gives ~1e-2).
  double smearingWidthSamples = 3;
};

/// Samples both level sets on a local grid covering the intersection of their world-space
/// bounding boxes and integrates the product of the two moment-corrected smeared Heavisides. The
/// grid is refined (by up to 3x per pass, up to 9 times, on the shrinking support of the kernel)
/// until the smearing width is at most a quarter of the overlap depth, so shallow contacts keep
/// their accuracy; an overlap shallower than ~1e-6 of the spacing is missed. Deterministic
/// (fixed-order reduction). Throws InputError on a spacing that would need more than 2^27 samples
/// or a smearing width beyond either band.
OverlapResult computeOverlap(const LevelSet& a, const RigidPose& poseA, const LevelSet& b,
                             const RigidPose& poseB, const OverlapOptions& options = {});

}  // namespace hfdib

#pragma once
// Volume, centre of mass and inertia of a uniform body from its level set, with a moment-corrected
// smeared Heaviside (sub-voxel accurate; see docs/GEOMETRY.md).
#include "geometry/LevelSet.h"

namespace hfdib {

/// Mass properties per unit density (multiply inertia by density for kg m^2).
struct MassProperties {
  double volume_m3 = 0;
  /// Centre of mass in the level set's frame, m.
  Vec3 centroid_m = Vec3::Zero();
  /// Inertia tensor about the centroid, per unit density: integral of (|r|^2 I - r r^T) dV, m^5.
  Mat3 inertia_m5 = Mat3::Zero();
  /// Principal moments (ascending), m^5, and the axes as the columns of a rotation (det = +1).
  Vec3 principalMoments_m5 = Vec3::Zero();
  Mat3 principalAxes = Mat3::Identity();
};

/// Options of the level-set integration.
struct MassIntegrationOptions {
  /// Half width epsilon of the smeared Heaviside, in voxels; needs the narrow band to be at least
  /// this wide. 2 voxels resolve the kernel well enough for errors far below 1e-3.
  double smearingWidthVoxels = 2.0;
};

/// Smeared Heaviside with zero second moment of its derivative (kernel on s = phi/epsilon in
/// [-1, 1]): delta(s) = 105/64 (1 - s^2)^2 (1 - 3 s^2), so that int delta = 1, int s^2 delta = 0
/// and H is C^2. Returns the inside fraction 1 - H(phi/epsilon) in [-0.06, 1.06].
double insideFraction(double phi_m, double epsilon_m);
/// The matching smeared delta, d/dphi H(phi/epsilon) = delta(phi/epsilon) / epsilon, 1/m.
double smearedDelta(double phi_m, double epsilon_m);

/// Integrates over the level set: sum over voxels of f(x) * insideFraction(phi) * h^3, interior
/// tiles in closed form. For a smooth body whose signed distance is sampled exactly, the
/// continuous volume integral is exact (Steiner: the area of the level set {phi = s} is
/// quadratic in s, and the odd kernel moments vanish); what remains is quadrature error.
/// Deterministic (fixed-order reduction). Throws InputError if the band is narrower than the
/// smearing width.
MassProperties computeMassProperties(const LevelSet& levelSet,
                                     const MassIntegrationOptions& options = {});

/// Principal moments (ascending) and axes (columns, right-handed) of a symmetric inertia tensor.
void principalFrame(const Mat3& inertia, Vec3& moments, Mat3& axes);

/// How far mass properties are from a body frame: the centroid's distance from the origin per
/// size (cube root of the volume) and the largest off-diagonal inertia per trace. Grid noise of
/// the integration is ~1e-6 for the analytic shapes and ~1e-4 for resampled meshes and VDB grids;
/// a frame rotated by 1 degree gives ~1e-2 for a rod.
struct BodyFrameError {
  double centroid = 0, offDiagonal = 0;
  /// Within kBodyFrameTolerance on both: the rigid-body update may take x, y, z as the
  /// principal axes.
  bool acceptable() const;
};
inline constexpr double kBodyFrameTolerance = 1e-3;
BodyFrameError bodyFrameError(const MassProperties& mass);

}  // namespace hfdib

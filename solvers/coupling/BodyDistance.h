#pragma once
// The signed distance of an immersed body, as the indicator reads it (internal to
// solvers/coupling: ImmersedBoundary.cc and SharedFaces.cc).
#include <algorithm>

#include "geometry/DenseDistance.h"
#include "geometry/LevelSet.h"
#include "solvers/coupling/ImmersedBoundary.h"

namespace hfdib::coupling {

/// The body's signed distance (body frame): closed form for an exact sphere, else from its
/// dense mirror when it has one, else from the tree.
struct BodyDistance {
  const LevelSetSampler* tree;
  const DenseDistance* dense;
  double sphereRadius = 0;  ///< > 0: |p| - r
  double distance(const Vec3& p) const {
    if (sphereRadius > 0) return p.norm() - sphereRadius;
    return dense ? dense->distance(p) : tree->distance(p);
  }
  double distanceAndGradient(const Vec3& p, Vec3* g) const {
    if (sphereRadius > 0) {
      const double r = p.norm();
      *g = r > 0 ? Vec3(p / r) : Vec3::UnitX();
      return r - sphereRadius;
    }
    return dense ? dense->distanceAndGradient(p, g) : tree->distanceAndGradient(p, g);
  }
  /// kappa_1 + kappa_2 = Laplacian of the signed distance (2/R on a sphere), central
  /// differences over one level-set voxel (a sphere: 2 / |p|, exact).
  double curvatureSum(const Vec3& p, double delta) const {
    if (sphereRadius > 0) return 2 / std::max(p.norm(), 1e-3 * sphereRadius);
    double sum = -6 * distance(p);
    for (int a = 0; a < 3; ++a)
      sum += distance(p + delta * Vec3::Unit(a)) + distance(p - delta * Vec3::Unit(a));
    return sum / (delta * delta);
  }
};

}  // namespace hfdib::coupling

#pragma once
// Signed-distance kernels of the analytic shapes (pure functions, m in, m out, negative inside).
#include "geometry/LevelSet.h"

namespace hfdib::sdf {

/// |p| - r.
double sphere(const Vec3& p, double radius);
/// Exact distance to an ellipsoid by Eberly's robust bisection ("Distance from a Point to an
/// Ellipse, an Ellipsoid, or a Hyperellipsoid", Geometric Tools, 2013).
double ellipsoid(const Vec3& p, const Vec3& semiAxes);
/// Capsule along z: |(x, y, max(|z| - L/2, 0))| - r.
double spherocylinder(const Vec3& p, double radius, double cylinderLength);
/// Cylinder along z (radius R, half thickness H) with rim radius e: with
/// q = (rho - (R - e), |z| - (H - e)): min(max(q), 0) + |max(q, 0)| - e (exact; Quilez, "distance
/// functions", rounded cylinder).
double roundedCylinder(const Vec3& p, double radius, double thickness, double edgeRadius);
/// Rounded box: q = |p| - (b - e): |max(q, 0)| + min(max_i q_i, 0) - e (exact).
double roundedBox(const Vec3& p, const Vec3& halfExtents, double edgeRadius);
/// Radial distance to a superquadric: |p| (1 - F(p)^(-e1/2)), F the inside-outside function
/// (F(lambda p) = lambda^(2/e1) F(p), so p F^(-e1/2) lies on the surface). Not a true distance.
double superquadricRadial(const Vec3& p, const Vec3& semiAxes, double e1, double e2);

}  // namespace hfdib::sdf

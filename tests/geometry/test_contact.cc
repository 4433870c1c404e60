// Validation: surface sampling ("virtual mesh") and level-set overlap queries against closed forms
// (sphere areas, sphere-sphere lens, sphere-plane cap), with convergence.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <numbers>

#include "geometry/MassProperties.h"
#include "geometry/Overlap.h"
#include "geometry/Shapes.h"
#include "geometry/SurfaceSampling.h"
#include "tests/geometry/ClosedForms.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

constexpr double kPi = std::numbers::pi;

/// Lens of two spheres R1, R2 at centre distance d (MathWorld, "Sphere-Sphere Intersection"):
/// V = pi (R1 + R2 - d)^2 (d^2 + 2 d (R1 + R2) - 3 (R1 - R2)^2) / (12 d);
/// circle radius a = sqrt(4 d^2 R1^2 - (d^2 - R2^2 + R1^2)^2) / (2 d).
double lensVolume(double r1, double r2, double d) {
  return kPi * std::pow(r1 + r2 - d, 2) * (d * d + 2 * d * (r1 + r2) - 3 * std::pow(r1 - r2, 2)) /
         (12 * d);
}
double lensCircleRadius(double r1, double r2, double d) {
  return std::sqrt(4 * d * d * r1 * r1 - std::pow(d * d - r2 * r2 + r1 * r1, 2)) / (2 * d);
}
/// Spherical cap of height t on a sphere R: V = pi t^2 (3R - t) / 3, base radius^2 = 2 R t - t^2,
/// centroid at 3 (2R - t)^2 / (4 (3R - t)) from the sphere's centre (standard results).
double capVolume(double r, double t) { return kPi * t * t * (3 * r - t) / 3; }
double capCentroidFromCentre(double r, double t) {
  return 3 * std::pow(2 * r - t, 2) / (4 * (3 * r - t));
}

double relative(double value, double reference) { return std::abs(value / reference - 1); }

TEST(GeometrySurfaceSampling, SphereAreaNormalsAndDivergence) {
  // Area and (1/3) sum w x.n = V within 1 % (the issue's contact tolerance); the spacing is chosen
  // unlike the voxel size (0.8 h and 2.5 h) to show it is independent of it.
  const double r = 0.5e-3;
  const LevelSet ls = buildLevelSet(SphereShape{r}, {16, 3});
  for (double spacingVoxels : {0.8, 2.5}) {
    const double spacing = spacingVoxels * ls.voxelSize();
    const auto start = std::chrono::steady_clock::now();
    const auto points = sampleSurface(ls, spacing);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double area = 0, divergence = 0, radialError = 0, normalError = 0;
    Vec3 vectorArea = Vec3::Zero();
    for (const SurfacePoint& p : points) {
      area += p.area_m2;
      vectorArea += p.area_m2 * p.normal;
      divergence += p.area_m2 * p.position_m.dot(p.normal) / 3;
      radialError = std::max(radialError, std::abs(p.position_m.norm() - r));
      normalError = std::max(normalError, (p.normal - p.position_m.normalized()).norm());
    }
    const double exactArea = 4 * kPi * r * r, exactVolume = 4.0 / 3.0 * kPi * r * r * r;
    const double areaError = relative(area, exactArea),
                 volumeError = relative(divergence, exactVolume);
    const std::string name = fmt::format("geometry_surface_sphere_spacing{}h", spacingVoxels);
    fmt::print(
        "{}: {} points, area error {:.2e}, divergence volume error {:.2e}, max |r - R| / h "
        "{:.2e}, max normal error {:.2e}, {:.3f} s\n",
        name, points.size(), areaError, volumeError, radialError / ls.voxelSize(), normalError,
        seconds);
    test::recordValidation(name, "area_rel_error", areaError, 0, 1e-2, "-", areaError <= 1e-2);
    test::recordValidation(name, "divergence_volume_rel_error", volumeError, 0, 1e-2, "-",
                           volumeError <= 1e-2);
    EXPECT_LE(areaError, 1e-2);
    EXPECT_LE(volumeError, 1e-2);
    // Closed surface: the vector area vanishes (limited by the weight errors, << 1 %).
    EXPECT_LE(vectorArea.norm() / exactArea, 1e-3);
    // Points on the surface to 1 % of a voxel; normals radial to 1e-2 rad.
    EXPECT_LE(radialError, 1e-2 * ls.voxelSize());
    EXPECT_LE(normalError, 1e-2);
    // One point per spacing^2 of area, up to the partly covered cubes (between 1x and 3x).
    const double expected = exactArea / (spacing * spacing);
    EXPECT_GE(double(points.size()), expected);
    EXPECT_LE(double(points.size()), 3 * expected);
  }
}

TEST(GeometrySurfaceSampling, RoundedBoxArea) {
  // Steiner: area of a box core a x b x c dilated by e: 2(ab + bc + ca) + 2 pi (a + b + c) e + 4 pi
  // e^2.
  const Vec3 half(1.0e-3, 0.7e-3, 0.5e-3);
  const double e = 0.2e-3;
  const Vec3 core = 2 * (half - Vec3::Constant(e));
  const double exact = 2 * (core.x() * core.y() + core.y() * core.z() + core.z() * core.x()) +
                       2 * kPi * core.sum() * e + 4 * kPi * e * e;
  const LevelSet ls = buildLevelSet(RoundedBoxShape{half, e}, {16, 3});
  double area = 0;
  for (const SurfacePoint& p : sampleSurface(ls, 0.05e-3)) area += p.area_m2;
  const double error = relative(area, exact);
  fmt::print("rounded box area error {:.2e}\n", error);
  test::recordValidation("geometry_surface_rounded_box", "area_rel_error", error, 0, 1e-2, "-",
                         error <= 1e-2);
  EXPECT_LE(error, 1e-2);
}

struct OverlapErrors {
  double volume, centroid, normal, area, depth;
  double seconds = 0;  // the overlap query alone
};

/// Two spheres along x at centre distance d (sphere A at the origin), optionally the whole scene
/// rotated; errors relative to the closed form (centroid and depth relative to the overlap depth).
OverlapErrors sphereSphere(double r1, double r2, double overlapDepth, double voxelsAcross,
                           const Mat3& rotation = Mat3::Identity()) {
  const double d = r1 + r2 - overlapDepth;
  const LevelSet a = buildLevelSet(SphereShape{r1}, {voxelsAcross, 3});
  const LevelSet b = buildLevelSet(SphereShape{r2}, {voxelsAcross * r2 / r1, 3});
  RigidPose poseA, poseB;
  poseA.rotation = poseB.rotation = rotation;
  poseB.position_m = rotation * Vec3(d, 0, 0);
  const auto start = std::chrono::steady_clock::now();
  const OverlapResult o = computeOverlap(a, poseA, b, poseB);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Lens centroid: the two caps' centroids weighted by their volumes. Cap heights
  // t1 = (r2^2 - (d - r1)^2) / (2 d), t2 = overlapDepth - t1.
  const double t1 = (r2 * r2 - (d - r1) * (d - r1)) / (2 * d), t2 = overlapDepth - t1;
  const double v1 = capVolume(r1, t1), v2 = capVolume(r2, t2);
  const double x =
      (v1 * capCentroidFromCentre(r1, t1) + v2 * (d - capCentroidFromCentre(r2, t2))) / (v1 + v2);
  const Vec3 centroid = rotation * Vec3(x, 0, 0), normal = rotation * Vec3(1, 0, 0);
  const double circle = lensCircleRadius(r1, r2, d);
  return {relative(o.volume_m3, lensVolume(r1, r2, d)),
          (o.centroid_m - centroid).norm() / overlapDepth,
          (o.normal - normal).norm(),
          relative(o.contactArea_m2, kPi * circle * circle),
          std::abs(o.depth_m - overlapDepth) / overlapDepth,
          seconds};
}

/// Centroid tolerance relative to the depth: 1 % of the depth, but not below 0.003 voxel (h), the
/// scale of the triquadratic reconstruction error of the level sets, which dominates for contacts
/// shallower than ~0.3 h (0.02 R at 16 voxels across: 1.9 % of the depth).
double centroidToleranceOverDepth(double depth, double voxelSize) {
  return std::max(0.01 * depth, 0.003 * voxelSize) / depth;
}

void record(const std::string& name, const OverlapErrors& e, double tolerance,
            double centroidTolerance) {
  fmt::print(
      "{}: volume {:.2e}, centroid {:.2e}, normal {:.2e}, contact area {:.2e}, depth {:.2e}, "
      "{:.3f} s\n",
      name, e.volume, e.centroid, e.normal, e.area, e.depth, e.seconds);
  test::recordValidation(name, "volume_rel_error", e.volume, 0, tolerance, "-",
                         e.volume <= tolerance);
  test::recordValidation(name, "contact_area_rel_error", e.area, 0, tolerance, "-",
                         e.area <= tolerance);
  test::recordValidation(name, "centroid_error_over_depth", e.centroid, 0, centroidTolerance, "-",
                         e.centroid <= centroidTolerance);
  test::printTiming(name, "query_seconds", e.seconds, 0, 0, "s", true);
}

// Records one overlap case and asserts the common bounds: volume and area within 1 % (issue 3),
// centroid within the depth-dependent tolerance, normal exact to 1e-3 (symmetric cases).
void checkOverlap(const std::string& name, const OverlapErrors& e, double depth, double r,
                  double depthFraction) {
  const double centroidTolerance = centroidToleranceOverDepth(depth, r / 8);
  record(name, e, 1e-2, centroidTolerance);
  EXPECT_LE(e.volume, 1e-2) << depthFraction;
  EXPECT_LE(e.area, 1e-2) << depthFraction;
  EXPECT_LE(e.centroid, centroidTolerance) << depthFraction;
  EXPECT_LE(e.normal, 1e-3) << depthFraction;
}

TEST(GeometryOverlap, SphereSphereLensAtDefaultResolution) {
  // Default resolution: 16 voxels across, samples at half a voxel. Issue 3: <= 1 % at the default
  // resolution. Depths 2-40 % of R (shallow contacts are resolved by the automatic refinement of
  // the sample grid to a quarter of the depth).
  const double r = 0.5e-3;
  const Mat3 tilted = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  for (double depthFraction : {0.02, 0.1, 0.2, 0.4}) {
    const OverlapErrors e = sphereSphere(r, r, depthFraction * r, 16, tilted);
    checkOverlap(fmt::format("geometry_overlap_lens_depth{}R", depthFraction), e,
                 depthFraction * r, r, depthFraction);
    EXPECT_LE(e.depth, 0.1) << depthFraction;  // min over samples: sampled to ~1/4 sample
  }
  const OverlapErrors unequal = sphereSphere(r, 0.6 * r, 0.2 * r, 16);
  record("geometry_overlap_lens_unequal", unequal, 1e-2, 1e-2);
  EXPECT_LE(unequal.volume, 1e-2);
  EXPECT_LE(unequal.area, 1e-2);
  EXPECT_LE(unequal.centroid, 1e-2);
}

TEST(GeometryOverlap, SphereSphereConvergence) {
  const double r = 0.5e-3;
  std::vector<double> errors;
  const std::vector<double> resolutions{8, 16, 32};
  for (double n : resolutions) {
    const OverlapErrors e = sphereSphere(r, r, 0.2 * r, n);
    record(fmt::format("geometry_overlap_lens_convergence_n{}", n), e, 1, 1);
    errors.push_back(e.volume);
  }
  const double order = test::observedOrder(errors[0], errors[2], 8, 32);
  fmt::print("lens volume order over 8/16/32 voxels: {:.2f}\n", order);
  test::recordValidation("geometry_overlap_lens_convergence", "volume_order_n8_n32", order, 2, 1.8,
                         "-", order >= 1.8);
  EXPECT_LT(errors[2], errors[0]);  // converges
}

OverlapErrors spherePlane(double r, double depth, double voxelsAcross) {
  // The plane: the top face z = 0.5 mm of a 4 x 4 x 1 mm box (far from its edges).
  const double halfThickness = 0.5e-3;
  const LevelSet wall =
      buildLevelSet(RoundedBoxShape{Vec3(2e-3, 2e-3, halfThickness), 0.0}, {voxelsAcross, 3});
  const LevelSet ball = buildLevelSet(SphereShape{r}, {voxelsAcross, 3});
  RigidPose poseWall, poseBall;
  poseBall.position_m = Vec3(0.1e-3, -0.2e-3, halfThickness + r - depth);
  const auto start = std::chrono::steady_clock::now();
  const OverlapResult o = computeOverlap(ball, poseBall, wall, poseWall);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Vec3 centroid = poseBall.position_m - Vec3(0, 0, capCentroidFromCentre(r, depth));
  return {relative(o.volume_m3, capVolume(r, depth)),
          (o.centroid_m - centroid).norm() / depth,
          (o.normal - Vec3(0, 0, -1)).norm(),
          relative(o.contactArea_m2, kPi * (2 * r * depth - depth * depth)),
          std::abs(o.depth_m - depth) / depth,
          seconds};
}

TEST(GeometryOverlap, SpherePlaneCap) {
  const double r = 0.5e-3;
  for (double depthFraction : {0.02, 0.1, 0.2, 0.4}) {
    const OverlapErrors e = spherePlane(r, depthFraction * r, 16);
    checkOverlap(fmt::format("geometry_overlap_sphere_plane_depth{}R", depthFraction), e,
                 depthFraction * r, r, depthFraction);
  }
  std::vector<double> errors;
  for (double n : {8.0, 16.0, 32.0}) errors.push_back(spherePlane(r, 0.2 * r, n).volume);
  const double order = test::observedOrder(errors[0], errors[2], 8, 32);
  fmt::print("sphere-plane volume errors {:.2e} {:.2e} {:.2e}, order {:.2f}\n", errors[0],
             errors[1], errors[2], order);
  test::recordValidation("geometry_overlap_sphere_plane_convergence", "volume_order_n8_n32", order,
                         2, 1.8, "-", order >= 1.8);
  EXPECT_LT(errors[2], errors[0]);
}

TEST(GeometryOverlap, SameResultOnOneAndTwoThreads) {
  // Deterministic reductions (STYLE.md): slab sums are added in slab order.
  const LevelSet a = buildLevelSet(SphereShape{0.5e-3}, {16, 3});
  RigidPose poseB;
  poseB.position_m = Vec3(0.9e-3, 0.05e-3, 0.02e-3);
  const OverlapResult many = computeOverlap(a, RigidPose{}, a, poseB);
  const MassProperties massMany = computeMassProperties(a);
  OverlapResult one;
  MassProperties massOne;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = computeOverlap(a, RigidPose{}, a, poseB);
    massOne = computeMassProperties(a);
  }
  EXPECT_EQ(one.volume_m3, many.volume_m3);
  EXPECT_EQ(one.centroid_m, many.centroid_m);
  EXPECT_EQ(one.contactArea_m2, many.contactArea_m2);
  EXPECT_EQ(massOne.volume_m3, massMany.volume_m3);
  EXPECT_EQ(massOne.inertia_m5, massMany.inertia_m5);
}

TEST(GeometryOverlap, SeparatedBodiesDoNotOverlap) {
  const LevelSet a = buildLevelSet(SphereShape{0.5e-3}, {16, 3});
  RigidPose far;
  far.position_m = Vec3(1.2e-3, 0, 0);
  EXPECT_FALSE(computeOverlap(a, RigidPose{}, a, far).overlapping());
}

}  // namespace
}  // namespace hfdib

// Unit tests of the analytic shapes: distance kernels, level-set construction, I/O, errors.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include "engine/Errors.h"
#include "geometry/MassProperties.h"
#include "geometry/ShapeDistance.h"
#include "geometry/Shapes.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

TEST(GeometryShapes, EllipsoidDistanceAlongNormals) {
  // A point at signed offset t along the outward normal of a surface point x_s is at distance t
  // exactly, as long as |t| is below the smallest radius of curvature (c^2/a = 0.25 here).
  const Vec3 axes(2.0, 1.5, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), offset(-0.2, 0.5);
  for (int n = 0; n < 200; ++n) {
    const double theta = angle(rng), phi = 0.5 * angle(rng);
    const Vec3 xs(axes.x() * std::sin(phi) * std::cos(theta),
                  axes.y() * std::sin(phi) * std::sin(theta), axes.z() * std::cos(phi));
    const Vec3 normal = xs.cwiseQuotient(axes.cwiseProduct(axes)).normalized();
    const double t = offset(rng);
    EXPECT_NEAR(sdf::ellipsoid(xs + t * normal, axes), t, 1e-9) << n;
  }
  EXPECT_NEAR(sdf::ellipsoid(Vec3(4, 0, 0), axes), 2.0, 1e-12);
  EXPECT_NEAR(sdf::ellipsoid(Vec3::Zero(), axes), -1.0, 1e-12);
  // From (0, 0.5, 0) the nearest surface point is (0, 0.9, 0.745): minimise (y - 0.5)^2 + z^2 on
  // y^2/2.25 + z^2 = 1, giving y = 0.9 and d^2 = 0.8.
  EXPECT_NEAR(sdf::ellipsoid(Vec3(0, 0.5, 0), axes), -std::sqrt(0.8), 1e-9);
}

TEST(GeometryShapes, ExactDistancesOfRoundedShapes) {
  // Capsule r = 1, L = 2: on the axis beyond the cap, and beside the cylinder.
  EXPECT_NEAR(sdf::spherocylinder(Vec3(0, 0, 3), 1, 2), 1.0, 1e-12);
  EXPECT_NEAR(sdf::spherocylinder(Vec3(3, 0, 0.5), 1, 2), 2.0, 1e-12);
  // Platelet R = 1, thickness 0.2, rim radius 0.1: above the face, and out from the rim.
  EXPECT_NEAR(sdf::roundedCylinder(Vec3(0, 0, 0.5), 1, 0.2, 0.1), 0.4, 1e-12);
  EXPECT_NEAR(sdf::roundedCylinder(Vec3(1.5, 0, 0), 1, 0.2, 0.1), 0.5, 1e-12);
  EXPECT_NEAR(sdf::roundedCylinder(Vec3(0, 0, 0), 1, 0.2, 0.1), -0.1, 1e-12);
  // Rounded box: beyond a corner the distance is to the corner sphere.
  const Vec3 half(1, 1, 1);
  EXPECT_NEAR(sdf::roundedBox(Vec3(2, 2, 2), half, 0.2), std::sqrt(3.0) * 1.2 - 0.2, 1e-12);
  EXPECT_NEAR(sdf::roundedBox(Vec3(0, 0, 0.5), half, 0.2), -0.5, 1e-12);
  // Superquadric with e1 = e2 = 1 is the ellipsoid; its radial distance vanishes on the surface.
  EXPECT_NEAR(sdf::superquadricRadial(Vec3(2, 0, 0), Vec3(2, 1, 1), 1, 1), 0.0, 1e-12);
  EXPECT_NEAR(sdf::superquadricRadial(Vec3(4, 0, 0), Vec3(2, 1, 1), 0.3, 0.3), 2.0, 1e-12);
}

TEST(GeometryShapes, VoxelSizeAndBandFollowTheResolution) {
  const LevelSet ls = buildLevelSet(EllipsoidShape{Vec3(2e-3, 1e-3, 0.5e-3)}, {16, 3});
  EXPECT_NEAR(ls.voxelSize(), 1e-3 / 16, 1e-12);
  EXPECT_NEAR(ls.halfWidth(), 3 * 1e-3 / 16, 1e-9);
  const Aabb box = ls.bounds();
  // Active voxels reach the band: up to 3 voxels beyond the surface (+- one voxel of sampling).
  EXPECT_NEAR(box.max.x(), 2e-3 + 3 * ls.voxelSize(), 1.01 * ls.voxelSize());
  EXPECT_NEAR(box.min.z(), -0.5e-3 - 3 * ls.voxelSize(), 1.01 * ls.voxelSize());
  LevelSetSampler sampler(ls);
  EXPECT_LT(sampler.distance(Vec3::Zero()), 0.0);                   // inside: -background
  EXPECT_NEAR(sampler.distance(Vec3(2.1e-3, 0, 0)), 0.1e-3, 1e-6);  // exact samples, 1 % of h
  EXPECT_NEAR(sampler.gradient(Vec3(2.05e-3, 0, 0)).x(), 1.0, 1e-2);
}

TEST(GeometryShapes, BadSizesAreInputErrors) {
  EXPECT_THROW(buildLevelSet(SphereShape{-1.0}), InputError);
  EXPECT_THROW(buildLevelSet(SphereShape{1e-3}, {2, 3}), InputError);
  EXPECT_THROW(buildLevelSet(SphereShape{1e-3}, {16, 1}), InputError);
  EXPECT_THROW(buildLevelSet(RoundedBoxShape{Vec3(1, 1, 1), 2.0}), InputError);
  EXPECT_THROW(buildLevelSet(RoundedCylinderShape{1, 0.2, 0.3}), InputError);
  EXPECT_THROW(buildLevelSet(SuperquadricShape{Vec3(1, 1, 1), 0.01, 1}), InputError);
  EXPECT_THROW(buildLevelSet(SpherocylinderShape::fromAspectRatio(1e-3, 0.5)), InputError);
  try {
    buildLevelSet(SphereShape{0.0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
}

TEST(GeometryShapes, ColloidSizedParticles) {
  // A 2 um sphere at 16 voxels (h = 0.125 um): OpenVDB rejects transforms with a scale
  // determinant under 3e-15 (~14 um voxels in metres), so grids are kept in micrometres. The
  // volume must be as accurate as for a millimetre particle (the method is scale-free: 0.5 %).
  const double r = 1e-6;
  const LevelSet ls = buildLevelSet(SphereShape{r}, {16, 3});
  EXPECT_NEAR(ls.voxelSize(), 2 * r / 16, 1e-18);
  const double exact = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(computeMassProperties(ls).volume_m3 / exact, 1, 5e-3);
  LevelSetSampler sampler(ls);
  EXPECT_NEAR(sampler.distance(Vec3(1.2e-6, 0, 0)), 0.2e-6, 1e-9);  // inside the 3h band
  const auto ellipsoid = buildLevelSet(EllipsoidShape{Vec3(3e-6, 2e-6, 1e-6)}, {16, 3});
  EXPECT_NEAR(computeMassProperties(ellipsoid).volume_m3 / (4.0 / 3.0 * M_PI * 6e-18), 1, 5e-3);
}

TEST(GeometryShapes, AspectRatioFactories) {
  const auto rod = SpherocylinderShape::fromAspectRatio(1e-3, 4);
  EXPECT_DOUBLE_EQ(rod.radius_m, 0.5e-3);
  EXPECT_DOUBLE_EQ(rod.cylinderLength_m + 2 * rod.radius_m, 4e-3);
  const auto glitter = RoundedCylinderShape::platelet(1e-3, 0.1);
  EXPECT_DOUBLE_EQ(glitter.thickness_m, 1e-4);
  EXPECT_DOUBLE_EQ(glitter.edgeRadius_m, 0.5e-4);
  EXPECT_DOUBLE_EQ(smallestDimension(glitter), 1e-4);
}

TEST(GeometryShapes, VdbRoundTripAndSharedInstances) {
  const LevelSet ls = buildLevelSet(SphereShape{1e-3}, {16, 3});
  const LevelSet instance = ls;  // instancing: same grid
  EXPECT_EQ(&instance.impl(), &ls.impl());
  const std::string path = test::validationDir("geometry") + "/sphere_roundtrip.vdb";
  ls.write(path, "body");
  const LevelSet back = LevelSet::read(path, "body");
  EXPECT_EQ(back.activeVoxelCount(), ls.activeVoxelCount());
  EXPECT_NEAR(computeMassProperties(back).volume_m3, computeMassProperties(ls).volume_m3, 1e-15);
  EXPECT_THROW(LevelSet::read(path, "missing"), InputError);
  EXPECT_THROW(LevelSet::read(path + ".nothere", "body"), IoError);
}

TEST(GeometryShapes, PrincipalFrameIsRightHanded) {
  Mat3 rotation = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Mat3 inertia = rotation * Vec3(1, 2, 3).asDiagonal() * rotation.transpose();
  Vec3 moments;
  Mat3 axes;
  principalFrame(inertia, moments, axes);
  EXPECT_NEAR(moments[0], 1, 1e-12);
  EXPECT_NEAR(moments[2], 3, 1e-12);
  EXPECT_NEAR(axes.determinant(), 1, 1e-12);
  EXPECT_NEAR(std::abs(axes.col(0).dot(rotation.col(0))), 1, 1e-12);
}

TEST(GeometryShapes, BuildCostPerParticle) {
  // Informational: microseconds to build one particle at 16 voxels across (issue 3 asks for a
  // report; a timing assertion would be flaky on a shared machine). Asserts only sanity.
  for (const ShapeSpec& shape :
       {ShapeSpec(SphereShape{0.5e-3}), ShapeSpec(EllipsoidShape{Vec3(1e-3, 0.7e-3, 0.5e-3)}),
        ShapeSpec(SpherocylinderShape::fromAspectRatio(1e-3, 4)),
        ShapeSpec(RoundedCylinderShape::platelet(4e-3, 0.25)),
        ShapeSpec(RoundedBoxShape{Vec3(1e-3, 0.7e-3, 0.5e-3), 0.1e-3}),
        ShapeSpec(SuperquadricShape{Vec3(1e-3, 0.7e-3, 0.5e-3), 0.5, 0.5})}) {
    // Repeat for at least 0.2 s (at most 50 times) to average out the shared machine's noise.
    int repeats = 0;
    double us = 0;
    std::size_t voxels = 0;
    const auto start = std::chrono::steady_clock::now();
    while (repeats < 50 && us < 2e5) {
      voxels = buildLevelSet(shape, {16, 3}).activeVoxelCount();
      ++repeats;
      us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
               .count();
    }
    us /= repeats;
    fmt::print("build {} at 16 voxels across: {:.0f} us, {} active voxels\n", shapeName(shape), us,
               voxels);
    test::printTiming("geometry_build_" + shapeName(shape), "microseconds_per_particle_n16",
                           us, 0, 0, "us", true);
    EXPECT_GT(voxels, 1000u);
  }
}

}  // namespace
}  // namespace hfdib

// Validation of the rheometer's seeding by compression (solvers/rheology/Seeding.h, issue 6):
//   - spheres to phi = 0.45 (beyond the ~0.38 of random sequential addition) in a periodic box
//     between plates: the count, no overlap (checked on the centre distances, independently of
//     the DEM), every sphere between the plates, and the fraction N V / box;
//   - aspect-ratio-3 prolate ellipsoids to phi = 0.3 (RSA of their bounding spheres jams near
//     0.04), the overlaps checked by a fresh DEM's own narrow phase;
//   - spheres at phi = 0.7 (above random close packing, 0.64) stop with an InputError naming
//     rheometer.volume_fraction.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "geometry/Shapes.h"
#include "solvers/dem/DemSystem.h"
#include "solvers/rheology/Seeding.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::rheology {
namespace {

constexpr double kRadius = 1e-3;  // m; a sphere's radius, an ellipsoid's short semi-axis

/// The shape as a coupled run builds it at 6 fluid cells per smallest dimension
/// (coupling::couplingResolution: 12 voxels across, band 4 voxels), contact spacing 1/16 of it.
dem::ContactShape contactShape(const ShapeSpec& spec) {
  const double smallest = smallestDimension(spec);
  return dem::makeContactShape(shapeName(spec), buildLevelSet(spec, {12, 4}), smallest / 16);
}

SeedingRequest request(double phi, const dem::ContactShape& shape, double lx, double ly,
                       double gap) {
  SeedingRequest q;
  q.lengthX = lx;
  q.lengthY = ly;
  q.gap = gap;
  q.count = std::llround(phi * lx * ly * gap / shape.volume);
  q.seed = 7;
  return q;
}

/// The largest overlap of the poses by the DEM's narrow phase: a fresh system with the plates.
double demOverlapRatio(const dem::ContactShape& shape, const SeedingRequest& q,
                       const SeedingResult& r) {
  dem::DemOptions o;
  o.law = dem::NormalLaw::LinearSpringDashpot;
  o.box.periodic = {true, true, false};
  o.box.hi = dem::Vec3(q.lengthX, q.lengthY, q.gap);
  dem::DemSystem dem(o);
  const int s = dem.addShape(shape);
  dem::Material m;
  m.friction = 0;
  const int mat = dem.addMaterial(m);
  dem.addWall({dem::Wall::Kind::Plane, dem::Vec3::UnitZ(), dem::Vec3::Zero(), {}, {}, mat});
  dem.addWall({dem::Wall::Kind::Plane, -dem::Vec3::UnitZ(), dem::Vec3(0, 0, q.gap), {}, {}, mat});
  for (const BodyPose& p : r.poses) dem.addBody(s, mat, p.position, p.orientation);
  dem.finalize();
  return dem.statistics().maxOverlapRatio;
}

void report(const std::string& name, const SeedingRequest& q, const SeedingResult& r) {
  fmt::print("{}: {} bodies, phi = {:.5f} from RSA at {:.3g} H, {} stages ({} undone), {} DEM "
             "steps, largest overlap {:.2e} of the bounding radius, {:.1f} s\n",
             name, q.count, r.volumeFraction, r.heightRatio, r.stages, r.undone, r.steps,
             r.maxOverlapRatio, r.seconds);
}

TEST(Seeding, SpheresToPointFourFive) {
  setVerbosity(std::getenv("HFDIB_SEED_LOG") ? std::getenv("HFDIB_SEED_LOG") : "quiet");
  const double d = 2 * kRadius;
  const dem::ContactShape shape = contactShape(SphereShape{kRadius});
  const SeedingRequest q = request(0.45, shape, 6 * d, 6 * d, 10 * d);  // 310 spheres
  const SeedingResult r = seedByCompression(shape, q);
  report("spheres", q, r);
  ASSERT_EQ(static_cast<long long>(r.poses.size()), q.count);
  // Centre distances (minimum image along the periodic x, y): overlap 2 R - |x_i - x_j|. The
  // level set's surface lies within ~1e-3 voxel of R; allow one thousandth of R besides.
  double worstPair = -1, worstPlate = -1;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const dem::Vec3& xi = r.poses[i].position;
    EXPECT_GT(xi.z(), 0);
    EXPECT_LT(xi.z(), q.gap);
    worstPlate = std::max({worstPlate, kRadius - xi.z(), xi.z() - (q.gap - kRadius)});
    for (std::size_t j = i + 1; j < r.poses.size(); ++j) {
      dem::Vec3 dx = r.poses[j].position - xi;
      dx.x() -= q.lengthX * std::round(dx.x() / q.lengthX);
      dx.y() -= q.lengthY * std::round(dx.y() / q.lengthY);
      worstPair = std::max(worstPair, 2 * kRadius - dx.norm());
    }
  }
  const double tolerance = q.overlapTolerance + 1e-3;
  fmt::print("spheres: largest overlap of centre distances {:.2e} R, of the plates {:.2e} R "
             "(tolerance {:.1e} R)\n",
             worstPair / kRadius, worstPlate / kRadius, tolerance);
  EXPECT_LE(worstPair / kRadius, tolerance);
  EXPECT_LE(worstPlate / kRadius, tolerance);
  EXPECT_LE(r.maxOverlapRatio, q.overlapTolerance);
  const double box = q.lengthX * q.lengthY * q.gap;
  EXPECT_NEAR(r.volumeFraction, q.count * shape.volume / box, 1e-9);
  // The nearest whole number of spheres: within half a sphere of 0.45; the level set's volume
  // (which counts them) within 0.5 % of the exact sphere's.
  EXPECT_NEAR(r.volumeFraction, 0.45, 0.5 * shape.volume / box);
  const double exact = 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  fmt::print("spheres: level-set volume / exact volume - 1 = {:.2e}\n", shape.volume / exact - 1);
  EXPECT_NEAR(shape.volume / exact, 1, 5e-3);
  test::recordValidation("seeding_spheres", "volume_fraction", r.volumeFraction, 0.45,
                         0.5 * shape.volume / box, "-",
                         std::abs(r.volumeFraction - 0.45) <= 0.5 * shape.volume / box);
  test::recordValidation("seeding_spheres", "max_overlap_over_radius", worstPair / kRadius, 0,
                         tolerance, "-", worstPair / kRadius <= tolerance);
}

TEST(Seeding, EllipsoidsToPointThree) {
  setVerbosity(std::getenv("HFDIB_SEED_LOG") ? std::getenv("HFDIB_SEED_LOG") : "quiet");
  const ShapeSpec spec = EllipsoidShape{dem::Vec3(kRadius, kRadius, 3 * kRadius)};
  const dem::ContactShape shape = contactShape(spec);
  const double a = kRadius;
  const SeedingRequest q = request(0.3, shape, 15 * a, 15 * a, 20 * a);  // 107 ellipsoids
  const SeedingResult r = seedByCompression(shape, q);
  report("ellipsoids (aspect ratio 3)", q, r);
  ASSERT_EQ(static_cast<long long>(r.poses.size()), q.count);
  for (const BodyPose& p : r.poses) {
    EXPECT_GT(p.position.z(), 0);
    EXPECT_LT(p.position.z(), q.gap);
  }
  const double overlap = demOverlapRatio(shape, q, r);
  fmt::print("ellipsoids: largest overlap by a fresh DEM {:.2e} of the bounding radius\n", overlap);
  EXPECT_LE(overlap, q.overlapTolerance);
  const double box = q.lengthX * q.lengthY * q.gap;
  EXPECT_NEAR(r.volumeFraction, q.count * shape.volume / box, 1e-9);
  EXPECT_NEAR(r.volumeFraction, 0.3, 0.5 * shape.volume / box);
  test::recordValidation("seeding_ellipsoids_ar3", "volume_fraction", r.volumeFraction, 0.3,
                         0.5 * shape.volume / box, "-",
                         std::abs(r.volumeFraction - 0.3) <= 0.5 * shape.volume / box);
}

TEST(Seeding, AboveRandomClosePackingIsAnInputError) {
  setVerbosity(std::getenv("HFDIB_SEED_LOG") ? std::getenv("HFDIB_SEED_LOG") : "quiet");
  const double d = 2 * kRadius;
  const dem::ContactShape shape = contactShape(SphereShape{kRadius});
  const SeedingRequest q = request(0.7, shape, 3 * d, 3 * d, 4 * d);  // 48 spheres
  try {
    seedByCompression(shape, q);
    FAIL() << "phi = 0.7 of spheres was reached";
  } catch (const InputError& e) {
    const std::string what = e.what();
    fmt::print("phi = 0.7: {}\n", what);
    EXPECT_NE(what.find("rheometer.volume_fraction"), std::string::npos) << what;
    EXPECT_NE(what.find("stopped at phi = "), std::string::npos) << what;
  }
}

/// Study (run with --gtest_also_run_disabled_tests): the fraction at which the compression
/// jams, per shape, in a box of 4 x 4 x 6 bounding radii (HFDIB_SEED_BOX scales it), from a
/// request of phi = 0.75 that cannot be met. HFDIB_SEED_ONLY: the shapes whose name contains it;
/// HFDIB_SEED_PHI: another fraction (below jamming: the time it takes).
TEST(Seeding, DISABLED_JammingFraction) {
  const char* scale = std::getenv("HFDIB_SEED_BOX");
  const double k = scale ? std::atof(scale) : 1.0;
  const char* fraction = std::getenv("HFDIB_SEED_PHI");
  const double phi = fraction ? std::atof(fraction) : 0.75;
  const double d = 2 * kRadius;
  const std::vector<std::pair<std::string, ShapeSpec>> shapes{
      {"sphere", SphereShape{kRadius}},
      {"ellipsoid 1:1:3", EllipsoidShape{dem::Vec3(kRadius, kRadius, 3 * kRadius)}},
      {"spherocylinder r_p = 4", SpherocylinderShape::fromAspectRatio(d, 4)},
      {"platelet r_p = 0.25", RoundedCylinderShape::platelet(d, 0.25)}};
  const char* only = std::getenv("HFDIB_SEED_ONLY");
  for (const auto& [name, spec] : shapes) {
    if (only && name.find(only) == std::string::npos) continue;
    const dem::ContactShape shape = contactShape(spec);
    const double rb = shape.boundingRadius;
    SeedingRequest q = request(phi, shape, 4 * k * rb, 4 * k * rb, 6 * k * rb);
    try {
      const SeedingResult r = seedByCompression(shape, q);
      report(name, q, r);
    } catch (const InputError& e) {
      fmt::print("{} ({} bodies, box {:.3g} x {:.3g} x {:.3g} d): {}\n", name, q.count,
                 q.lengthX / d, q.lengthY / d, q.gap / d, e.what());
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace hfdib::rheology

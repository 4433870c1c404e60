// Sub-grid lubrication (Lubrication.h) in the DEM alone: a sphere pushed towards a plane by a
// constant force through a viscous film. Quasi-static (the sphere's relaxation time m / c is
// ~1e-3 of the approach time), the force balance F = 6 pi mu a^2 (1/h - 1/h_c) dh/dt integrates
// in closed form (Brenner 1961's leading term with the cut-off subtracted):
//   t(h) = 6 pi mu a^2 [ln(h0 / h) - (h0 - h) / h_c] / F,
// and below h_min the gap closes at the saturated rate. Checked at h = a/20, a/50 and a/100:
// the DEM's explicit integration of the force, the step limit from the lubrication time scale
// and the normal from the narrow phase. Also: a sphere released at rest beyond the cut-off
// feels no force; the force opposes separation as well (it pulls a receding sphere back).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solvers/dem/NarrowPhase.h"
#include "tests/solvers/dem/DemTestUtil.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::dem {
namespace {

constexpr double kA = 1e-3, kMu = 1.0, kRho = 1000;

/// Gap the narrow phase reports for the sphere's centre at height z above the plane z = 0 (the
/// level set's surface lies ~h^2/(6 a) inside the true sphere, which matters at gaps of 1 % of a).
double narrowPhaseGap(const ContactShape& s, double z, double cutoff) {
  LevelSetSampler sampler(s.levelSet);
  NarrowPhaseOptions npo;
  npo.refineBelow = cutoff + 0.05 * s.spacing;
  npo.margin = npo.refineBelow + 0.25 * s.spacing;
  const auto regions = contactBodyWall(PlacedBody{&s, {Mat3::Identity(), Vec3(0, 0, z)}, &sampler},
                                       DistanceField(Vec3::UnitZ(), Vec3::Zero()), npo);
  EXPECT_EQ(regions.size(), 1u);
  return regions.empty() ? 0.0 : -regions[0].overlap;
}

TEST(Lubrication, SphereSqueezedOntoPlane) {
  const ContactShape shape = testutil::sphereShape(kA, 16, kA / 8);
  const double cutoff = 0.25 * kA, minGap = 0.005;  // h_c = a/4 (one cell at 8 cells per D)
  const double h0 = 0.1 * kA;
  const double offset = narrowPhaseGap(shape, kA + 0.05 * kA, cutoff) - 0.05 * kA;
  fmt::print("level-set gap offset {:.3e} a\n", offset / kA);
  DemOptions o;
  DemSystem dem(o);
  const int sh = dem.addShape(shape);
  Material m = testutil::softMaterial(0.5);
  m.density = kRho;
  const int mat = dem.addMaterial(m);
  dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
  const int b = dem.addBody(sh, mat, Vec3(0, 0, kA + h0 - offset), Quat::Identity());
  dem.setLubrication({kMu, cutoff, minGap});
  const double mass = dem.bodies()[b].mass, force = 1e-4;
  auto c = [&](double h) { return 6 * std::numbers::pi * kMu * kA * kA * (1 / h - 1 / cutoff); };
  dem.bodies()[b].state.velocity = Vec3(0, 0, -force / c(h0));  // quasi-static start
  const std::vector<Vec3> push{Vec3(0, 0, -force)};
  const double dt = dem.stableTimeStep();
  fmt::print("mass {:.3e} kg, relaxation m/c(h0) {:.3e} s, DEM step {:.3e} s\n", mass,
             mass / c(h0), dt);
  auto tOf = [&](double h) {
    return 6 * std::numbers::pi * kMu * kA * kA * (std::log(h0 / h) - (h0 - h) / cutoff) / force;
  };
  double worst = 0;
  for (double target : {0.05, 0.02, 0.01}) {
    const double h = target * kA;
    while (dem.bodies()[b].state.position.z() - kA + offset > h) dem.advance(dt, &push);
    const double t = dem.time(), ref = tOf(h);
    const double err = std::abs(t / ref - 1);
    worst = std::max(worst, err);
    fmt::print("gap {:.3f} a reached at t = {:.5e} s, closed form {:.5e} s, error {:.2e}\n",
               target, t, ref, err);
  }
  // Tolerance 1 %: the quasi-static closed form neglects the sphere's inertia, m/c(h) / t ~ 1e-3,
  // and the explicit step at c dt / m <= 1/2 integrates a smooth approach to O(dt).
  hfdib::test::recordValidation("dem_lubrication_sphere_plane", "approach_time_rel_error", worst,
                                0, 0.01, "-", worst <= 0.01);
  EXPECT_LE(worst, 0.01);
  EXPECT_GT(dem.statistics().lubricated, 0u);
}

TEST(Lubrication, NoForceBeyondCutoffAndPullsBack) {
  const ContactShape shape = testutil::sphereShape(kA, 16, kA / 8);
  for (double speed : {0.0, 1e-3}) {  // at rest beyond the cut-off; receding inside it
    DemSystem dem(DemOptions{});
    const int sh = dem.addShape(shape);
    const int mat = dem.addMaterial(testutil::softMaterial(0.5));
    dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
    const double z = speed == 0 ? kA + 0.3 * kA : kA + 0.05 * kA;
    const int b = dem.addBody(sh, mat, Vec3(0, 0, z), Quat::Identity());
    dem.bodies()[b].state.velocity = Vec3(0, 0, speed);
    dem.setLubrication({kMu, 0.25 * kA, 0.005});
    dem.step(dem.stableTimeStep());
    const double fz = dem.contactForces()[b].z();
    fmt::print("speed {:.0e} m/s at z - a = {:.2f} a: force {:.4e} N\n", speed, z / kA - 1, fz);
    if (speed == 0) EXPECT_EQ(fz, 0.0);
    else EXPECT_LT(fz, 0.0);  // a receding sphere is held back
  }
}

// The coupling's links (DemSystem::lubricationLinks): a gap beyond the squeeze's cut-off but
// within the tangential terms' pair cut-off gets a link with no squeeze damping; the same gap
// to a wall, whose tangential cut-off is shorter, gets none, nor does the pair with the
// tangential terms off.
TEST(Lubrication, TangentialOnlyLinkBeyondTheSqueezeCutoff) {
  const ContactShape shape = testutil::sphereShape(kA, 16, kA / 8);
  const double gap = 0.35 * kA;
  for (const bool withWall : {false, true}) {
    for (const bool tangential : {false, true}) {
      DemOptions options;
      options.gravity = Vec3::Zero();
      DemSystem dem(options);
      const int sh = dem.addShape(shape);
      const int mat = dem.addMaterial(testutil::softMaterial(0.5));
      const int a = dem.addBody(sh, mat, Vec3(0, 0, 0), Quat::Identity());
      if (withWall)
        dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3(0, 0, -kA - gap), {}, {}, mat});
      else dem.addBody(sh, mat, Vec3(0, 0, 2 * kA + gap), Quat::Identity());
      // No step first: lubricationLinks finalizes the system itself (it used to need a step).
      LubricationOptions o{kMu, 0.25 * kA, 0.005, tangential, 0.2 * kA};
      o.pairTangentialCutoff = 0.5 * kA;
      const std::vector<LubricationLink> links = dem.lubricationLinks(o);
      fmt::print("{} at gap {:.2f} a, tangential {}: {} link(s)\n", withWall ? "wall" : "pair",
                 gap / kA, tangential, links.size());
      if (tangential && !withWall) {
        ASSERT_EQ(links.size(), 1u);
        EXPECT_EQ(links[0].a, a);
        EXPECT_EQ(links[0].damping, 0.0);
        EXPECT_NEAR(links[0].gap, gap, 0.02 * kA);  // the level set's facets: ~h^2 / (6 a)
      } else {
        EXPECT_TRUE(links.empty());
      }
    }
  }
}

}  // namespace
}  // namespace hfdib::dem

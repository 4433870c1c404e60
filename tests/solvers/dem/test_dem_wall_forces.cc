// What a particle meets at a filter wall (docs/WASHCOAT.md): the sphere-plate van der Waals and
// double layer (Colloid.h sphereSurfaceForce) against the exact Hamaker sphere-plate form and the
// sphere-sphere forms in the limit a2 -> infinity; the same through DemSystem for a sphere facing
// a fixed body with a flat face (its level set) and a convex one (a large sphere, a CT-like curved
// grain) against the closed forms; the pull-off force of an adhesive sphere from a plate against
// DMT 2 pi W a; and DemSystem::removeBodies keeping the state of the bodies it keeps.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/Shapes.h"
#include "solvers/dem/DemSystem.h"
#include "tests/solvers/dem/DemTestUtil.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::dem {
namespace {

constexpr double kA = 3.67e-20, kNm = 1e-9, kPi = std::numbers::pi;

ColloidLaw law(VanDerWaalsModel vdw) {
  ColloidOptions o;
  o.electrolyte.ionicStrength_molar = 1e-3;
  o.vanDerWaals = vdw;
  return makeColloidLaw(kA, 0.040, 0.030, o);
}

double relative(double value, double reference) { return std::abs(value / reference - 1); }

TEST(WallForces, SpherePlateClosedForms) {
  // A 1.5 um alumina sphere at 1-40 nm from a flat wall, 1 mM: every form against its reference.
  const double a = 1.5e-6;
  const ColloidLaw hamaker = law(VanDerWaalsModel::HamakerExact);
  ColloidLaw vdwOnly = hamaker, edlOnly = hamaker;
  vdwOnly.zetaA = vdwOnly.zetaB = 0;
  edlOnly.hamaker = 0;
  double worstVdw = 0, worstEdl = 0;
  for (double h : {1.0, 2.0, 5.0, 10.0, 20.0, 40.0}) {
    h *= kNm;
    // van der Waals: the exact Hamaker sphere-plate force (../shared/reference/filter_walls.md),
    // F = -2 A a^3 / (3 h^2 (h + 2a)^2), written out here.
    const double exact = -2 * kA * a * a * a / (3 * h * h * std::pow(h + 2 * a, 2));
    worstVdw = std::max(worstVdw, relative(sphereSurfaceForce(vdwOnly, a, h, 0), exact));
    // Double layer: the sphere-sphere form as the second sphere grows (a2 = 1e5 a).
    const double limit = edlSphereForce(edlOnly, a, 1e5 * a, h);
    worstEdl = std::max(worstEdl, relative(sphereSurfaceForce(edlOnly, a, h, 0), limit));
    // The energy is the force's integral: -dE/dh by central differences.
    const double dh = 1e-3 * h;
    const double f = -(sphereSurfaceEnergy(hamaker, a, h + dh, 0) -
                       sphereSurfaceEnergy(hamaker, a, h - dh, 0)) / (2 * dh);
    EXPECT_NEAR(f, sphereSurfaceForce(hamaker, a, h, 0),
                1e-5 * (std::abs(sphereSurfaceForce(hamaker, a, h, 0)) +
                        std::abs(sphereSurfaceForce(vdwOnly, a, h, 0))));
    // ... and the two-sphere exact Hamaker form (Hamaker 1937) as the second sphere grows.
    EXPECT_NEAR(sphereSurfaceForce(vdwOnly, a, h, 0), vdwSphereForceHamaker(kA, a, 1e5 * a, h),
                2e-5 * std::abs(exact));
  }
  test::recordValidation("sphere_plate_vdw", "max_rel_error_1_40nm", worstVdw, 0, 0.005, "-",
                         worstVdw <= 0.005);
  test::recordValidation("sphere_plate_edl", "max_rel_error_1_40nm", worstEdl, 0, 0.005, "-",
                         worstEdl <= 0.005);
  EXPECT_LE(worstVdw, 0.005);
  EXPECT_LE(worstEdl, 0.005);
  // A convex surface of radius R is the sphere-sphere form with a2 = R.
  const double R = 10 * a, h = 5 * kNm;
  EXPECT_DOUBLE_EQ(sphereSurfaceForce(hamaker, a, h, 1 / R), sphereForce(hamaker, a, R, h));
}

/// A sphere of radius a at gap h from a fixed body (level set `other`, placed at `centre`),
/// through DemSystem: the colloidal force on the sphere along +x (repulsive > 0).
double systemForce(const ContactShape& other, const Vec3& centre, double a, const Vec3& sphere) {
  DemSystem dem(DemOptions{});
  const int s = dem.addShape(testutil::sphereShape(a, 16, a / 8));
  const int o = dem.addShape(other);
  const int m = dem.addMaterial(testutil::aluminaMaterial());
  ColloidOptions opt;
  opt.electrolyte.ionicStrength_molar = 1e-3;
  dem.enableColloids(opt).setMaterial(m, kA, 0.040);
  dem.addBody(o, m, centre, Quat::Identity(), BodyKind::Fixed);
  dem.addBody(s, m, sphere, Quat::Identity());
  dem.finalize();
  return dem.contactForces()[1].x();
}

TEST(WallForces, SphereFacingFixedBodies) {
  const double a = 1.5e-6;
  ColloidOptions opt;
  opt.electrolyte.ionicStrength_molar = 1e-3;
  const ColloidLaw l = makeColloidLaw(kA, 0.040, 0.040, opt);
  // A flat face: a fixed box 4 x 12 x 12 um, level set at 0.1 um voxels with a band of 2 um
  // (the sphere's centre lies in it); its face at x = 2 um.
  const double half = 2e-6, voxel = 0.1e-6;
  const ContactShape box = makeContactShape(
      "plate", buildLevelSet(RoundedBoxShape{Vec3(half, 6e-6, 6e-6), 0}, {2 * half / voxel, 20}),
      0.4e-6);
  double worstFlat = 0;
  for (double h : {2.0, 5.0, 10.0, 20.0}) {
    h *= kNm;
    const double f = systemForce(box, Vec3::Zero(), a, Vec3(half + a + h, 0, 0));
    worstFlat = std::max(worstFlat, relative(f, sphereSurfaceForce(l, a, h, 0)));
  }
  test::recordValidation("sphere_wall_levelset_flat", "max_rel_error_2_20nm", worstFlat, 0, 0.005,
                         "-", worstFlat <= 0.005);
  EXPECT_LE(worstFlat, 0.005);
  // A convex grain: a fixed sphere of radius 10 a (no closed form between it and the particle in
  // the DEM: its level set is read), against the exact sphere-sphere forms.
  const double R = 10 * a;
  const ContactShape grain =
      makeContactShape("grain", buildLevelSet(SphereShape{R}, {2 * R / voxel, 22}), 0.4e-6);
  double worstCurved = 0;
  for (double h : {2.0, 5.0, 10.0, 20.0}) {
    h *= kNm;
    const double f = systemForce(grain, Vec3::Zero(), a, Vec3(R + a + h, 0, 0));
    worstCurved = std::max(worstCurved, relative(f, sphereForce(l, a, R, h)));
  }
  test::recordValidation("sphere_wall_levelset_curved", "max_rel_error_2_20nm", worstCurved, 0,
                         0.02, "-", worstCurved <= 0.02);
  EXPECT_LE(worstCurved, 0.02);
}

/// Steps a sphere adhering to the plane z = 0 (in contact at rest) under a constant pull F along
/// +z; true if it stays attached (its gap below the adhesion range after `steps`).
bool staysAttached(double pull, double a, const Material& m, int steps) {
  DemOptions o;
  o.law = NormalLaw::HertzMindlin;
  o.referenceSpeed = 0.01;
  DemSystem dem(o);
  const int s = dem.addShape(testutil::sphereShape(a, 16, a / 8));
  const int mat = dem.addMaterial(m);
  Wall w;
  w.material = mat;
  dem.addWall(w);
  dem.addBody(s, mat, Vec3(0, 0, a), Quat::Identity());
  const double dt = dem.stableTimeStep();
  std::vector<Vec3> force(1, Vec3(0, 0, pull)), torque(1, Vec3::Zero());
  for (int i = 0; i < steps; ++i) dem.advance(dt, &force, &torque);
  return dem.bodies()[0].state.position.z() - a < m.adhesionRange;
}

TEST(WallForces, AdhesionPullOffIsDmt) {
  // DMT pull-off 2 pi W a: a 1.5 um sphere with W = 0.05 J/m^2 holds 0.47 uN.
  const double a = 1.5e-6;
  Material m = testutil::aluminaMaterial();
  m.restitution = 0.1;
  m.adhesionEnergy = 0.05;
  m.adhesionRange = 20e-9;
  const double dmt = 2 * kPi * m.adhesionEnergy * a;
  // Bisection of the largest pull that it withstands (10 contact durations each).
  double lo = 0.5 * dmt, hi = 1.5 * dmt;
  ASSERT_TRUE(staysAttached(lo, a, m, 4000));
  ASSERT_FALSE(staysAttached(hi, a, m, 4000));
  for (int k = 0; k < 8; ++k) {
    const double mid = 0.5 * (lo + hi);
    (staysAttached(mid, a, m, 4000) ? lo : hi) = mid;
  }
  const double pullOff = 0.5 * (lo + hi), error = relative(pullOff, dmt);
  test::recordValidation("adhesion_pull_off_dmt", "rel_error", error, 0, 0.02, "-", error <= 0.02);
  EXPECT_LE(error, 0.02);
}

TEST(WallForces, RemovingBodiesKeepsTheOthers) {
  // Two spheres rolling in contact on a plane with friction, and a third one far away: removing
  // the third mid-run leaves the first two exactly as in a run without it.
  auto run = [](bool third, bool removeIt) {
    DemOptions o;
    o.gravity = Vec3(0, 0, -9.81);
    o.referenceSpeed = 0.5;
    DemSystem dem(o);
    const int s = dem.addShape(testutil::sphereShape(1e-3, 16, 1e-3 / 8));
    Material m = testutil::softMaterial(0.5);
    m.friction = 0.4;
    const int mat = dem.addMaterial(m);
    Wall w;
    w.material = mat;
    dem.addWall(w);
    if (third) dem.addBody(s, mat, Vec3(0.05, 0, 1e-3), Quat::Identity());
    dem.addBody(s, mat, Vec3(0, 0, 0.99e-3), Quat::Identity());
    dem.addBody(s, mat, Vec3(1.99e-3, 0, 0.99e-3), Quat::Identity());
    for (RigidBody& b : dem.bodies()) b.state.velocity = Vec3(0.1, 0.02, 0);
    dem.bodies()[third ? 1 : 0].state.velocity = Vec3(0.3, 0, 0);
    const double dt = dem.stableTimeStep();
    for (int i = 0; i < 400; ++i) {
      if (i == 200 && removeIt) dem.removeBodies({1, 0, 0});
      dem.step(dt);
    }
    return dem.bodies();
  };
  const std::vector<RigidBody> plain = run(false, false), removed = run(true, true);
  ASSERT_EQ(removed.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(plain[i].state.position, removed[i].state.position) << i;
    EXPECT_EQ(plain[i].state.velocity, removed[i].state.velocity) << i;
    EXPECT_EQ(plain[i].state.angularMomentum, removed[i].state.angularMomentum) << i;
  }
}

}  // namespace
}  // namespace hfdib::dem

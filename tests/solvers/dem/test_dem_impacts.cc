// Validation: head-on sphere-wall and sphere-sphere impacts against the closed forms of
// ../shared/reference/contact_mechanics.md (restitution of the linear spring-dashpot; Hertz peak
// force, peak overlap and contact duration), and their convergence with the level-set
// resolution and the surface-point spacing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <memory>

#include "solvers/dem/NarrowPhase.h"

#include "tests/solvers/dem/DemTestUtil.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::dem {
namespace {

constexpr double kRadius = 5e-3, kSpeed = 1.0;

std::unique_ptr<DemSystem> makeImpact(NormalLaw law, double e, double voxelsAcross, double spacing,
                                      bool wall, int lensLines = 0, bool closedForm = false) {
  DemOptions o;
  o.lensLines = lensLines;
  o.closedFormSpheres = closedForm;
  o.law = law;
  o.referenceSpeed = kSpeed;
  auto dem = std::make_unique<DemSystem>(o);
  const int shape = dem->addShape(testutil::sphereShape(kRadius, voxelsAcross, spacing * kRadius));
  const int mat = dem->addMaterial(testutil::softMaterial(e));
  const double gap = 0.5 * spacing * kRadius;  // start just outside the detection margin
  if (wall) {
    dem->addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
    const int b = dem->addBody(shape, mat, Vec3(0, 0, kRadius + gap), Quat::Identity());
    dem->bodies()[b].state.velocity = Vec3(0, 0, -kSpeed);
  } else {
    const int a = dem->addBody(shape, mat, Vec3(0, 0, -kRadius - gap), Quat::Identity());
    const int b = dem->addBody(shape, mat, Vec3(0, 0, kRadius + gap), Quat::Identity());
    dem->bodies()[a].state.velocity = Vec3(0, 0, 0.5 * kSpeed);
    dem->bodies()[b].state.velocity = Vec3(0, 0, -0.5 * kSpeed);
  }
  return dem;
}

/// Hertz closed forms (contact_mechanics.md) for a sphere on a wall of the same material
/// (m* = m, R* = R) or two identical spheres (m* = m/2, R* = R/2); both bodies deform, so
/// E* = E / (2 (1 - nu^2)) in both cases.
struct HertzReference {
  double peakOverlap, peakForce, contactTime;
};
HertzReference hertz(const Material& m, bool wall) {
  const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  const double eStar = m.youngsModulus / (2 * (1 - m.poissonRatio * m.poissonRatio));
  const double mStar = wall ? mass : mass / 2, rStar = wall ? kRadius : kRadius / 2;
  HertzReference r{};
  r.peakOverlap = std::pow(15 * mStar * kSpeed * kSpeed / (16 * eStar * std::sqrt(rStar)), 0.4);
  r.peakForce = 4.0 / 3.0 * eStar * std::sqrt(rStar) * std::pow(r.peakOverlap, 1.5);
  r.contactTime = 2.94328 * r.peakOverlap / kSpeed;
  return r;
}

/// Relative errors of an impact's Hertz figures; records force and time as validation rows
/// under `name` and expects all three within the 2 %.
struct HertzErrors {
  double overlap, force, time;
};
HertzErrors checkHertz(const std::string& name, const testutil::ImpactFigures& f,
                       const HertzReference& ref) {
  const HertzErrors e{std::abs(f.peakOverlap / ref.peakOverlap - 1),
                      std::abs(f.peakForce / ref.peakForce - 1),
                      std::abs(f.contactTime / ref.contactTime - 1)};
  hfdib::test::recordValidation(name, "peak_force_rel_error", e.force, 0, 0.02, "-", e.force <= 0.02);
  hfdib::test::recordValidation(name, "contact_time_rel_error", e.time, 0, 0.02, "-", e.time <= 0.02);
  EXPECT_LE(e.overlap, 0.02) << name;
  EXPECT_LE(e.force, 0.02) << name;
  EXPECT_LE(e.time, 0.02) << name;
  return e;
}

TEST(DemImpacts, LinearRestitution) {
  // Restitution within 1 % (the figure) for e = 0.1, 0.5, 0.9, sphere-wall and
  // sphere-sphere, at the default resolution (16 voxels across, spacing R/8).
  for (bool wall : {true, false})
    for (double e : {0.1, 0.5, 0.9}) {
      auto dem = makeImpact(NormalLaw::LinearSpringDashpot, e, 16, 0.125, wall);
      const testutil::ImpactFigures f = testutil::runImpact(*dem, kSpeed, kRadius, wall);
      const double err = std::abs(f.restitution / e - 1);
      const std::string name = fmt::format("dem_linear_{}_e{}", wall ? "wall" : "pair", e);
      fmt::print("{}: e = {:.5f} (error {:.2e}), {} steps, spin {:.1e}\n", name, f.restitution,
                 err, f.steps, f.maxSpin);
      hfdib::test::recordValidation(name, "restitution_rel_error", err, 0, 0.01, "-", err <= 0.01);
      EXPECT_LE(err, 0.01) << name;
      // Head-on: no torque in the exact problem. The level set's interpolated gradient (error
      // ~1e-4 at 16 voxels) puts the refined deepest point ~1e-4 R off the axis, which spins
      // the spheres to omega R / v ~ 1e-4 (rotational energy ~4e-9 of the kinetic).
      EXPECT_LE(f.maxSpin, 1e-3) << name;
    }
}

TEST(DemImpacts, RestitutionAgainstStepsPerContact) {
  // The linear law's force jumps at the end of a damped contact (eta d(delta)/dt != 0 when the
  // overlap returns to zero), so the restitution error is first order in the step: a table.
  for (double e : {0.1, 0.5}) {
    std::vector<double> errors;
    for (int n : {25, 50, 100, 200}) {
      auto dem = makeImpact(NormalLaw::LinearSpringDashpot, e, 16, 0.125, true);
      const double dt = dem->stableTimeStep() * 50.0 / n;  // default: 50 steps per contact
      const testutil::ImpactFigures f = testutil::runImpact(*dem, kSpeed, kRadius, true, dt);
      errors.push_back(std::abs(f.restitution / e - 1));
      fmt::print("e = {}: {:>3} steps per contact: restitution error {:.2e}\n", e, n,
                 errors.back());
    }
    EXPECT_LT(errors.back(), errors.front());  // converges
  }
}

TEST(DemImpacts, HertzPeakAndDuration) {
  // Hertz peak force, peak overlap and contact time within 2 % (issue) at the default resolution,
  // and the errors against level-set resolution and point spacing (a table, convergence).
  for (bool wall : {true, false}) {
    const HertzReference ref = hertz(testutil::softMaterial(1.0), wall);
    fmt::print("{}: reference delta_max {:.4e} m ({:.2f} % of R), F_max {:.4f} N, t_c {:.4e} s\n",
               wall ? "wall" : "pair", ref.peakOverlap, 100 * ref.peakOverlap / kRadius,
               ref.peakForce, ref.contactTime);
    struct Resolution { double voxels, spacing; };
    for (const Resolution r : {Resolution{8, 0.25}, Resolution{16, 0.125}, Resolution{32, 0.0625},
                               Resolution{16, 0.0625}}) {
      auto dem = makeImpact(NormalLaw::HertzMindlin, 1.0, r.voxels, r.spacing, wall);
      const testutil::ImpactFigures f = testutil::runImpact(*dem, kSpeed, kRadius, wall);
      const double eD = std::abs(f.peakOverlap / ref.peakOverlap - 1);
      const double eF = std::abs(f.peakForce / ref.peakForce - 1);
      const double eT = std::abs(f.contactTime / ref.contactTime - 1);
      fmt::print("  {:>2} voxels, spacing R/{:<3}: overlap {:.2e}, force {:.2e}, time {:.2e}, "
                 "e {:.5f}, {} points\n", r.voxels, 1 / r.spacing, eD, eF, eT, f.restitution,
                 dem->shapes()[0].points.size());
      if (r.voxels == 16 && r.spacing == 0.125) {
        const std::string name = fmt::format("dem_hertz_{}", wall ? "wall" : "pair");
        hfdib::test::recordValidation(name, "peak_overlap_rel_error", eD, 0, 0.02, "-", eD <= 0.02);
        hfdib::test::recordValidation(name, "peak_force_rel_error", eF, 0, 0.02, "-", eF <= 0.02);
        hfdib::test::recordValidation(name, "contact_time_rel_error", eT, 0, 0.02, "-", eT <= 0.02);
        EXPECT_LE(eD, 0.02);
        EXPECT_LE(eF, 0.02);
        EXPECT_LE(eT, 0.02);
      }
    }
  }
}

TEST(DemImpacts, HertzWithOverlapVolumeRadius) {
  // The same impacts with R* from the overlap volume (dem.lens_lines = 12, ContactLens.h) instead
  // of the mean curvatures: within the 2 % as well.
  for (bool wall : {true, false}) {
    const HertzReference ref = hertz(testutil::softMaterial(1.0), wall);
    auto dem = makeImpact(NormalLaw::HertzMindlin, 1.0, 16, 0.125, wall, 12);
    const testutil::ImpactFigures f = testutil::runImpact(*dem, kSpeed, kRadius, wall);
    const HertzErrors e =
        checkHertz(fmt::format("dem_hertz_lens_{}", wall ? "wall" : "pair"), f, ref);
    fmt::print("{} with the lens radius: overlap {:.2e}, force {:.2e}, time {:.2e}, e {:.5f}\n",
               wall ? "wall" : "pair", e.overlap, e.force, e.time, f.restitution);
    // Elastic: the radius is recomputed as the overlap changes by 5 %, so loading and unloading
    // see the same R*; kept regardless of the overlap it gave e = 1.007. 2e-3 is the largest
    // energy error (e^2 - 1 = 4e-3) of one impact that keeps a bouncing ball's 1000-impact drift
    // meaningful to track; measured 1.4e-4 (wall) and 1.6e-4 (pair).
    EXPECT_LT(std::abs(f.restitution - 1), 2e-3);
  }
}

TEST(DemImpacts, ClosedFormSpheres) {
  // DemOptions::closedFormSpheres (dem.exact_spheres): the same impacts with the regions from
  // the line of centres. Hertz within the 2 % and the linear restitution within 1 %, as for the level
  // set; head-on, the exact normal is the axis, so no spin at all (the level set: ~1e-4).
  for (bool wall : {true, false}) {
    const HertzReference ref = hertz(testutil::softMaterial(1.0), wall);
    auto dem = makeImpact(NormalLaw::HertzMindlin, 1.0, 16, 0.125, wall, 0, true);
    const testutil::ImpactFigures f = testutil::runImpact(*dem, kSpeed, kRadius, wall);
    const HertzErrors e =
        checkHertz(fmt::format("dem_hertz_closed_form_{}", wall ? "wall" : "pair"), f, ref);
    fmt::print("{}, closed form: overlap {:.2e}, force {:.2e}, time {:.2e}, e {:.5f}, spin {:.1e}\n",
               wall ? "wall" : "pair", e.overlap, e.force, e.time, f.restitution, f.maxSpin);
    EXPECT_EQ(f.maxSpin, 0.0);
    for (double e : {0.1, 0.9}) {
      auto lin = makeImpact(NormalLaw::LinearSpringDashpot, e, 16, 0.125, wall, 0, true);
      const testutil::ImpactFigures g = testutil::runImpact(*lin, kSpeed, kRadius, wall);
      fmt::print("  linear e = {}: {:.5f}\n", e, g.restitution);
      EXPECT_LE(std::abs(g.restitution / e - 1), 0.01);
    }
  }
}

TEST(DemImpacts, ClosedFormMatchesLevelSetRegions) {
  // The two narrow phases give the same region for a sphere pair and a sphere on a plane, from
  // 2 % overlap to a gap of 10 % of R (the lubrication range): overlaps within 2e-3 R (the level
  // set at 16 voxels across lies ~h^2 / (6 R) = 1e-3 R inside the sphere), normals within
  // 1e-3 rad, points within 2e-3 R, and R* within 2 % (the curvature from the Laplacian stencil).
  const ContactShape s = testutil::sphereShape(kRadius, 16, 0.125 * kRadius);
  LevelSetSampler sa(s.levelSet), sb(s.levelSet);
  NarrowPhaseOptions npo;
  npo.refineBelow = 0.12 * kRadius;
  npo.margin = npo.refineBelow + 0.25 * s.spacing;
  const Vec3 dir = Vec3(1, 2, 2).normalized();  // off the grid axes
  for (double gap : {-0.02, 0.0, 0.03, 0.1}) {
    const Vec3 ca(1e-4, -2e-4, 3e-4), cb = ca + (2 + gap) * kRadius * dir;
    const PlacedBody pa{&s, {Mat3::Identity(), ca}, &sa}, pb{&s, {Mat3::Identity(), cb}, &sb};
    const auto ls = contactBodyBody(pa, pb, npo);
    const auto cf = contactSphereSphere(ca, kRadius, cb, kRadius, npo);
    const Vec3 wn = -dir, wp = ca - (1 + gap) * kRadius * wn;  // plane at that gap
    const auto lw = contactBodyWall(pa, DistanceField(wn, wp), npo);
    const auto cw = contactSpherePlane(ca, kRadius, wn, wp, npo);
    ASSERT_EQ(ls.size(), 1u);
    ASSERT_EQ(cf.size(), 1u);
    ASSERT_EQ(lw.size(), 1u);
    ASSERT_EQ(cw.size(), 1u);
    for (const auto& [l, c] : {std::pair{ls[0], cf[0]}, std::pair{lw[0], cw[0]}}) {
      const double dOverlap = std::abs(l.overlap - c.overlap) / kRadius;
      const double dNormal = std::acos(std::min(1.0, l.normal.dot(c.normal)));
      const double dPoint = (l.point - c.point).norm() / kRadius;
      const double dRadius = std::abs(l.effectiveRadius / c.effectiveRadius - 1);
      fmt::print("gap {:+.2f} R: overlap {:.1e} R, normal {:.1e}, point {:.1e} R, R* {:.1e}\n", gap,
                 dOverlap, dNormal, dPoint, dRadius);
      EXPECT_LT(dOverlap, 2e-3);
      EXPECT_LT(dNormal, 1e-3);
      EXPECT_LT(dPoint, 2e-3);
      EXPECT_LT(dRadius, 0.02);
    }
  }
}

}  // namespace
}  // namespace hfdib::dem

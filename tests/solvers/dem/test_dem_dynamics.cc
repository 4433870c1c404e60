// Validation of the DEM time integration: energy over 1000 elastic impacts, torque-free rotation
// of an asymmetric body (against an independent RK4 integration of Euler's equations; angular
// momentum; the intermediate-axis instability), and bitwise identity on 1 and 2 threads.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <memory>
#include <random>

#include "tests/solvers/dem/DemTestUtil.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::dem {
namespace {

TEST(DemDynamics, ElasticImpactsConserveEnergy) {
  // A sphere bouncing between two planes (Hertz, e = 1, no gravity) for 1000 impacts; the issue
  // allows a total energy drift of 0.1 %. Energy is measured when the sphere is in flight.
  const double r = 5e-3, gap = 0.5e-3, v = 1.0;
  DemOptions o;
  o.law = NormalLaw::HertzMindlin;
  DemSystem dem(o);
  const int shape = dem.addShape(testutil::sphereShape(r, 16, r / 8));
  const int mat = dem.addMaterial(testutil::softMaterial(1.0));
  dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
  dem.addWall({Wall::Kind::Plane, -Vec3::UnitZ(), Vec3(0, 0, 2 * r + gap), {}, {}, mat});
  dem.addBody(shape, mat, Vec3(0, 0, r + 0.5 * gap), Quat::Identity());
  dem.bodies()[0].state.velocity = Vec3(0, 0, v);
  const double e0 = dem.kineticEnergy();
  const double dt = dem.stableTimeStep();
  int impacts = 0;
  bool inContact = false;
  double maxDrift = 0;
  long steps = 0;
  while (impacts < 1000 && steps < 2000000) {
    dem.step(dt);
    ++steps;
    const bool now = dem.statistics().contacts > 0;
    if (inContact && !now) {
      ++impacts;
      maxDrift = std::max(maxDrift, std::abs(dem.kineticEnergy() + dem.elasticEnergy() - e0) / e0);
    }
    inContact = now;
  }
  const double drift = std::abs(dem.kineticEnergy() - e0) / e0;
  fmt::print("{} impacts in {} steps: energy drift {:.2e} (max over impacts {:.2e})\n", impacts,
             steps, drift, maxDrift);
  ASSERT_EQ(impacts, 1000);
  hfdib::test::recordValidation("dem_energy_1000_impacts", "energy_rel_drift", maxDrift, 0, 1e-3,
                                "-", maxDrift <= 1e-3);
  EXPECT_LE(maxDrift, 1e-3);
}

/// Euler's equations in the body frame, I w' = (I w) x w, by classical RK4 with a small step:
/// an integration independent of the DEM's splitting.
Vec3 eulerReference(const Vec3& inertia, Vec3 w, double t, int steps) {
  auto f = [&](const Vec3& x) {
    return Vec3(inertia.cwiseProduct(x).cross(x).cwiseQuotient(inertia));
  };
  const double h = t / steps;
  for (int s = 0; s < steps; ++s) {
    const Vec3 k1 = f(w), k2 = f(w + 0.5 * h * k1), k3 = f(w + 0.5 * h * k2), k4 = f(w + h * k3);
    w += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return w;
}

TEST(DemDynamics, TorqueFreeRotation) {
  // Asymmetric ellipsoid (semi-axes 3, 2, 1 mm), spinning about the intermediate axis with a
  // 1e-3 perturbation: the axis flips (intermediate-axis instability); |L| and the world L are
  // conserved to 1e-6 over 1e4 steps (issue); the energy is conserved; the body-frame angular
  // velocity follows an independent RK4 solution of Euler's equations.
  DemSystem dem(DemOptions{});
  const LevelSet ls = buildLevelSet(EllipsoidShape{Vec3(3e-3, 2e-3, 1e-3)}, {16, 3});
  const int shape = dem.addShape(makeContactShape("ellipsoid", ls, 0.25e-3));
  const int mat = dem.addMaterial(testutil::softMaterial(0.5));
  dem.addBody(shape, mat, Vec3::Zero(), Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())));
  RigidBody& body = dem.bodies()[0];
  const Vec3 inertia = body.principalInertia;
  ASSERT_TRUE(inertia[0] < inertia[1] && inertia[1] < inertia[2]);
  const Vec3 w0Body(1e-3, 10.0, 1e-3);  // rad/s, mostly about the intermediate axis
  body.setAngularVelocity(body.rotation() * w0Body);
  const Vec3 l0 = body.state.angularMomentum;
  const double e0 = body.kineticEnergy();
  const double dt = 1e-3;  // omega dt = 0.01
  double maxL = 0, maxE = 0, maxOmegaError = 0;
  bool flipped = false;
  for (int s = 1; s <= 10000; ++s) {
    dem.step(dt);
    const RigidBody& b = dem.bodies()[0];
    maxL = std::max(maxL, (b.state.angularMomentum - l0).norm() / l0.norm());
    maxE = std::max(maxE, std::abs(b.kineticEnergy() / e0 - 1));
    const Vec3 wBody = b.rotation().transpose() * b.angularVelocity();
    if (wBody.y() < -5) flipped = true;
    if (s % 1000 == 0 && s <= 3000) {  // before the flip's sensitivity amplifies differences
      const Vec3 ref = eulerReference(inertia, w0Body, s * dt, 20 * s);
      maxOmegaError = std::max(maxOmegaError, (wBody - ref).norm() / w0Body.norm());
    }
  }
  fmt::print("torque-free: max |L - L0|/|L0| {:.2e}, energy {:.2e}, omega vs RK4 {:.2e}, "
             "flipped {}\n", maxL, maxE, maxOmegaError, flipped);
  hfdib::test::recordValidation("dem_torque_free", "angular_momentum_rel_error", maxL, 0, 1e-6,
                                "-", maxL <= 1e-6);
  // Energy: the splitting is second order; omega dt = 0.01 gives ~(omega dt)^2 / 12 ~ 1e-5.
  hfdib::test::recordValidation("dem_torque_free", "energy_rel_error", maxE, 0, 1e-4, "-",
                                maxE <= 1e-4);
  // Body-frame omega against RK4 over 3 s (before the flip, where the dynamics amplify phase
  // errors): second-order splitting, ~1e-3 expected.
  hfdib::test::recordValidation("dem_torque_free", "omega_vs_rk4_rel_error", maxOmegaError, 0,
                                1e-2, "-", maxOmegaError <= 1e-2);
  EXPECT_LE(maxL, 1e-6);
  EXPECT_LE(maxE, 1e-4);
  EXPECT_LE(maxOmegaError, 1e-2);
  EXPECT_TRUE(flipped) << "the intermediate-axis instability did not appear";
}

// advance(dt_fluid) splits a fluid step into DEM steps no longer than the stable one and holds
// the external force constant: a free sphere under a constant force F moves x = F T^2 / (2 m)
// (velocity Verlet is exact for a constant force). With a second sphere within reach it takes
// ceil(T / dt_stable) sub-steps; alone (no contact possible within T) one step.
double subSteppedShift(bool neighbour, int* subSteps, double* reference) {
  DemSystem dem(DemOptions{});
  const double r = 5e-3;
  const int shape = dem.addShape(testutil::sphereShape(r, 8, r / 4));
  const int mat = dem.addMaterial(testutil::softMaterial(0.5));
  dem.addBody(shape, mat, Vec3::Zero(), Quat::Identity());
  // 1.05 r behind the first sphere's path: candidate, but never touching within T.
  if (neighbour) dem.addBody(shape, mat, Vec3(0, 0, 2.05 * r), Quat::Identity(), BodyKind::Fixed);
  const double stable = dem.stableTimeStep();
  const double outer = 7.3 * stable;
  std::vector<Vec3> force(dem.bodies().size(), Vec3::Zero()), torque(force.size(), Vec3::Zero());
  force[0] = Vec3(1e-3, 0, 0);
  *subSteps = dem.advance(outer, &force, &torque);
  *reference = 1e-3 * outer * outer / (2 * dem.bodies()[0].mass);
  fmt::print("{}: sub-steps {} (outer {:.3e} s, stable {:.3e} s); x = {:.6e} m, F T^2/2m = {:.6e}\n",
             neighbour ? "with a neighbour" : "alone", *subSteps, outer, stable,
             dem.bodies()[0].state.position.x(), *reference);
  return dem.bodies()[0].state.position.x();
}

TEST(DemDynamics, SubSteppingHoldsExternalForce) {
  int sub = 0;
  double ref = 0;
  const double xNear = subSteppedShift(true, &sub, &ref);
  EXPECT_EQ(sub, 8);
  EXPECT_NEAR(xNear / ref, 1.0, 1e-12);
  const double xAlone = subSteppedShift(false, &sub, &ref);
  EXPECT_EQ(sub, 1);
  EXPECT_NEAR(xAlone / ref, 1.0, 1e-12);
}

/// A small pour (spheres into a box of planes) run for a number of steps.
std::vector<Vec3> pour(int threads, int steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const double r = 1e-3;
  DemOptions o;
  o.law = NormalLaw::HertzMindlin;
  o.gravity = Vec3(0, 0, -9.81);
  DemSystem dem(o);
  const int shape = dem.addShape(testutil::sphereShape(r, 16, r / 6));
  Material m = testutil::softMaterial(0.5);
  m.friction = 0.3;
  const int mat = dem.addMaterial(m);
  const double side = 14 * r;  // 5 columns at 2.2 r pitch from 2.2 r: 13.2 r + r clear
  for (int a = 0; a < 2; ++a) {
    dem.addWall({Wall::Kind::Plane, Vec3::Unit(a), Vec3::Zero(), {}, {}, mat});
    dem.addWall({Wall::Kind::Plane, -Vec3::Unit(a), side * Vec3::Unit(a), {}, {}, mat});
  }
  dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2 * r, 0.2 * r);
  for (int k = 0; k < 100; ++k) {
    const int ix = k % 5, iy = (k / 5) % 5, iz = k / 25;
    dem.addBody(shape, mat,
                Vec3((ix + 1) * 2.2 * r + jitter(rng), (iy + 1) * 2.2 * r + jitter(rng),
                     (iz + 1) * 2.2 * r), Quat::Identity());
  }
  const double dt = dem.stableTimeStep();
  for (int s = 0; s < steps; ++s) dem.step(dt);
  std::vector<Vec3> x;
  for (const RigidBody& b : dem.bodies()) x.push_back(b.state.position);
  return x;
}

TEST(DemDynamics, SameResultOnOneAndTwoThreads) {
  // Bitwise: the narrow phase runs in parallel, the forces are summed serially in pair order.
  const std::vector<Vec3> one = pour(1, 200), two = pour(2, 200);
  double maxDiff = 0;
  for (std::size_t i = 0; i < one.size(); ++i) maxDiff = std::max(maxDiff, (one[i] - two[i]).norm());
  fmt::print("1 vs 2 threads after 200 steps of a 100-sphere pour: max position difference {}\n",
             maxDiff);
  hfdib::test::recordValidation("dem_threads", "max_position_difference_m", maxDiff, 0, 0, "m",
                                maxDiff == 0);
  EXPECT_EQ(maxDiff, 0.0);
}

}  // namespace
}  // namespace hfdib::dem

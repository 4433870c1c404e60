// Validation: a free, neutrally buoyant sphere at the centre of a plane Couette flow spins at half
// the shear rate (omega_y = gamma_dot / 2 in the Stokes limit; the finite-Re correction is
// -0.0385 Re^(3/2) relative, Mikulencak & Morris 2004, J. Fluid Mech. 520:215: 1e-3 at
// Re = gamma_dot D^2 / nu = 0.1), and stays there (zero net force by symmetry). Exercises the
// torque of the momentum exchange, the coupled step and density ratio 1 (the internal-fluid term).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "geometry/Shapes.h"
#include "engine/Errors.h"
#include "solvers/coupling/CoupledSystem.h"
#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

namespace hfdib::coupling {
namespace {

struct SpinResult {
  double spinRatio = 0;  ///< omega_y / (gamma_dot / 2)
  double drift = 0;      ///< |x - x0| / D
  double seconds = 0;
  long steps = 0;
};

SpinResult runSpin(double cellsPerDiameter, double gapInD, double offsetInD, double endTime) {
  const auto t0 = std::chrono::steady_clock::now();
  const double D = 1, nu = 1, shear = 0.1;
  const int n = static_cast<int>(std::lround(gapInD * cellsPerDiameter));
  const double h = D / cellsPerDiameter, L = n * h, U = shear * L;
  ParameterSet p = makeParameterSet();
  for (const std::string& o :
       {fmt::format("domain.cells=[{},{},{}]", n, n, n),
        fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", L, L, L),
        fmt::format("fluid.viscosity={}", nu), std::string("boundary.x_min.type=periodic"),
        std::string("boundary.x_max.type=periodic"), std::string("boundary.y_min.type=periodic"),
        std::string("boundary.y_max.type=periodic"), std::string("boundary.z_min.type=wall"),
        std::string("boundary.z_max.type=wall"),
        fmt::format("boundary.z_min.velocity=[{:.17g},0,0]", -0.5 * U),
        fmt::format("boundary.z_max.velocity=[{:.17g},0,0]", 0.5 * U),
        std::string("pressure.tolerance=1e-9"), std::string("momentum.tolerance=1e-9")})
    p.applyOverride(o);
  FluidSolver fluid(fluidCaseFromParameters(p));
  fluid.setVelocity([&](int a, double, double, double z) { return a == 0 ? shear * (z - 0.5 * L) : 0.0; });
  dem::DemOptions o;
  dem::DemSystem dem(o);
  const int shape = dem.addShape(dem::makeContactShape(
      "sphere", buildLevelSet(SphereShape{0.5 * D}, couplingResolution(cellsPerDiameter)),
      D / 16));
  dem::Material m;
  const double densityRatio = std::getenv("HFDIB_SPIN_RHO") ? std::atof(std::getenv("HFDIB_SPIN_RHO")) : 1.0;
  m.density = densityRatio;  // 1: neutrally buoyant (fluid density 1)
  const int mat = dem.addMaterial(m);
  const double xFraction = std::getenv("HFDIB_SPIN_X") ? std::atof(std::getenv("HFDIB_SPIN_X")) : 0.5;
  const Vec3 x0(xFraction * L, 0.5 * L, 0.5 * L + offsetInD * D);
  dem.addBody(shape, mat, x0, dem::Quat::Identity());
  CoupledSystem coupled(fluid, dem, 1.0);
  // The rotational relaxation time of the sphere is I / (8 pi mu R^3) = R^2 / (15 nu); the
  // explicit coupling needs dt below it: dt = R^2 / (60 nu).
  const double dtFraction = std::getenv("HFDIB_SPIN_DTF") ? std::atof(std::getenv("HFDIB_SPIN_DTF")) : 0.25;
  const double dt = dtFraction * densityRatio * 0.25 * D * D / (15 * nu);
  SpinResult r;
  while (fluid.time() < endTime * D * D / nu) {
    coupled.step(dt);
    ++r.steps;
    if (std::getenv("HFDIB_SPIN_TRACE") && r.steps % 50 == 0)
      fmt::print("  t {:.3f} omega_y {:.6f} x {:.5f} {:.5f} {:.5f}\n", fluid.time(),
                 dem.bodies()[0].angularVelocity().y() / (0.5 * shear),
                 dem.bodies()[0].state.position.x(), dem.bodies()[0].state.position.y(),
                 dem.bodies()[0].state.position.z());
  }
  r.spinRatio = dem.bodies()[0].angularVelocity().y() / (0.5 * shear);
  const Vec3 d = dem.bodies()[0].state.position - x0;
  r.drift = std::hypot(d.y(), d.z()) / D;  // x: carried along by the local flow
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

TEST(CouetteSphere, SpinsAtHalfTheShearRate) {
  const double cpd = std::getenv("HFDIB_SPIN_CPD") ? std::atof(std::getenv("HFDIB_SPIN_CPD")) : 8;
  const double gap = std::getenv("HFDIB_SPIN_GAP") ? std::atof(std::getenv("HFDIB_SPIN_GAP")) : 4;
  const double end = std::getenv("HFDIB_SPIN_END") ? std::atof(std::getenv("HFDIB_SPIN_END")) : 2.0;
  const SpinResult r = runSpin(cpd, gap, 0, end);
  fmt::print("sphere in Couette flow, {} cells/D, gap {} D: omega_y / (gamma/2) = {:.5f}, "
             "cross-stream drift {:.2e} D, {} steps, {:.1f} s\n", cpd, gap, r.spinRatio, r.drift,
             r.steps, r.seconds);
  const bool ok = std::abs(r.spinRatio - 1) <= 0.02;
  test::recordValidation(fmt::format("ib_couette_sphere_{}cpd", static_cast<int>(cpd)),
                         "spin_over_half_shear", r.spinRatio, 1.0, 0.02, "-", ok);
  // 2 %: the tolerance; the Stokes-limit value is exact for an unbounded shear flow, the
  // finite-Re and wall corrections at gap 4 D are below 0.5 %.
  EXPECT_NEAR(r.spinRatio, 1.0, 0.02);
  EXPECT_LE(r.drift, 1e-3);
}

// A light sphere (rho_p / rho_f = 0.5; unstable before the virtual mass) spins at half the shear
// rate too. Tolerance as above.
TEST(CouetteSphere, LightSphereSpins) {
  setenv("HFDIB_SPIN_RHO", "0.5", 1);
  const SpinResult r = runSpin(8, 4, 0, 1.0);
  unsetenv("HFDIB_SPIN_RHO");
  fmt::print("light sphere (rho_p / rho_f = 0.5) in Couette flow: omega_y / (gamma/2) = {:.5f}, "
             "drift {:.2e} D, {} steps\n", r.spinRatio, r.drift, r.steps);
  const bool ok = std::abs(r.spinRatio - 1) <= 0.02;
  test::recordValidation("ib_couette_light_sphere_8cpd", "spin_over_half_shear", r.spinRatio, 1.0,
                         0.02, "-", ok);
  EXPECT_TRUE(ok);
  EXPECT_LE(r.drift, 1e-3);
}

// Stability limits of the coupling (measured with this case and a rising sphere,
// docs/VALIDATION.md): a body below 0.01 of the fluid's density, and a step above 1 rotational
// relaxation time, stop with a message instead of blowing up.
TEST(CouetteSphere, LightBodyIsRefused) {
  setenv("HFDIB_SPIN_RHO", "0.005", 1);
  EXPECT_THROW(runSpin(8, 4, 0, 0.1), InputError);
  unsetenv("HFDIB_SPIN_RHO");
}

TEST(CouetteSphere, LongStepIsRefused) {
  setenv("HFDIB_SPIN_DTF", "4", 1);
  EXPECT_THROW(runSpin(8, 4, 0, 0.1), SimulationError);
  unsetenv("HFDIB_SPIN_DTF");
}

}  // namespace
}  // namespace hfdib::coupling

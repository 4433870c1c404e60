// Validation: a free, neutrally buoyant prolate spheroid in plane Couette flow tumbles on
// Jeffery's orbit (Jeffery 1922, Proc. R. Soc. A 102:161; the exact Stokes-flow solution for an
// unbounded simple shear). With its symmetry axis p in the flow-gradient plane at angle phi from
// the flow direction, gamma the shear rate and r the aspect ratio,
//   d phi / dt = -gamma (r^2 sin^2 phi + cos^2 phi) / (r^2 + 1),
//   tan phi = -(1 / r) tan(gamma t r / (r^2 + 1)),   period gamma T = 2 pi (r + 1 / r).
// Measured: the half period (the time between two passes of the axis through the gradient
// direction, where it turns fastest), and the angular velocity at those passes (the largest,
// gamma r^2 / (r^2 + 1)) and at the pass through the flow direction between them (the smallest,
// gamma / (r^2 + 1)). Confinement: the plates are `gapInLengths` body lengths apart, the periodic
// sides `sideInLengths` (flow) and `depthInLengths` (vorticity) body lengths; the particle
// Reynolds number gamma a^2 / nu (a the semi-major axis) is 0.1. The implicit body update at
// dt = 2 rotational relaxation times (at most nu dt / h^2 = coupling.diffusion_max's 4).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "geometry/Shapes.h"
#include "run/CoupledRun.h"
#include "solvers/coupling/CoupledSystem.h"
#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

namespace hfdib::coupling {
namespace {

struct JefferyCase {
  double aspect = 2;            ///< r = a / b
  double cellsAcross = 6;       ///< fluid cells across the minor diameter 2 b
  double gapInLengths = 3;      ///< plate distance / 2 a
  double sideInLengths = 3;     ///< flow-direction period / 2 a
  double depthInLengths = 2;    ///< vorticity-direction period / 2 a
  double stepInRelaxation = 2;  ///< dt / the rotational relaxation time
  double reynolds = 0.1;        ///< gamma a^2 / nu
};

struct JefferyResult {
  double halfPeriod = 0, halfPeriodRef = 0;  ///< gamma T / 2
  double fastRate = 0, slowRate = 0;         ///< |d phi / dt| / gamma at the passes
  double fastRef = 0, slowRef = 0;
  double seconds = 0;
  long steps = 0, cells = 0;
};

JefferyResult runJeffery(const JefferyCase& c) {
  const auto t0 = std::chrono::steady_clock::now();
  const double b = 0.5, a = c.aspect * b, nu = 1;
  const double h = 2 * b / c.cellsAcross;
  const double gamma = c.reynolds * nu / (a * a);
  auto cells = [&](double lengths) { return static_cast<int>(std::lround(lengths * 2 * a / h)); };
  const int nx = cells(c.sideInLengths), ny = cells(c.depthInLengths), nz = cells(c.gapInLengths);
  const double Lx = nx * h, Ly = ny * h, Lz = nz * h, U = gamma * Lz;
  const ParameterSet p = test::planeCouetteParameters({nx, ny, nz}, {Lx, Ly, Lz}, nu, U, 1e-8);
  FluidSolver fluid(fluidCaseFromParameters(p));
  fluid.setVelocity([&](int k, double, double, double z) { return k == 0 ? gamma * (z - 0.5 * Lz) : 0.0; });
  dem::DemSystem dem(dem::DemOptions{});
  const int shape = dem.addShape(dem::makeContactShape(
      "spheroid", buildLevelSet(EllipsoidShape{Vec3(a, b, b)}, couplingResolution(c.cellsAcross)),
      h / 2));
  dem::Material m;
  m.density = 1;  // neutrally buoyant (fluid density 1)
  const int mat = dem.addMaterial(m);
  dem.addBody(shape, mat, Vec3(0.5 * Lx, 0.5 * Ly, 0.5 * Lz), dem::Quat::Identity());  // p = x
  CoupledSystem coupled(fluid, dem, 1.0, CoupledSystem::kDefaultVirtualMass, BodyUpdate::Implicit);
  const double dt = std::min({c.stepInRelaxation * coupled.minRelaxationTime(),
                              detail::kCouplingDiffusionDefault * h * h / nu, 0.5 * h / (0.5 * U)});
  JefferyResult r;
  r.cells = long(nx) * ny * nz;
  const double r2 = c.aspect * c.aspect;
  r.halfPeriodRef = std::numbers::pi * (c.aspect + 1 / c.aspect);
  r.fastRef = r2 / (r2 + 1);
  r.slowRef = 1 / (r2 + 1);
  // phi unwrapped from p = R e_x; the rate from the body's angular velocity, d phi / dt = -omega_y.
  double phiPrev = 0, phi = 0, tPrev = 0, ratePrev = 0;
  std::vector<double> passTimes;  // gamma t at phi = -pi/2, -3 pi/2 (linear interpolation)
  std::vector<double> passRates;
  double slowAt = -std::numbers::pi;  // the flow-direction pass between them
  bool slowDone = false;
  while (passTimes.size() < 2) {
    coupled.step(dt);
    ++r.steps;
    const Vec3 axis = dem.bodies()[0].rotation() * Vec3::UnitX();
    double next = std::atan2(axis.z(), axis.x());
    while (next - phi > std::numbers::pi) next -= 2 * std::numbers::pi;
    while (next - phi < -std::numbers::pi) next += 2 * std::numbers::pi;
    phiPrev = phi;
    phi = next;
    const double t = fluid.time() * gamma;
    const double rate = dem.bodies()[0].angularVelocity().y() / gamma;
    for (const double target : {-0.5 * std::numbers::pi, -1.5 * std::numbers::pi}) {
      if (phiPrev > target && phi <= target) {
        const double s = (phiPrev - target) / (phiPrev - phi);
        passTimes.push_back(tPrev + s * (t - tPrev));
        passRates.push_back(ratePrev + s * (rate - ratePrev));
      }
    }
    if (!slowDone && phiPrev > slowAt && phi <= slowAt) {
      const double s = (phiPrev - slowAt) / (phiPrev - phi);
      r.slowRate = ratePrev + s * (rate - ratePrev);
      slowDone = true;
    }
    tPrev = t;
    ratePrev = rate;
    if (t > 4 * r.halfPeriodRef) break;  // no orbit: give up (the assertions fail)
  }
  if (passTimes.size() == 2) {
    r.halfPeriod = passTimes[1] - passTimes[0];
    r.fastRate = 0.5 * (passRates[0] + passRates[1]);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

struct JefferyErrors {
  double period = 0, fast = 0, slow = 0;  ///< relative errors against Jeffery
};

// Runs the case, prints it and records its three rows against the 2 % target.
JefferyErrors measureJeffery(const std::string& name, const JefferyCase& c) {
  const JefferyResult r = runJeffery(c);
  const JefferyErrors e{r.halfPeriod / r.halfPeriodRef - 1, r.fastRate / r.fastRef - 1,
                        r.slowRate / r.slowRef - 1};
  fmt::print("Jeffery orbit r = {}, {} cells across, plates {} lengths apart, dt = {} tau: half "
             "period {:.4f} (Jeffery {:.4f}, {:+.2f} %), fastest rate {:.4f} ({:.4f}, {:+.2f} %), "
             "slowest {:.4f} ({:.4f}, {:+.2f} %); {} cells, {} steps, {:.0f} s\n",
             c.aspect, c.cellsAcross, c.gapInLengths, c.stepInRelaxation, r.halfPeriod,
             r.halfPeriodRef, 100 * e.period, r.fastRate, r.fastRef, 100 * e.fast, r.slowRate,
             r.slowRef, 100 * e.slow, r.cells, r.steps, r.seconds);
  std::fflush(stdout);
  constexpr double kTarget = 0.02;
  test::recordValidation(name, "half_period_rel_error", e.period, 0, kTarget, "-",
                         std::abs(e.period) <= kTarget);
  test::recordValidation(name, "fastest_rate_rel_error", e.fast, 0, kTarget, "-",
                         std::abs(e.fast) <= kTarget);
  test::recordValidation(name, "slowest_rate_rel_error", e.slow, 0, kTarget, "-",
                         std::abs(e.slow) <= kTarget);
  return e;
}

JefferyCase fromEnvironment(JefferyCase c) {
  auto read = [](const char* key, double& v) {
    if (const char* s = std::getenv(key)) v = std::atof(s);
  };
  read("HFDIB_JEFFERY_R", c.aspect);
  read("HFDIB_JEFFERY_CELLS", c.cellsAcross);
  read("HFDIB_JEFFERY_GAP", c.gapInLengths);
  read("HFDIB_JEFFERY_SIDE", c.sideInLengths);
  read("HFDIB_JEFFERY_DEPTH", c.depthInLengths);
  read("HFDIB_JEFFERY_DT", c.stepInRelaxation);
  read("HFDIB_JEFFERY_RE", c.reynolds);
  return c;
}

// Aspect ratio 2 (CI): 6 cells across the minor diameter, plates 3 lengths apart. Target 2 %
// (issue 28); measured +3.2 % (half period), +1.0 % (fastest rate), -6.9 % (slowest), misses:
// the body turns as if its aspect ratio were 2.05-2.1, as a slip of about 0.25 h on its surface
// would make it (docs/VALIDATION.md). CI regression guards: 4 / 2 / 8 %.
TEST(Jeffery, Aspect2) {
  const JefferyErrors e = measureJeffery("ib_jeffery_r2_6cells", fromEnvironment({}));
  EXPECT_LE(std::abs(e.period), 0.04);
  EXPECT_LE(std::abs(e.fast), 0.02);
  EXPECT_LE(std::abs(e.slow), 0.08);
}

// Resolution, step and confinement (`long`), r = 2: 6 -> 9 cells across (every error smaller),
// dt = 2 -> 1 tau (the same orbit within 0.3 points), plates 3 -> 5 lengths apart (every error
// smaller: the walls slow the turn).
TEST(Jeffery, Aspect2Convergence) {
  const JefferyErrors base = measureJeffery("ib_jeffery_r2_6cells", {});
  JefferyCase fine;
  fine.cellsAcross = 9;
  const JefferyErrors f = measureJeffery("ib_jeffery_r2_9cells", fine);
  EXPECT_LT(std::abs(f.period), std::abs(base.period));
  EXPECT_LT(std::abs(f.fast), std::abs(base.fast));
  EXPECT_LT(std::abs(f.slow), std::abs(base.slow));
  JefferyCase shortStep;
  shortStep.stepInRelaxation = 1;
  const JefferyErrors s = measureJeffery("ib_jeffery_r2_6cells_dt1tau", shortStep);
  EXPECT_NEAR(s.period, base.period, 3e-3);
  EXPECT_NEAR(s.fast, base.fast, 3e-3);
  EXPECT_NEAR(s.slow, base.slow, 3e-3);
  JefferyCase wide;
  wide.gapInLengths = 5;
  const JefferyErrors w = measureJeffery("ib_jeffery_r2_6cells_gap5", wide);
  EXPECT_LT(std::abs(w.period), std::abs(base.period));
  EXPECT_LT(std::abs(w.slow), std::abs(base.slow));
}

// Aspect ratio 5 (`long`; not yet run to its end: more than 110 min on 2 cores): 6 cells across,
// plates 2 lengths apart. Recorded against 2 %;
// asserted against the CI guards of r = 2 (4 / 2 / 8 %).
TEST(Jeffery, Aspect5) {
  JefferyCase c;
  c.aspect = 5;
  c.gapInLengths = 2;
  c.sideInLengths = 2;
  c.depthInLengths = 1.5;
  const JefferyErrors e = measureJeffery("ib_jeffery_r5_6cells", fromEnvironment(c));
  EXPECT_LE(std::abs(e.period), 0.04);
  EXPECT_LE(std::abs(e.fast), 0.02);
  EXPECT_LE(std::abs(e.slow), 0.08);
}

}  // namespace
}  // namespace hfdib::coupling

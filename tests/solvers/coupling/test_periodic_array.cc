// Validation: Stokes flow through a simple cubic array of fixed spheres (one sphere in a triply
// periodic box, driven by a uniform body force g). Independent reference: the dimensionless drag
// K = F / (6 pi mu a U) of Hasimoto (1959, J. Fluid Mech. 5:317) as extended by Sangani & Acrivos
// (1982, Int. J. Multiphase Flow 8:343),
//   1/K = 1 - 1.7601 c^(1/3) + c - 1.5593 c^2 + 3.9799 c^(8/3) - 3.0734 c^(10/3),
// c = solid fraction, U = superficial velocity (flux per unit cross-section). At steady state the
// force on the sphere is F = rho g L^3 (momentum balance of the cell); the test measures U, i.e.
// how well the forcing holds the no-slip surface, and checks the momentum-exchange force against
// rho g L^3. Re = U D / nu ~ 0.01 (Stokes regime: inertia changes K by O(Re), < 1e-3).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "geometry/Shapes.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

namespace hfdib::coupling {
namespace {

double hasimotoK(double c) {
  const double x = std::cbrt(c);
  return 1 / (1 - 1.7601 * x + c - 1.5593 * c * c + 3.9799 * std::pow(x, 8) -
              3.0734 * std::pow(x, 10));
}

/// The triply periodic cube of n^3 cells and side L, viscosity nu, driven by a body force g along
/// x, with solver tolerances 1e-9 (all tests of this file).
FluidCase periodicBox(int n, double L, double nu, double g) {
  ParameterSet p = makeParameterSet();
  for (const std::string& o :
       {fmt::format("domain.cells=[{},{},{}]", n, n, n),
        fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", L, L, L),
        fmt::format("fluid.viscosity={}", nu), fmt::format("fluid.body_force=[{},0,0]", g),
        std::string("pressure.tolerance=1e-9"), std::string("momentum.tolerance=1e-9")})
    p.applyOverride(o);
  for (const char* f : {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"})
    p.applyOverride(fmt::format("boundary.{}.type=periodic", f));
  return fluidCaseFromParameters(p);
}

struct ArrayResult {
  double k = 0, kRef = 0, forceRatio = 0, seconds = 0;
  long steps = 0;
};

ArrayResult runArray(double cellsPerDiameter, double boxInDiameters) {
  const double D = 1, R = 0.5, nu = 1, g = 1e-3;
  const int n = static_cast<int>(std::lround(boxInDiameters * cellsPerDiameter));
  const double h = D / cellsPerDiameter, L = n * h;
  FluidSolver solver(periodicBox(n, L, nu, g));
  const char* mode = std::getenv("HFDIB_IB_MODE");
  ImmersedBoundary ib(solver.mac(), 1.0,
                      mode && std::string(mode) == "volume" ? ForcingMode::Volume
                                                            : ForcingMode::Interpolated);
  std::vector<ImmersedBody> bodies(1);
  bodies[0].levelSet = buildLevelSet(SphereShape{R}, couplingResolution(cellsPerDiameter));
  bodies[0].pose.position_m = Vec3(0.5 * L, 0.5 * L, 0.5 * L);
  ib.project(bodies);
  // The mean flow relaxes to its steady value with the time constant rho L^3 / (6 pi mu R K)
  // ~ 0.28 L^2 / nu, so starting from rest takes ~3 L^2 / nu. It starts instead from the uniform
  // superficial velocity of the reference drag (the steady state does not depend on the start;
  // the run continues until the steadiness stop or 1.5 L^2 / nu, > 5 time constants).
  const double cRef = 4.0 / 3.0 * std::numbers::pi * R * R * R / (L * L * L);
  const double u0 = g * L * L * L / (6 * std::numbers::pi * nu * R * hasimotoK(cRef));
  solver.setVelocity([&](int a, double, double, double) { return a == 0 ? u0 : 0.0; });
  solver.setSource([&](FaceField& rhs, double dt) { ib.addSource(rhs, dt); });
  solver.setForcing([&](FaceField& u, double dt) { ib.applyForcing(u, dt, bodies); });
  // Time step: nu dt / h^2 <= 0.25. The no-slip error of the forcing grows with dt (the projection
  // after the forcing moves the interface velocity by dt grad phi): at 8 cells per diameter,
  // L = 4 D, K is -8.3 % at nu dt / h^2 = 1 and +1.0 % at 0.25 (docs/VALIDATION.md).
  const double dm = std::getenv("HFDIB_ARRAY_DM") ? std::atof(std::getenv("HFDIB_ARRAY_DM")) : 0.25;
  const double tEnd = std::getenv("HFDIB_ARRAY_T") ? std::atof(std::getenv("HFDIB_ARRAY_T")) : 1.5;
  const auto r = test::advance(solver, tEnd * L * L / nu, 1e-2, 0.5, dm, 0, 1e-8);
  // Superficial velocity: the flux through the plane x = 0 per unit area.
  double flux = 0;
  const auto& topo = solver.topology();
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) flux += solver.velocity()[0][topo.cellIndex(0, j, k)];
  const double U = flux / (n * n);
  const double F = g * L * L * L;  // rho = 1
  ArrayResult out;
  out.k = F / (6 * std::numbers::pi * nu * R * U);
  out.kRef = hasimotoK(4.0 / 3.0 * std::numbers::pi * R * R * R / (L * L * L));
  out.forceRatio = ib.loads()[0].force.x() / F;
  out.steps = r.steps;
  out.seconds = r.wallSeconds;
  return out;
}

void checkArray(double cpd, double boxInDiameters) {
  const ArrayResult r = runArray(cpd, boxInDiameters);
  const double err = r.k / r.kRef - 1;
  fmt::print("simple cubic array, L = {} D, {} cells/D: K {:.4f} (Hasimoto {:.4f}, {:+.2f} %), "
             "forcing force / (rho g L^3) {:.6f}, {} steps, {:.1f} s\n",
             boxInDiameters, cpd, r.k, r.kRef, 100 * err, r.forceRatio, r.steps, r.seconds);
  std::fflush(stdout);
  const std::string name = fmt::format("ib_periodic_array_L{}D_{}cpd",
                                       static_cast<int>(boxInDiameters), static_cast<int>(cpd));
  // Momentum exchange: at steady state the forcing carries the whole body force (1e-3: the mean
  // flow may still relax by ~1e-4 of itself at the end of the run).
  test::recordValidation(name, "force_over_body_force", r.forceRatio, 1.0, 1e-3, "-",
                         std::abs(r.forceRatio - 1) <= 1e-3);
  EXPECT_NEAR(r.forceRatio, 1.0, 1e-3);
  // Drag within 3 %, the drag tolerance (measured +1.0 % at 8 cells per diameter, L = 4 D).
  test::recordValidation(name, "drag_K_rel_error", err, 0, 0.03, "-", std::abs(err) <= 0.03);
  EXPECT_LE(std::abs(err), 0.03);
}

// Two fixed spheres 0.2 cells apart across the flow in the array's cell: their forcing bands
// overlap, so faces carry a source from each body. Momentum balance (exact at steady state): the
// two forces add up to rho g L^3; by symmetry they are equal.
TEST(PeriodicArray, TwoNearlyTouchingSpheres) {
  const double D = 1, R = 0.5, nu = 1, g = 1e-3, cpd = 8;
  const int n = 24;
  const double h = D / cpd, L = n * h;
  FluidSolver solver(periodicBox(n, L, nu, g));
  ImmersedBoundary ib(solver.mac(), 1.0);
  std::vector<ImmersedBody> bodies(2);
  const double offset = R + 0.1 * h;  // centre to the symmetry plane
  for (int b = 0; b < 2; ++b) {
    bodies[b].levelSet = buildLevelSet(SphereShape{R}, couplingResolution(cpd));
    bodies[b].pose.position_m = Vec3(0.5 * L, 0.5 * L + (b ? offset : -offset), 0.5 * L);
  }
  ib.project(bodies);
  solver.setSource([&](FaceField& rhs, double dt) { ib.addSource(rhs, dt); });
  solver.setForcing([&](FaceField& u, double dt) { ib.applyForcing(u, dt, bodies); });
  test::advance(solver, 1.0 * L * L / nu, 1e-2, 0.5, 0.25, 0, 1e-8);
  const double F = g * L * L * L;
  const double f0 = ib.loads()[0].force.x() / F, f1 = ib.loads()[1].force.x() / F;
  fmt::print("two spheres 0.2 h apart: F / (rho g L^3) = {:.6f} + {:.6f} = {:.6f}\n", f0, f1, f0 + f1);
  std::fflush(stdout);
  // 1e-3 as for the single sphere (the mean flow is still relaxing by ~1e-4 at the end).
  test::recordValidation("ib_two_spheres_0.2h_8cpd", "force_sum_over_body_force", f0 + f1, 1.0, 1e-3,
                         "-", std::abs(f0 + f1 - 1) <= 1e-3);
  EXPECT_NEAR(f0 + f1, 1.0, 1e-3);
  EXPECT_NEAR(f0, f1, 1e-3);
}

// Galilean invariance of the moving-body forcing: the array at Re ~ 1.4 is first brought to a
// steady state with the sphere fixed; then the whole flow is shifted by V = -U (the fluid far from
// the sphere comes nearly to rest, as around a settling sphere) and the sphere translates at V
// through the grid for 0.7 D, ~0.05 cells per step like the settling cases. In the sphere's frame
// nothing changed, so the force must stay rho g L^3, step by step: a forcing that is not a
// continuous function of the body position shows here as force spikes (+-100 % before the
// weight ramp of ForcingMode::Interpolated).
struct GalileanResult {
  double forceFixed = 0, forceMoving = 0, maxDeviation = 0, uFixed = 0, uRelMoving = 0;
  double maxFreeDrift = 0;  ///< max |V / V0 - 1| of the free sphere
  long movingSteps = 0;
};

GalileanResult runGalilean(double cellsPerDiameter, double boxInDiameters, double g) {
  const double D = 1, R = 0.5, nu = 1;
  const int n = static_cast<int>(std::lround(boxInDiameters * cellsPerDiameter));
  const double h = D / cellsPerDiameter, L = n * h;
  FluidSolver solver(periodicBox(n, L, nu, g));
  ImmersedBoundary ib(solver.mac(), 1.0);
  std::vector<ImmersedBody> bodies(1);
  bodies[0].levelSet = buildLevelSet(SphereShape{R}, couplingResolution(cellsPerDiameter));
  // Off-centre start, so that the 0.7 D of travel stays clear of the periodic seam (the cover
  // does not wrap).
  Vec3 x0(0.5 * L + 0.35 * D, 0.5 * L, 0.5 * L);
  bodies[0].pose.position_m = x0;
  ib.project(bodies);
  const double cRef = 4.0 / 3.0 * std::numbers::pi * R * R * R / (L * L * L);
  const double u0 = g * L * L * L / (6 * std::numbers::pi * nu * R * hasimotoK(cRef));
  solver.setVelocity([&](int a, double, double, double) { return a == 0 ? u0 : 0.0; });
  bool moving = false, shift = false;
  double V = 0, tStart = 0;
  solver.setSource([&](FaceField& rhs, double dt) { ib.addSource(rhs, dt); });
  solver.setForcing([&](FaceField& u, double dt) {
    if (moving) {
      if (shift) {  // the Galilean shift of the whole field, once
        for (double& v : u[0]) v += V;
        shift = false;
      }
      bodies[0].velocity = Vec3(V, 0, 0);
      bodies[0].pose.position_m = x0 + Vec3(V * (solver.time() - tStart), 0, 0);
      ib.project(bodies);
    }
    ib.applyForcing(u, dt, bodies);
  });
  const auto& topo = solver.topology();
  auto flux = [&] {
    double sum = 0;
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) sum += solver.velocity()[0][topo.cellIndex(0, j, k)];
    return sum / (n * n);
  };
  const double dm = std::getenv("HFDIB_ARRAY_GDM") ? std::atof(std::getenv("HFDIB_ARRAY_GDM")) : 0.25;
  const double dt = dm * h * h / nu;
  test::advance(solver, 1.5 * L * L / nu, 1.0, 0.5, dm, dt, 1e-8);
  GalileanResult out;
  out.uFixed = flux();
  const double F = g * L * L * L;
  out.forceFixed = ib.loads()[0].force.x() / F;
  moving = shift = true;
  V = -out.uFixed;
  tStart = solver.time();
  const long steps = static_cast<long>(0.7 * D / (std::abs(V) * dt)), skip = 10;
  double fSum = 0, uSum = 0;
  for (long s = 0; s < steps; ++s) {
    solver.step(dt);
    const double f = ib.loads()[0].force.x() / F;
    // The first steps carry the shift's inconsistent advection history (AB2).
    if (s >= skip) {
      fSum += f;
      uSum += flux() - V;
      out.maxDeviation = std::max(out.maxDeviation, std::abs(f - out.forceFixed));
    }
    if (std::getenv("HFDIB_ARRAY_TRACE") && s % 10 == 0)
      fmt::print("  moving step {} x {:.4f} F/(rho g L^3) {:.5f} U_rel {:.5f}\n", s,
                 bodies[0].pose.position_m.x(), f, flux() - V);
  }
  // Then the sphere is set free, with the mass of ten Cate's nylon sphere in silicone oil E1
  // (rho_p / rho_f = 1.155) and an external force -rho g L^3 that balances the steady drag, its
  // velocity integrated explicitly from the momentum-exchange force as in CoupledSystem: it must
  // keep its speed (tests the internal-fluid term and the explicit coupling).
  const double volume = 4.0 / 3.0 * std::numbers::pi * R * R * R, mass = 1.155 * volume;
  for (long s = 0; s < 200; ++s) {
    solver.step(dt);
    V += dt * (ib.loads()[0].force.x() - F) / mass;
    x0 = bodies[0].pose.position_m;
    tStart = solver.time();
    out.maxFreeDrift = std::max(out.maxFreeDrift, std::abs(V / out.uFixed + 1));
    if (std::getenv("HFDIB_ARRAY_TRACE") && s % 10 == 0)
      fmt::print("  free step {} V/V0 {:.5f} F/(rho g L^3) {:.5f}\n", s, -V / out.uFixed,
                 ib.loads()[0].force.x() / F);
  }
  out.movingSteps = steps - skip;
  out.forceMoving = fSum / out.movingSteps;
  out.uRelMoving = uSum / out.movingSteps;
  return out;
}

// CI: 24^3 cells, 8 cells per diameter.
TEST(PeriodicArray, GalileanInvariance) {
  const GalileanResult r =
      runGalilean(8, 3, std::getenv("HFDIB_ARRAY_G") ? std::atof(std::getenv("HFDIB_ARRAY_G")) : 0.9);
  fmt::print("Galilean invariance, Re {:.3f}: F / (rho g L^3) fixed {:.5f}, moving {:.5f} (mean over {} "
             "steps), largest step deviation {:.4f}; U_rel {:.5f}; free sphere speed drift {:.2e}\n",
             r.uFixed, r.forceFixed, r.forceMoving, r.movingSteps, r.maxDeviation, r.uRelMoving,
             r.maxFreeDrift);
  std::fflush(stdout);
  // Mean within 1 % (measured -0.4 %: the relative flow relaxes slightly as the sphere crosses
  // cells); each step within 3 % (measured 0.7 %; the weight ramp's purpose).
  const double meanErr = r.forceMoving - r.forceFixed;
  test::recordValidation("ib_galilean_sphere_8cpd", "moving_force_rel_error", meanErr, 0, 0.01, "-",
                         std::abs(meanErr) <= 0.01);
  test::recordValidation("ib_galilean_sphere_8cpd", "max_step_force_deviation", r.maxDeviation, 0,
                         0.03, "-", r.maxDeviation <= 0.03);
  EXPECT_LE(std::abs(meanErr), 0.01);
  EXPECT_LE(r.maxDeviation, 0.03);
  // Free sphere: speed kept within 0.5 % over 200 steps (measured 1.6e-3).
  test::recordValidation("ib_galilean_sphere_8cpd", "free_sphere_speed_drift", r.maxFreeDrift, 0,
                         5e-3, "-", r.maxFreeDrift <= 5e-3);
  EXPECT_LE(r.maxFreeDrift, 5e-3);
}

// CI: a 3 D cell (c = 0.019) at 8 cells per diameter, 24^3 cells.
TEST(PeriodicArray, Coarse) { checkArray(8, 3); }
TEST(PeriodicArray, Medium) { checkArray(8, 4); }
TEST(PeriodicArray, Fine) { checkArray(16, 4); }

}  // namespace
}  // namespace hfdib::coupling

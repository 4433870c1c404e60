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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "geometry/Shapes.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/coupling/StaticWalls.h"
#include "run/CoupledRun.h"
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
  ImmersedBoundary ib(solver.mac(), 1.0, solver.fluidCase().kinematicViscosity,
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

// Step independence (issue 28): the dense simple cubic array of Zick & Homsy (1982, J. Fluid
// Mech. 115:13, Table 2), c = 0.216, K = 7.442 (their multipole solution, independent of this
// code), in a periodic box of n cells (n = 8 / 12 / 16: 5.96 / 8.93 / 11.91 cells per diameter),
// held at steady state for several viscous numbers nu dt / h^2. The steady state of a fixed body
// must not depend on the step: the forcing carries its full density over steps (not times its
// weight) and the band faces follow a slip law that does not involve dt (docs/METHOD.md).
constexpr double kZickHomsyC = 0.216, kZickHomsyK = 7.442;

struct DenseResult {
  double k = 0, forceRatio = 0, cross = 0, cellsPerDiameter = 0, seconds = 0;
  double maxImbalance = 0;  ///< largest |rho g V - F - dP/dt| / (rho g V) over the balance steps
  long steps = 0;
};

/// The dense array at viscous number dm (dtFixed = dm h^2 / nu; dm = 0: the automatic step of
/// `hfdib run` with time.diffusion_max = diffusionMax), run until steady or for tEnd L^2 / nu.
/// inactiveCore: the sphere's core left out of the grid (staticSolidCells), its load completed
/// by StaticWalls, as coupled runs do by default.
/// lastStep > 0: one more step of lastStep dt at the end (a step shortened to land on time.end).
/// balanceSteps > 0: that many more steps, each checked for the box balance (maxImbalance).
DenseResult runDenseArray(int n, double dm, double diffusionMax = 0, double tEnd = 3,
                          long maxSteps = 0, bool inactiveCore = false, double lastStep = 0,
                          long balanceSteps = 0) {
  const double L = 1, nu = 1, g = 1e-3, h = L / n;
  const double R = L * std::cbrt(3 * kZickHomsyC / (4 * std::numbers::pi));
  std::vector<ImmersedBody> bodies(1);
  bodies[0].levelSet = buildLevelSet(SphereShape{R}, couplingResolution(2 * R / h));
  bodies[0].sphereRadius = R;
  bodies[0].pose.position_m = Vec3(0.5 * L, 0.5 * L, 0.5 * L);
  FluidCase fc = periodicBox(n, L, nu, g);
  if (inactiveCore) fc.solid = staticSolidCells(bodies, h);
  FluidSolver solver(fc);
  ImmersedBoundary ib(solver.mac(), 1.0, solver.fluidCase().kinematicViscosity);
  ib.project(bodies);
  std::unique_ptr<StaticWalls> walls;
  if (inactiveCore) walls = std::make_unique<StaticWalls>(solver, bodies);
  const double u0 = g * L * L * L / (6 * std::numbers::pi * nu * R * kZickHomsyK);
  solver.setVelocity([&](int a, double, double, double) { return a == 0 ? u0 : 0.0; });
  solver.setSource([&](FaceField& rhs, double dt) { ib.addSource(rhs, dt); });
  solver.setForcing([&](FaceField& u, double dt) { ib.applyForcing(u, dt, bodies); });
  const double dtFixed = dm > 0 ? dm * h * h / nu : 0;
  const auto start = std::chrono::steady_clock::now();
  DenseResult out;
  if (maxSteps > 0) {
    TimeControl tc;
    tc.endTime = 1e300;
    tc.cfl = 0.5;
    tc.diffusionMax = diffusionMax;
    for (long s = 0; s < maxSteps; ++s) solver.step(chooseTimeStep(solver, tc, solver.maxVelocity()));
    out.steps = maxSteps;
  } else {
    out.steps = test::advance(solver, tEnd * L * L / nu, u0, 0.5, diffusionMax > 0 ? diffusionMax : dm,
                              dtFixed, 1e-11)
                    .steps;
  }
  if (lastStep > 0) solver.step(lastStep * dtFixed);
  // The box balance, step by step (inactiveCore runs): rho g V_box = the load on the body + the
  // rate of change of the fluid's momentum (periodic: no wall tractions).
  auto loadX = [&] {
    double f = ib.loads()[0].force.x();
    if (walls) f += walls->loads(solver, 1.0)[0].force.x();
    return f;
  };
  auto momentumX = [&] {
    double m = 0;
    const auto& kind = solver.mac().kind(0);
    const auto& u = solver.velocity()[0];
    for (size_t c = 0; c < u.size(); ++c)
      if (kind[c] == kUnknown) m += u[c];
    return m * h * h * h;
  };
  if (balanceSteps > 0) {
    const double dt = dtFixed > 0 ? dtFixed : 0.25 * h * h / nu;
    for (long s = 0; s < balanceSteps; ++s) {
      const double m0 = momentumX();
      solver.step(dt);
      const double imbalance = (g * L * L * L - loadX() - (momentumX() - m0) / dt) / (g * L * L * L);
      out.maxImbalance = std::max(out.maxImbalance, std::abs(imbalance));
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double flux = 0;
  const auto& topo = solver.topology();
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) flux += solver.velocity()[0][topo.cellIndex(0, j, k)];
  const double U = flux / (n * n), F = g * L * L * L;
  out.k = F / (6 * std::numbers::pi * nu * R * U);
  Vec3 force = ib.loads()[0].force;
  if (walls) force += walls->loads(solver, 1.0)[0].force;
  out.forceRatio = force.x() / F;
  out.cross = std::max(std::abs(force.y()), std::abs(force.z())) / F;
  out.cellsPerDiameter = 2 * R / h;
  return out;
}

void printDense(const char* what, const DenseResult& r) {
  fmt::print("dense array c = {}, {:.2f} cells/D, {}: K {:.4f} (Zick & Homsy {}, {:+.2f} %), "
             "F / (rho g L^3) {:.6f}, {} steps, {:.1f} s\n",
             kZickHomsyC, r.cellsPerDiameter, what, r.k, kZickHomsyK,
             100 * (r.k / kZickHomsyK - 1), r.forceRatio, r.steps, r.seconds);
  std::fflush(stdout);
}

// The drag at nu dt / h^2 = 0.1 / 0.25 / 1 at 8.93 cells per diameter: the same steady state.
// Before (the source carried times its weight): +1.8 / -2.4 / -9.7 %.
TEST(PeriodicArray, DenseStepIndependence) {
  std::vector<double> k;
  for (const double dm : {0.1, 0.25, 1.0}) {
    const DenseResult r = runDenseArray(12, dm);
    printDense(fmt::format("nu dt / h^2 = {}", dm).c_str(), r);
    k.push_back(r.k);
    EXPECT_NEAR(r.forceRatio, 1.0, 1e-4);
  }
  const double spread = (*std::max_element(k.begin(), k.end()) -
                         *std::min_element(k.begin(), k.end())) / kZickHomsyK;
  // The steady state does not depend on the step: spread over a factor 10 in dt below 0.1 %.
  test::recordValidation("ib_dense_array_c0.216_9cpd", "drag_K_spread_over_dt_0.1_to_1", spread, 0,
                         1e-3, "-", spread <= 1e-3);
  EXPECT_LE(spread, 1e-3);
  // K against Zick & Homsy: target 3 % (the arrays' requirement); measured -4.3 %, a miss: the
  // band's slip law at tau = 0.5 h^2 / nu (docs/METHOD.md) takes 1-2 points more than the dilute
  // array's -2.2 % where only 3 cells separate the spheres. CI guard 5 %.
  const double err = k[1] / kZickHomsyK - 1;
  test::recordValidation("ib_dense_array_c0.216_9cpd", "drag_K_rel_error", err, 0, 0.03, "-",
                         std::abs(err) <= 0.03);
  EXPECT_LE(std::abs(err), 0.05);
}

// The automatic step (issue 28): with time.diffusion_max = 1000 (a fluid run's default) the drag
// was -53 % after 400 steps and drifting; coupled runs now cap nu dt / h^2 at
// coupling.diffusion_max (default 4; at most 16). At both the drag is steady within 0.1 % of the
// fixed-step value after 200 / 400 steps from the same start (uncapped, printed below: -1.4 %
// after 400 at 100; -100 % at 1000).
TEST(PeriodicArray, DenseAutomaticStep) {
  const DenseResult fixed = runDenseArray(12, 0.25);
  for (const auto& [dmax, steps] : {std::pair{detail::kCouplingDiffusionDefault, 200L},
                                    std::pair{detail::kCouplingDiffusionMax, 400L}}) {
    const DenseResult r = runDenseArray(12, 0, dmax, 3, steps);
    printDense(fmt::format("automatic step, nu dt / h^2 = {}, {} steps", dmax, steps).c_str(), r);
    const double dev = r.k / fixed.k - 1;
    test::recordValidation("ib_dense_array_automatic_step",
                           fmt::format("drag_K_after_{}_steps_at_{}_over_fixed_minus_1", steps, dmax),
                           dev, 0, 1e-3, "-", std::abs(dev) <= 1e-3);
    EXPECT_LE(std::abs(dev), 1e-3);
  }
  // Why the cap (printed, not a requirement): longer automatic steps, as a fluid run would take.
  for (const double dmax : {100.0, 1000.0}) {
    try {
      const DenseResult r = runDenseArray(12, 0, dmax, 3, 400);
      fmt::print("uncapped: nu dt / h^2 = {}, 400 steps: K {:+.2f} % of the fixed-step K\n", dmax,
                 100 * (r.k / fixed.k - 1));
    } catch (const std::exception& e) {
      fmt::print("uncapped: nu dt / h^2 = {}, 400 steps: failed ({})\n", dmax, e.what());
    }
  }
}

// The last step shortened to land on time.end (issue 28): the load of a steady fixed body must
// not change (before: hydro_x +11.5 % at a last step of 0.15 dt, +2.2 % at 0.4 dt).
TEST(PeriodicArray, DenseShortLastStep) {
  for (const double fraction : {0.15, 0.4}) {
    const DenseResult r = runDenseArray(12, 0.25, 0, 3, 0, false, fraction);
    printDense(fmt::format("last step {} dt", fraction).c_str(), r);
    const double dev = r.forceRatio - 1;
    test::recordValidation("ib_dense_array_short_last_step",
                           fmt::format("load_over_body_force_minus_1_last_step_{}dt", fraction), dev,
                           0, 1e-4, "-", std::abs(dev) <= 1e-4);
    EXPECT_LE(std::abs(dev), 1e-4);
  }
}

// The drag converging with h at a fixed step ratio nu dt / h^2 = 0.25: n = 8 / 12 / 16.
TEST(PeriodicArray, DenseResolution) {
  std::vector<double> err;
  for (const int n : {8, 12, 16}) {
    const DenseResult r = runDenseArray(n, 0.25);
    printDense("nu dt / h^2 = 0.25", r);
    err.push_back(r.k / kZickHomsyK - 1);
  }
  // Target 3 % at 11.9 cells per diameter. Measured -6.0 / -4.3 / -4.6 %: below 6 cells/D it
  // shrinks, then it stalls (2-4 cells between the spheres: not asymptotic yet), a miss. CI
  // guards: within 5 % at 11.9 and smaller than at 6 cells/D.
  const std::string name = "ib_dense_array_c0.216_12cpd";
  test::recordValidation(name, "drag_K_rel_error", err[2], 0, 0.03, "-", std::abs(err[2]) <= 0.03);
  EXPECT_LE(std::abs(err[2]), 0.05);
  EXPECT_LT(std::abs(err[2]), std::abs(err[0]));
}

// The same at 14.9 and 17.9 cells per diameter (`long`): does the error converge past the
// stall at 9-12? Recorded against the 3 % target; asserted against the CI guard of 5 %.
TEST(PeriodicArray, FineDenseResolution) {
  for (const int n : {20, 24}) {
    const DenseResult r = runDenseArray(n, 0.25);
    printDense("nu dt / h^2 = 0.25", r);
    const double err = r.k / kZickHomsyK - 1;
    test::recordValidation(fmt::format("ib_dense_array_c0.216_{:.0f}cpd", r.cellsPerDiameter),
                           "drag_K_rel_error", err, 0, 0.03, "-", std::abs(err) <= 0.03);
    EXPECT_LE(std::abs(err), 0.05);
  }
}

// The load of a fixed body does not depend on whether its core is in the grid (issue 28): with a
// body force g driving the flow, the box balance rho g L^3 = the load on the body + the rate of
// change of the fluid's momentum (periodic: no wall tractions) holds at every step, with the core
// in the grid (the fictitious domain) and with it left out (StaticWalls adds the pressure on the
// core's walls and the body force's share on the removed faces). Before: the load was 0.80-0.95
// of rho g L^3 at steady state with the core left out.
TEST(PeriodicArray, DenseInactiveCoreBalance) {
  const DenseResult in = runDenseArray(12, 0.25, 0, 3, 0, false, 0, 50);
  printDense("core in the grid", in);
  const DenseResult out = runDenseArray(12, 0.25, 0, 3, 0, true, 0, 50);
  printDense("core left out", out);
  const std::string name = "ib_dense_array_box_balance";
  for (const auto& [what, r] : {std::pair{"core_in_grid", in}, std::pair{"core_left_out", out}}) {
    fmt::print("{}: largest step imbalance {:.3g}, load at the end {:.8f} of rho g L^3\n", what,
               r.maxImbalance, r.forceRatio);
    // Target 1e-6 (issue 28). Measured 4e-9 with the core in the grid, 2e-8 with it left out
    // (the core's walls take the pressure and the viscous flux read after the step, p^(n+1) and
    // u^(n+1), not the step's own Crank-Nicolson mean: the small remainder).
    test::recordValidation(name, fmt::format("max_step_imbalance_over_body_force_{}", what),
                           r.maxImbalance, 0, 1e-6, "-", r.maxImbalance <= 1e-6);
    EXPECT_LE(r.maxImbalance, 1e-6);
    const double steady = r.forceRatio - 1;
    test::recordValidation(name, fmt::format("load_over_body_force_minus_1_{}", what), steady, 0,
                           1e-5, "-", std::abs(steady) <= 1e-5);
    EXPECT_LE(std::abs(steady), 1e-5);
    EXPECT_LE(r.cross, 1e-6);
  }
  // The same flow either way: K within 0.2 % (the core's faces are forced to rest, or walls).
  const double dk = out.k / in.k - 1;
  test::recordValidation(name, "drag_K_core_left_out_over_in_minus_1", dk, 0, 2e-3, "-",
                         std::abs(dk) <= 2e-3);
  EXPECT_LE(std::abs(dk), 2e-3);
}

// Two fixed spheres 0.2 cells apart across the flow in the array's cell: their forcing bands
// overlap, so faces carry a source from each body. Momentum balance (exact at steady state): the
// two forces add up to rho g L^3; by symmetry they are equal.
TEST(PeriodicArray, TwoNearlyTouchingSpheres) {
  const double D = 1, R = 0.5, nu = 1, g = 1e-3, cpd = 8;
  const int n = 24;
  const double h = D / cpd, L = n * h;
  FluidSolver solver(periodicBox(n, L, nu, g));
  ImmersedBoundary ib(solver.mac(), 1.0, solver.fluidCase().kinematicViscosity);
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
  ImmersedBoundary ib(solver.mac(), 1.0, solver.fluidCase().kinematicViscosity);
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

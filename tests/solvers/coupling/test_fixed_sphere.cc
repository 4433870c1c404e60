// Validation: drag of a fixed sphere in a uniform stream, against the standard drag correlations
// of ../shared/reference/drag_sphere.csv (Schiller & Naumann 1933; Clift, Grace & Weber 1978;
// both fits to experiments with a few per cent scatter), copied below with its source line.
// Velocity inlet at x = 0, pressure outlet at x = Lx, periodic sides of width W: the sphere sits
// in a square array of period W across the stream, so W is the domain-size parameter (the drag
// rises with D / W; two widths quantify it). Dimensionless: D = 1, U = 1, nu = 1 / Re. The drag
// is the momentum-exchange force of the forcing (ImmersedBoundary), run to a steady value.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "geometry/Shapes.h"
#include "run/StepRule.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/coupling/StaticWalls.h"
#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

namespace hfdib::coupling {
namespace {

// drag_sphere.csv: Re, C_D (Schiller-Naumann), C_D (Clift-Grace-Weber).
struct DragRow { double re, cdSN, cdCGW; };
constexpr DragRow kDrag[] = {{1, 27.60, 27.16}, {10, 4.151, 4.258}, {20, 2.610, 2.715},
                             {50, 1.538, 1.574}, {100, 1.092, 1.087}, {200, 0.806, 0.776}};

DragRow reference(double re) {
  for (const DragRow& r : kDrag)
    if (std::abs(r.re - re) < 1e-9) return r;
  throw std::runtime_error(fmt::format("Re = {} is not a row of drag_sphere.csv", re));
}

struct DragResult {
  double cd = 0, time = 0, seconds = 0, change = 0;
  long steps = 0, cells = 0;
};

DragResult runSphere(double re, double cellsPerDiameter, double widthInD, double lengthInD,
                     double upstreamInD = 4, bool inactiveInterior = false) {
  const auto t0 = std::chrono::steady_clock::now();
  const double D = 1, U = 1, nu = U * D / re, h = D / cellsPerDiameter;
  const int nx = static_cast<int>(std::lround(lengthInD * cellsPerDiameter));
  const int ny = static_cast<int>(std::lround(widthInD * cellsPerDiameter));
  ParameterSet p = makeParameterSet();
  for (const std::string& o :
       {fmt::format("domain.cells=[{},{},{}]", nx, ny, ny),
        fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", nx * h, ny * h, ny * h),
        fmt::format("fluid.viscosity={:.17g}", nu), std::string("boundary.x_min.type=inlet"),
        fmt::format("boundary.x_min.velocity=[{},0,0]", U), std::string("boundary.x_max.type=outlet"),
        std::string("boundary.y_min.type=periodic"), std::string("boundary.y_max.type=periodic"),
        std::string("boundary.z_min.type=periodic"), std::string("boundary.z_max.type=periodic")})
    p.applyOverride(o);
  std::vector<ImmersedBody> bodies(1);
  bodies[0].levelSet = buildLevelSet(SphereShape{0.5 * D}, couplingResolution(cellsPerDiameter));
  // upstreamInD behind the inlet; the rest of the box is wake.
  bodies[0].pose.position_m = Vec3(upstreamInD * D, 0.5 * ny * h, 0.5 * ny * h);
  FluidCase fc = fluidCaseFromParameters(p);
  if (inactiveInterior) fc.solid = staticSolidCells(bodies, h);
  FluidSolver solver(fc);
  ImmersedBoundary ib(solver.mac(), 1.0, solver.fluidCase().kinematicViscosity);
  ib.project(bodies);
  const StaticWalls walls(solver, bodies);  // none unless the interior was left out
  solver.setVelocity([&](int a, double, double, double) { return a == 0 ? U : 0.0; });
  solver.setSource([&](FaceField& rhs, double dt) { ib.addSource(rhs, dt); });
  solver.setForcing([&](FaceField& u, double dt) { ib.applyForcing(u, dt, bodies); });
  const double area = std::numbers::pi * D * D / 4;
  auto dragCoefficient = [&] {
    return (ib.loads()[0].force.x() + walls.loads(solver, 1.0)[0].force.x()) / (0.5 * U * U * area);
  };
  // CFL 0.5 and nu dt / h^2 <= 0.5. Steady when C_D changed by less than 2e-4 of itself over the
  // last convective time D / U (after 5 of them); at most 40 D / U, or 3 W^2 / nu at low Re (the
  // viscous time across the cell of the array).
  TimeControl tc;
  tc.cfl = 0.5;
  tc.diffusionMax = 0.5;
  const double tMax = std::max(40 * D / U, std::min(3 * widthInD * widthInD * D * D / nu, 200.0));
  DragResult r;
  double last = 0, nextCheck = D / U;
  while (solver.time() < tMax) {
    tc.endTime = tMax;
    solver.step(chooseTimeStep(solver, tc, solver.maxVelocity()));
    ++r.steps;
    if (solver.time() >= nextCheck) {
      const double cd = dragCoefficient();
      r.change = std::abs(cd - last) / std::abs(cd);
      if (std::getenv("HFDIB_SPHERE_TRACE"))
        fmt::print("  t {:.2f} C_D {:.5f} change {:.2e}\n", solver.time(), cd, r.change);
      std::fflush(stdout);
      if (solver.time() > 5 * D / U && r.change < 2e-4) break;
      last = cd;
      nextCheck += D / U;
    }
  }
  r.cd = dragCoefficient();
  r.time = solver.time();
  r.cells = static_cast<long>(solver.topology().fluidCount());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

double envOr(const char* key, double fallback) {
  const char* v = std::getenv(key);
  return v ? std::atof(v) : fallback;
}

// The assertion is against Clift, Grace & Weber, the standard drag curve; Schiller-Naumann is a
// simpler fit that lies 2-4 % below it at Re = 10-20 (both are printed and recorded).
void checkDrag(double re, double cpd, double width, double length, double tolerance,
               double upstream = 4) {
  const DragRow ref = reference(re);
  const DragResult r = runSphere(re, cpd, width, length, upstream);
  const double err = r.cd / ref.cdCGW - 1, errSN = r.cd / ref.cdSN - 1;
  fmt::print("fixed sphere Re {} at {} cells/D, box {} D x {} D^2, inlet {} D upstream: C_D "
             "{:.4f} (Clift-Grace-Weber {:.4f}, {:+.2f} %; Schiller-Naumann {:.4f}, {:+.2f} %), "
             "t = {:.1f} D/U, last change {:.1e}, {} steps, {} cells, {:.1f} s\n",
             re, cpd, length, width, upstream, r.cd, ref.cdCGW, 100 * err, ref.cdSN, 100 * errSN,
             r.time, r.change, r.steps, r.cells, r.seconds);
  std::fflush(stdout);
  const std::string name =
      upstream == 4 ? fmt::format("ib_fixed_sphere_Re{}_{}cpd_W{}D", re, cpd, width)
                    : fmt::format("ib_fixed_sphere_Re{}_{}cpd_W{}D_up{}D", re, cpd, width, upstream);
  test::recordValidation(name, "drag_rel_error_CGW", err, 0, tolerance, "-",
                         std::abs(err) <= tolerance);
  test::recordValidation(name, "drag_rel_error_SN", errSN, 0, tolerance + 0.04, "-",
                         std::abs(errSN) <= tolerance + 0.04);
  EXPECT_LE(std::abs(err), tolerance);
}

// CI: Re 20 at 8 cells per diameter in a 10 D x 10 D x 10 D box (512 000 cells). The limit is the
// issue's 3 % plus the blockage left at W = 10 D: C_D falls by 4.0 % from W = 5 D to 10 D
// (docs/VALIDATION.md); scaling as (D/W)^2, 1.3 % of it remains at 10 D; so 5 %.
TEST(FixedSphere, Re20) { checkDrag(20, 8, 10, 10, 0.05); }

// The static sphere's interior left out of the fluid grid (staticSolidCells: cells deeper than
// 1.5 h) against the full fictitious domain, Re 20 at 8 cells/D in a 5 D x 5 D x 8 D box: the same
// drag and fewer cells. The removed cells were forced to rest anyway and their faces towards the
// band become walls at rest, so C_D may change only by the slightly different pressure inside the
// body: 0.5 % (the issue names no figure; the fixed-sphere tolerance is 3-5 %).
TEST(FixedSphere, InactiveInterior) {
  const DragResult full = runSphere(20, 8, 5, 8), carved = runSphere(20, 8, 5, 8, 4, true);
  const double diff = carved.cd / full.cd - 1;
  fmt::print("fixed sphere Re 20, 8 cells/D, 5 D x 8 D: C_D {:.5f} with the interior active ({} "
             "cells, {} steps, {:.1f} s), {:.5f} without it ({} cells, {} steps, {:.1f} s): "
             "{:+.3f} %; {} cells fewer (sphere volume / h^3 = {:.0f})\n",
             full.cd, full.cells, full.steps, full.seconds, carved.cd, carved.cells, carved.steps,
             carved.seconds, 100 * diff, full.cells - carved.cells,
             std::numbers::pi / 6 * 8 * 8 * 8);
  test::recordValidation("ib_fixed_sphere_inactive_interior", "drag_rel_change", diff, 0, 0.005,
                         "-", std::abs(diff) <= 0.005);
  EXPECT_LE(std::abs(diff), 0.005);
  // Independent count: cell centres closer than D/2 - 1.5 h to the sphere's centre (the exact
  // sphere; the level set may differ by a few cells whose centre sits on that radius).
  const double h = 1.0 / 8, R = 0.5 - 1.5 * h;
  const Vec3 centre(4.0, 0.5 * 40 * h, 0.5 * 40 * h);
  long inside = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k)
        inside += (Vec3((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h) - centre).norm() < R;
  fmt::print("cells removed {}, centres within D/2 - 1.5 h of the centre {}\n",
             full.cells - carved.cells, inside);
  EXPECT_NEAR(double(full.cells - carved.cells), double(inside), 8.0);
}

// By hand (not in CTest): Re and width from HFDIB_SPHERE_RE (1, 10, 20, 50, 100, 200) and
// HFDIB_SPHERE_W (in D), resolution HFDIB_SPHERE_CPD, box length HFDIB_SPHERE_L, inlet distance
// HFDIB_SPHERE_UPSTREAM; the 3 %.
TEST(FixedSphere, Sweep) {
  checkDrag(envOr("HFDIB_SPHERE_RE", 100), envOr("HFDIB_SPHERE_CPD", 8), envOr("HFDIB_SPHERE_W", 8),
            envOr("HFDIB_SPHERE_L", 14), envOr("HFDIB_SPHERE_TOL", 0.03),
            envOr("HFDIB_SPHERE_UPSTREAM", 4));
}

// Long: the figures at the boxes and resolutions that meet them (docs/VALIDATION.md,
// "Fixed sphere in a uniform stream"). The tolerance is the 3 % against CGW; the box
// effect left is measured beside it: Re 1, W = 5 / 10 / 15 D fall off as W^-2.85, which leaves
// ~0.8 points at 15 D; Re 10, W = 10 -> 15 D moved C_D by 0.3 points (~0.1 left by the fit), the
// inlet 4 -> 8 D upstream by 1.9; Re 100, W = 5 -> 10 D by 3.4 points at 8 cells/D.
// Measured run times on 1 thread (docs/BENCHMARKS.md): 702 s, 294 s, 1915 s.
TEST(FixedSphere, Re1Wide) { checkDrag(1, 8, 15, 16, 0.03, 10); }   // 1.84 M cells
TEST(FixedSphere, Re10Wide) { checkDrag(10, 8, 15, 18, 0.03, 8); }  // 2.07 M cells
TEST(FixedSphere, Re100Fine) { checkDrag(100, 16, 10, 12, 0.03); }  // 4.92 M cells

}  // namespace
}  // namespace hfdib::coupling

// Validation: a sphere settling in a closed box, the cases of ten Cate, Nieuwstad, Derksen & Van
// den Akker (2002, Phys. Fluids 14:4012; ../shared/reference/tencate2002_settling.csv, copied
// below with its source line). Nylon sphere d = 15 mm, rho_p = 1120 kg/m^3, box 100 x 100 x 160
// mm with no-slip walls, released at rest with its centre at (50, 50, 127.5) mm. The measured
// terminal velocity u_inf includes the wall effects of that box, which the simulation has too.
// The run stops when the sphere's bottom is one diameter above the floor; the terminal velocity is
// the largest settling speed reached.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>

#include "geometry/Shapes.h"
#include "solvers/amr/SettlingSphereCase.h"
#include "solvers/coupling/CoupledSystem.h"
#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

namespace hfdib::coupling {
namespace {

// One case of tencate2002_settling.csv (its table: tenCate2002, solvers/amr/SettlingSphereCase):
// rho_f (kg/m^3), nu_f = mu_f / rho_f (m^2/s), u_inf (m/s).
struct TenCate { std::string name; double rhoF, nu, uInf; };
TenCate tenCateCase(int index) {
  const std::string name = fmt::format("E{}", index + 1);
  const SettlingSphereCase c = tenCate2002(name);
  return {name, c.fluidDensity, c.viscosity, c.referenceSpeed};
}

struct SettlingResult {
  double uMax = 0, seconds = 0, cpuSeconds = 0, time = 0;
  long steps = 0, subSteps = 0;
};

SettlingResult settle(const TenCate& c, double cellsPerDiameter) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const double D = 0.015, rhoP = 1120, nu = c.nu, h = D / cellsPerDiameter;
  const int nx = static_cast<int>(std::lround(0.100 / h)), nz = static_cast<int>(std::lround(0.160 / h));
  ParameterSet p = makeParameterSet();
  p.applyOverride(fmt::format("domain.cells=[{},{},{}]", nx, nx, nz));
  p.applyOverride(fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", nx * h, nx * h, nz * h));
  p.applyOverride(fmt::format("fluid.viscosity={:.17g}", nu));
  p.applyOverride(fmt::format("fluid.density={:.17g}", c.rhoF));
  if (const char* adv = std::getenv("HFDIB_SETTLE_ADVECTION")) p.applyOverride(fmt::format("fluid.advection={}", adv));
  for (const char* f : {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"}) {
    p.applyOverride(fmt::format("boundary.{}.type=wall", f));
    p.applyOverride(fmt::format("boundary.{}.velocity=[0,0,0]", f));
  }
  FluidSolver fluid(fluidCaseFromParameters(p));
  dem::DemOptions o;
  o.gravity = Vec3(0, 0, -9.81);
  o.referenceSpeed = 0.2;
  dem::DemSystem dem(o);
  const int shape = dem.addShape(dem::makeContactShape(
      "sphere", buildLevelSet(SphereShape{0.5 * D}, couplingResolution(cellsPerDiameter)),
      D / 16));
  dem::Material m;
  m.density = rhoP;
  m.youngsModulus = 1e7;
  const int mat = dem.addMaterial(m);
  dem.addWall({dem::Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
  dem.addBody(shape, mat, Vec3(0.5 * nx * h, 0.5 * nx * h, 0.1275), dem::Quat::Identity());
  const double vm = std::getenv("HFDIB_SETTLE_VM") ? std::atof(std::getenv("HFDIB_SETTLE_VM"))
                                                   : CoupledSystem::kDefaultVirtualMass;
  CoupledSystem coupled(fluid, dem, c.rhoF, vm);
  // Explicit coupling: dt below a quarter of the rotational relaxation time
  // (rho_p / rho_f) R^2 / (15 nu), and a CFL number of 0.4 at the expected settling speed.
  const double R = 0.5 * D;
  const char* cflEnv = std::getenv("HFDIB_SETTLE_CFL");
  const double cfl = cflEnv ? std::atof(cflEnv) : 0.4;
  const double dt = std::min(0.25 * rhoP / c.rhoF * R * R / (15 * nu), cfl * h / c.uInf);
  SettlingResult r;
  // Trajectory for the plot (scripts/plot_settling.py): build/validation/settling/<case>_<N>cpd.csv.
  std::FILE* trajectory = std::fopen(
      fmt::format("{}/{}_{}cpd.csv", test::validationDir("settling"), c.name,
                  static_cast<int>(cellsPerDiameter)).c_str(), "w");
  if (trajectory) std::fprintf(trajectory, "t_s,z_m,w_m_s\n");
  while (dem.bodies()[0].state.position.z() > 1.5 * D && fluid.time() < 3.0) {
    r.subSteps += coupled.step(dt);
    ++r.steps;
    r.uMax = std::max(r.uMax, -dem.bodies()[0].state.velocity.z());
    if (trajectory)
      std::fprintf(trajectory, "%.6g,%.8g,%.8g\n", fluid.time(), dem.bodies()[0].state.position.z(),
                   -dem.bodies()[0].state.velocity.z());
    if (std::getenv("HFDIB_SETTLE_TRACE") && r.steps % 20 == 0)
      fmt::print("  t {:.3f} z {:.5f} w {:.5f}\n", fluid.time(), dem.bodies()[0].state.position.z(),
                 -dem.bodies()[0].state.velocity.z());
  }
  if (trajectory) std::fclose(trajectory);
  r.time = fluid.time();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpuSeconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;  // all threads
  return r;
}

void check(int index, double cellsPerDiameter, double tolerance) {
  const TenCate c = tenCateCase(index);
  const SettlingResult r = settle(c, cellsPerDiameter);
  const double err = r.uMax / c.uInf - 1;
  fmt::print("ten Cate {} at {} cells/D: u_inf {:.5f} m/s (measured {:.3f}, {:+.2f} %), t = {:.2f} s, "
             "{} fluid steps, {} DEM sub-steps, {:.1f} s wall, {:.1f} s CPU\n", c.name, cellsPerDiameter, r.uMax,
             c.uInf, 100 * err, r.time, r.steps, r.subSteps, r.seconds, r.cpuSeconds);
  std::fflush(stdout);
  // One line per run for the error-vs-resolution/CPU chart (scripts/plot_settling.py).
  const std::string runs = test::validationDir("settling") + "/runs.csv";
  const bool fresh = !std::ifstream(runs).good();
  if (std::FILE* f = std::fopen(runs.c_str(), "a")) {
    if (fresh) std::fprintf(f, "case,cells_per_diameter,u_max_m_s,u_ref_m_s,rel_error,fluid_steps,wall_s,cpu_s\n");
    std::fprintf(f, "%s,%g,%.6g,%.6g,%.5g,%ld,%.1f,%.1f\n", c.name.c_str(), cellsPerDiameter, r.uMax, c.uInf,
                 err, r.steps, r.seconds, r.cpuSeconds);
    std::fclose(f);
  }
  test::recordValidation(fmt::format("ib_settling_{}_{}cpd", c.name, static_cast<int>(cellsPerDiameter)),
                         "terminal_velocity_rel_error", err, 0, tolerance, "-",
                         std::abs(err) <= tolerance);
  EXPECT_LE(std::abs(err), tolerance);
}

double envOr(const char* key, double fallback) {
  const char* v = std::getenv(key);
  return v ? std::atof(v) : fallback;
}

// Case and resolution from HFDIB_SETTLE_CASE (0-3 for E1-E4, default E1) and HFDIB_SETTLE_CPD
// (default 8), HFDIB_SETTLE_CFL (default 0.4), HFDIB_SETTLE_ADVECTION (central / van_leer); the
// limit is the 3 % (E4 is 6.4 % slow at 8 cells per diameter, 4.5 % at 16;
// docs/VALIDATION.md). Trajectories and a runs table go to build/validation/settling/.
TEST(SettlingSphere, TenCate) {
  check(static_cast<int>(envOr("HFDIB_SETTLE_CASE", 0)), envOr("HFDIB_SETTLE_CPD", 8),
        envOr("HFDIB_SETTLE_TOL", 0.03));
}

}  // namespace
}  // namespace hfdib::coupling

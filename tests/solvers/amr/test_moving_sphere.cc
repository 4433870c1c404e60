// A moving sphere on the composite grid (issue 8): its indicator, the refusal of a surface on
// coarse leaves, and the settling sphere of ten Cate et al. (2002, Phys. Fluids 14:4012; case E4
// of ../shared/reference/tencate2002_settling.csv: u_inf = 0.128 m/s) with the fine band
// following it, against the uniform grid of the same spacing and against the measurement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/Errors.h"
#include "solvers/amr/CompositeFluid.h"
#include "solvers/amr/MovingSphere.h"
#include "solvers/amr/SettlingSphereCase.h"
#include "tests/support/ValidationSummary.h"

using namespace hfdib;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::shared_ptr<const AmrHierarchy> bandAround(const Vec3d& x, double r, double h, int n,
                                               int levels, double band) {
  return AmrHierarchy::build({n, n, n}, {false, false, false}, h, levels,
                             sphereBandCriterion(x, r, h, band * h));
}

}  // namespace

// The indicator's volume sum lambda V against 4/3 pi R^3, over fine and coarse (interior)
// leaves: the plane-cut fraction with the curvature shift is second order (the uniform
// indicator's unit test measures 4.1e-5 at 16 cells/D and requires 2e-4), so 16 cells/D must
// give < 2e-4.
TEST(MovingSphere, IndicatorVolume) {
  const double h = 1.0 / 64, r = 0.125;  // 16 cells per diameter
  const Vec3d x{0.51, 0.47, 0.5};
  auto hier = bandAround(x, r, h, 64, 3, 3);
  const SphereForcing f = sphereForcing(*hier, x, r, {1, 0, 0}, {0, 0, 0});
  double v = 0;
  int coarse = 0;
  for (size_t k = 0; k < f.leaves.size(); ++k) {
    const int level = hier->leaf(size_t(f.leaves[k])).level;
    v += f.lambda[k] * std::pow(hier->voxelSize(level), 3);
    coarse += level > 0;
  }
  const double err = v / (4.0 / 3.0 * kPi * r * r * r) - 1;
  std::printf("sphere volume from lambda: relative error %.3e over %zu leaves (%d coarse)\n", err,
              f.leaves.size(), coarse);
  EXPECT_LT(std::abs(err), 2e-4);
  EXPECT_GT(coarse, 0);  // the core is coarse: the band is 3 cells and R is 8
}

// A surface on a coarse leaf means the body has left its fine band: the step must stop, not
// force a coarse leaf with a wrong lambda.
TEST(MovingSphere, RefusesASurfaceOnCoarseLeaves) {
  const double h = 1.0 / 32, r = 0.125;
  auto hier = bandAround({0.5, 0.5, 0.5}, r, h, 32, 3, 2);
  EXPECT_NO_THROW(sphereForcing(*hier, {0.5, 0.5, 0.5 + 1.5 * h}, r, {0, 0, 0}, {0, 0, 0}));
  EXPECT_THROW(sphereForcing(*hier, {0.5, 0.5, 0.5 + 4 * h}, r, {0, 0, 0}, {0, 0, 0}),
               SimulationError);
  EXPECT_THROW(MovingSphere({0.5, 0.5, 0.5}, r, 900, 1000, {0, 0, -9.81}), InputError);
}

// The torque: a sphere spun at a fixed rate at the centre of a closed box of fluid at rest, at
// rotational Reynolds number Omega R^2 / nu = 0.1, against the Stokes torque 8 pi mu R^3 Omega
// (Lamb; the walls at 7 D add (R / L)^3 ~ 0.3 %, the O(Re^2) inertia less). Measured at 8 cells/D
// (3 levels, band 4): -16.6 / -28.8 / -35.0 % at nu dt / h^2 = 0.25 / 1 / 2 (docs/VALIDATION.md).
// The volume forcing with the carried source slips on the partial leaves by dt (1 - lambda) F /
// lambda at its fixed point, so the torque depends on dt; the 3 % is NOT met for the
// torque. This test guards that figure (sign, steadiness, and no worse than 20 % at
// nu dt / h^2 = 0.25) until an interpolated forcing (the uniform solver's) replaces it.
TEST(MovingSphere, SpinningSphereStokesTorque) {
  const double D = 0.015, R = 0.5 * D, L = 0.1, nu = 3.85e-4, rho = 970;
  const double omega = 0.1 * nu / (R * R);
  const int cpd = 8, n = 56;  // h = D / 8, the box 56 h = 0.105 m
  const double h = D / cpd;
  const Vec3d x{0.5 * n * h, 0.5 * n * h, 0.5 * n * h};
  auto hier = AmrHierarchy::build({n, n, n}, {false, false, false}, h, 3,
                                  sphereBandCriterion(x, R, h, 4 * h));
  CompositeFluidSettings s;
  std::array<BoundaryType, 6> walls;
  for (int f = 0; f < 6; ++f) s.faces[f].type = walls[f] = BoundaryType::Wall;
  s.viscosity = nu;
  s.pressureTolerance = s.momentumTolerance = 1e-8;
  CompositeFluid fluid(std::make_shared<CompositeGrid>(hier, walls), s);
  fluid.projectInitial();
  MovingSphere sphere(x, R, 2 * rho, rho, {0, 0, 0});
  sphere.prescribe({0, 0, 0}, {0, 0, omega});
  // The rotlet decays as 1/r^2: the torque settles within some tens of R^2 / nu (2 s = 14 R^2 /
  // nu; it moves by 4e-4 of itself over the last quarter). HFDIB_SPIN_K sets nu dt / h^2.
  const double dt = (std::getenv("HFDIB_SPIN_K") ? std::atof(std::getenv("HFDIB_SPIN_K")) : 0.25) * h * h / nu;
  const int steps = int(2.0 / dt);
  double last = 0;
  for (int k = 0; k < steps; ++k) {
    sphere.applyForcing(fluid);
    fluid.step(dt);
    sphere.advance(fluid, dt);
    last = sphere.torque()[2];
    if (std::getenv("HFDIB_SPIN_K") && k % (steps / 8) == 0) std::printf("  t %.3f torque %.5e\n", fluid.time(), last);
  }
  const double stokes = -8 * kPi * rho * nu * R * R * R * omega * (1 + std::pow(R / (0.5 * L), 3));
  const double err = last / stokes - 1;
  std::printf("spinning sphere, Re_rot 0.1, %d cells/D, %d steps: torque %.5e N m against Stokes "
              "%.5e (%+.2f %%); force %.1e N\n",
              cpd, steps, last, stokes, 100 * err, std::abs(sphere.force()[0]) + std::abs(sphere.force()[1]));
  EXPECT_LT(std::abs(err), 0.20);
  EXPECT_LT(last, 0);  // it resists the spin
  test::recordValidation("amr_spinning_sphere_8cpd", "torque_rel_error_vs_stokes", err, 0, 0.20,
                         "1", std::abs(err) < 0.20);
}

namespace {

SettlingSphereResult settle(const char* tenCate, int cpd, int levels, double band, double buffer,
                            const std::string& tag) {
  SettlingSphereCase c = tenCate2002(tenCate);
  c.cellsPerDiameter = cpd;
  c.levels = levels;
  c.bandCells = band;
  c.bufferCells = buffer;
  c.trajectoryCsv = test::validationDir("settling") + "/amr_" + tag + ".csv";
  const SettlingSphereResult r = runSettlingSphere(c);
  std::printf("%s, %d cells/D, %d levels, band %g + buffer %g: u_max %.5f m/s (%+.2f %% of "
              "ten Cate's %.3f), %.0f mean leaves, %d steps, %d regrids, t %.3f s, step %.1f s, "
              "regrid %.2f s, max divergence h/U %.2e\n",
              tenCate, cpd, levels, band, buffer, r.maxSpeed,
              100 * (r.maxSpeed / c.referenceSpeed - 1), c.referenceSpeed, r.meanLeaves, r.steps,
              r.regrids, r.time, r.stepSeconds, r.regridSeconds, r.maxDivergence);
  std::fflush(stdout);
  return r;
}

/// The terminal velocity against ten Cate's measurement, and mass conservation on every grid
/// of the run (solver tolerance 1e-8 on the projection: far below 1e-6 of U / h).
void checkAgainstMeasured(const std::string& name, const char* tenCate,
                          const SettlingSphereResult& r, double tolerance) {
  const double err = r.maxSpeed / tenCate2002(tenCate).referenceSpeed - 1;
  EXPECT_LT(std::abs(err), tolerance);
  EXPECT_LT(r.maxDivergence, 1e-6);
  test::recordValidation(name, "u_inf_rel_error_vs_ten_cate", err, 0, tolerance, "1",
                         std::abs(err) < tolerance);
  test::recordValidation(name, "max_divergence_h_over_U", r.maxDivergence, 0, 1e-6, "1",
                         r.maxDivergence < 1e-6);
}

void compareSettling(const std::string& name, int cpd, int levels, double band, double buffer,
                     double referenceTolerance) {
  const SettlingSphereResult uniform = settle("E4", cpd, 1, band, buffer, name + "_uniform");
  const SettlingSphereResult adaptive = settle("E4", cpd, levels, band, buffer, name);
  const double vsUniform = adaptive.maxSpeed / uniform.maxSpeed - 1;
  const double saving = uniform.meanLeaves / adaptive.meanLeaves;
  std::printf("%s: adaptive %+.3f %% of uniform with %.1fx fewer leaves, %.1fx less step time; "
              "regridding %.1f %% of the adaptive run's time\n",
              name.c_str(), 100 * vsUniform, saving, uniform.stepSeconds / adaptive.stepSeconds,
              100 * adaptive.regridSeconds / (adaptive.stepSeconds + adaptive.regridSeconds));
  // Issue 8: the adaptive grid reaches the uniform fine grid's result within 1 % with at least
  // 5x fewer cells (as for the fixed sphere); the sphere moved through many bands.
  EXPECT_LT(std::abs(vsUniform), 0.01);
  EXPECT_GE(saving, 5.0);
  EXPECT_GT(adaptive.regrids, 5);
  test::recordValidation(name, "u_inf_rel_error_vs_uniform_fine", std::abs(vsUniform), 0, 0.01,
                         "1", std::abs(vsUniform) < 0.01);
  test::recordValidation(name, "leaf_saving_factor", saving, 5, 5, "1", saving >= 5);
  checkAgainstMeasured(name, "E4", adaptive, referenceTolerance);
}

}  // namespace

// E4 (Re 32) at 6 cells/D (CI, ~15 s): 3 levels, band 4 + buffer 2. Against ten Cate the
// tolerance is the coarse grid's: this grid is 5.7 % slow at 6 cells/D on one level (6.2 %
// adaptive) and 2.9-3.3 % at 12-24 (docs/VALIDATION.md), the uniform MAC solver 8.2 % at 6; 8 %
// bounds it.
TEST(AdaptiveSettling, E4At6CellsPerDiameter) {
  compareSettling("amr_settling_E4_6cpd", 6, 3, 4, 2, 0.08);
}

// E1 (Re 1.5) at 6 cells/D, adaptive (CI, ~15 s; 1030 steps: dt = tau / 4): the 3 %.
TEST(AdaptiveSettling, E1At6CellsPerDiameter) {
  const SettlingSphereResult r = settle("E1", 6, 3, 4, 2, "E1_6cpd");
  EXPECT_GT(r.regrids, 5);
  checkAgainstMeasured("amr_settling_E1_6cpd", "E1", r, 0.03);
}

// E4 at 12 cells/D (`long`, ~8 min: the uniform grid has 819 200 cells): 3 levels, band 6 +
// buffer 3 (0.5 D + 0.25 D). The 3 % is not reached for E4 on the adaptive grid: it
// stays at -3.3 % (12 and 24 cells/D; the uniform 12 cells/D grid -2.9 %), and the measured value
// lies 1.9 % above the standard drag curve (docs/VALIDATION.md), so the bound is 4 %.
TEST(AdaptiveSettling, E4At12CellsPerDiameter) {
  compareSettling("amr_settling_E4_12cpd", 12, 3, 6, 3, 0.04);
}

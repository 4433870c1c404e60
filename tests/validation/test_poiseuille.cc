// Plane Poiseuille flow driven by a body force g along x between walls at y = 0 and y = H:
// u(y) = g / (2 nu) y (H - y), wall shear stress rho g H / 2. Observed order of the max velocity
// error over three resolutions (8, 16, 32 cells across H... see kResolutions).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

using namespace hfdib;
using namespace hfdib::test;

namespace {

struct PoiseuilleResult {
  double maxError, tauError;
  double maxDivergenceScaled;
};

PoiseuilleResult run(int n) {
  const double H = 1.0, nu = 0.05, g = 0.4;
  const double uMax = g * H * H / (8 * nu);
  const double h = H / n;
  FluidCase c = fluidCase({"domain.cells=[8," + std::to_string(n) + ",8]",
                           "domain.size=[" + fmt::format("{:.17g}", 8 * h) + ",1.0," +
                               fmt::format("{:.17g}", 8 * h) + "]",
                           "boundary.x_min.type=periodic", "boundary.x_max.type=periodic",
                           "boundary.y_max.velocity=[0,0,0]", "fluid.viscosity=0.05",
                           "fluid.body_force=[0.4,0,0]", "pressure.tolerance=1e-10",
                           "momentum.tolerance=1e-12"});
  FluidSolver s(c);
  // Slowest mode decays like exp(-pi^2 nu t / H^2); t = 3 H^2 / nu leaves e^-29.6 ~ 1e-13.
  const auto r = advance(s, 3 * H * H / nu, uMax, 0.5, 2.0);
  const auto& t = s.topology();
  double maxErr = 0;
  for (size_t f = 0; f < t.cellCount(); ++f) {
    if (s.mac().kind(0)[f] != kUnknown) continue;
    const double y = (t.cellCoord(int64_t(f))[1] + 0.5) * h;
    maxErr = std::max(maxErr, std::abs(s.velocity()[0][f] - g / (2 * nu) * y * (H - y)));
  }
  const double tauRef = g * H / 2;  // density 1
  const double tauErr = std::abs(s.wallShearStress(2)[0] - tauRef) / tauRef;
  std::printf("poiseuille n=%d: max error / u_max %.4e, wall stress error %.4e, %ld steps %.2f s\n",
              n, maxErr / uMax, tauErr, r.steps, r.wallSeconds);
  return {maxErr / uMax, tauErr, r.maxDivergenceScaled};
}

}  // namespace

TEST(Poiseuille, SecondOrderConvergence) {
  const PoiseuilleResult a = run(8), b = run(16), c = run(32);
  {
    std::ofstream csv(validationDir("poiseuille") + "/convergence.csv");
    csv << "cells_across,max_error_over_umax\n8," << a.maxError << "\n16," << b.maxError
        << "\n32," << c.maxError << "\n";
  }
  const double order = std::log2(b.maxError / c.maxError);
  const double div = std::max({a.maxDivergenceScaled, b.maxDivergenceScaled, c.maxDivergenceScaled});
  // Second-order scheme: the issue asks for an observed order >= 1.9.
  recordValidation("poiseuille", "velocity_order_16_32", order, 2.0, 0.1, "-", order >= 1.9);
  recordValidation("poiseuille", "max_velocity_error_n32_over_umax", c.maxError, 0, 1e-2, "-",
                   c.maxError < 1e-2);
  // The wall stress uses the scheme's conservative wall flux, so at steady state it must equal
  // the force balance rho g H / 2 to solver tolerance at every resolution (1e-6 as for Couette).
  const double tauErr = std::max({a.tauError, b.tauError, c.tauError});
  recordValidation("poiseuille", "wall_shear_stress_rel_error", tauErr, 0, 1e-6, "-",
                   tauErr <= 1e-6);
  recordValidation("poiseuille", "max_divergence_h_over_U", div, 0, 1e-6, "-", div <= 1e-6);
  EXPECT_GE(order, 1.9);
  EXPECT_LE(tauErr, 1e-6);
  EXPECT_LE(div, 1e-6);
}

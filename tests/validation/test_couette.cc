// Plane Couette flow, steady: u(y) = U y / H between a wall at rest (y = 0) and a wall moving
// with U (y = H); wall shear stress mu U / H. The discrete MAC solution is exact for a linear
// profile, so the only error is the solver tolerance and the remaining transient.
#include <gtest/gtest.h>

#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

using namespace hfdib;
using namespace hfdib::test;

TEST(Couette, LinearProfileAndWallShearStress) {
  const double U = 1.0, H = 1.0, nu = 0.1, rho = 2.0;
  FluidCase c = fluidCase({"domain.cells=[8,16,8]", "domain.size=[0.5,1.0,0.5]",
                           "boundary.x_min.type=periodic", "boundary.x_max.type=periodic",
                           "boundary.y_max.velocity=[1.0,0,0]", "fluid.viscosity=0.1",
                           "fluid.density=2.0", "pressure.tolerance=1e-10",
                           "momentum.tolerance=1e-12"});
  FluidSolver s(c);
  // Transient decays like exp(-pi^2 nu t / H^2): t = 25 leaves e^-24.7 ~ 2e-11 of U.
  const auto run = advance(s, 25.0, U, 0.5, 1.0);
  const auto& t = s.topology();
  const double h = t.voxelSize();
  double maxErr = 0;
  for (size_t f = 0; f < t.cellCount(); ++f) {
    if (s.mac().kind(0)[f] != kUnknown) continue;
    const double y = (t.cellCoord(int64_t(f))[1] + 0.5) * h;
    maxErr = std::max(maxErr, std::abs(s.velocity()[0][f] - U * y / H));
  }
  const double tauRef = rho * nu * U / H;
  const double tauBottom = s.wallShearStress(2)[0];  // fluid drags the resting wall along +x
  const double tauTop = s.wallShearStress(3)[0];     // and holds the moving wall back
  const double tauErr = std::max(std::abs(tauBottom - tauRef), std::abs(tauTop + tauRef)) / tauRef;
  const bool okU = maxErr <= 1e-6 * U, okTau = tauErr <= 1e-6,
             okDiv = run.maxDivergenceScaled <= 1e-6;
  recordValidation("couette", "max_velocity_error_over_U", maxErr / U, 0, 1e-6, "-", okU);
  recordValidation("couette", "wall_shear_stress_rel_error", tauErr, 0, 1e-6, "-", okTau);
  recordValidation("couette", "max_divergence_h_over_U", run.maxDivergenceScaled, 0, 1e-6, "-",
                   okDiv);
  std::printf("couette 8x16x8: %ld steps, %.2f s, tau bottom %.9f top %.9f (ref %.9f)\n", run.steps,
              run.wallSeconds, tauBottom, tauTop, tauRef);
  EXPECT_TRUE(okU) << maxErr;
  EXPECT_TRUE(okTau) << tauErr;
  EXPECT_TRUE(okDiv) << run.maxDivergenceScaled;
}

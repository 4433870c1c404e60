// Developing channel flow: uniform velocity inlet (x_min), pressure outlet (x_max), no-slip walls
// in y, periodic in z. Checks (1) mass conservation through the open boundaries (outflow equals
// inflow to solver tolerance) and (2) the fully developed profile far downstream: plane
// Poiseuille with centre-line velocity 3/2 of the mean (exact for a fully developed laminar
// channel; the entrance length at Re_H = 10 is about 0.05 Re H + 0.6 H ~ 1.1 H, Durst et al. 2005,
// so x = 3 H of a 4 H channel is developed).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

using namespace hfdib;
using namespace hfdib::test;

TEST(ChannelInletOutlet, MassConservationAndDevelopedProfile) {
  const int n = 16;  // cells across the channel height H = 1
  const double U = 1.0, nu = 0.1;  // Re_H = U H / nu = 10
  const double h = 1.0 / n;
  FluidSolver s(fluidCase({fmt::format("domain.cells=[{},{},8]", 4 * n, n),
                           fmt::format("domain.size=[4.0,1.0,{:.17g}]", 8 * h),
                           "boundary.x_min.type=inlet", "boundary.x_min.velocity=[1.0,0,0]",
                           "boundary.x_max.type=outlet", "boundary.y_max.velocity=[0,0,0]",
                           fmt::format("fluid.viscosity={}", nu), "pressure.tolerance=1e-10",
                           "momentum.tolerance=1e-10"}));
  // Steady well before t = 20 (a run to t = 20 gives the same figures to 5 digits).
  const auto r = advance(s, 20.0, U, 0.5, 10.0, 0, 1e-9);
  const auto& t = s.topology();
  auto flux = [&](int i) {
    double q = 0;
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < 8; ++k) q += s.velocity()[0][t.cellIndex(i, j, k)];
    return q / (n * 8);  // mean velocity through the plane x = i h
  };
  const double qIn = flux(0), qOut = flux(4 * n);
  const double massErr = std::abs(qOut - qIn) / qIn;
  // Centre-line velocity at x = 3H: the two faces next to y = H/2 (linear interpolation).
  const int i3 = 3 * n;
  const double uc = 0.5 * (s.velocity()[0][t.cellIndex(i3, n / 2 - 1, 0)] +
                           s.velocity()[0][t.cellIndex(i3, n / 2, 0)]);
  // The two faces sit h/2 off the centre: a parabola there is 1.5 U (1 - (h/H)^2) at the
  // midpoint average; correct for it exactly.
  const double ucRef = 1.5 * U * (1 - h * h);
  const double profErr = std::abs(uc - ucRef) / ucRef;
  std::printf("channel %dx%dx8: t = %.2f, %ld steps, %.1f s; inflow %.9f outflow %.9f; centre-line u at "
              "x=3H %.5f (developed Poiseuille %.5f)\n",
              4 * n, n, s.time(), r.steps, r.wallSeconds, qIn, qOut, uc, ucRef);
  const bool okMass = massErr <= 1e-8, okProf = profErr <= 0.02,
             okDiv = r.maxDivergenceScaled <= 1e-6;
  recordValidation("channel_inlet_outlet", "mass_flux_rel_error", massErr, 0, 1e-8, "-", okMass);
  // 2 %: second-order error at 16 cells per height is ~(1/16)^2 ~ 0.4 %, plus the development
  // still under way; the fully developed reference is exact.
  recordValidation("channel_inlet_outlet", "centreline_velocity_rel_error_x3H", profErr, 0, 0.02,
                   "-", okProf);
  recordValidation("channel_inlet_outlet", "max_divergence_h_over_U", r.maxDivergenceScaled, 0,
                   1e-6, "-", okDiv);
  EXPECT_TRUE(okMass) << massErr;
  EXPECT_TRUE(okProf) << profErr;
  EXPECT_TRUE(okDiv) << r.maxDivergenceScaled;
}

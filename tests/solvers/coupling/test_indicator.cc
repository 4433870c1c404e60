// The HFDIB indicator: the plane-cut volume fraction against closed forms and direct sub-cell
// integration, and a sphere's volume as the grid sees it (sum of lambda h^3) against 4/3 pi R^3
// with its order of convergence.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "geometry/Shapes.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/coupling/VolumeFraction.h"
#include "tests/validation/FluidHarness.h"

namespace hfdib::coupling {
namespace {

TEST(PlaneCut, AxisAlignedIsLinear) {
  // A plane normal to x at signed distance phi from the centre of a unit cell leaves the slab
  // 1/2 - phi inside (exact).
  for (double phi : {-0.7, -0.5, -0.3, 0.0, 0.2, 0.49, 0.6})
    // 2e-5: normal components are raised to 1e-4 (VolumeFraction.h), which tilts the plane.
    EXPECT_NEAR(planeCutFraction(Vec3::UnitX(), phi, 1.0), std::clamp(0.5 - phi, 0.0, 1.0), 2e-5)
        << phi;
}

TEST(PlaneCut, MatchesSubCellIntegration) {
  // Random normals and offsets against the midpoint rule on 200^3 sub-cells: the rule errs by
  // about (cut area) / 200 / 2 cells' worth at most, < 3e-3 (measured 4e-6: errors cancel).
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  double worst = 0;
  const int m = 200;
  for (int trial = 0; trial < 12; ++trial) {
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    const double phi = u(rng);
    long inside = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        for (int k = 0; k < m; ++k) {
          const Vec3 x((i + 0.5) / m - 0.5, (j + 0.5) / m - 0.5, (k + 0.5) / m - 0.5);
          inside += n.dot(x) <= -phi;
        }
    const double ref = static_cast<double>(inside) / (double(m) * m * m);
    const double got = planeCutFraction(n, phi, 1.0);
    worst = std::max(worst, std::abs(got - ref));
    // Symmetry: the complement of the cut is the cut of the opposite side.
    EXPECT_NEAR(got + planeCutFraction(n, -phi, 1.0), 1.0, 1e-9);
  }
  fmt::print("plane cut vs 200^3 sub-cells: max |error| {:.2e}\n", worst);
  EXPECT_LE(worst, 3e-3);
}

/// Volume sum lambda h^3 of a sphere of radius R resolved by `cellsPerDiameter` in a closed box.
double sphereVolumeError(double cellsPerDiameter, const Vec3& centre) {
  const double R = 0.5, h = 2 * R / cellsPerDiameter;
  const int n = static_cast<int>(std::ceil(1.6 / h / 8)) * 8;
  FluidCase fc = test::fluidCase({fmt::format("domain.cells=[{},{},{}]", n, n, n),
                                  fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", n * h,
                                              n * h, n * h)});
  FluidSolver s(fc);
  ImmersedBoundary ib(s.mac(), 1.0, s.fluidCase().kinematicViscosity);
  ImmersedBody body;
  body.levelSet = buildLevelSet(SphereShape{R}, couplingResolution(cellsPerDiameter));
  body.pose.position_m = centre * (n * h);
  ib.project({body});
  const double exact = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  double worst = 0;
  for (int a = 0; a < 3; ++a) worst = std::max(worst, std::abs(ib.solidVolume(0, a) / exact - 1));
  return worst;
}

TEST(Indicator, SphereVolumeConverges) {
  const Vec3 centre(0.5013, 0.4987, 0.5031);  // off the grid's symmetry
  const double e8 = sphereVolumeError(8, centre), e16 = sphereVolumeError(16, centre),
               e32 = sphereVolumeError(32, centre);
  const double order = std::log2(e16 / e32);
  fmt::print("sphere volume from lambda: rel. error {:.2e} / {:.2e} / {:.2e} at 8/16/32 cells per "
             "diameter, order {:.2f}\n", e8, e16, e32, order);
  // The tangent plane alone over-estimates by (h/R)^2 / 4 (1.6e-2 at 8 cells per diameter); the
  // curvature shift removes that term, leaving O(h^3) or better (measured 3.2e-4, 4.1e-5, 2.4e-6).
  // Limits: 1e-3 at 8 and 2e-4 at 16 cells per diameter (3x the measured error, which depends on
  // the placement), and at least second order.
  EXPECT_LE(e8, 1e-3);
  EXPECT_LE(e16, 2e-4);
  EXPECT_GE(order, 2.0);
}

}  // namespace
}  // namespace hfdib::coupling

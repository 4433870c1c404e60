// Taylor-Green vortex (periodic, quasi-2D): u = U sin x cos y e^{-2 nu t}, v = -U cos x sin y
// e^{-2 nu t}, kinetic energy decays as e^{-4 nu t} (exact Navier-Stokes solution).
//  - space and time together: dt proportional to h (fixed CFL), error vs the exact solution at
//    N = 16, 32, 64: observed order >= 1.9;
//  - time alone: N = 32, dt halved twice; order from successive differences (self-convergence,
//    since the spatial error does not vanish).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

using namespace hfdib;
using namespace hfdib::test;

namespace {

constexpr double kNu = 0.05, kU = 1.0, kEnd = 2.0;

std::unique_ptr<FluidSolver> makeSolver(int n, const std::string& scheme) {
  const double L = 2 * M_PI, h = L / n;
  auto s = std::make_unique<FluidSolver>(fluidCase(
      {"domain.cells=[" + std::to_string(n) + "," + std::to_string(n) + ",8]",
       "domain.size=[" + fmt::format("{:.17g}", L) + "," + fmt::format("{:.17g}", L) + "," +
           fmt::format("{:.17g}", 8 * h) + "]",
       "boundary.x_min.type=periodic", "boundary.x_max.type=periodic",
       "boundary.y_min.type=periodic", "boundary.y_max.type=periodic",
       "fluid.viscosity=" + std::to_string(kNu), "fluid.advection=" + scheme,
       "initial.velocity=taylor_green", "pressure.tolerance=1e-10", "momentum.tolerance=1e-12"}));
  return s;
}

// Max velocity error against the exact solution at the solver's time, relative to U.
double exactError(const FluidSolver& s) {
  const auto& t = s.topology();
  const double h = t.voxelSize(), decay = std::exp(-2 * kNu * s.time());
  double err = 0;
  for (int a = 0; a < 2; ++a)
    for (size_t f = 0; f < t.cellCount(); ++f) {
      if (s.mac().kind(a)[f] != kUnknown) continue;
      const Coord3 g = t.cellCoord(int64_t(f));
      double x = (g[0] + 0.5) * h, y = (g[1] + 0.5) * h;
      (a == 0 ? x : y) -= 0.5 * h;
      const double exact = a == 0 ? kU * std::sin(x) * std::cos(y) * decay
                                  : -kU * std::cos(x) * std::sin(y) * decay;
      err = std::max(err, std::abs(s.velocity()[a][f] - exact));
    }
  return err / kU;
}

double maxDifference(const FluidSolver& a, const FluidSolver& b) {
  double d = 0;
  for (int c = 0; c < 3; ++c)
    for (size_t f = 0; f < a.velocity()[c].size(); ++f)
      d = std::max(d, std::abs(a.velocity()[c][f] - b.velocity()[c][f]));
  return d;
}

}  // namespace

class TaylorGreen : public ::testing::TestWithParam<std::string> {};

TEST_P(TaylorGreen, SpaceTimeOrder) {
  const std::string scheme = GetParam();
  double err[3], div = 0, keErr = 0;
  for (int m = 0; m < 3; ++m) {
    const int n = 16 << m;
    auto s = makeSolver(n, scheme);
    const double h = 2 * M_PI / n;
    const double ke0 = s->kineticEnergy();
    const auto r = advance(*s, kEnd, kU, 0, 0, 0.2 * h);  // CFL = 0.2 * (|u|+|v|) <= 0.4
    err[m] = exactError(*s);
    div = std::max(div, r.maxDivergenceScaled);
    keErr = std::abs(s->kineticEnergy() / ke0 - std::exp(-4 * kNu * kEnd));
    std::printf("taylor-green %s N=%d: max error %.4e, KE ratio error %.3e, %ld steps, %.2f s\n",
                scheme.c_str(), n, err[m], keErr, r.steps, r.wallSeconds);
  }
  {
    std::ofstream csv(validationDir("taylor_green") + "/convergence_" + scheme + ".csv");
    csv << "n,max_error_over_U\n";
    for (int m = 0; m < 3; ++m) csv << (16 << m) << "," << err[m] << "\n";
  }
  const double order = std::log2(err[1] / err[2]);
  recordValidation("taylor_green_" + scheme, "space_time_order_32_64", order, 2.0, 0.1, "-",
                   order >= 1.9);
  recordValidation("taylor_green_" + scheme, "max_velocity_error_n64_over_U", err[2], 0, 1e-2,
                   "-", err[2] < 1e-2);
  recordValidation("taylor_green_" + scheme, "kinetic_energy_decay_error_n64", keErr, 0, 1e-3,
                   "-", keErr < 1e-3);
  recordValidation("taylor_green_" + scheme, "max_divergence_h_over_U", div, 0, 1e-6, "-",
                   div <= 1e-6);
  EXPECT_GE(order, 1.9);
  EXPECT_LE(div, 1e-6);
}

TEST_P(TaylorGreen, TimeOrder) {
  const std::string scheme = GetParam();
  const int n = 32;
  const double h = 2 * M_PI / n;
  std::unique_ptr<FluidSolver> s[3];
  for (int m = 0; m < 3; ++m) {
    s[m] = makeSolver(n, scheme);
    advance(*s[m], kEnd, kU, 0, 0, 0.4 * h / double(1 << m));
  }
  const double d1 = maxDifference(*s[0], *s[1]), d2 = maxDifference(*s[1], *s[2]);
  const double order = std::log2(d1 / d2);
  std::printf("taylor-green %s time: |u(dt)-u(dt/2)| %.3e, |u(dt/2)-u(dt/4)| %.3e, order %.3f\n",
              scheme.c_str(), d1, d2, order);
  recordValidation("taylor_green_" + scheme, "time_order_self_convergence", order, 2.0, 0.1, "-",
                   order >= 1.9);
  EXPECT_GE(order, 1.9);
}

INSTANTIATE_TEST_SUITE_P(Schemes, TaylorGreen, ::testing::Values("central", "van_leer"));

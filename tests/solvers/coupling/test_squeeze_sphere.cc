// Validation: a heavy sphere settling onto a plane through a very viscous fluid
// (assets/cases/coupled/squeeze_sphere.toml: D = 1 mm, 8 cells/D, rho_p / rho_f = 2,
// Re_p ~ 0.06). Quasi-steady Stokes flow: the drag balances the net weight at every gap h, so
// lambda(h) = F_net / (6 pi mu a |v|) is the sphere's resistance factor, against Brenner's exact
// series (1961, Chem. Eng. Sci. 16:242) for a sphere moving normal to a plane wall. This checks
// the resolved near-wall drag of the HFDIB coupling down to a gap of one cell, and below it the
// forcing's fade near the wall together with the sub-grid lubrication force, down to 0.08 cells
// (docs/VALIDATION.md; the full table: scripts/squeeze_brenner.py).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/Log.h"
#include "run/CoupledRun.h"
#include "run/Simulation.h"
#include "tests/solvers/coupling/BrennerSeries.h"
#include "tests/support/CsvTable.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

constexpr double kA = 5e-4, kMu = 1.0, kNetForce = 1000 * 4.0 / 3.0 * std::numbers::pi * kA * kA * kA * 2000;

/// (h / a, settling speed) per row of bodies.csv, in time order.
std::vector<std::pair<double, double>> track(const std::string& dir) {
  const test::CsvTable t = test::readCsv(dir + "/bodies.csv");
  const size_t z = t.column("z"), vz = t.column("vz");
  std::vector<std::pair<double, double>> out;
  for (const std::vector<double>& v : t.rows)
    if (v.size() > std::max(z, vz)) out.emplace_back((v[z] - kA) / kA, -v[vz]);
  return out;
}

TEST(SqueezeSphere, DragAgainstBrennerDownToContact) {
  ParameterSet p = makeParameterSet();
  const std::string source = std::string(HFDIB_SOURCE_DIR) + "/assets/cases/coupled/squeeze_sphere.toml";
  p.readFile(source);
  // dt = tau / 4 gives nu dt / h^2 = 0.53, the rheometer's value (at 4 tau, 8.5, the forcing
  // slips and lambda is 15-30 % low: docs/VALIDATION.md). The case's defaults otherwise: the
  // forcing fades within 0.25-0.75 cells of the floor, the sub-grid lubrication below 0.75
  // cells. h = 0.02 a is reached at t = 0.036 s.
  for (const char* o : {"coupling.relaxation_fraction=0.25", "time.end=0.04",
                        "output.progress_every=100000"})
    p.applyOverride(o);
  RunOptions options;
  options.caseSource = source;
  options.outputDir = test::validationDir("squeeze_sphere");
  setVerbosity("quiet");
  runCoupledCase(p, options);
  const auto t = track(options.outputDir);
  for (const double g : {1.0, 0.5, 0.15, 0.1, 0.05, 0.03, 0.02}) {
    const double v = test::valueAtGap(t, g), lb = test::brennerWall(g);
    const double lm = v > 0 ? kNetForce / (6 * std::numbers::pi * kMu * kA * v) : 0;
    fmt::print("h/a = {:.2f} ({:.2f} cells): lambda {:.4f}, Brenner {:.4f}, ratio {:.4f}\n", g,
               g * 4, lm, lb, lm / lb);
    // 5 % at gaps of 4 and 2 cells, the resolved flow alone: the box (periodic sides 4 D, a lid
    // 2.5 D above the sphere) adds resistance (+2.8 % at h = 1.5 a, where Brenner's wall effect
    // is smaller), the resolution at 8 cells/D removes some (a fixed sphere's Stokes drag at 8
    // cells/D is a few % low); measured 0.992 and 0.952. 12 % from 0.6 cells to 0.08 cells,
    // resolved + sub-grid: the resolved flow's own deficit between 1 and 0.5 cells (0.90 at
    // 1 cell, before the lubrication starts) is what remains; measured 0.912 at 0.6 cells and
    // 0.99-1.04 below 0.4 cells. Before the fade the sphere stopped at 0.33 cells (h = 0.08 a).
    const double tolerance = g >= 0.5 ? 0.05 : 0.12;
    const bool ok = lm > 0 && std::abs(lm / lb - 1) <= tolerance;
    test::recordValidation(fmt::format("squeeze_sphere_h{:g}a", g), "lambda_over_brenner",
                           lm / lb, 1.0, tolerance, "-", ok);
    EXPECT_TRUE(ok) << "h/a = " << g;
  }
}

}  // namespace
}  // namespace hfdib

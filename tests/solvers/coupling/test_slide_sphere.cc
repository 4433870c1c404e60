// Validation: a sphere translating parallel to a plane wall at a fixed gap d through a very
// viscous fluid (assets/cases/coupled/slide_sphere.toml: D = 1 mm, 8 cells/D, 0.01 m/s,
// Re ~ 0.005; in the sphere's frame, the wall and the stream moving). The drag factor F* = F / (6 pi mu a U) against the references for a sphere
// sliding (without rotating) along a wall in unbounded fluid near contact, the asymptote of
// Goldman, Cox & Brenner (1967, Chem. Eng. Sci. 22:637):
//   F* = (8/15) ln(a / d) + 0.9588 + O(d / a ln(a / d)),  d <= 0.1 a.
// The sphere is fixed, so it takes no lubrication links: the measured factor is the
// resolved drag plus the tangential sub-grid force of solvers/dem/GapResistance.h at the case's
// cut-off, as the implicit update adds it between a free body and the wall. This checks the
// forcing's fade near a wall in shear (the normal squeeze is test_squeeze_sphere.cc) and the
// sub-grid model's log term together, from 0.4 to 0.1 cells of gap.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "engine/Log.h"
#include "run/CoupledRun.h"
#include "run/Simulation.h"
#include "solvers/dem/GapResistance.h"
#include "tests/support/CsvTable.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

constexpr double kA = 5e-4, kMu = 1.0, kSpeed = 0.01, kCell = 1.25e-4;

double goldmanCoxBrenner(double gap) { return 8.0 / 15 * std::log(kA / gap) + 0.9588; }

struct Slide {
  double resolved = 0, subGrid = 0;  // F*
};

Slide runSlide(double gap) {
  ParameterSet p = makeParameterSet();
  const std::string source = std::string(HFDIB_SOURCE_DIR) + "/assets/cases/coupled/slide_sphere.toml";
  p.readFile(source);
  // The inlet sets the stream at once (the first projection); the drag then falls by 3.6 %
  // to t = 2.5 ms and by 0.1 % from 3 to 4 ms (the box's diffusion time (4 mm)^2 / nu is 16 ms).
  // The mean over the last 0.5 ms is taken.
  for (const std::string& o : {fmt::format("body.sphere.position=[0.004, 0.003, {}]", kA + gap),
                               std::string("output.progress_every=100000")})
    p.applyOverride(o);
  RunOptions options;
  options.caseSource = source;
  options.outputDir = test::validationDir(fmt::format("slide_sphere_d{:g}a", gap / kA));
  setVerbosity("quiet");
  runCoupledCase(p, options);
  const test::CsvTable t = test::readCsv(options.outputDir + "/bodies.csv");
  const size_t time = t.column("time"), fx = t.column("hydro_fx");
  double sum = 0;
  int n = 0;
  for (const std::vector<double>& v : t.rows)
    if (v.size() > fx && v[time] >= 0.0035) sum += v[fx], ++n;
  Slide s;
  s.resolved = n > 0 ? sum / n / (6 * std::numbers::pi * kMu * kA * kSpeed) : 0;
  // The sub-grid force the implicit update would add: -R (0, 0, U_wall, 0), the sphere at rest.
  dem::LubricationOptions lub = lubricationOptions(p, kMu, kCell);
  lub.tangential = true;
  const dem::Mat12 r = dem::tangentialResistance(
      kMu, kA, std::numeric_limits<double>::infinity(), -Eigen::Vector3d::UnitZ(),
      dem::tangentialLogFactor(lub, gap, kA, true));
  s.subGrid = -r(0, 6) * kSpeed / (6 * std::numbers::pi * kMu * kA * kSpeed);
  return s;
}

TEST(SlideSphere, DragAlongAWallAgainstGoldmanCoxBrenner) {
  for (const double g : {0.1, 0.05, 0.025}) {
    const Slide s = runSlide(g * kA);
    const double total = s.resolved + s.subGrid, ref = goldmanCoxBrenner(g * kA);
    fmt::print("d/a = {:.3f} ({:.2f} cells): F* resolved {:.4f} + sub-grid {:.4f} = {:.4f}, GCB "
               "{:.4f}, ratio {:.4f} (resolved alone {:.4f})\n", g, g * kA / kCell, s.resolved,
               s.subGrid, total, ref, total / ref, s.resolved / ref);
    // 5 %: the cut-off coupling.lubrication_tangential_cutoff = 0.5 cells was fitted on these
    // runs (0.44-0.51 cells; measured 0.995 / 1.019 / 1.025), so the test guards the model
    // against changes of the forcing near walls; the asymptote itself neglects an
    // O(d/a ln(a/d)) term, a few % at d = 0.1 a. The resolved drag alone is 0.94 / 0.83 / 0.73
    // of it: the resolved flow saturates below half a cell.
    const double tolerance = 0.05;
    const bool ok = std::abs(total / ref - 1) <= tolerance;
    test::recordValidation(fmt::format("slide_sphere_d{:g}a", g), "drag_over_gcb", total / ref,
                           1.0, tolerance, "-", ok);
    EXPECT_TRUE(ok) << "d/a = " << g;
  }
}

}  // namespace
}  // namespace hfdib

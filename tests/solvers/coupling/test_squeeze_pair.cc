// Validation: two equal spheres driven towards each other along their line of centres through a
// very viscous fluid (assets/cases/coupled/squeeze_pair.toml: D = 1 mm, 8 cells/D, 0.01 m/s
// each, Re ~ 5e-6), against the exact resistance of the pair: by symmetry each sphere moves as
// a sphere approaching a free surface at half the gap h (Brenner 1961; Maude 1961). The bodies
// are prescribed, so they take no lubrication links: the measured factor is the resolved drag
// plus the sub-grid squeeze force of solvers/dem/Lubrication.h at the case's cut-off, as the
// implicit update would add it between free bodies. This checks the forcing's fade between two
// bodies (ImmersedBoundary::pairGapFactor) from 1.6 cells of gap down to 0.16 cells, with the
// mid-plane on a face plane (the worst alignment) and on a cell-centre plane.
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
#include "solvers/dem/Lubrication.h"
#include "tests/solvers/coupling/BrennerSeries.h"
#include "tests/support/CsvTable.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

constexpr double kA = 5e-4, kMu = 1.0, kSpeed = 0.01, kCell = 1.25e-4;
constexpr double kMid = 0.004;  // the mid-plane at the start: the face plane z = 32 h

/// (h / a, |F_z| of the upper sphere) per time row of bodies.csv, h = half the gap.
std::vector<std::pair<double, double>> track(const std::string& dir) {
  const test::CsvTable t = test::readCsv(dir + "/bodies.csv");
  const size_t id = t.column("id"), z = t.column("z"), fz = t.column("hydro_fz");
  std::vector<std::pair<double, double>> out;
  double zLower = 0;
  for (const std::vector<double>& v : t.rows) {
    if (v.size() <= std::max({id, z, fz})) continue;
    if (v[id] == 0) zLower = v[z];
    else out.emplace_back((v[z] - zLower - 2 * kA) / (2 * kA), std::abs(v[fz]));
  }
  return out;
}

void runPair(const char* name, double shift) {
  ParameterSet p = makeParameterSet();
  const std::string source = std::string(HFDIB_SOURCE_DIR) + "/assets/cases/coupled/squeeze_pair.toml";
  p.readFile(source);
  // Start at h = 0.2 a (1.6 cells of gap) and stop past h = 0.02 a (0.16 cells): 9 ms, about
  // 1100 steps. The squeeze flow is quasi-steady within a few steps (a^2 / nu = 0.25 ms); the
  // impulsive start's history force, ~ a / sqrt(pi nu t) of Stokes's drag, is below 3 % of the
  // pair's resistance by h = 0.1 a (the full run from h = a agrees within 1 %).
  const double start = 0.2 * kA;
  const double zA = kMid + shift - kA - start, zB = kMid + shift + kA + start;
  for (const std::string& o :
       {fmt::format("body.a.position=[0.002, 0.002, {}]", zA),
        fmt::format("body.b.position=[0.002, 0.002, {}]", zB),
        std::string("time.end=0.0091"), std::string("output.progress_every=100000")})
    p.applyOverride(o);
  const dem::LubricationOptions lub = lubricationOptions(p, kMu, kCell);
  RunOptions options;
  options.caseSource = source;
  options.outputDir = test::validationDir(name);
  setVerbosity("quiet");
  runCoupledCase(p, options);
  const auto t = track(options.outputDir);
  const double stokes = 6 * std::numbers::pi * kMu * kA * kSpeed;
  for (const double g : {0.15, 0.1, 0.05, 0.03, 0.02}) {
    const double resolved = test::valueAtGap(t, g) / stokes;
    const double subGrid = dem::lubricationForce(lub, 2 * g * kA, 0.5 * kA, 2 * kSpeed) / stokes;
    const double exact = test::brennerFreeSurface(g), ratio = (resolved + subGrid) / exact;
    fmt::print("{}: h/a = {:.2f} (gap {:.2f} cells): resolved {:.3f} + sub-grid {:.3f}, exact "
               "{:.3f}, ratio {:.4f}\n", name, g, 2 * g * kA / kCell, resolved, subGrid, exact,
               ratio);
    // 16 % at gaps of 0.8-1.2 cells: between the fade's onset (half-gap 0.75 cells) and the
    // sub-grid force's (0.75 cells) the resolved flow alone carries the squeeze, with the
    // sphere-wall case's deficit there (0.86 measured at 0.8 cells with the mid-plane on a face
    // plane). 8 % below 0.5 cells, where the fade frees the gap and the sub-grid force carries
    // the singular part: measured 0.95-1.00 (docs/VALIDATION.md). Before this fade the pair met
    // 3.7x the exact resistance at 0.4 cells.
    const double tolerance = g >= 0.1 ? 0.16 : 0.08;
    const bool ok = resolved > 0 && std::abs(ratio - 1) <= tolerance;
    test::recordValidation(fmt::format("{}_h{:g}a", name, g), "lambda_over_exact", ratio, 1.0,
                           tolerance, "-", ok);
    EXPECT_TRUE(ok) << name << " at h/a = " << g;
  }
}

TEST(SqueezePair, MidPlaneOnAFacePlane) { runPair("squeeze_pair_face", 0.0); }

TEST(SqueezePair, MidPlaneOnACellCentrePlane) { runPair("squeeze_pair_centre", 0.5 * kCell); }

}  // namespace
}  // namespace hfdib

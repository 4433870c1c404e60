// Validation: two equal spheres in tangential relative motion at a small gap through a very
// viscous fluid (assets/cases/coupled/slide_pair.toml: D = 1 mm, 8 cells/D, Re ~ 0.005, both
// prescribed), against the exact two-sphere resistance functions (tests/data/
// two_sphere_resistance.csv, Jeffrey & Onishi 1984 tabulated):
//   sliding, U_A = -U/2 x, U_B = +U/2 x, line of centres z, no spin:
//     F_B = -6 pi mu a (U/2) (Y11A - Y12A) x,  T_B = +4 pi mu a^2 (U/2) (Y12B - Y11B) y;
//   co-rotating, Omega_A = Omega_B = Omega y, at rest (the surfaces slide at 2 Omega a):
//     T_A = -8 pi mu a^3 Omega (Y11C + Y12C) y,  F_A = -4 pi mu a^2 Omega (Y12B - Y11B) x.
// (Signs from the resistance's symmetry and the physics: the gap's shear pulls each surface
// back.) The bodies are prescribed, so they take no lubrication links: the measured loads are
// the resolved ones plus the tangential sub-grid load of solvers/dem/GapResistance.h at the
// case's cut-off, as the implicit update adds it between free bodies. The sliding sphere at a
// wall (test_slide_sphere.cc) fitted that cut-off; this is where a suspension's gaps are.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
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

constexpr double kA = 5e-4, kMu = 1.0, kSpeed = 0.01, kCell = 1.25e-4, kMid = 0.004;
constexpr double kEnd = 0.004, kOmega = 10.0;  // s, rad/s (surface speed 0.005 m/s)
constexpr double kPi = std::numbers::pi;

struct Exact {
  double ya11, ya12, yb11, yb12, yc11, yc12;
};

Exact exactAt(double xi) {
  const test::CsvTable t =
      test::readCsv(std::string(HFDIB_SOURCE_DIR) + "/tests/data/two_sphere_resistance.csv");
  for (const std::vector<double>& r : t.rows)
    if (r.size() >= 7 && std::abs(r[0] - xi) < 1e-9) return {r[1], r[2], r[3], r[4], r[5], r[6]};
  throw std::runtime_error(fmt::format("two_sphere_resistance.csv has no row xi = {}", xi));
}

/// Means over t >= 3 ms of a body's hydrodynamic force x and torque y.
struct Load {
  double fx = 0, ty = 0;
};

Load meanLoad(const test::CsvTable& t, int id) {
  const size_t time = t.column("time"), i = t.column("id"), fx = t.column("hydro_fx"),
               ty = t.column("hydro_ty");
  Load m;
  int n = 0;
  for (const std::vector<double>& v : t.rows)
    if (v.size() > ty && v[i] == id && v[time] >= 0.75 * kEnd) m.fx += v[fx], m.ty += v[ty], ++n;
  if (n > 0) m.fx /= n, m.ty /= n;
  return m;
}

enum class Motion { Slide, CoRotate };

/// One run: the resolved loads of A and B and the sub-grid loads per unit log factor
/// L = ln(h_t / h) (GapResistance.h is linear in L).
struct PairRun {
  Load resolvedA, resolvedB, perLogA, perLogB;
};

PairRun runPair(double xi, Motion motion) {
  ParameterSet p = makeParameterSet();
  const std::string source =
      std::string(HFDIB_SOURCE_DIR) + "/assets/cases/coupled/slide_pair.toml";
  p.readFile(source);
  const double zA = kMid - kA - 0.5 * xi * kA, zB = kMid + kA + 0.5 * xi * kA;
  // Sliding: the pair passes level at mid-run, so the centre distance grows by at most
  // (U T / 2)^2 / (2 r) = 4e-4 a at the ends; in the window (3-4 ms) by 1e-4 to 4e-4 a, 0.4-1.6 %
  // of the smallest gap (0.1-0.4 % at xi = 0.1), which moves the loads by 0.1-0.25 %.
  const bool slide = motion == Motion::Slide;
  const double shift = slide ? 0.25 * kSpeed * kEnd : 0.0;
  const double u = slide ? 0.5 * kSpeed : 0.0, w = slide ? 0.0 : kOmega;
  for (const std::string& o : {fmt::format("body.a.position=[{}, 0.003, {}]", 0.003 + shift, zA),
                               fmt::format("body.b.position=[{}, 0.003, {}]", 0.003 - shift, zB),
                               fmt::format("body.a.velocity=[{}, 0, 0]", -u),
                               fmt::format("body.b.velocity=[{}, 0, 0]", u),
                               fmt::format("body.a.angular_velocity=[0, {}, 0]", w),
                               fmt::format("body.b.angular_velocity=[0, {}, 0]", w),
                               fmt::format("time.end={}", kEnd),
                               std::string("output.progress_every=100000")})
    p.applyOverride(o);
  RunOptions options;
  options.caseSource = source;
  options.outputDir = test::validationDir(
      fmt::format("slide_pair_{}_xi{:g}", slide ? "slide" : "corotate", xi));
  setVerbosity("quiet");
  runCoupledCase(p, options);
  const test::CsvTable t = test::readCsv(options.outputDir + "/bodies.csv");
  PairRun r{meanLoad(t, 0), meanLoad(t, 1), {}, {}};
  // The sub-grid load the implicit update would add, -R (U_A, Omega_A, U_B, Omega_B), at L = 1.
  Eigen::Matrix<double, 12, 1> v = Eigen::Matrix<double, 12, 1>::Zero();
  v(0) = -u, v(6) = u, v(4) = w, v(10) = w;
  const Eigen::Matrix<double, 12, 1> load =
      -dem::tangentialResistance(kMu, kA, kA, Eigen::Vector3d::UnitZ(), 1.0) * v;
  r.perLogA = {load(0), load(4)};
  r.perLogB = {load(6), load(10)};
  return r;
}

/// The case's sub-grid lubrication, with the tangential terms on (the bodies are prescribed, so
/// the run itself applies none).
dem::LubricationOptions caseLubrication() {
  ParameterSet p = makeParameterSet();
  p.readFile(std::string(HFDIB_SOURCE_DIR) + "/assets/cases/coupled/slide_pair.toml");
  dem::LubricationOptions lub = lubricationOptions(p, kMu, kCell);
  lub.tangential = true;
  return lub;
}

/// Prints and records one load: resolved + sub-grid against exact, and the cut-off (cells) at
/// which the sum would equal exact.
bool check(const dem::LubricationOptions& lub, const std::string& name, double xi,
           double resolved, double perLog, double exact, double scale) {
  const double l = dem::tangentialLogFactor(lub, xi * kA, 0.5 * kA, false);
  const double total = resolved + l * perLog;
  const double fitCutoff = xi * kA / kCell * std::exp((exact - resolved) / perLog);
  fmt::print("{} xi = {:.3f} ({:.2f} cells): resolved {:.4f} + sub-grid {:.4f} = {:.4f}, exact "
             "{:.4f}, ratio {:.4f} (resolved alone {:.4f}); exact-fit cut-off {:.3f} cells\n",
             name, xi, xi * kA / kCell, resolved / scale, l * perLog / scale, total / scale,
             exact / scale, total / exact, resolved / exact, fitCutoff);
  // 6 %: the pair cut-off coupling.lubrication_tangential_cutoff_pair = 1.0 cells was fitted on
  // these runs (exact-fit 0.94-1.07 cells for three of the loads, 1.12-1.28 for the
  // co-rotating torque; measured within 0.954-1.019), so the test guards the model against
  // changes of the forcing between bodies. Measured on the way: a box of 8 x 8 x 10 D moves
  // the sliding force by +0.4 %, the mid-plane on a cell-centre plane by -0.2 % (torque -1.4 %),
  // the window 2-3 ms against 3-4 ms by 0.3 %.
  const double tolerance = 0.06;
  const bool ok = std::abs(total / exact - 1) <= tolerance;
  test::recordValidation(fmt::format("{}_xi{:g}", name, xi), "load_over_exact", total / exact, 1.0,
                         tolerance, "-", ok);
  return ok;
}

TEST(SlidePair, SlidingAndCoRotatingAgainstTwoSphereResistance) {
  const dem::LubricationOptions lub = caseLubrication();
  for (const double xi : {0.1, 0.05, 0.025}) {
    const Exact e = exactAt(xi);
    const PairRun s = runPair(xi, Motion::Slide), c = runPair(xi, Motion::CoRotate);
    // Sliding, units 6 pi mu a U/2 and 4 pi mu a^2 U/2.
    const double slideF = 6 * kPi * kMu * kA * 0.5 * kSpeed;
    const double slideT = 4 * kPi * kMu * kA * kA * 0.5 * kSpeed;
    EXPECT_TRUE(check(lub, "slide_pair_force", xi, s.resolvedB.fx, s.perLogB.fx,
                      -slideF * (e.ya11 - e.ya12), slideF));
    EXPECT_TRUE(check(lub, "slide_pair_torque", xi, s.resolvedB.ty, s.perLogB.ty,
                      slideT * (e.yb12 - e.yb11), slideT));
    // Co-rotating, units 8 pi mu a^3 Omega and 4 pi mu a^2 Omega.
    const double spinT = 8 * kPi * kMu * kA * kA * kA * kOmega;
    const double spinF = 4 * kPi * kMu * kA * kA * kOmega;
    EXPECT_TRUE(check(lub, "corotate_pair_torque", xi, c.resolvedA.ty, c.perLogA.ty,
                      -spinT * (e.yc11 + e.yc12), spinT));
    EXPECT_TRUE(check(lub, "corotate_pair_force", xi, c.resolvedA.fx, c.perLogA.fx,
                      -spinF * (e.yb12 - e.yb11), spinF));
    // Reciprocity of the resolved flow alone (Lorentz; exact in Stokes flow, independent of the
    // table and of the fit): in the units above the sliding torque and the co-rotating force are
    // both (Y12B - Y11B), with opposite signs. 2 %: the grid and the forcing are not exactly
    // symmetric, Re = 0.005; measured within 0.3 %.
    const double torque = s.resolvedB.ty / slideT, force = -c.resolvedA.fx / spinF;
    fmt::print("reciprocity xi = {}: sliding torque {:.4f}, co-rotating force {:.4f}, ratio "
               "{:.4f}\n", xi, torque, force, torque / force);
    const bool ok = std::abs(torque / force - 1) <= 0.02;
    test::recordValidation(fmt::format("slide_pair_reciprocity_xi{:g}", xi), "torque_over_force",
                           torque / force, 1.0, 0.02, "-", ok);
    EXPECT_TRUE(ok) << "xi = " << xi;
  }
}

}  // namespace
}  // namespace hfdib

// Validation of the virtual Couette rheometer (solvers/rheology/, docs/RHEOLOGY.md) through the
// example case assets/cases/rheology/spheres_dilute.toml:
//   - the fluid alone has eta_r = 1 (plates' traction of the linear profile, within 0.1 %);
//   - dilute spheres (phi ~ 0.05, 34 of them, plates 10 D apart) reach Einstein's 1 + 2.5 phi
//     within 2 % (issue 6) by the particle stresslets, and the plates' traction agrees with them.
// Env for studies: HFDIB_RHEO_CPD, _STRAIN, _PHI, _WIDTH and _GAP (in D), _SHEAR (1/s), _FRACTION
// (coupling.relaxation_fraction), _VM (coupling.virtual_mass).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "run/RheometerRun.h"
#include "solvers/rheology/Rheometer.h"
#include "tests/support/CsvTable.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::rheology {
namespace {

double envOr(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

ParameterSet exampleCase(const std::vector<std::string>& overrides) {
  ParameterSet p = makeParameterSet();
  p.readFile(std::string(HFDIB_SOURCE_DIR) + "/assets/cases/rheology/spheres_dilute.toml");
  p.applyOverride("output.fields_interval=0");
  p.applyOverride("output.progress_every=100000");
  for (const std::string& o : overrides) p.applyOverride(o);
  return p;
}

nlohmann::json run(const ParameterSet& p, const std::string& name) {
  RunOptions options;
  options.caseSource = std::string(HFDIB_SOURCE_DIR) + "/assets/cases/rheology/spheres_dilute.toml";
  options.outputDir = test::validationDir("rheology/" + name);
  setVerbosity("quiet");
  runRheometerCase(p, options);
  std::ifstream in(options.outputDir + "/rheology.json");
  return nlohmann::json::parse(in);
}

TEST(Rheometer, FluidAlone) {
  const nlohmann::json j = run(exampleCase({"rheometer.volume_fraction=0", "rheometer.strain=2",
                                            "domain.cells=[8,8,16]",
                                            "domain.size=[0.001,0.001,0.002]"}),
                               "fluid_alone");
  const double eta = j["relative_viscosity"]["mean"];
  fmt::print("fluid alone: eta_r = {:.6f} (+- {:.2e}) over {} steps\n", eta,
             double(j["relative_viscosity"]["half_width"]), int(j["steps"]));
  // 0.1 %: the figure. The linear profile is a steady solution of the discrete
  // equations, so anything above round-off means a wrong traction, sign or shear rate.
  const bool ok = std::abs(eta - 1) <= 1e-3;
  test::recordValidation("rheometer_fluid_alone", "relative_viscosity", eta, 1.0, 1e-3, "-", ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR(double(j["relative_viscosity_stresslet"]["mean"]), 1.0, 1e-12);  // no bodies
}

TEST(Rheometer, DiluteSpheresEinstein) {
  // The example case in a box that meets the reference's conditions: plates 10 D apart,
  // periodic sides 6 D (34 spheres at phi = 0.05), Re_p = gamma a^2 / nu = 0.1, 5 strain units.
  const double cpd = envOr("HFDIB_RHEO_CPD", 8), strain = envOr("HFDIB_RHEO_STRAIN", 5);
  std::vector<std::string> o = {fmt::format("rheometer.strain={}", strain),
                                fmt::format("coupling.relaxation_fraction={}",
                                            envOr("HFDIB_RHEO_FRACTION", 0.5))};
  const double width = envOr("HFDIB_RHEO_WIDTH", 6);  // periodic sides, in D
  const double gap = envOr("HFDIB_RHEO_GAP", 10);     // plate gap, in D
  o.push_back(fmt::format("rheometer.shear_rate={}", envOr("HFDIB_RHEO_SHEAR", 0.4)));
  {  // box in diameters: width x width x gap
    const int n = static_cast<int>(std::lround(width * cpd)), nz = static_cast<int>(std::lround(gap * cpd));
    o.push_back(fmt::format("domain.cells=[{},{},{}]", n, n, nz));
    o.push_back(fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", n * 1e-3 / cpd, n * 1e-3 / cpd,
                            nz * 1e-3 / cpd));
  }
  if (std::getenv("HFDIB_RHEO_VM")) o.push_back(fmt::format("coupling.virtual_mass={}", envOr("HFDIB_RHEO_VM", 1)));
  if (std::getenv("HFDIB_RHEO_PHI")) o.push_back(fmt::format("rheometer.volume_fraction={}", envOr("HFDIB_RHEO_PHI", 0.05)));
  const std::string name = fmt::format("dilute_{}cpd", int(cpd));
  const nlohmann::json j = run(exampleCase(o), name);
  const double phi = j["volume_fraction"];
  const double einstein = 1 + 2.5 * phi, batchelor = einstein + 6.2 * phi * phi;
  double eta[2] = {0, 0};
  const char* keys[2] = {"relative_viscosity_stresslet", "relative_viscosity"};
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json& r = j[keys[k]];
    eta[k] = r["mean"];
    fmt::print("dilute spheres, {} cells/D, phi = {:.4f} ({} bodies), gap/D = {:.2f}, Re_p = {:.3g}: "
               "{} = {:.4f} +- {:.4f} (steady {} from strain {:.2f}); Einstein {:.4f} ({:+.2f} %), "
               "Batchelor {:.4f} ({:+.2f} %); {} steps, {:.1f} s\n",
               cpd, phi, int(j["bodies"]), double(j["gap_over_diameter"]),
               double(j["particle_reynolds"]), keys[k], eta[k], double(r["half_width"]),
               bool(r["steady"]), double(r["window_start_strain"]), einstein,
               100 * (eta[k] / einstein - 1), batchelor, 100 * (eta[k] / batchelor - 1),
               int(j["steps"]), double(j["wall_seconds"]));
  }
  // The primary estimate must be steady: its means over strains 1-3 and 3-5 agree within 0.5 %
  // (a quarter of the 2 % figure). MSER-5's flag is printed, not asserted: on this series (per
  // strain unit 1.133-1.135, batch noise ~0.04 %) it reads a 0.1 % drift as "not steady".
  const test::CsvTable series =
      test::readCsv(test::validationDir("rheology/" + name) + "/rheology.csv");
  const std::vector<double> st = series.values("strain"), bulk = series.values("eta_r_stresslet");
  double sum[2] = {0, 0};
  int count[2] = {0, 0};
  for (size_t i = 0; i < st.size(); ++i)
    if (st[i] >= 1) {
      const int half = st[i] >= 1 + 0.5 * (strain - 1) ? 1 : 0;
      sum[half] += bulk[i];
      ++count[half];
    }
  ASSERT_GT(count[0] * count[1], 0);
  const double drift = (sum[1] / count[1]) / (sum[0] / count[0]) - 1;
  fmt::print("stresslet drift between the halves of strains 1-{:g}: {:+.3f} %\n", strain,
             100 * drift);
  test::recordValidation(fmt::format("rheometer_dilute_stresslet_{}cpd", int(cpd)),
                         "drift_between_halves", drift, 0, 0.005, "-", std::abs(drift) <= 0.005);
  EXPECT_LE(std::abs(drift), 0.005);
  // The suspension viscosity is the bulk stress (stresslets): within 2 % of Einstein, the issue's
  // figure for phi <= 0.05 (Einstein is the dilute limit; Batchelor's O(phi^2) term is +1.4 % of
  // it at 0.05).
  const bool ok = std::abs(eta[0] / einstein - 1) <= 0.02;
  test::recordValidation(fmt::format("rheometer_dilute_stresslet_{}cpd", int(cpd)),
                         "relative_viscosity", eta[0], einstein, 0.02 * einstein, "-", ok);
  EXPECT_TRUE(ok);
  // The plates see the same stress through the fluid (momentum balance across the gap) and
  // average more slowly (wider interval). 1.5 %: 3 times the plates' 95 % half width of the
  // 8-cell run (0.45 %).
  const bool agree = std::abs(eta[1] / eta[0] - 1) <= 0.015;
  test::recordValidation(fmt::format("rheometer_dilute_plates_vs_stresslet_{}cpd", int(cpd)),
                         "ratio", eta[1] / eta[0], 1.0, 0.015, "-", agree);
  EXPECT_TRUE(agree);
  // The box's momentum balance, step by step the same series (docs/RHEOLOGY.md): over strains
  // 1-5 the plates' flux equals the first moment of the bodies' loads up to the change of the
  // velocity profile's own moment over the window and the Reynolds stress (Re_p = 0.1). 1 %:
  // measured 0.4 % at phi = 0.1 and 0.1 % at 0.2-0.3 in the validation box (session 14); the
  // end-of-step plates of sessions 5-13 failed it at phi = 0.4 by 7 %. The bodies' force balance
  // (imbalance, in units of eta_r) is 6e-4 at phi = 0.1-0.2: 2e-3 allowed.
  const std::vector<double> plates = series.values("eta_r_wall"),
                            first = series.values("eta_r_first_moment"),
                            imbalance = series.values("imbalance");
  double sp = 0, sf = 0, si = 0;
  int n = 0;
  for (size_t i = 0; i < st.size(); ++i) {
    if (st[i] < 1) continue;
    sp += plates[i];
    sf += first[i];
    si += imbalance[i];
    ++n;
  }
  const double balance = sp / sf - 1, meanImbalance = si / n;
  fmt::print("plates {:.4f} against the loads' first moment {:.4f} ({:+.3f} %), imbalance {:.2e} "
             "(means over strains 1-{:g})\n", sp / n, sf / n, 100 * balance, meanImbalance, strain);
  const bool balanced = std::abs(balance) <= 0.01 && std::abs(meanImbalance) <= 2e-3;
  test::recordValidation(fmt::format("rheometer_dilute_momentum_balance_{}cpd", int(cpd)),
                         "plates_over_first_moment", sp / sf, 1.0, 0.01, "-", balanced);
  EXPECT_TRUE(balanced);
}

TEST(Rheometer, OwnedKeysAreRefused) {
  ParameterSet p = exampleCase({"boundary.z_max.velocity=[1,0,0]"});
  try {
    configureRheometer(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary.z_max.velocity"), std::string::npos) << e.what();
  }
  ParameterSet q = exampleCase({"rheometer.shape=\"rod\""});
  EXPECT_THROW(configureRheometer(q), InputError);
}

/// Largest |omega| of any body over bodies.csv, in units of gamma / 2 (a free sphere's spin in
/// the undisturbed shear).
double largestSpin(const std::string& dir, double shearRate) {
  const test::CsvTable t = test::readCsv(dir + "/bodies.csv");
  const size_t wx = t.column("wx"), wy = t.column("wy"), wz = t.column("wz");
  double largest = 0;
  for (const std::vector<double>& v : t.rows) {
    if (v.size() <= std::max({wx, wy, wz})) continue;
    largest = std::max(largest, std::sqrt(v[wx] * v[wx] + v[wy] * v[wy] + v[wz] * v[wz]));
  }
  return largest / (0.5 * shearRate);
}

TEST(Rheometer, LubricatedDenseSuspensionIsStable) {
  // phi = 0.4 with sub-grid lubrication (33 spheres in the example's small box, 1 strain unit).
  // Integrated in the DEM's sub-steps, the squeeze force and the implicit update disagreed on the
  // bodies' velocities and the bodies rattled at the fluid step's frequency: spins of 10-112 x
  // gamma/2 within 0.2 strain units and the step cut 5-fold by the CFL limit. Solved with the
  // bodies' equations (CoupledSystem::setLubrication) it is stable. 3 x gamma/2: a free sphere
  // spins at gamma/2 and its neighbours perturb it; the stable runs at phi = 0.3-0.4 stay below
  // 2.05 x (docs/VALIDATION.md).
  const std::vector<std::string> common = {"rheometer.volume_fraction=0.4", "rheometer.strain=1"};
  std::vector<std::string> lubricated = common;
  lubricated.push_back("coupling.lubrication=true");
  const double gamma = exampleCase({}).getReal("rheometer.shear_rate");
  const nlohmann::json with = run(exampleCase(lubricated), "dense_lubricated");
  const nlohmann::json without = run(exampleCase(common), "dense_unlubricated");
  const double spin = largestSpin(test::validationDir("rheology/dense_lubricated"), gamma);
  const double etaWith = with["relative_viscosity"]["mean"];
  const double etaWithout = without["relative_viscosity"]["mean"];
  fmt::print("phi = {:.4f}, 1 strain unit: eta_r (plates) {:.4f} with lubrication, {:.4f} without "
             "({:+.1f} %); largest spin with it {:.2f} x gamma/2; {} steps\n",
             double(with["volume_fraction"]), etaWith, etaWithout,
             100 * (etaWith / etaWithout - 1), spin, int(with["steps"]));
  const bool stable = spin <= 3.0;
  test::recordValidation("rheometer_dense_lubricated", "largest_spin_over_half_shear", spin, 1.0,
                         2.0, "-", stable);
  EXPECT_TRUE(stable);
  // The squeeze force resists every approach and separation, so it can only add dissipation:
  // the viscosity must rise (by 14-17 % at phi = 0.3, docs/VALIDATION.md).
  EXPECT_GT(etaWith, etaWithout);
  // The same number of steps: the CFL limit never cut the step.
  EXPECT_EQ(int(with["steps"]), int(without["steps"]));
}

}  // namespace
}  // namespace hfdib::rheology

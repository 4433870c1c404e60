// DEM bodies on the composite (adaptive) grid (solvers/amr/CompositeBodies.h, AdaptiveCoupledRun.h):
// the indicator of a level-set body of any shape against its closed-form volume, the band the
// grid refines around it, the refusal of a body that left its band, and `hfdib run` of coupled
// cases on 3 levels: the settling sphere (assets/cases/coupled/settling_sphere.toml) against ten
// Cate et al. (2002) E4, against the sphere-only coupling (MovingSphere) and, after landing,
// against the buoyant weight its contact must carry; two spheres side by side; a fixed sphere
// in a stream against the drag validation's FixedSphereCase.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "geometry/Shapes.h"
#include "run/Simulation.h"
#include "solvers/amr/CompositeBodies.h"
#include "solvers/amr/FixedSphereCase.h"
#include "solvers/amr/MovingSphere.h"
#include "solvers/amr/SettlingSphereCase.h"
#include "solvers/coupling/BodyDistance.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/dem/DemSystem.h"
#include "tests/support/CsvTable.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

constexpr double kH = 1e-3;  // finest cell, m
const Vec3 kSemiAxes(6e-3, 4e-3, 3e-3);

/// A DEM with one ellipsoid (semi-axes 6, 4, 3 h), off the grid's symmetry and turned 30 degrees
/// about (1, 1, 0), its level set at voxel h/2 with a band of 9 h (as a coupled run builds it
/// for band 4 + buffer 2: band + buffer + 3 cells).
struct Ellipsoid {
  dem::DemSystem dem{dem::DemOptions{}};
  Ellipsoid() {
    const LevelSet ls = buildLevelSet(EllipsoidShape{kSemiAxes}, {12, 18});
    const int shape = dem.addShape(dem::makeContactShape("ellipsoid", ls, 0.5 * kH));
    dem::Material m;
    m.density = 2000;
    const int mat = dem.addMaterial(m);
    const dem::Quat q(Eigen::AngleAxisd(std::numbers::pi / 6, Vec3(1, 1, 0).normalized()));
    dem.addBody(shape, mat, Vec3(16.3e-3, 15.7e-3, 16.1e-3), q);
  }
};

std::shared_ptr<const AmrHierarchy> gridAround(const CompositeBodies& bodies, double band) {
  return AmrHierarchy::build({32, 32, 32}, {false, false, false}, kH, 3,
                             bodies.bandCriterion(kH, band));
}

TEST(CompositeBodies, EllipsoidIndicatorVolume) {
  Ellipsoid e;
  CompositeBodies bodies(e.dem, 1000);
  const auto h = gridAround(bodies, 6 * kH);
  const BodyLeaves leaves = bodyLeaves(*h, coupling::immersedBody(e.dem, 0),
                                       e.dem.shapes()[0].boundingRadius, 0);
  double volume = 0;
  for (size_t k = 0; k < leaves.forced.size(); ++k)
    volume += leaves.lambda[k] * std::pow(h->voxelSize(h->leaf(leaves.forced[k].leaf).level), 3);
  const double exact = 4.0 / 3.0 * std::numbers::pi * kSemiAxes.prod();
  const double err = volume / exact - 1;
  std::vector<size_t> per = h->leavesPerLevel();
  fmt::print("ellipsoid 12 x 8 x 6 h: grid volume {:.6e} m^3, exact {:.6e}: {:+.3e}; leaves per "
             "level {} {} {}\n",
             volume, exact, err, per[0], per[1], per[2]);
  // The sphere's indicator (the same plane cut with the curvature shift) errs by 3.2e-4 at 8
  // cells per diameter (tests/solvers/coupling/test_indicator.cc). The ellipsoid's curvature
  // varies along the surface and its smallest axis has 6 cells: 1e-3 (measured 1.4e-4).
  EXPECT_LT(std::abs(err), 1e-3);
  test::recordValidation("amr_body_indicator_ellipsoid", "volume_rel_error", err, 0, 1e-3, "1",
                         std::abs(err) < 1e-3);
  // The band: every finest cell within 6 h of the surface lies in a level-0 leaf (its distance
  // from the level set, which reaches that far), and the grid is coarser elsewhere.
  LevelSetSampler sampler(e.dem.shapes()[0].levelSet);
  const coupling::ImmersedBody body = coupling::immersedBody(e.dem, 0);
  int missing = 0, inBand = 0;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j)
      for (int k = 0; k < 32; ++k) {
        const Vec3 x((i + 0.5) * kH, (j + 0.5) * kH, (k + 0.5) * kH);
        if (std::abs(sampler.distance(body.pose.toBody(x))) >= 5.9 * kH) continue;
        ++inBand;
        if (h->leaf(h->leafAtFinestCell({i, j, k})).level != 0) ++missing;
      }
  EXPECT_EQ(missing, 0) << "of " << inBand << " finest cells within the band";
  EXPECT_GT(per[1] + per[2], 0u);
  EXPECT_LT(per[0], size_t(32 * 32 * 32) / 2);
}

TEST(CompositeBodies, RefusesABodyThatLeftItsBand) {
  Ellipsoid e;
  CompositeBodies bodies(e.dem, 1000);
  const auto h = gridAround(bodies, 2 * kH);
  EXPECT_NO_THROW(bodyLeaves(*h, coupling::immersedBody(e.dem, 0),
                             e.dem.shapes()[0].boundingRadius, 0));
  e.dem.bodies()[0].state.position.x() += 4 * kH;  // beyond its band of 2 cells
  EXPECT_GT(bodies.surfaceTravel(), 3.9 * kH);
  EXPECT_THROW(bodyLeaves(*h, coupling::immersedBody(e.dem, 0),
                          e.dem.shapes()[0].boundingRadius, 0),
               SimulationError);
}

TEST(CompositeBodies, RegridAcrossACoarseCore) {
  // A sphere of 24 cells across with a band of 2 + 1 cells: its core is coarse, and moved by
  // 1.5 cells the new grid refines and merges some core leaves. The inside momentum of the last
  // step's leaves must be taken on the new grid all the same (insideMomentumAcrossRegrid): in a
  // uniform stream it is the same sum lambda V U before and after, to round-off.
  dem::DemOptions o;
  o.closedFormSpheres = true;
  dem::DemSystem dem(o);
  const double R = 12 * kH;
  const int shape = dem.addShape(dem::makeContactShape(
      "ball", buildLevelSet(SphereShape{R}, {24, 12}), 2 * kH));
  dem::Material m;
  m.density = 2000;
  dem.addBody(shape, dem.addMaterial(m), Vec3(32.3e-3, 31.6e-3, 32.2e-3), dem::Quat::Identity());
  CompositeBodies bodies(dem, 1000);
  std::array<BoundaryType, 6> types;
  types.fill(BoundaryType::Periodic);
  CompositeFluidSettings s;
  for (auto& f : s.faces) f.type = BoundaryType::Periodic;
  auto fluidAround = [&] {
    auto h = AmrHierarchy::build({64, 64, 64}, {true, true, true}, kH, 3,
                                 bodies.bandCriterion(kH, 3 * kH));
    auto f = std::make_unique<CompositeFluid>(std::make_shared<CompositeGrid>(h, types), s);
    for (auto& v : f->velocity()[0]) v = 0.01;
    return f;
  };
  auto before = fluidAround();
  before->projectInitial();
  const BodyLeaves leaves = bodyLeaves(before->grid().hierarchy(), coupling::immersedBody(dem, 0),
                                       dem.shapes()[0].boundingRadius, 0);
  size_t core = 0;
  for (const ForcedLeaf& f : leaves.forced)
    if (before->grid().hierarchy().leaf(f.leaf).level > 0) ++core;
  bodies.applyForcing(*before);
  dem.bodies()[0].state.position.x() += 1.5 * kH;
  auto after = fluidAround();
  after->regridFrom(*before);
  EXPECT_NO_THROW(bodies.regridded(*before, *after));
  const Vec3d X{32.3e-3, 31.6e-3, 32.2e-3};
  Vec3d p0, l0, p1, l1;
  insideMomentumAcrossRegrid(before->grid().hierarchy(), *before, leaves.forced, leaves.lambda, X,
                             p0, l0);
  insideMomentumAcrossRegrid(before->grid().hierarchy(), *after, leaves.forced, leaves.lambda, X,
                             p1, l1);
  size_t lost = 0;
  for (const ForcedLeaf& f : leaves.forced) {
    const AmrLeaf& lf = before->grid().hierarchy().leaf(f.leaf);
    if (after->grid().hierarchy().lookup(lf.level, lf.cell) < 0) ++lost;
  }
  fmt::print("coarse core: {} of {} forced leaves coarse, {} not leaves of the new grid; inside "
             "momentum {:.9e} -> {:.9e}\n",
             core, leaves.forced.size(), lost, p0[0], p1[0]);
  EXPECT_GT(core, 0u);
  EXPECT_GT(lost, 0u);  // the case the regrid used to refuse
  EXPECT_NEAR(p1[0] / p0[0], 1.0, 1e-9);
}

TEST(CompositeBodies, RefusesABodyLighterThanTheFluid) {
  Ellipsoid e;  // 2000 kg/m^3
  EXPECT_THROW(CompositeBodies(e.dem, 2000), InputError);
  EXPECT_NO_THROW(CompositeBodies(e.dem, 1000));
}

struct CaseRun {
  test::CsvTable bodies;  ///< bodies.csv
  RunSummary summary;
};

/// `hfdib run` of assets/cases/coupled/<file> with the overrides (and no field snapshots, no
/// progress lines) into build/validation/<tag>.
CaseRun runCoupledCaseFile(const std::string& file, const std::vector<std::string>& overrides,
                           const std::string& tag) {
  ParameterSet p = makeParameterSet();
  const std::string source = std::string(HFDIB_SOURCE_DIR) + "/assets/cases/coupled/" + file;
  p.readFile(source);
  for (const std::string& o : overrides) p.applyOverride(o);
  p.applyOverride("output.fields_interval=0");
  p.applyOverride("output.progress_every=100000");
  RunOptions options;
  options.caseSource = source;
  options.outputDir = test::validationDir(tag);
  setVerbosity("quiet");
  CaseRun r;
  r.summary = runCase(p, options);
  r.bodies = test::readCsv(options.outputDir + "/bodies.csv");
  return r;
}

/// The settling sphere case on 3 levels (band 4 + buffer 2 cells) with the step of the
/// sphere-only run (SettlingSphereCase: min(tau / 4, 0.4 h / u_inf) = 0.0078125 s), to `end`.
test::CsvTable settleByCaseFile(double end, const std::string& tag) {
  return runCoupledCaseFile("settling_sphere.toml",
                            {"refinement.levels=3", "time.dt_fixed=0.0078125", "time.dt_max=0.01",
                             fmt::format("time.end={}", end)},
                            "amr_coupled_" + tag)
      .bodies;
}

TEST(AdaptiveCoupled, SettlingSphereLandsAndRests) {
  const test::CsvTable t = settleByCaseFile(2.5, "settling_E4_6cpd");
  const auto z = t.values("z"), vz = t.values("vz"), fz = t.values("contact_fz"),
             hz = t.values("hydro_fz"), time = t.values("time");
  const double D = 0.015, uInf = 0.128;  // ten Cate E4
  double uMax = 0;
  for (size_t i = 0; i < z.size() && z[i] > 1.5 * D; ++i) uMax = std::max(uMax, -vz[i]);
  // The sphere-only coupling (MovingSphere) on the same grids and steps, to its stop 1.5 D
  // above the floor.
  SettlingSphereCase c = tenCate2002("E4");
  c.levels = 3;
  const SettlingSphereResult ref = runSettlingSphere(c);
  const double vsTenCate = uMax / uInf - 1, vsSphere = uMax / ref.maxSpeed - 1;
  // At rest on the floor the contact carries the buoyant weight (m - rho_f V) g: the fluid's
  // pressure is the dynamic one, so the hydrodynamic load vanishes once the wake has come to
  // rest (its downward momentum still reaches the sphere: hydro F_z -3.3 % of the weight at
  // 2 s, -1.6 % at 2.5 s).
  const double V = std::numbers::pi * D * D * D / 6, weight = (1120.0 - 960.0) * V * 9.81;
  const double restForce = fz.back() / weight - 1;
  fmt::print("hfdib run, 3 levels: u_max {:.5f} m/s ({:+.2f} % of ten Cate's {:.3f}, {:+.3f} % of "
             "the sphere-only coupling's {:.5f}); at t = {:.2f} s: z {:.5f} m (radius {:.4f}), vz "
             "{:.2e} m/s, contact F_z {:.4e} N ({:+.2f} % of the buoyant weight {:.4e}), hydro "
             "F_z {:.2e} N\n",
             uMax, 100 * vsTenCate, uInf, 100 * vsSphere, ref.maxSpeed, time.back(), z.back(),
             0.5 * D, vz.back(), fz.back(), 100 * restForce, weight, hz.back());
  // 8 %: the sphere-only run's bound at 6 cells/D on this grid (test_moving_sphere.cc: 6.2 %
  // slow adaptive, 5.7 % on one level).
  EXPECT_LT(std::abs(vsTenCate), 0.08);
  // The same coupling through the DEM (velocity Verlet with the load held, the virtual mass of
  // the case) instead of the sphere's own update (none): measured +0.045 % (-0.07 % without the
  // virtual mass, whose terms cancel at a steady motion); 0.5 %.
  EXPECT_LT(std::abs(vsSphere), 0.005);
  // At rest: the speed below 1 % of u_inf, the contact force the buoyant weight within 2 % (the
  // decaying wake above, measured +1.7 %; +1.6 % without the virtual mass).
  EXPECT_LT(std::abs(vz.back()), 0.01 * uInf);
  EXPECT_LT(std::abs(restForce), 0.02);
  EXPECT_NEAR(z.back(), 0.5 * D, 0.05 * D);
  test::recordValidation("amr_coupled_settling_E4_6cpd", "u_inf_rel_error_vs_ten_cate",
                         vsTenCate, 0, 0.08, "1", std::abs(vsTenCate) < 0.08);
  test::recordValidation("amr_coupled_settling_E4_6cpd", "u_inf_rel_diff_vs_sphere_coupling",
                         vsSphere, 0, 0.005, "1", std::abs(vsSphere) < 0.005);
  test::recordValidation("amr_coupled_settling_E4_6cpd", "rest_contact_force_rel_error",
                         restForce, 0, 0.02, "1", std::abs(restForce) < 0.02);
}

/// Rows of body `id` in bodies.csv.
test::CsvTable bodyRows(const test::CsvTable& t, int id) {
  test::CsvTable out = t;
  out.rows.clear();
  const size_t c = t.column("id");
  for (const auto& r : t.rows)
    if (r.size() > c && r[c] == id) out.rows.push_back(r);
  return out;
}

// Light spheres rise (the virtual mass, coupling.virtual_mass = 8 by default): the E4 sphere
// with rho_p = 480 and 96 kg/m^3 (ratio 0.5 and 0.1) released at z = 30 mm, 0.6 s: up the box and
// onto the lid. Without the virtual mass the explicit update is unstable below a ratio of 1.
TEST(AdaptiveCoupled, LightSpheresRiseStably) {
  const double D = 0.015, lid = 0.16;
  for (const double rhoP : {480.0, 96.0}) {
    const test::CsvTable t =
        runCoupledCaseFile("settling_sphere.toml",
                           {"refinement.levels=3", fmt::format("material.nylon.density={}", rhoP),
                            "body.sphere.position=[0.05,0.05,0.03]", "time.end=0.6"},
                           fmt::format("amr_coupled_rising_{:.0f}", rhoP))
            .bodies;
    const auto z = t.values("z"), vz = t.values("vz"), vx = t.values("vx");
    double uMax = 0, side = 0;
    for (size_t i = 0; i < z.size(); ++i) {
      if (z[i] < lid - 1.5 * D) uMax = std::max(uMax, vz[i]);
      side = std::max(side, std::abs(vx[i]));
    }
    fmt::print("rising sphere, rho_p / rho_f = {:.2f}: u_max {:.4f} m/s, at the end z {:.5f} m "
               "(lid - R = {:.5f}), vz {:.1e} m/s, largest |vx| {:.1e} m/s\n",
               rhoP / 960, uMax, z.back(), lid - 0.5 * D, vz.back(), side);
    // Stable: it rises, stays on the axis, and ends on the lid (its contact holds it there).
    EXPECT_TRUE(std::isfinite(z.back()));
    EXPECT_NEAR(z.back(), lid - 0.5 * D, 0.05 * D);
    EXPECT_LT(side, 1e-9);
    if (rhoP == 480.0) {
      // Ratio 0.5 at Re 60: the unbounded Clift-Grace-Weber speed is 0.268 m/s; the uniform MAC
      // coupling reads 0.242 m/s in this box at 6 cells/D (-10 %, docs/VALIDATION.md; E4 is -8 %
      // there). 12 %.
      const double err = uMax / 0.268 - 1;
      EXPECT_LT(std::abs(err), 0.12);
      test::recordValidation("amr_coupled_rising_ratio05", "u_rel_error_vs_unbounded_cgw", err, 0,
                             0.12, "1", std::abs(err) < 0.12);
    }
  }
}

// A sphere settling down a periodic column (the E4 box with z periodic and no lid or floor)
// crosses the periodic face at t = 1.2 s: its band, forcing and regrids follow its nearest image
// through the face without a jump (then it falls into its own wake and speeds up).
TEST(AdaptiveCoupled, SphereCrossesAPeriodicFace) {
  const test::CsvTable t =
      runCoupledCaseFile("settling_sphere.toml",
                         {"refinement.levels=3", "boundary.z_min.type=periodic",
                          "boundary.z_max.type=periodic", "wall.box.lo=[0,0,-10]",
                          "wall.box.hi=[0.1,0.1,10]", "time.end=1.6", "time.dt_fixed=0.0078125",
                          "time.dt_max=0.01"},
                         "amr_coupled_periodic_column")
          .bodies;
  const auto time = t.values("time"), z = t.values("z"), vz = t.values("vz"), vx = t.values("vx");
  double jump = 0, side = 0;
  for (size_t i = 1; i < z.size(); ++i) {
    if (time[i] > 0.6) jump = std::max(jump, std::abs(vz[i] - vz[i - 1]) / std::abs(vz[i]));
    side = std::max(side, std::abs(vx[i]));
  }
  fmt::print("periodic column: z {:.4f} -> {:.4f} m, vz {:.5f} m/s at the end; largest change of "
             "vz per step after 0.6 s {:.2e} of vz; largest |vx| {:.1e} m/s\n",
             z.front(), z.back(), vz.back(), jump, side);
  EXPECT_LT(z.back(), -0.03);  // through the face
  // Terminal motion: the step's change of speed stays below 0.5 % across the face (measured
  // 0.14 %, which is the slow acceleration into its own wake).
  EXPECT_LT(jump, 0.005);
  EXPECT_LT(side, 1e-9);
}

// Two spheres side by side (assets/cases/coupled/settling_pair_adaptive.toml: 100 mm apart in a
// 200 mm wide box, mirror images about x = 100 mm) settle, land and rest: several bodies, each
// with its own leaves, carried source and load, and each with its own floor contact.
TEST(AdaptiveCoupled, SpherePairSettlesAsMirrorImages) {
  const test::CsvTable all =
      runCoupledCaseFile("settling_pair_adaptive.toml", {}, "amr_coupled_pair").bodies;
  const test::CsvTable a = bodyRows(all, 0), b = bodyRows(all, 1);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const auto xa = a.values("x"), xb = b.values("x"), za = a.values("z"), va = a.values("vz"),
             vb = b.values("vz"), fa = a.values("contact_fz"), fb = b.values("contact_fz");
  const double D = 0.015, uInf = 0.128;
  double asymmetry = 0, uMax = 0;
  for (size_t i = 0; i < xa.size(); ++i) {
    asymmetry = std::max({asymmetry, std::abs(xa[i] + xb[i] - 0.2) / D,
                          std::abs(va[i] - vb[i]) / uInf});
    if (za[i] > 1.5 * D) uMax = std::max(uMax, -va[i]);
  }
  const double weight = (1120.0 - 960.0) * std::numbers::pi * D * D * D / 6 * 9.81;
  const double vsTenCate = uMax / uInf - 1, restA = fa.back() / weight - 1,
               restB = fb.back() / weight - 1;
  fmt::print("sphere pair, 3 levels: largest mirror asymmetry {:.2e} (of D and u_inf); u_max "
             "{:.5f} m/s ({:+.2f} % of ten Cate's single sphere); at rest contact F_z {:+.2f} / "
             "{:+.2f} % of the buoyant weight\n",
             asymmetry, uMax, 100 * vsTenCate, 100 * restA, 100 * restB);
  // The grid, the bodies and the box are symmetric about x = 100 mm and every sum over a body's
  // leaves runs in the same order for both: round-off (measured 1e-13 to 6e-13 over runs).
  EXPECT_LT(asymmetry, 1e-9);
  // Each sphere as the single one (8 %, see above); the neighbour at 6.7 D instead of a wall at
  // 3.3 D changes u_max by -0.9 % (measured).
  EXPECT_LT(std::abs(vsTenCate), 0.08);
  // At rest each contact carries its sphere's buoyant weight; the pair's wake decays more slowly
  // than the single sphere's (measured +1.9 % at 2.5 s; +2.9 % without the virtual mass): 5 %.
  EXPECT_LT(std::abs(restA), 0.05);
  EXPECT_LT(std::abs(restB), 0.05);
  test::recordValidation("amr_coupled_pair_E4_6cpd", "mirror_asymmetry", asymmetry, 0, 1e-9, "1",
                         asymmetry < 1e-9);
  test::recordValidation("amr_coupled_pair_E4_6cpd", "u_inf_rel_error_vs_ten_cate", vsTenCate, 0,
                         0.08, "1", std::abs(vsTenCate) < 0.08);
  test::recordValidation("amr_coupled_pair_E4_6cpd", "rest_contact_force_rel_error", restA, 0,
                         0.05, "1", std::abs(restA) < 0.05);
}

// A fixed body from the case file (assets/cases/coupled/fixed_sphere_re20_adaptive.toml: inlet,
// outlet, periodic sides, 3 levels, band 6) against the adaptive grid's drag validation set up
// in code (FixedSphereCase: the same box, grid and forcing, validated at +0.43 % of the uniform
// grid with 7.4x fewer cells, tests/solvers/amr/test_adaptive_sphere.cc).
TEST(AdaptiveCoupled, FixedSphereFromTheCaseFile) {
  const CaseRun centred =
      runCoupledCaseFile("fixed_sphere_re20_adaptive.toml", {}, "amr_coupled_fixed_sphere");
  const test::CsvTable& t = centred.bodies;
  const RunSummary& run = centred.summary;
  const auto time = t.values("time"), fx = t.values("hydro_fx"), fy = t.values("hydro_fy");
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < time.size(); ++i)
    if (time[i] >= 0.8 * 15.0) {  // the last fifth, as FixedSphereCase
      sum += fx[i];
      ++n;
    }
  const double cd = sum / n / (0.5 * std::numbers::pi * 0.25);
  FixedSphereCase c;
  c.reynolds = 20;
  c.advection = "central";
  c.levels = 3;
  c.bandCells = 6;
  const FixedSphereResult ref = runFixedSphere(c);
  const double diff = cd / ref.dragCoefficient - 1;
  fmt::print("fixed sphere Re 20 from the case file: C_D {:.4f} on {} leaves; FixedSphereCase "
             "{:.4f} on {}: {:+.3f} %; lateral force {:.1e} N\n",
             cd, run.fluidCells, ref.dragCoefficient, ref.cells, 100 * diff, fy.back());
  // The same sphere across two periodic faces (centre at y = z = 0.5 D, its band reaching
  // through both): moved by 1.5 D, three of the coarsest cells, the grid is a translated copy
  // and the flow the same, the sphere forced and refined through its nearest images.
  const test::CsvTable ts =
      runCoupledCaseFile("fixed_sphere_re20_adaptive.toml", {"body.ball.position=[2.5,0.5,0.5]"},
                         "amr_coupled_fixed_sphere_shifted")
          .bodies;
  const auto ts_time = ts.values("time"), ts_fx = ts.values("hydro_fx");
  double sumShifted = 0;
  for (size_t i = 0; i < ts_time.size(); ++i)
    if (ts_time[i] >= 0.8 * 15.0) sumShifted += ts_fx[i];
  const double acrossFaces = sumShifted / sum - 1;
  fmt::print("the same sphere across two periodic faces: C_D relative difference {:.2e}\n",
             acrossFaces);
  // Round-off on a renumbered grid: measured 4e-15.
  EXPECT_LT(std::abs(acrossFaces), 1e-6);
  EXPECT_EQ(run.fluidCells, ref.cells);  // the same grid
  // The same discretisation; the case file starts from rest (FixedSphereCase from the uniform
  // stream) and takes the closed-form sphere's curvature at each leaf instead of 1/R: measured
  // +0.03 %, bounded at 0.2 %.
  EXPECT_LT(std::abs(diff), 0.002);
  EXPECT_LT(std::abs(fy.back()), 1e-6 * fx.back());
  test::recordValidation("amr_coupled_fixed_sphere_re20", "cd_rel_diff_vs_fixed_sphere_case", diff,
                         0, 0.002, "1", std::abs(diff) < 0.002);
}

}  // namespace
}  // namespace hfdib

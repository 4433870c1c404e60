// The rheometer's run (case.solver = "rheology"): a coupled run whose hooks seed the bodies,
// start the shear, record the plates' and the bodies' stresses every step (kept in
// checkpoints) and write rheology.csv and rheology.json (docs/RHEOLOGY.md).
#include "run/RheometerRun.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/SteadyStatistics.h"
#include "run/CoupledRun.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/dem/DemCase.h"
#include "solvers/dem/DemSystem.h"
#include "solvers/fluid/FluidSolver.h"
#include "solvers/rheology/Rheometer.h"

namespace hfdib::rheology {

namespace {

/// Shape facts for the report: aspect ratio (long / short axis for prolate bodies, thickness /
/// diameter for oblate ones, 1 for round ones) from the body-frame extents, and the
/// volume-equivalent diameter.
struct ShapeFacts {
  double aspectRatio = 1, diameter = 0, volume = 0;
};

ShapeFacts shapeFacts(const dem::ContactShape& shape) {
  ShapeFacts f;
  f.volume = shape.volume;
  f.diameter = std::cbrt(6 * shape.volume / std::numbers::pi);
  std::array<double, 3> e{};
  if (!shape.points.empty()) {
    // Extents of the surface points (on the zero level set, body frame). The level set's
    // bounds less its band were voxel-rounded: a rod of aspect ratio 2 came out as 2.14.
    Vec3 lo = shape.points.front().position_m, hi = lo;
    for (const SurfacePoint& q : shape.points)
      lo = lo.cwiseMin(q.position_m), hi = hi.cwiseMax(q.position_m);
    for (int a = 0; a < 3; ++a) e[a] = hi[a] - lo[a];
  } else {
    const Aabb b = shape.levelSet.bounds();
    for (int a = 0; a < 3; ++a) e[a] = b.max[a] - b.min[a] - 2 * shape.levelSet.halfWidth();
  }
  std::sort(e.begin(), e.end());  // e[0] <= e[1] <= e[2]
  if (!(e[0] > 0)) return f;
  const double prolate = e[2] / e[1], oblate = e[1] / e[0];
  if (prolate > 1.05 && prolate >= oblate) f.aspectRatio = e[2] / std::sqrt(e[0] * e[1]);
  else if (oblate > 1.05) f.aspectRatio = e[0] / std::sqrt(e[1] * e[2]);
  return f;
}

/// windowStart: the strain at the estimate's first sample.
nlohmann::json estimateJson(const stats::SteadyEstimate& e, double windowStart) {
  return {{"mean", e.mean},
          {"half_width", e.halfWidth},
          {"steady", e.steady},
          {"reason", e.reason},
          {"window_start_strain", windowStart},
          {"samples", e.samples},
          {"batches", e.batches}};
}

/// The measurement through the run: one row per fluid step, the result at the end.
class Recorder {
 public:
  Recorder(const RheometerSetup& setup, const ParameterSet& p) : setup_(setup), params_(p) {}

  void start(FluidSolver& fluid, dem::DemSystem& dem) {
    const double gamma = setup_.shearRate, mid = 0.5 * setup_.gap;
    fluid.setVelocity([&](int a, double, double, double z) {
      return a == 0 ? gamma * (z - mid) : 0.0;
    });
    // Each body starts moving and spinning with the undisturbed shear flow (vorticity gamma
    // along y, a free sphere spins at half of it).
    for (dem::RigidBody& b : dem.bodies()) {
      if (!b.movesFreely()) continue;
      b.state.velocity = Vec3(gamma * (b.state.position.z() - mid), 0, 0);
      b.setAngularVelocity(Vec3(0, 0.5 * gamma, 0));
    }
    bodies_ = dem.bodies().size();
    dem_ = &dem;
    for (size_t w = 0; w < dem.walls().size(); ++w)
      (dem.walls()[w].normal.z() > 0 ? bottomWall_ : topWall_) = static_cast<int>(w);
    if (!dem.shapes().empty() && bodies_ > 0) facts_ = shapeFacts(dem.shapes()[dem.bodies()[0].shape]);
    h_ = fluid.topology().voxelSize();
  }

  void seeded(const SeedingResult& r) { seeding_ = r; }

  /// The records so far, for checkpoints.
  void save(CheckpointWriter& out) const {
    out.put("rheometer/time", time_);
    out.put("rheometer/tau_bottom", tauBottom_);
    out.put("rheometer/tau_top", tauTop_);
    out.put("rheometer/eta_wall", wall_);
    out.put("rheometer/eta_stresslet", stresslet_);
    out.put("rheometer/eta_first_moment", firstMoment_);
    out.put("rheometer/imbalance", imbalance_);
  }
  void restore(const CheckpointReader& in) {
    time_ = in.reals("rheometer/time");
    const size_t n = time_.size();
    tauBottom_ = in.reals("rheometer/tau_bottom", n);
    tauTop_ = in.reals("rheometer/tau_top", n);
    wall_ = in.reals("rheometer/eta_wall", n);
    stresslet_ = in.reals("rheometer/eta_stresslet", n);
    firstMoment_ = in.reals("rheometer/eta_first_moment", n);
    imbalance_ = in.reals("rheometer/imbalance", n);
  }

  void step(const FluidSolver& fluid, const coupling::CoupledSystem& coupled) {
    // The plates' shear: the fluid's, plus what the bodies hand them directly: through the
    // tangential sub-grid lubrication (the coupling's links) and through contact friction
    // (the DEM, over the step's sub-steps). Both are 0 for frictionless bodies under the
    // normal squeeze alone.
    const std::vector<Vec3>& links = coupled.immersedBoundary().linkWallForces();
    const std::vector<Vec3>& contacts = dem_->meanWallForces();
    auto bodyShear = [&](int w) {
      double fx = 0;
      if (w >= 0 && static_cast<size_t>(w) < links.size()) fx += links[w].x();
      if (w >= 0 && static_cast<size_t>(w) < contacts.size()) fx += contacts[w].x();
      return fx / (setup_.lengthX * setup_.lengthY);
    };
    // The fluid's part is the flux the step's momentum balance carried into each plate
    // (stepWallShearStress). The end-of-step gradient (wallShearStress) also counts the
    // forcing's pull on the faces next to a plate that a body nearly touches, which the plate
    // never receives: at phi = 0.4 it read 7 % above the bodies' first moment, the consistent
    // estimate (docs/RHEOLOGY.md, "Plates against stresslets").
    const double tb = fluid.stepWallShearStress(4)[0] + bodyShear(bottomWall_);
    const double tt = fluid.stepWallShearStress(5)[0] + bodyShear(topWall_);
    time_.push_back(fluid.time());
    tauBottom_.push_back(tb);
    tauTop_.push_back(tt);
    wall_.push_back(wallViscosity(setup_, tb, tt));
    // Lubrication: in the hydrodynamic loads when the coupling solves it, else the DEM's.
    lubrication_ = coupled.lubrication().enabled() ? coupled.lubrication() : dem_->lubrication();
    stresslet_.push_back(stressletViscosity(setup_, coupled.hydroLoads(), dem_->contactMoments()));
    const FirstMoments m = firstMoments(coupled);
    firstMoment_.push_back(m.viscosity);
    imbalance_.push_back(m.imbalance);
  }

  void finish(const std::string& dir, double wallSeconds) const {
    std::string csv =
        "time,strain,tau_bottom,tau_top,eta_r_wall,eta_r_stresslet,eta_r_first_moment,"
        "imbalance\n";
    for (size_t i = 0; i < time_.size(); ++i)
      csv += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n",
                         time_[i], strain(i), tauBottom_[i], tauTop_[i], wall_[i], stresslet_[i],
                         firstMoment_[i], imbalance_[i]);
    writeFileAtomic(dir + "/rheology.csv", csv);
    const stats::SteadyEstimate w = stats::steadyMean(wall_), s = stats::steadyMean(stresslet_);
    const double phi = bodies_ * facts_.volume / setup_.volume();
    const double a = 0.5 * facts_.diameter;
    nlohmann::json j = {
        {"shape", bodies_ > 0 ? params_.getString("rheometer.shape") : std::string("none")},
        {"aspect_ratio", facts_.aspectRatio},
        {"bodies", bodies_},
        {"volume_fraction", phi},
        {"volume_fraction_target", params_.getReal("rheometer.volume_fraction")},
        {"cells_per_diameter", facts_.diameter / h_},
        {"gap_over_diameter", bodies_ > 0 ? setup_.gap / facts_.diameter : 0.0},
        {"particle_reynolds", setup_.shearRate * a * a / setup_.viscosity},
        {"shear_rate", setup_.shearRate},
        {"strain", time_.empty() ? 0.0 : strain(time_.size() - 1)},
        {"relative_viscosity", estimateJson(w, strain(w.start))},
        {"relative_viscosity_stresslet", estimateJson(s, strain(s.start))},
        {"steps", time_.size()},
        {"wall_seconds", wallSeconds}};
    const dem::LubricationOptions lub = lubrication_;
    j["lubrication"] = lub.enabled()
                           ? nlohmann::json{{"cutoff_cells", lub.cutoff / h_},
                                            {"min_gap_over_radius", lub.minGap}}
                           : nlohmann::json(false);
    if (lub.enabled() && lub.tangential) {
      j["lubrication"]["tangential_cutoff_cells"] = lub.tangentialCutoffFor(true) / h_;
      j["lubrication"]["tangential_cutoff_pair_cells"] = lub.tangentialCutoffFor(false) / h_;
    }
    if (setup_.compress)
      j["seeding"] = {{"method", "compress"},
                      {"height_ratio", seeding_.heightRatio},
                      {"stages", seeding_.stages},
                      {"stages_undone", seeding_.undone},
                      {"dem_steps", seeding_.steps},
                      {"max_overlap_ratio", seeding_.maxOverlapRatio},
                      {"seconds", seeding_.seconds}};
    else
      j["seeding"] = {{"method", bodies_ > 0 ? "rsa" : "none"}};
    writeFileAtomic(dir + "/rheology.json", j.dump(2) + "\n");
    logger().info("rheometer: phi = {:.4f} ({} bodies), eta_r (plates) = {:.4f} +- {:.4f}{}, "
                  "eta_r (stresslets) = {:.4f} +- {:.4f}{}; {}/rheology.json",
                  phi, bodies_, w.mean, w.halfWidth, w.steady ? "" : " (NOT steady: " + w.reason + ")",
                  s.mean, s.halfWidth, s.steady ? "" : " (NOT steady: " + s.reason + ")", dir);
  }

 private:
  RheometerSetup setup_;
  const ParameterSet& params_;
  ShapeFacts facts_;
  SeedingResult seeding_;
  size_t bodies_ = 0;
  const dem::DemSystem* dem_ = nullptr;
  dem::LubricationOptions lubrication_;
  double h_ = 1;
  /// Strain gamma t of sample i (0 past the end).
  double strain(size_t i) const { return i < time_.size() ? time_[i] * setup_.shearRate : 0.0; }

  /// Two checks of the stresslet estimate (docs/RHEOLOGY.md, "What it measures"), in
  /// units of mu gamma V. viscosity: 1 + the first moment of the bodies' loads about the
  /// mid-plane, sum_a (z_a - H/2) F_a,x + M_a,zx, which for frictionless bodies under normal
  /// links equals the plates' eta_r in steady Stokes flow (the forcing's momentum balance over
  /// the box; pair links cancel). imbalance: sum_a (z_a - H/2) (F_a + F_contact,a)_x, zero on
  /// average when each body's hydrodynamic and contact forces balance; the stresslet sum
  /// (centre arms) is viscosity less imbalance.
  struct FirstMoments {
    double viscosity = 1, imbalance = 0;
  };
  FirstMoments firstMoments(const coupling::CoupledSystem& coupled) const {
    const std::vector<coupling::HydroLoad>& loads = coupled.hydroLoads();
    const std::vector<coupling::ImmersedBody>& bodies = coupled.immersedBodies();
    const std::vector<Vec3>& contact = dem_->contactForces();
    const double mid = 0.5 * setup_.gap;
    double first = 0, imbalance = 0;
    for (size_t a = 0; a < loads.size() && a < bodies.size(); ++a) {
      const double z = bodies[a].pose.position_m.z() - mid;
      first += z * loads[a].force.x() + loads[a].moment(2, 0);
      imbalance += z * (loads[a].force.x() + (a < contact.size() ? contact[a].x() : 0.0));
    }
    const double scale = setup_.volume() * setup_.density * setup_.viscosity * setup_.shearRate;
    return {1 + first / scale, imbalance / scale};
  }

  std::vector<double> time_, tauBottom_, tauTop_, wall_, stresslet_, firstMoment_, imbalance_;
  int bottomWall_ = -1, topWall_ = -1;  // the plates' DEM walls
};

}  // namespace

RunSummary runRheometerCase(ParameterSet params, const RunOptions& options) {
  const RheometerSetup setup = configureRheometer(params);
  logger().info("rheometer: gap {:.4g} m, plates at -/+ {:.4g} m/s (shear rate {:.4g} 1/s), {:.4g} "
                "strain units; periodic {:.4g} x {:.4g} m",
                setup.gap, setup.plateSpeed, setup.shearRate, setup.strain, setup.lengthX,
                setup.lengthY);
  auto recorder = std::make_shared<Recorder>(setup, params);
  CoupledRunHooks hooks;
  if (setup.compress)
    hooks.placeBodies = [recorder, &params, &setup](dem::DemCase& dc) {
      recorder->seeded(placeByCompression(dc, params, setup));
    };
  hooks.start = [recorder](FluidSolver& f, dem::DemSystem& d) { recorder->start(f, d); };
  hooks.step = [recorder](const FluidSolver& f, const coupling::CoupledSystem& c, double) {
    recorder->step(f, c);
  };
  std::string dir;
  hooks.finish = [&dir](const std::string& d) { dir = d; };
  hooks.save = [recorder](CheckpointWriter& out) { recorder->save(out); };
  hooks.restore = [recorder](const CheckpointReader& in) { recorder->restore(in); };
  hooks.kind = "rheology";
  RunSummary summary;
  try {
    summary = runCoupledCase(params, options, hooks);
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (setup.compress || what.find("pour.rheometer") == std::string::npos ||
        what.find("fitted") == std::string::npos)
      throw;
    throw InputError(what + "; or set rheometer.seeding = \"compress\" (random sequential "
                            "addition, then compression: higher fractions)");
  }
  if (!options.dryRun) recorder->finish(dir, summary.wallSeconds);
  return summary;
}

}  // namespace hfdib::rheology


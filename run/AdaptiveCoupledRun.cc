// The coupled run on the adaptive grid (`hfdib run`, case.solver = "coupled", refinement.levels
// > 1): set-up and checks, the grid following the bodies, the loop and its outputs.
#include "run/AdaptiveCoupledRun.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/RunControl.h"
#include "engine/Version.h"
#include "run/BodySeries.h"
#include "run/CoupledRun.h"
#include "run/StepRule.h"
#include "run/RunOutput.h"
#include "run/TimeLoop.h"
#include "solvers/amr/AdaptiveCheckpoint.h"
#include "run/AdaptiveRunParts.h"
#include "solvers/amr/CompositeBodies.h"
#include "solvers/amr/Regrid.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/dem/DemCase.h"

namespace hfdib {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

/// A coupled case on the adaptive grid, built and checked.
struct Run {
  FluidCase fc;
  TimeControl tc;
  OutputControl oc;
  int levels = 2;
  double band = 4, buffer = 2;  ///< finest cells
  bool refineBodies = true;
  double vorticity = 0;
  long regridEvery = 10;
  CouplingParameters cc;
  double maxAcceleration = 0;  ///< largest buoyancy-reduced gravity of a free body, m/s^2
  std::unique_ptr<dem::DemCase> dem;
  std::unique_ptr<CompositeBodies> bodies;
  AmrHierarchy::Criterion staticCriterion;
  std::unique_ptr<CompositeFluid> fluid;
  int regrids = 0;
  double regridSeconds = 0;
};

/// What the adaptive coupling does not have, refused by key.
void refuseUnsupported(const ParameterSet& p, const CouplingParameters& cc) {
  if (cc.implicitUpdate)
    throw InputError(fmt::format("{}coupling.body_update = \"{}\": the adaptive grid "
                                 "(refinement.levels > 1) has the explicit update only",
                                 p.originPrefix("coupling.body_update"),
                                 p.getString("coupling.body_update")));
  if (cc.lubrication)
    throw InputError(fmt::format("{}coupling.lubrication = true: the adaptive grid "
                                 "(refinement.levels > 1) has no sub-grid lubrication yet",
                                 p.originPrefix("coupling.lubrication")));
}

/// The grid at the bodies' current poses: the static criteria, the band of band + buffer around
/// every body, and the vorticity of `flow` when given.
std::unique_ptr<CompositeFluid> fluidOnNewGrid(const Run& r, const CompositeFluid* flow) {
  const double h = r.fc.voxelSize;
  AmrHierarchy::Criterion refine = r.staticCriterion;
  if (r.refineBodies) {
    auto near = r.bodies->bandCriterion(h, (r.band + r.buffer) * h);
    refine = [base = r.staticCriterion, near](int l, const Coord3& c) {
      return base(l, c) || near(l, c);
    };
  }
  if (flow && r.vorticity > 0) refine = withVorticity(refine, *flow, r.vorticity);
  const std::array<bool, 3> periodic{r.fc.periodic(0), r.fc.periodic(1), r.fc.periodic(2)};
  auto hier = AmrHierarchy::build(r.fc.cells, periodic, h, r.levels, refine);
  return std::make_unique<CompositeFluid>(
      std::make_shared<CompositeGrid>(hier, adaptive::types(r.fc)), adaptive::settingsFromCase(r.fc));
}

Run buildRun(const ParameterSet& p, const RunOptions& options) {
  Run r;
  r.fc = fluidCaseFromParameters(p);
  r.tc = timeControlFromParameters(p);
  r.oc = outputControlFromParameters(p);
  adaptive::checkCase(p, options, r.fc, r.tc);
  r.cc = couplingParameters(p);
  refuseUnsupported(p, r.cc);
  detail::checkNoFluidGravity(p, r.fc);
  r.levels = int(p.getInt("refinement.levels"));
  r.band = p.getReal("refinement.band_cells");
  r.buffer = p.getReal("refinement.buffer_cells");
  r.refineBodies = p.getBool("refinement.bodies");
  r.vorticity = p.getReal("refinement.vorticity");
  r.regridEvery = p.getInt("refinement.regrid_every");
  if (r.tc.dtFixed > 0) detail::checkFixedStepDiffusion(p, r.fc, r.tc.dtFixed);
  // The level sets reach past the refined band: band + buffer + 3 cells, so that the distance
  // bound (half width less one level-set voxel, h / 2) exceeds band + buffer + sqrt(3) h, the
  // threshold of the level-1 cells: the band comes from the distance rather than from the
  // bounding sphere (with + 2 every level-1 cell within the bounding sphere was refined).
  r.dem = std::make_unique<dem::DemCase>(
      p, fs::path(options.caseSource).parent_path().string(),
      detail::couplingShapes(r.fc.voxelSize, r.band + r.buffer + 3));
  detail::checkCoupledGeometry(p, r.fc, *r.dem);
  try {
    r.bodies = std::make_unique<CompositeBodies>(r.dem->system(), r.fc.density,
                                                 r.cc.virtualMass);
  } catch (const InputError& e) {
    throw InputError(detail::nameBodies(e.what(), *r.dem, true));
  }
  if (r.cc.relaxationFraction > r.bodies->maxStepOverRelaxation())
    throw InputError(fmt::format(
        "{}coupling.relaxation_fraction = {} exceeds {}, the longest stable step in relaxation "
        "times of the explicit coupling with coupling.virtual_mass = {}",
        p.originPrefix("coupling.relaxation_fraction"), r.cc.relaxationFraction,
        r.bodies->maxStepOverRelaxation(), r.cc.virtualMass));
  const double h = r.fc.voxelSize;
  r.bodies->setBox({r.fc.cells[0] * h, r.fc.cells[1] * h, r.fc.cells[2] * h},
                   {r.fc.periodic(0), r.fc.periodic(1), r.fc.periodic(2)});
  r.staticCriterion = adaptive::criterionFromParameters(p, r.fc, r.refineBodies);
  r.maxAcceleration = detail::reducedGravity(r.dem->system(), r.fc.density);
  r.fluid = fluidOnNewGrid(r, nullptr);
  // Each body's forcing on the first grid, up front: a body too large for a periodic box is an
  // input error naming it, not a failed first step.
  const dem::DemSystem& dem = r.dem->system();
  for (size_t b = 0; b < dem.bodies().size(); ++b) {
    try {
      bodyLeaves(r.fluid->grid().hierarchy(), coupling::immersedBody(dem, b),
                 dem.shapes()[dem.bodies()[b].shape].boundingRadius, b);
    } catch (const SimulationError& e) {
      throw InputError(detail::nameBodies(e.what(), *r.dem, false));
    }
  }
  adaptive::setInitialField(*r.fluid, r.fc);
  return r;
}

/// time.dt_fixed, or the fluid's automatic step limited by the bodies' travel
/// (coupling.max_body_cells) and their relaxation (coupling.relaxation_fraction).
double stepOf(const Run& r, const Vec3d& m) {
  const double left = r.tc.endTime - r.fluid->time();
  const double dt = adaptive::timeStep(r.tc, r.fc, m, left);
  const double tau = r.bodies->minRelaxationTime(r.fc.kinematicViscosity);
  if (r.tc.dtFixed > 0) {
    if (r.tc.dtFixed > r.bodies->maxStepOverRelaxation() * tau)
      throw InputError(fmt::format(
          "time.dt_fixed = {} s exceeds {} x the shortest rotational relaxation time "
          "(rho_p/rho_f) r^2 / (15 nu) = {:.4g} s of a free body: the explicit coupling is "
          "unstable there",
          r.tc.dtFixed, r.bodies->maxStepOverRelaxation(), tau));
    return dt;
  }
  const double travel = detail::travelLimitedStep(coupling::maxBodySpeed(r.dem->system()),
                                                  r.maxAcceleration, r.cc.maxBodyCells * r.fc.voxelSize);
  return stepBeforeEnd(std::min({dt, travel, r.cc.relaxationFraction * tau,
                                 detail::diffusionLimitedStep(r.fc, r.cc.diffusionMax)}),
                       left);
}

/// The grid rebuilt around the bodies' current poses, the state moved onto it.
void regrid(Run& r) {
  const auto t0 = Clock::now();
  auto next = fluidOnNewGrid(r, r.fluid.get());
  next->regridFrom(*r.fluid);
  r.bodies->regridded(*r.fluid, *next);
  r.fluid = std::move(next);
  r.bodies->markRegrid();
  r.regridSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
  ++r.regrids;
  logger().debug("regrid at step {}: {} leaves", r.fluid->steps(),
                 r.fluid->grid().hierarchy().leafCount());
}

bool regridDue(const Run& r) {
  if (r.refineBodies && r.bodies->surfaceTravel() > r.buffer * r.fc.voxelSize) return true;
  return r.vorticity > 0 && r.fluid->steps() > 0 && r.fluid->steps() % r.regridEvery == 0;
}

/// The adaptive coupled kind of the one time loop (run/TimeLoop.h): the grid follows the
/// bodies (a regrid when a surface point may have moved refinement.buffer_cells).
class AdaptiveCoupledStepper : public run::Stepper {
 public:
  AdaptiveCoupledStepper(Run& r, const std::string& dir) : r_(r), dir_(dir) {
    m_ = adaptive::maxSpeeds(*r_.fluid);
  }

  std::string kind() const override { return "adaptive_coupled"; }
  long steps() const override { return r_.fluid->steps(); }
  double time() const override { return r_.fluid->time(); }
  double stepLimit(const TimeControl&) override { return stepOf(r_, m_); }
  void beforeStep(const std::string& lastGood) override {
    if (!regridDue(r_)) return;
    try {
      regrid(r_);
    } catch (const SimulationError& e) {
      throw SimulationError(fmt::format("{} (regrid at t = {:.6g} s); stopping. Last good "
                                        "snapshot: {}",
                                        detail::nameBodies(e.what(), *r_.dem, false),
                                        r_.fluid->time(), lastGood));
    }
  }
  run::StepReport step(double dt) override {
    U_ = detail::referenceSpeed(r_.fc, m_);
    r_.bodies->applyForcing(*r_.fluid);
    r_.fluid->step(dt);
    sub_ = r_.bodies->advance(*r_.fluid, dt);
    subSteps_ += sub_;
    const CompositeFluid& fluid = *r_.fluid;
    leafSteps_ += double(fluid.grid().cellCount());
    m_ = adaptive::maxSpeeds(fluid);
    const double h = r_.fc.voxelSize;
    cfl_ = (m_[0] + m_[1] + m_[2]) * dt / h;
    div_ = fluid.maxDivergence() * h / U_;
    return {cfl_, div_, fluid.lastPressureIterations(), ""};
  }
  std::string describe(const std::string& m) const override {
    return detail::nameBodies(m, *r_.dem, false);
  }
  std::string advice() const override {
    return "Reduce time.cfl, coupling.max_body_cells or time.dt_fixed.";
  }
  void check(double, const std::string& lastGood) override {
    // Its own message names the step, the body and the last snapshot.
    detail::checkBodyStates(*r_.dem, r_.fc, r_.fluid->steps(), r_.fluid->time(), lastGood);
  }

  std::vector<std::string> appendedFiles() const override {
    return {"series.csv", "bodies.csv"};
  }
  void openOutputs(bool append) override {
    series_ = CsvSeries(dir_ + "/series.csv",
                        {"step", "time", "dt", "cfl", "kinetic_energy", "max_divergence_h_over_U",
                         "pressure_iterations", "momentum_iterations", "leaves", "body_courant",
                         "dem_substeps"},
                        append);
    bodies_.emplace(dir_ + "/bodies.csv", append);
    if (append) return;
    r_.dem->writeBodyNames(dir_);
    bodies_->append(time(), r_.dem->system(), r_.bodies->loads());
  }
  void writeRow(double dt) override {
    const CompositeFluid& fluid = *r_.fluid;
    series_.append({double(fluid.steps()), fluid.time(), dt, cfl_,
                    adaptive::kineticEnergy(fluid, r_.fc.density), div_,
                    double(fluid.lastPressureIterations()),
                    double(fluid.lastMomentumIterations()), double(fluid.grid().cellCount()),
                    coupling::maxBodySpeed(r_.dem->system()) * dt / r_.fc.voxelSize,
                    double(sub_)});
    bodies_->append(fluid.time(), r_.dem->system(), r_.bodies->loads());
  }
  std::string writeSnapshot(int index) override {
    const std::vector<double> solid = r_.bodies->solidFraction(r_.fluid->grid().cellCount());
    return adaptive::writeFields(*r_.fluid, r_.fc, dir_, index, {{"solid", &solid}});
  }
  void save(CheckpointWriter& out) const override {
    saveAdaptiveFluid(out, "fluid", *r_.fluid);
    r_.dem->system().save(out, "dem");
    r_.bodies->save(out, "coupling");
    out.putInt("run/dem_substeps", subSteps_);
  }
  void restore(const CheckpointReader& in) override {
    const FluidCase& fc = r_.fc;
    r_.fluid = restoreAdaptiveFluid(in, "fluid", fc.cells,
                                    {fc.periodic(0), fc.periodic(1), fc.periodic(2)},
                                    fc.voxelSize, r_.levels, adaptive::types(fc),
                                    adaptive::settingsFromCase(fc));
    r_.dem->system().restore(in, "dem");
    r_.bodies->restore(in, "coupling");
    subSteps_ = long(in.integer("run/dem_substeps"));
    m_ = adaptive::maxSpeeds(*r_.fluid);
  }
  void finish(RunSummary& summary) override {
    summary.fluidCells = r_.fluid->grid().cellCount();
    std::string per;
    for (size_t n : r_.fluid->grid().hierarchy().leavesPerLevel()) per += fmt::format(" {}", n);
    const long steps = summary.steps;
    logger().info("adaptive coupling: {} regrids, {:.2f} s ({:.1f} % of the run); {:.0f} leaves "
                  "on average, {} at the end (per level, finest first:{}); {} DEM sub-steps",
                  r_.regrids, r_.regridSeconds,
                  100 * r_.regridSeconds / std::max(1e-9, summary.wallSeconds),
                  steps ? leafSteps_ / double(steps) : 0.0, r_.fluid->grid().cellCount(), per,
                  subSteps_);
    logger().info("done: {} steps, t = {:.6g} s, wall {:.2f} s; bodies in {}/bodies.csv, fields "
                  "in {}",
                  summary.steps, summary.time, summary.wallSeconds, dir_, summary.lastSnapshot);
  }

 private:
  Run& r_;
  std::string dir_;
  CsvSeries series_;
  std::optional<detail::BodySeries> bodies_;
  Vec3d m_{0, 0, 0};
  double U_ = 1, cfl_ = 0, div_ = 0, leafSteps_ = 0;
  int sub_ = 0;
  long subSteps_ = 0;
};

void logSetup(const ParameterSet& p, const Run& r) {
  adaptive::logGrid(r.fluid->grid().hierarchy(), r.fluid->grid(), r.fc);
  r.dem->logSetup();
  logger().info("adaptive coupling: band {} + buffer {} finest cells around the bodies; "
                "shortest rotational relaxation time {:.4g} s",
                r.band, r.buffer, r.bodies->minRelaxationTime(r.fc.kinematicViscosity));
  if (r.oc.xdmf) logger().info("adaptive runs write VDB snapshots only (output.xdmf is ignored)");
  if (r.tc.steadyTolerance > 0) logger().warn("time.steady_tolerance is not used in coupled runs");
}

}  // namespace

RunSummary runAdaptiveCoupledCase(const ParameterSet& params, const RunOptions& options) {
  logger().info("HFDIB-VDB {} | case {} | coupled, adaptive grid, {} levels", HFDIB_VERSION,
                options.caseSource, params.getInt("refinement.levels"));
  Run r = buildRun(params, options);
  logSetup(params, r);
  const double dt0 = stepOf(r, adaptive::maxSpeeds(*r.fluid));
  if (options.dryRun) {
    logger().info("dry run: case is valid; {} bodies, {} leaves, first time step {:.4g} s",
                  r.dem->bodies().size(), r.fluid->grid().cellCount(), dt0);
    RunSummary summary;
    summary.fluidCells = r.fluid->grid().cellCount();
    return summary;
  }
  AdaptiveCoupledStepper stepper(r, options.outputDir);
  return run::runTimeLoop(stepper, r.tc, r.oc, params, options);
}

}  // namespace hfdib

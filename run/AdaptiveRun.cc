#include "run/AdaptiveRun.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "engine/AmrOutput.h"
#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/RunControl.h"
#include "engine/Version.h"
#include "run/RunOutput.h"
#include "run/TimeLoop.h"
#include "solvers/amr/AdaptiveCheckpoint.h"
#include "run/AdaptiveRunParts.h"
#include "solvers/amr/CompositeFluid.h"
#include "solvers/amr/Regrid.h"
#include "engine/ParallelOps.h"

namespace hfdib {

void declareRefinementParameters(ParameterSet& p) {
  p.declareInt("refinement.levels", 1, 1, 6, "",
               "Levels of the adaptive fluid grid (cells h, 2h, 4h, ...; h = domain.size / "
               "domain.cells). 1: the uniform MAC solver. > 1: the composite-grid solver "
               "(docs/ADAPTIVE.md); domain.cells must then be multiples of 2^(levels - 1).");
  p.declareReal("refinement.band_cells", 4, 1, 64, "cells",
                "Width, in finest cells, of the finest-level band around the refined surfaces "
                "(refinement.walls).");
  p.declareBool("refinement.walls", false,
                "Refine a band of refinement.band_cells next to the no-slip walls and inlets of "
                "the box.");
  p.declareVec3("refinement.box_lo", {0, 0, 0}, -1e6, 1e6, "m",
                "Low corner of a box kept at the finest level (none while box_hi <= box_lo).");
  p.declareVec3("refinement.box_hi", {0, 0, 0}, -1e6, 1e6, "m",
                "High corner of the finest-level box.");
  p.declareReal("refinement.vorticity", 0, 0, 1e12, "1/s",
                "Keep the cells where |curl u| exceeds this at the finest level, following the "
                "flow: the grid is rebuilt every refinement.regrid_every steps and the state "
                "moved onto it (conservatively, then projected). 0: off.");
  p.declareInt("refinement.regrid_every", 10, 1, 1000000, "steps",
               "Steps between regrids when refinement.vorticity > 0.");
  p.declareBool("refinement.bodies", true,
                "Coupled runs (case.solver = \"coupled\"): refine a band of "
                "refinement.band_cells around every body's surface, following the bodies: the grid "
                "is rebuilt when a surface point may have moved refinement.buffer_cells.");
  p.declareReal("refinement.buffer_cells", 2, 0.25, 64, "cells",
                "Coupled runs: the finest level covers band_cells + buffer_cells around each "
                "body at a regrid, and the next regrid comes when a surface point may have moved "
                "buffer_cells (finest cells), so no body leaves its band of band_cells.");
}

bool adaptiveRequested(const ParameterSet& params) {
  return params.getInt("refinement.levels") > 1;
}

namespace adaptive {

AmrHierarchy::Criterion criterionFromParameters(const ParameterSet& params, const FluidCase& fc,
                                                bool bodiesRefined) {
  const double h = fc.voxelSize, band = params.getReal("refinement.band_cells") * h;
  const Vec3d lo = params.getVec3("refinement.box_lo"), hi = params.getVec3("refinement.box_hi");
  const bool box = hi[0] > lo[0] && hi[1] > lo[1] && hi[2] > lo[2];
  std::array<bool, 6> wall{};
  bool anyWall = false;
  if (params.getBool("refinement.walls"))
    for (int f = 0; f < 6; ++f) {
      wall[f] = fc.faces[f].type == BoundaryType::Wall || fc.faces[f].type == BoundaryType::Inlet;
      anyWall = anyWall || wall[f];
    }
  if (!box && !anyWall && params.getReal("refinement.vorticity") <= 0 && !bodiesRefined)
    throw InputError(fmt::format(
        "refinement.levels = {} but nothing is refined: set refinement.walls = true (with "
        "no-slip walls or inlets in the box), a refinement.box_lo < refinement.box_hi or "
        "refinement.vorticity > 0",
        params.getInt("refinement.levels")));
  const std::array<double, 3> L{fc.cells[0] * h, fc.cells[1] * h, fc.cells[2] * h};
  auto wallDistance = [=](const std::array<double, 3>& x) {
    double d = 1e300;
    for (int f = 0; f < 6; ++f)
      if (wall[f]) d = std::min(d, f % 2 ? L[f / 2] - x[f / 2] : x[f / 2]);
    return d;
  };
  auto nearWall = surfaceBandCriterion(wallDistance, h, band);
  return [=](int level, const Coord3& c) {
    const double s = h * double(1 << level);
    if (anyWall && nearWall(level, c)) return true;
    if (!box) return false;
    for (int a = 0; a < 3; ++a)
      if (!(c[a] * s < hi[a] && (c[a] + 1) * s > lo[a])) return false;
    return true;
  };
}

std::array<BoundaryType, 6> types(const FluidCase& fc) {
  std::array<BoundaryType, 6> t;
  for (int f = 0; f < 6; ++f) t[f] = fc.faces[f].type;
  return t;
}

CompositeFluidSettings settingsFromCase(const FluidCase& fc) {
  CompositeFluidSettings s;
  s.faces = fc.faces;
  s.viscosity = fc.kinematicViscosity;
  s.bodyForce = fc.bodyForce;
  s.advection = fc.advection;
  s.pressureTolerance = fc.pressureTolerance;
  s.momentumTolerance = fc.momentumTolerance;
  s.maxIterations = std::max(fc.pressureMaxIterations, fc.momentumMaxIterations);
  return s;
}

void setInitialField(CompositeFluid& fluid, const FluidCase& fc) {
  if (fc.initial == "taylor_green") {
    const AmrHierarchy& h = fluid.grid().hierarchy();
    const double kx = 2 * M_PI / (fc.cells[0] * fc.voxelSize);
    const double ky = 2 * M_PI / (fc.cells[1] * fc.voxelSize);
    for (size_t c = 0; c < h.leafCount(); ++c) {
      const auto x = h.centre(c);
      fluid.velocity()[0][c] = fc.initialVelocity * std::sin(kx * x[0]) * std::cos(ky * x[1]);
      fluid.velocity()[1][c] = -fc.initialVelocity * std::cos(kx * x[0]) * std::sin(ky * x[1]);
    }
  }
  fluid.projectInitial();
}

Vec3d maxSpeeds(const CompositeFluid& fluid) {
  Vec3d m{0, 0, 0};
  const size_t n = fluid.grid().cellCount();
  for (int a = 0; a < 3; ++a)
    m[a] = parallelMax(n, [&](size_t c) { return std::abs(fluid.velocity()[a][c]); });
  return m;
}

double timeStep(const TimeControl& tc, const FluidCase& fc, const Vec3d& m, double timeLeft) {
  double dt = tc.dtFixed;
  if (dt <= 0) {
    double speed = m[0] + m[1] + m[2];
    for (const auto& f : fc.faces)
      speed = std::max(speed, std::abs(f.velocity[0]) + std::abs(f.velocity[1]) +
                                  std::abs(f.velocity[2]));
    dt = speed > 0 ? tc.cfl * fc.voxelSize / speed : tc.dtMax;
    dt = std::min(dt, tc.diffusionMax * fc.voxelSize * fc.voxelSize / fc.kinematicViscosity);
  }
  dt = std::min({dt, tc.dtMax, timeLeft});
  if (!std::isfinite(dt) || dt <= 0)
    throw SimulationError(fmt::format("adaptive run: time step {} (not finite or not positive)", dt));
  return dt;
}

double kineticEnergy(const CompositeFluid& fluid, double density) {
  const auto& vol = fluid.grid().volumes();
  const auto& u = fluid.velocity();
  return deterministicSum(vol.size(), [&](size_t c) {
    return 0.5 * density * vol[c] * (u[0][c] * u[0][c] + u[1][c] * u[1][c] + u[2][c] * u[2][c]);
  });
}

std::string writeFields(const CompositeFluid& fluid, const FluidCase& fc, const std::string& dir,
                        int& snapshot, const std::vector<ScalarFieldRef>& extra) {
  const std::string path = fmt::format("{}/fields_{:05d}.vdb", dir, snapshot++);
  std::vector<double> p = fluid.pressure();
  for (double& v : p) v *= fc.density;
  const auto& u = fluid.velocity();
  std::vector<ScalarFieldRef> scalars{{"pressure", &p}};
  scalars.insert(scalars.end(), extra.begin(), extra.end());
  writeAmrVdb(path, fluid.grid().hierarchy(), scalars,
              {{"velocity", {&u[0], &u[1], &u[2]}}});
  return path;
}

void logGrid(const AmrHierarchy& h, const CompositeGrid& grid, const FluidCase& fc) {
  std::string per;
  for (size_t n : h.leavesPerLevel()) per += fmt::format(" {}", n);
  const size_t uniform = size_t(fc.cells[0]) * fc.cells[1] * fc.cells[2];
  logger().info("composite grid: {} leaves (per level, finest first:{}), {:.1f}x fewer than the "
                "uniform {} x {} x {}; {} faces",
                h.leafCount(), per, double(uniform) / h.leafCount(), fc.cells[0], fc.cells[1],
                fc.cells[2], grid.faces().size());
}

void checkCase(const ParameterSet& params, const RunOptions& options, const FluidCase& fc,
               const TimeControl& tc) {
  if (fc.region != "box")
    throw InputError(fmt::format("domain.region = \"{}\": adaptive-grid runs (refinement.levels "
                                 "> 1) support the box only",
                                 fc.region));
  if (tc.endTime <= 0 && tc.maxSteps == 0)
    throw InputError("time.end = 0 and time.max_steps = 0: nothing to run");
  const int levels = int(params.getInt("refinement.levels"));
  const int unit = 1 << (levels - 1);
  for (int a = 0; a < 3; ++a)
    if (fc.cells[a] % unit != 0)
      throw InputError(fmt::format(
          "domain.cells = [{}, {}, {}]: with refinement.levels = {} each count must be a "
          "multiple of 2^(levels - 1) = {} ({} along {} is not)",
          fc.cells[0], fc.cells[1], fc.cells[2], levels, unit, fc.cells[a], "xyz"[a]));
}

}  // namespace adaptive

using namespace adaptive;

namespace {

/// The adaptive fluid kind of the one time loop (run/TimeLoop.h): the composite grid, rebuilt
/// every refinement.regrid_every steps on the vorticity when refinement.vorticity > 0.
class AdaptiveStepper : public run::Stepper {
 public:
  AdaptiveStepper(const ParameterSet& params, const FluidCase& fc, const std::string& dir)
      : fc_(fc),
        dir_(dir),
        levels_(int(params.getInt("refinement.levels"))),
        staticCriterion_(criterionFromParameters(params, fc, false)),
        vorticity_(params.getReal("refinement.vorticity")),
        regridEvery_(params.getInt("refinement.regrid_every")) {
    auto h = AmrHierarchy::build(fc.cells, periodic(), fc.voxelSize, levels_, staticCriterion_);
    fluid_ = std::make_unique<CompositeFluid>(std::make_shared<CompositeGrid>(h, types(fc)),
                                              settingsFromCase(fc));
    setInitialField(*fluid_, fc);
    m_ = maxSpeeds(*fluid_);
  }
  const CompositeFluid& fluid() const { return *fluid_; }

  std::string kind() const override { return "adaptive_fluid"; }
  long steps() const override { return fluid_->steps(); }
  double time() const override { return fluid_->time(); }
  double stepLimit(const TimeControl& tc) override {
    return timeStep(tc, fc_, m_, tc.endTime - fluid_->time());
  }
  void beforeStep(const std::string&) override {
    if (vorticity_ > 0 && fluid_->steps() > 0 && fluid_->steps() % regridEvery_ == 0) regrid();
  }
  run::StepReport step(double dt) override {
    U_ = detail::referenceSpeed(fc_, m_);
    if (measureSteady_) before_ = fluid_->velocity();
    fluid_->step(dt);
    m_ = maxSpeeds(*fluid_);
    const double h = fc_.voxelSize;
    cfl_ = (m_[0] + m_[1] + m_[2]) * dt / h;
    div_ = fluid_->maxDivergence() * h / U_;
    return {cfl_, div_, fluid_->lastPressureIterations(), ""};
  }
  void check(double, const std::string&) override {}
  double steadiness(double dt) override {
    if (!measureSteady_) return -1;
    double change = 0;  // max |du| / dt h / U^2, as the uniform solver
    for (int a = 0; a < 3; ++a)
      change = std::max(change, parallelMax(before_[a].size(), [&](size_t c) {
                          return std::abs(fluid_->velocity()[a][c] - before_[a][c]);
                        }));
    return change / dt * fc_.voxelSize / (U_ * U_);
  }
  void measureSteadiness() { measureSteady_ = true; }

  std::vector<std::string> appendedFiles() const override { return {"series.csv"}; }
  void openOutputs(bool append) override {
    series_ = CsvSeries(dir_ + "/series.csv",
                        {"step", "time", "dt", "cfl", "kinetic_energy", "max_divergence_h_over_U",
                         "pressure_iterations", "momentum_iterations", "leaves"},
                        append);
  }
  void writeRow(double dt) override {
    series_.append({double(fluid_->steps()), fluid_->time(), dt, cfl_,
                    kineticEnergy(*fluid_, fc_.density), div_,
                    double(fluid_->lastPressureIterations()),
                    double(fluid_->lastMomentumIterations()),
                    double(fluid_->grid().hierarchy().leafCount())});
  }
  std::string writeSnapshot(int index) override {
    return writeFields(*fluid_, fc_, dir_, index);
  }
  void save(CheckpointWriter& out) const override { saveAdaptiveFluid(out, "fluid", *fluid_); }
  void restore(const CheckpointReader& in) override {
    fluid_ = restoreAdaptiveFluid(in, "fluid", fc_.cells, periodic(), fc_.voxelSize, levels_,
                                  types(fc_), settingsFromCase(fc_));
    m_ = maxSpeeds(*fluid_);
  }
  void finish(RunSummary& summary) override {
    const size_t leaves = fluid_->grid().hierarchy().leafCount();
    summary.fluidCells = leaves;
    if (regrids_ > 0)
      logger().info("{} regrids (every {} steps on |curl u| > {:.4g} 1/s), {:.2f} s: {:.1f} % of "
                    "the run; {} leaves at the end",
                    regrids_, regridEvery_, vorticity_, regridSeconds_,
                    100 * regridSeconds_ / std::max(1e-9, summary.wallSeconds), leaves);
    logger().info("done: {} steps, t = {:.6g} s, wall {:.2f} s ({:.3f} us per leaf per step); "
                  "fields in {}",
                  summary.steps, summary.time, summary.wallSeconds,
                  summary.steps ? 1e6 * summary.wallSeconds / double(summary.steps) / double(leaves)
                                : 0.0,
                  summary.lastSnapshot);
  }

 private:
  std::array<bool, 3> periodic() const {
    return {fc_.periodic(0), fc_.periodic(1), fc_.periodic(2)};
  }
  /// Rebuilds the grid on the static criteria and the current vorticity, and moves the state.
  void regrid() {
    const auto t0 = std::chrono::steady_clock::now();
    fluid_ = regridOnVorticity(*fluid_, staticCriterion_, vorticity_, types(fc_),
                               settingsFromCase(fc_));
    regridSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++regrids_;
    logger().debug("regrid at step {}: {} leaves", fluid_->steps(),
                   fluid_->grid().hierarchy().leafCount());
  }

  FluidCase fc_;
  std::string dir_;
  int levels_;
  AmrHierarchy::Criterion staticCriterion_;
  double vorticity_;
  long regridEvery_;
  std::unique_ptr<CompositeFluid> fluid_;
  CsvSeries series_;
  std::array<std::vector<double>, 3> before_;
  bool measureSteady_ = false;
  Vec3d m_{0, 0, 0};
  double U_ = 1, cfl_ = 0, div_ = 0, regridSeconds_ = 0;
  int regrids_ = 0;
};

}  // namespace

RunSummary runAdaptiveCase(const ParameterSet& params, const RunOptions& options) {
  const FluidCase fc = fluidCaseFromParameters(params);
  const TimeControl tc = timeControlFromParameters(params);
  const OutputControl oc = outputControlFromParameters(params);
  checkCase(params, options, fc, tc);
  logger().info("HFDIB-VDB {} | case {} | adaptive grid, {} levels", HFDIB_VERSION,
                options.caseSource, params.getInt("refinement.levels"));
  AdaptiveStepper stepper(params, fc, options.outputDir);
  if (tc.steadyTolerance > 0) stepper.measureSteadiness();
  logGrid(stepper.fluid().grid().hierarchy(), stepper.fluid().grid(), fc);
  if (options.dryRun) {
    logger().info("dry run: case is valid");
    RunSummary summary;
    summary.fluidCells = stepper.fluid().grid().hierarchy().leafCount();
    return summary;
  }
  if (oc.xdmf) logger().info("adaptive runs write VDB snapshots only (output.xdmf is ignored)");
  return run::runTimeLoop(stepper, tc, oc, params, options);
}

}  // namespace hfdib

// The fluid run (case.solver = "fluid" on the uniform grid): Navier-Stokes alone, as a Stepper
// of the one time loop (run/TimeLoop.h).
#include <fmt/format.h>

#include <memory>
#include <optional>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Version.h"
#include "run/RunOutput.h"
#include "run/Simulation.h"
#include "run/StepRule.h"
#include "run/TimeLoop.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib {
namespace {

class FluidStepper : public run::Stepper {
 public:
  FluidStepper(const FluidCase& fc, const OutputControl& oc, const std::string& dir)
      : fc_(fc), oc_(oc), dir_(dir), solver_(fc), snapshots_(dir, oc) {
    maxVel_ = solver_.maxVelocity();
  }
  FluidSolver& solver() { return solver_; }

  std::string kind() const override { return "fluid"; }
  long steps() const override { return solver_.stepCount(); }
  double time() const override { return solver_.time(); }
  double stepLimit(const TimeControl& tc) override {
    return tc.dtFixed > 0 ? tc.dtFixed : solver_.stableTimeStep(tc.cfl, tc.diffusionMax, maxVel_);
  }
  run::StepReport step(double dt) override {
    if (steady_ && !previous_) previous_.emplace(solver_);
    cfl_ = solver_.cflNumber(dt, maxVel_);
    solver_.step(dt);
    maxVel_ = solver_.maxVelocity();  // one scan per step, shared by dt, CFL and U
    U_ = detail::referenceSpeed(fc_, maxVel_);
    const StepStats& st = solver_.lastStep();
    return {cfl_, st.maxDivergence * fc_.voxelSize / U_, st.pressureIterations, ""};
  }
  void check(double dt, const std::string& lastGood) override {
    std::string badField;
    if (!solver_.finite(&badField))
      throw SimulationError(fmt::format(
          "step {} (t = {:.6g} s): field '{}' became NaN/Inf; stopping. Last good snapshot: {}. "
          "Reduce time.cfl or time.dt_fixed.",
          solver_.stepCount(), solver_.time(), badField, lastGood));
    checkBlowUp(solver_, dt, lastGood);
  }
  double steadiness(double dt) override {
    return previous_ ? previous_->update(solver_, dt, U_) : -1;
  }
  void measureSteadiness() { steady_ = true; }

  std::vector<std::string> appendedFiles() const override { return {"series.csv"}; }
  void openOutputs(bool append) override {
    series_.emplace(dir_ + "/series.csv", fc_, append);
  }
  void writeRow(double dt) override { series_->append(solver_, dt, cfl_, U_); }
  std::string writeSnapshot(int index) override { return snapshots_.write(solver_, index); }
  void save(CheckpointWriter& out) const override { solver_.save(out, "fluid"); }
  void restore(const CheckpointReader& in) override {
    solver_.restore(in, "fluid");
    maxVel_ = solver_.maxVelocity();
  }
  void finish(RunSummary& summary) override {
    summary.fluidCells = solver_.topology().fluidCount();
    logger().info("done: {} steps, t = {:.6g} s, wall {:.2f} s ({:.3f} us per cell per step); "
                  "fields in {}",
                  summary.steps, summary.time, summary.wallSeconds,
                  summary.steps ? 1e6 * summary.wallSeconds / double(summary.steps) /
                                      double(summary.fluidCells)
                                : 0.0,
                  summary.lastSnapshot);
  }

 private:
  FluidCase fc_;
  OutputControl oc_;
  std::string dir_;
  FluidSolver solver_;
  detail::SnapshotWriter snapshots_;
  std::optional<detail::SeriesWriter> series_;
  std::optional<SteadyMonitor> previous_;
  bool steady_ = false;
  Vec3d maxVel_{0, 0, 0};
  double cfl_ = 0, U_ = 1;
};

}  // namespace

RunSummary runFluidCase(const ParameterSet& params, const RunOptions& options) {
  const FluidCase fc = fluidCaseFromParameters(params);
  const TimeControl tc = timeControlFromParameters(params);
  const OutputControl oc = outputControlFromParameters(params);
  if (tc.endTime <= 0 && tc.maxSteps == 0)
    throw InputError("time.end = 0 and time.max_steps = 0: nothing to run");
  logger().info("HFDIB-VDB {} | case {}", HFDIB_VERSION, options.caseSource);
  FluidStepper stepper(fc, oc, options.outputDir);
  if (tc.steadyTolerance > 0) stepper.measureSteadiness();
  const FluidSolver& solver = stepper.solver();
  const BlockTopology& topo = solver.topology();
  logger().info("grid {} x {} x {} cells, h = {:.4g} m, {} fluid cells in {} leaves, {} multigrid "
                "levels, {:.1f} bytes per fluid cell",
                fc.cells[0], fc.cells[1], fc.cells[2], fc.voxelSize, topo.fluidCount(),
                topo.leafCount(), solver.pressureSolver().levelCount(),
                double(solver.memoryBytes()) / double(topo.fluidCount()));
  if (options.dryRun) {
    logger().info("dry run: case is valid; first time step would be {:.4g} s",
                  chooseTimeStep(solver, tc, solver.maxVelocity()));
    RunSummary summary;
    summary.fluidCells = topo.fluidCount();
    return summary;
  }
  return run::runTimeLoop(stepper, tc, oc, params, options);
}

}  // namespace hfdib

// The dry granular run (case.solver = "dem"): the DEM alone, no fluid grid, as a Stepper of the
// one time loop (run/TimeLoop.h). Outputs: series.csv (energies, contacts), body_names.csv,
// bodies_NNNNN.csv and snapshots.csv per output time, scene_NNNNN.vdb with output.scene_vdb.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/Version.h"
#include "run/RunOutput.h"
#include "run/Simulation.h"
#include "run/TimeLoop.h"
#include "solvers/dem/DemCase.h"

namespace hfdib {
namespace fs = std::filesystem;
namespace {

class DemStepper : public run::Stepper {
 public:
  DemStepper(dem::DemCase& dc, const std::string& dir) : case_(dc), dem_(dc.system()), dir_(dir) {}

  std::string kind() const override { return "dem"; }
  long steps() const override { return steps_; }
  double time() const override { return dem_.time(); }
  /// The DEM's own step (dem.time_step or the contacts' stable step); time.dt_fixed is a fluid
  /// key and not used.
  double stepLimit(const TimeControl&) override { return case_.timeStep(); }
  run::StepReport step(double dt) override {
    dem_.step(dt);
    ++steps_;
    dt_ = dt;
    return {0, 0, 0,
            fmt::format("contacts {:6d}  overlap {:.2e}  KE {:.4e}", dem_.statistics().contacts,
                        dem_.statistics().maxOverlapRatio, dem_.kineticEnergy())};
  }
  std::string advice() const override {
    return "Lower dem.time_step or raise dem.steps_per_contact.";
  }
  void check(double, const std::string& lastGood) override {
    double vmax = 0;
    for (std::size_t i = 0; i < dem_.bodies().size(); ++i) {
      const dem::BodyState& s = dem_.bodies()[i].state;
      if (!s.position.allFinite() || !s.velocity.allFinite() || !s.angularMomentum.allFinite())
        throw SimulationError(fmt::format(
            "step {} (t = {:.6g} s): the state of {} became NaN/Inf; stopping. Last output: {}. "
            "{}",
            steps_, dem_.time(), case_.bodies()[i].name, lastGood, advice()));
      vmax = std::max(vmax, s.velocity.norm());
    }
    if (!warned_ && vmax > 1.5 * case_.referenceSpeed()) {
      warned_ = true;
      logger().warn("a body moves at {:.3g} m/s, above dem.reference_speed = {} m/s: Hertz "
                    "contacts at this speed are shorter than the step was chosen for; raise "
                    "dem.reference_speed",
                    vmax, case_.referenceSpeed());
    }
  }

  std::vector<std::string> appendedFiles() const override {
    return {"series.csv", "snapshots.csv"};
  }
  void openOutputs(bool append) override {
    std::vector<std::string> columns{"step", "time", "dt", "kinetic_energy", "potential_energy",
                                     "elastic_energy", "contacts", "max_overlap_ratio", "bodies"};
    if (dem_.colloids())  // pairs within the cut-off, pairs closer than 2 h_min, 2 x that / bodies, J
      columns.insert(columns.end(), {"colloid_pairs", "colloid_bonded", "coordination",
                                     "colloid_energy"});
    series_.emplace(dir_ + "/series.csv", columns, append);
    snapshots_.emplace(dir_ + "/snapshots.csv", std::vector<std::string>{"index", "time", "step"},
                       append);
    if (append) return;
    case_.writeBodyNames(dir_);
    dt_ = case_.timeStep();
    writeRow(dt_);
    case_.writeSnapshot(dir_, 0);  // the initial state; the loop's snapshots follow from 1
    snapshots_->append({0.0, dem_.time(), 0.0});
  }
  void writeRow(double dt) override {
    const dem::StepStatistics& st = dem_.statistics();
    std::vector<double> values{double(steps_), dem_.time(), dt, dem_.kineticEnergy(),
                               dem_.potentialEnergy(), dem_.elasticEnergy(), double(st.contacts),
                               st.maxOverlapRatio, double(dem_.bodies().size())};
    if (dem_.colloids()) {
      const dem::ColloidStatistics& cs = dem_.colloidStatistics();
      values.insert(values.end(), {double(cs.pairs), double(cs.bonded),
                                   2.0 * double(cs.bonded) / double(dem_.bodies().size()),
                                   cs.energy});
    }
    series_->append(values);
  }
  std::string writeSnapshot(int index) override {
    const int file = index + 1;  // bodies_00000.csv is the initial state
    case_.writeSnapshot(dir_, file);
    snapshots_->append({double(file), dem_.time(), double(steps_)});
    return fmt::format("bodies_{:05d}.csv", file);
  }
  void save(CheckpointWriter& out) const override {
    out.putInt("run/steps", steps_);
    out.putInt("run/warned", warned_ ? 1 : 0);
    dem_.save(out, "dem");
  }
  void restore(const CheckpointReader& in) override {
    steps_ = long(in.integer("run/steps"));
    warned_ = in.integer("run/warned") != 0;
    dem_.restore(in, "dem");
  }
  void finish(RunSummary& summary) override {
    logger().info("done: {} steps, t = {:.6g} s, wall {:.2f} s ({:.3f} us per body per step); "
                  "bodies in {}/bodies_NNNNN.csv",
                  summary.steps, summary.time, summary.wallSeconds,
                  summary.steps ? 1e6 * summary.wallSeconds / double(summary.steps) /
                                      double(dem_.bodies().size())
                                : 0.0,
                  dir_);
  }

 private:
  dem::DemCase& case_;
  dem::DemSystem& dem_;
  std::string dir_;
  std::optional<CsvSeries> series_, snapshots_;
  long steps_ = 0;
  double dt_ = 0;
  bool warned_ = false;
};

}  // namespace

RunSummary runDemCase(const ParameterSet& params, const RunOptions& options) {
  const TimeControl tc = timeControlFromParameters(params);
  const OutputControl oc = outputControlFromParameters(params);
  if (tc.endTime <= 0 && tc.maxSteps == 0)
    throw InputError("time.end = 0 and time.max_steps = 0: nothing to run");
  logger().info("HFDIB-VDB {} | case {}", HFDIB_VERSION, options.caseSource);
  dem::DemCase demCase(params, fs::path(options.caseSource).parent_path().string());
  demCase.logSetup();
  if (options.dryRun) {
    logger().info("dry run: case is valid; {} bodies, DEM step {:.4g} s, about {:.0f} steps to "
                  "time.end",
                  demCase.bodies().size(), demCase.timeStep(),
                  std::ceil(tc.endTime / demCase.timeStep()));
    return {};
  }
  DemStepper stepper(demCase, options.outputDir);
  return run::runTimeLoop(stepper, tc, oc, params, options);
}

}  // namespace hfdib

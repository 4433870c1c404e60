#pragma once
// The one time loop of `hfdib run`: every run kind (fluid, adaptive fluid, coupled, adaptive
// coupled, DEM; the rheometer as hooks on the coupled kind) is a Stepper, and runTimeLoop owns
// what they share: the time-step rule (time.dt_max, the time left, no sliver before time.end),
// the stop conditions (time.end, time.max_steps, steady state, SIGINT/SIGTERM), the progress
// line with its ETA, the cadence of series rows, snapshots and checkpoints, the error wrapping
// (step, time, last good snapshot, advice) and the continuation of a restart.
#include <string>
#include <vector>

#include "engine/Checkpoint.h"
#include "engine/RunControl.h"
#include "run/Simulation.h"

namespace hfdib::run {

/// What the progress line shows after a step.
struct StepReport {
  double cfl = 0;         ///< advective Courant number of the step
  double divergence = 0;  ///< max |div u| h / U after the step (0: not measured)
  int pressureIterations = 0;
  std::string extra;      ///< kind-specific fields ("contacts 12  KE 1.2e-3")
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  /// The run kind, written into and checked against checkpoints ("fluid", "coupled", ...).
  virtual std::string kind() const = 0;
  virtual long steps() const = 0;
  virtual double time() const = 0;
  /// The next step as the kind's limits allow it (time.dt_fixed where the kind uses it); the
  /// loop then caps it by time.dt_max and the time left.
  virtual double stepLimit(const TimeControl& tc) = 0;
  /// Before each step (the adaptive grid's regrid).
  virtual void beforeStep(const std::string& lastGood) {}
  /// Advances by dt. A SimulationError from here is completed by the loop with the time, the
  /// last good snapshot and advice().
  virtual StepReport step(double dt) = 0;
  /// A SimulationError's message as the user should read it (the coupling names bodies by
  /// their tables) and the advice appended to it.
  virtual std::string describe(const std::string& message) const { return message; }
  virtual std::string advice() const { return "Reduce time.cfl or time.dt_fixed."; }
  /// After each step: SimulationError (complete, naming lastGood) for a state that is not
  /// finite, has blown up or has left the box.
  virtual void check(double dt, const std::string& lastGood) = 0;
  /// Steadiness max |u(n+1) - u(n)| h / (dt U^2) of the step just taken; < 0: not measured.
  virtual double steadiness(double dt) { return -1; }

  /// The outputs the kind appends to (series.csv, bodies.csv, ...), in the run folder: truncated
  /// to their size at the checkpoint on a restart.
  virtual std::vector<std::string> appendedFiles() const = 0;
  /// Opens them (append: continue after a restart) and, on a fresh start, writes the rows of
  /// the initial state.
  virtual void openOutputs(bool append) = 0;
  virtual void writeRow(double dt) = 0;
  /// Writes snapshot `index` (fields_NNNNN.* or bodies_NNNNN.csv); returns its path.
  virtual std::string writeSnapshot(int index) = 0;
  virtual void save(CheckpointWriter& out) const = 0;
  virtual void restore(const CheckpointReader& in) = 0;
  /// After the last step (summary outputs, the closing log line); fills the summary.
  virtual void finish(RunSummary& summary) = 0;
};

/// The latest checkpoint in `dir` (checkpoint_NNNNNNNN.h5, the highest step), "" if none.
std::string latestCheckpoint(const std::string& dir);

/// The checkpoint file that --restart names: `restart` itself, the latest in it when it is a
/// folder, the latest in outputDir when it is "latest". InputError when there is none.
std::string resolveRestart(const std::string& restart, const std::string& outputDir);

/// Runs `stepper` to time.end / time.max_steps (or a steady state, or a signal) in the run folder
/// options.outputDir, which it prepares (case.resolved.toml, version.txt, run.log) once the
/// restart's checkpoint has been read; restarts from options.restartPath when it is set
/// (resolveRestart).
RunSummary runTimeLoop(Stepper& stepper, const TimeControl& tc, const OutputControl& oc,
                       const ParameterSet& params, const RunOptions& options);

}  // namespace hfdib::run

#pragma once
// Time-loop settings (time.*, output.*) and the progress line with wall time and ETA.
#include <chrono>
#include <string>

#include "engine/Parameters.h"

namespace hfdib {

struct TimeControl {
  double endTime = 1;          ///< s
  double cfl = 0.5;            ///< advective CFL number limit
  double diffusionMax = 1e3;   ///< limit of nu dt / h^2
  double dtMax = 1e30;         ///< s
  double dtFixed = 0;          ///< s; > 0 disables adaptivity
  long maxSteps = 0;           ///< 0: no limit
  double steadyTolerance = 0;  ///< stop when max |du|/dt * h / U^2 drops below (0: off)
};

struct OutputControl {
  long progressEvery = 50;      ///< steps between progress lines
  long seriesEvery = 1;         ///< steps between rows of series.csv
  double fieldsInterval = 0;    ///< s between field snapshots (0: final only)
  bool vdb = true;
  bool xdmf = true;
  double checkpointSeconds = 600;  ///< wall-clock seconds between checkpoints (0: off)
  long checkpointEvery = 0;        ///< steps between checkpoints (0: off)
  bool checkpoints() const { return checkpointSeconds > 0 || checkpointEvery > 0; }
};

void declareRunParameters(ParameterSet& params);
TimeControl timeControlFromParameters(const ParameterSet& params);
OutputControl outputControlFromParameters(const ParameterSet& params);

/// Logs "step, time, dt, CFL, divergence, wall time, ETA" lines. The ETA counts to time.end or
/// time.max_steps (0: none), whichever comes first, at the pace since (startStep, startTime).
class ProgressReporter {
 public:
  ProgressReporter(double endTime, long maxSteps, long startStep = 0, double startTime = 0);
  void report(long step, double time, double dt, double cfl, double divergence,
              int pressureIterations, const std::string& extra = "");
  double wallSeconds() const;
  double eta(long step, double time) const;

 private:
  double endTime_;
  long maxSteps_, startStep_;
  double startTime_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hfdib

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
};

void declareRunParameters(ParameterSet& params);
TimeControl timeControlFromParameters(const ParameterSet& params);
OutputControl outputControlFromParameters(const ParameterSet& params);

/// Logs "step, time, dt, CFL, divergence, wall time, ETA" lines.
class ProgressReporter {
 public:
  explicit ProgressReporter(double endTime);
  void report(long step, double time, double dt, double cfl, double divergence,
              int pressureIterations);
  double wallSeconds() const;

 private:
  double endTime_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hfdib

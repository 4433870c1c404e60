#pragma once
// `hfdib run`: the case's keys, the run options, and the dispatch from case.solver and
// refinement.levels to a run kind (run/TimeLoop.h: one loop, a Stepper per kind).
#include <string>

#include "engine/Parameters.h"

namespace hfdib {

/// All case-file keys of HFDIB-VDB, with defaults.
ParameterSet makeParameterSet();

struct RunOptions {
  std::string outputDir;
  bool dryRun = false;
  std::string caseSource;  ///< case file name, for the log
  /// Checkpoint to continue from: a file, a folder (its latest checkpoint) or "latest" (the
  /// output folder's); empty: start at t = 0.
  std::string restartPath;
};

struct RunSummary {
  long steps = 0;
  double time = 0;
  double wallSeconds = 0;
  size_t fluidCells = 0;
  bool interrupted = false;  ///< stopped by SIGINT / SIGTERM (checkpoint and outputs written)
  std::string lastSnapshot;
};

/// Exit code of `hfdib run` when SIGINT or SIGTERM stopped it after writing its checkpoint.
inline constexpr int kExitInterrupted = 5;

/// Runs a case. Throws InputError (bad case), SimulationError (NaN, solver failure), IoError.
RunSummary runCase(const ParameterSet& params, const RunOptions& options);

/// The run kinds (run/FluidRun.cc, run/DemRun.cc, ...).
RunSummary runFluidCase(const ParameterSet& params, const RunOptions& options);
RunSummary runDemCase(const ParameterSet& params, const RunOptions& options);

}  // namespace hfdib

#pragma once
// The run driver: case parameters -> solver -> time loop -> outputs in the run folder.
#include <string>

#include "engine/Parameters.h"

namespace hfdib {

/// All case-file keys of HFDIB-VDB, with defaults.
ParameterSet makeParameterSet();

struct RunOptions {
  std::string outputDir;
  bool dryRun = false;
  std::string caseSource;  ///< case file name, for the log
  std::string restartPath; ///< checkpoint to continue from (empty: start at t = 0)
};

struct RunSummary {
  long steps = 0;
  double time = 0;
  double wallSeconds = 0;
  size_t fluidCells = 0;
};

/// Runs a case. Throws InputError (bad case), SimulationError (NaN, solver failure), IoError.
RunSummary runCase(const ParameterSet& params, const RunOptions& options);

}  // namespace hfdib

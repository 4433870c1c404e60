#pragma once
// `hfdib run` with case.solver = "rheology": the virtual Couette rheometer (docs/RHEOLOGY.md).
#include "run/Simulation.h"

namespace hfdib::rheology {

/// Configures the rheometer from its keys (solvers/rheology/Rheometer.h), runs the coupled case
/// with its hooks and writes rheology.csv and rheology.json into the output folder.
RunSummary runRheometerCase(ParameterSet params, const RunOptions& options);

}  // namespace hfdib::rheology

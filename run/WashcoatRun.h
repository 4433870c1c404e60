#pragma once
// `hfdib run` with case.solver = "washcoat": catalyst slurry pushed through a porous filter wall
// (a level set, e.g. from `hfdib ct2vdb`), resolved particles coupled to the fluid by the HFDIB
// immersed boundary (docs/WASHCOAT.md). A coupled run whose hooks place the wall, inject the
// slurry at the inlet, remove what reaches the outlet, find the deposited particles and write
// washcoat.json, washcoat_series.csv, deposit.csv and profile.csv.
#include "engine/Parameters.h"
#include "run/Simulation.h"

namespace hfdib::washcoat {

/// Declares the washcoat.* keys.
void declareWashcoatParameters(ParameterSet& params);

RunSummary runWashcoatCase(const ParameterSet& params, const RunOptions& options);

}  // namespace hfdib::washcoat

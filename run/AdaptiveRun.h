#pragma once
// Fluid cases on the adaptive grid from case files (issue 8): the refinement.* keys and the run
// loop of `hfdib run` when refinement.levels > 1 (docs/ADAPTIVE.md). With one level the uniform
// MAC solver runs as before.
#include "engine/Parameters.h"
#include "run/Simulation.h"

namespace hfdib {

void declareRefinementParameters(ParameterSet& params);
/// Whether the case asks for the adaptive grid (refinement.levels > 1).
bool adaptiveRequested(const ParameterSet& params);
/// Runs a fluid case on the composite grid. Throws InputError naming the key for cases it does
/// not support (a non-box region, counts not multiples of 2^(levels - 1), no refinement
/// criterion). Writes VDB snapshots only (no XDMF) and checkpoint.bin every
/// output.checkpoint_interval and at the end (AdaptiveCheckpoint.h; --restart continues it).
RunSummary runAdaptiveCase(const ParameterSet& params, const RunOptions& options);

}  // namespace hfdib

#pragma once
// `hfdib run` with case.solver = "coupled" and refinement.levels > 1: the DEM bodies of the
// case (any shape, fixed, prescribed or free, with contacts) on the adaptive fluid grid, fine in
// a band around every body and following them (CompositeBodies; docs/ADAPTIVE.md "Coupled
// runs"). The same case file as the uniform coupled run; what the adaptive coupling does not
// have is refused by key: coupling.body_update = "implicit", coupling.lubrication, bodies
// lighter than 0.01 of the fluid, --restart. Bodies cross periodic faces (their nearest image
// is forced and refined). coupling.virtual_mass, the gap fade and
// coupling.static_cells_inactive do not apply (logged). Outputs: series.csv, bodies.csv,
// body_names.csv, fields_NNNNN.vdb with the solid fraction `solid` (no XDMF).
#include "engine/Parameters.h"
#include "run/Simulation.h"

namespace hfdib {

RunSummary runAdaptiveCoupledCase(const ParameterSet& params, const RunOptions& options);

}  // namespace hfdib

#pragma once
// The adaptive-grid fluid in a checkpoint (engine/Checkpoint.h): the hierarchy's leaves and the
// fluid's state (CompositeFluid::save). A restart rebuilds the same hierarchy from the leaves
// and continues bit for bit (tested). Not saved: the momentum multigrid's set-up step
// (CompositeFluidSettings::momentumMultigrid, not a case-file option), which a restart builds
// for its first step; with it a restart is exact only to the solver tolerance.
#include <array>
#include <memory>
#include <string>

#include "engine/Checkpoint.h"
#include "solvers/amr/CompositeFluid.h"

namespace hfdib {

/// Writes the grid and the fluid into group g.
void saveAdaptiveFluid(CheckpointWriter& out, const std::string& g, const CompositeFluid& fluid);

/// The fluid of group g on its rebuilt hierarchy. InputError (naming the file) when it is
/// corrupt or was written for another box, spacing or level count than these.
std::unique_ptr<CompositeFluid> restoreAdaptiveFluid(
    const CheckpointReader& in, const std::string& g, const std::array<int, 3>& finestCells,
    const std::array<bool, 3>& periodic, double finestVoxel, int levels,
    const std::array<BoundaryType, 6>& boundary, const CompositeFluidSettings& settings);

}  // namespace hfdib

#pragma once
// checkpoint.bin of an adaptive-grid fluid run (`hfdib run` with refinement.levels > 1 and
// case.solver = "fluid"; `--restart`): the hierarchy's leaves, the fluid's state
// (CompositeFluid::saveState) and the run's snapshot counter, written atomically. A restart
// rebuilds the same hierarchy from the leaves and continues bit for bit (tested). Not saved: the
// momentum multigrid's set-up step (CompositeFluidSettings::momentumMultigrid, not a case-file
// option), which a restart builds for its first step; with it a restart is exact only to the
// solver tolerance.
#include <array>
#include <memory>
#include <string>

#include "solvers/amr/CompositeFluid.h"

namespace hfdib {

void writeAdaptiveCheckpoint(const std::string& path, const CompositeFluid& fluid, int snapshot,
                             double nextSnapshot);

/// The fluid of a checkpoint on its rebuilt hierarchy. InputError (naming the file) when it is
/// not an adaptive checkpoint, is truncated, or was written for another box, spacing or level
/// count than these.
std::unique_ptr<CompositeFluid> readAdaptiveCheckpoint(
    const std::string& path, const std::array<int, 3>& finestCells,
    const std::array<bool, 3>& periodic, double finestVoxel, int levels,
    const std::array<BoundaryType, 6>& boundary, const CompositeFluidSettings& settings,
    int& snapshot, double& nextSnapshot);

}  // namespace hfdib

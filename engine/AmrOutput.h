#pragma once
// OpenVDB output of fields on the leaves of an AmrHierarchy: one grid per field and level, named
// NAME_levelL, each with the transform of its own voxel size (2^L h, cell-centred), so Houdini,
// Blender or ParaView show every level at its resolution. Written atomically.
#include <string>
#include <vector>

#include "engine/AmrHierarchy.h"
#include "engine/Output.h"

namespace hfdib {

/// scalars: one value per leaf; vectors: three components per leaf (cell-centred).
void writeAmrVdb(const std::string& path, const AmrHierarchy& hierarchy,
                 const std::vector<ScalarFieldRef>& scalars,
                 const std::vector<std::pair<std::string, std::array<const std::vector<double>*, 3>>>&
                     vectors);

}  // namespace hfdib

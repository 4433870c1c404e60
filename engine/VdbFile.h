#pragma once
// Writing an OpenVDB file atomically (NAME.tmp, then renamed), for every VDB writer of the
// project: field snapshots (VdbOutput.cc, AmrOutput.cc) and render scenes (geometry/SceneWriter).
#include <openvdb/openvdb.h>

#include <string>

namespace hfdib {

/// The smallest voxel a .vdb file stores in metres: OpenVDB (and so Houdini and Blender) refuses a
/// transform whose scale determinant is below 3e-15, i.e. voxels under 14.4 um in metres; with a
/// margin, files hold metres from 25 um up and micrometres below.
inline constexpr double kMinMetreVoxel_m = 25e-6;
/// The length unit of a .vdb file whose finest voxel is voxelSize_m (m): 1 from kMinMetreVoxel_m
/// up, else 1e-6 (micrometres). Writers put it in the grids' `length_unit_m` / `length_unit`
/// metadata (tagLengthUnit).
inline double vdbLengthUnit(double voxelSize_m) {
  return voxelSize_m >= kMinMetreVoxel_m ? 1.0 : 1e-6;
}
/// Sets `length_unit_m` and `length_unit` ("m" or "um") on a grid.
inline void tagLengthUnit(openvdb::GridBase& grid, double unit_m) {
  grid.insertMeta("length_unit_m", openvdb::DoubleMetadata(unit_m));
  grid.insertMeta("length_unit", openvdb::StringMetadata(unit_m == 1.0 ? "m" : "um"));
}

/// Writes grids (and file metadata) to path; throws IoError naming `what` and the path.
void writeVdbFileAtomic(const std::string& path, const openvdb::GridPtrVec& grids,
                        const openvdb::MetaMap& meta = openvdb::MetaMap(),
                        const std::string& what = "VDB file");

}  // namespace hfdib

#pragma once
// The OpenVDB side of LevelSet, for the few translation units that work on the grid itself
// (geometry/*.cc, output writers). Including this header pulls in OpenVDB.
#include <openvdb/openvdb.h>

#include "engine/VdbFile.h"  // kMinMetreVoxel_m: the file unit rule
#include "geometry/LevelSet.h"

namespace hfdib {

/// World unit of every grid behind a LevelSet: one micrometre. OpenVDB refuses transforms whose
/// scale determinant is below 3e-15 (voxels under ~14 um if the unit were the metre), too coarse
/// for colloids; in micrometres voxels down to ~1.4e-11 m work, and float distances keep 7 digits
/// up to metre-sized walls. Grid values and grid world coordinates are therefore in um; the
/// LevelSet API converts to metres. Files carry their unit as metadata (fileGrid).
inline constexpr double kGridLengthUnit_m = 1e-6;


/// A copy of a level-set grid for a .vdb file: lengths (values, background, transform) in metres
/// when its voxel is at least kMinMetreVoxel_m, else in micrometres, with the unit as metadata
/// (`length_unit_m`: 1 or 1e-6; `length_unit`: "m" or "um"). LevelSet::read reads either (and
/// files without the metadata as metres). *unit_m, if given, receives the unit.
openvdb::FloatGrid::Ptr fileGrid(const openvdb::FloatGrid& grid, double* unit_m = nullptr);

struct LevelSet::Impl {
  openvdb::FloatGrid::ConstPtr grid;
};

/// The grid behind a LevelSet (world units = kGridLengthUnit_m, voxel centres at index * voxel).
openvdb::FloatGrid::ConstPtr vdbGrid(const LevelSet& levelSet);

/// Wraps a float level-set grid. Throws InputError if it is not a level set with cubic voxels and a
/// linear transform.
LevelSet levelSetFromVdb(openvdb::FloatGrid::Ptr grid);

}  // namespace hfdib

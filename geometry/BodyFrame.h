#pragma once
// Level sets from any signed-distance function or .vdb file, moved into their body frame.
#include <functional>
#include <string>

#include "geometry/MassProperties.h"

namespace hfdib {

/// Level set of a user signed-distance function (m -> m, negative inside, 1-Lipschitz) sampled on
/// voxel centres i * voxelSize_m covering box (m) plus the band. Throws InputError on a
/// non-positive voxel size or a band under 3 voxels.
LevelSet buildLevelSetFromDistance(const std::function<double(const Vec3&)>& signedDistance,
                                   const Aabb& box, double voxelSize_m, double halfWidthVoxels = 3);

/// A level set moved into its body frame.
struct BodyFrameLevelSet {
  LevelSet levelSet;              // centred at the centroid, principal axes along x, y, z
  MassProperties massProperties;  // of levelSet (body frame)
  RigidPose bodyToInput;          // x_input = rotation x_body + position_m
};

/// Computes the input's mass properties and resamples it (triquadratic, same voxel size and band)
/// onto an axis-aligned grid in the body frame: centroid at the origin, principal axes (ascending
/// moments) along x, y, z.
BodyFrameLevelSet toBodyFrame(const LevelSet& input);

/// The level set moved by shift_m: its grid's transform is translated, the voxels are not
/// resampled (sub-voxel shifts included), so the mass properties move exactly with it. Shares the
/// input's voxels.
LevelSet translatedLevelSet(const LevelSet& input, const Vec3& shift_m);

/// LevelSet::read + toBodyFrame: a named level-set grid of a .vdb file as a body.
BodyFrameLevelSet importVdbBody(const std::string& path, const std::string& gridName);

}  // namespace hfdib

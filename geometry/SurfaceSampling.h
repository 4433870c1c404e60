#pragma once
// Surface points of a body ("virtual mesh") for level-set contact: positions on the zero level
// set, outward unit normals and area weights, at a contact spacing chosen independently of the
// level set's voxel size.
#include <vector>

#include "geometry/LevelSet.h"

namespace hfdib {

struct SurfacePoint {
  Vec3 position_m = Vec3::Zero();  // body frame, on the surface
  Vec3 normal = Vec3::Zero();      // outward unit normal (gradient of the level set)
  double area_m2 = 0;              // surface area this point stands for
};

/// Samples the zero level set at roughly one point per spacing_m x spacing_m of surface:
/// 1. openvdb::tools::volumeToMesh extracts the isosurface (at the voxel resolution);
/// 2. every triangle is split into sub-triangles with edges <= spacing_m / 2 whose vertices are
///    projected onto the level set (p <- p - phi(p) grad phi(p), twice, triquadratic samples);
/// 3. sub-triangles are binned by their centroid into cubes of edge spacing_m; each occupied cube
///    gives one point: the area-weighted centroid projected onto the surface, its normal, and the
///    summed area of its sub-triangles.
/// The weights sum to the surface area (second-order in the sub-triangle size); cubes the surface
/// only grazes give points with small weights. Deterministic order (sorted by cube).
/// Throws InputError if spacing_m is not positive or would give more than 50 million points.
std::vector<SurfacePoint> sampleSurface(const LevelSet& levelSet, double spacing_m);

}  // namespace hfdib

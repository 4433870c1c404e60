#pragma once
// What the DEM keeps per shape (shared by every body of that shape: instancing): the level set in
// the body frame, its surface points at the contact spacing (independent of the fluid grid and of
// the level set's voxel size), the points grouped into small clusters with bounding spheres for
// early rejection, and the mass properties per unit density.
#include <memory>
#include <string>
#include <vector>

#include "geometry/DenseDistance.h"
#include "geometry/LevelSet.h"
#include "geometry/SurfaceSampling.h"

namespace hfdib::dem {

/// Surface points whose bounding sphere is tested first (centre, radius, body frame).
struct PointCluster {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
  int begin = 0, end = 0;  ///< range in ContactShape::points
};

struct ContactShape {
  std::string name;
  LevelSet levelSet;
  /// Dense mirror of the level set for the contact kernel (shared by threads and bodies); empty
  /// for shapes too large for it (then the tree is sampled).
  std::shared_ptr<const DenseDistance> dense;
  std::vector<SurfacePoint> points;  ///< body frame, ordered by cluster
  std::vector<PointCluster> clusters;
  double spacing = 0;           ///< contact spacing of the points, m
  double boundingRadius = 0;    ///< max |x| over the surface points, m
  double sphereRadius = 0;      ///< > 0: an exact sphere of this radius (closed-form colloids)
  double volume = 0;            ///< m^3
  Vec3 principalMoments = Vec3::Zero();  ///< per unit density, m^5, about body x, y, z (unsorted)
};

/// Builds the contact data of a level set that is already in its body frame (centroid at the
/// origin, principal axes along x, y, z in any order: what geometry/ builds). The points are
/// binned in clusters (cubes of 4 spacings, about 16 points of surface each).
/// Throws InputError for a non-positive spacing, an empty level set, or one off its body frame.
/// staticBody: the level set stays in its own frame (a filter wall in its scan's coordinates):
/// it is never moved or rotated, so neither its centroid nor its axes are checked.
ContactShape makeContactShape(const std::string& name, const LevelSet& levelSet, double spacing,
                              bool staticBody = false);

}  // namespace hfdib::dem

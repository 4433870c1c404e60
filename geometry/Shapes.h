#pragma once
// Analytic particle shapes, in the body frame: centred at the centre of mass, principal axes along
// x, y, z (symmetry axis of rods and disks along z). Sizes in metres.
#include <string>
#include <variant>

#include "geometry/LevelSet.h"

namespace hfdib {

struct SphereShape {
  double radius_m = 0;
};
/// Ellipsoid with semi-axes along x, y, z (prolate: one long axis, oblate: one short axis).
struct EllipsoidShape {
  Vec3 semiAxes_m = Vec3::Zero();
};
/// Spherocylinder (rod, capsule) along z: a cylinder of cylinderLength_m between two hemispheres.
/// Aspect ratio r_p = (cylinderLength_m + 2 radius_m) / (2 radius_m) >= 1.
struct SpherocylinderShape {
  double radius_m = 0;
  double cylinderLength_m = 0;
  static SpherocylinderShape fromAspectRatio(double diameter_m, double aspectRatio);
};
/// Cylinder along z with a rounded rim (torus of edgeRadius_m): a disk / platelet ("glitter") when
/// thickness < diameter (r_p = thickness / diameter < 1). edgeRadius_m = 0 gives a sharp cylinder,
/// edgeRadius_m = thickness/2 a fully rounded rim. Requires edgeRadius_m <= min(radius,
/// thickness/2).
struct RoundedCylinderShape {
  double radius_m = 0;
  double thickness_m = 0;
  double edgeRadius_m = 0;
  static RoundedCylinderShape platelet(double diameter_m, double aspectRatio);
};
/// Box of half extents halfExtents_m whose edges and corners are rounded with edgeRadius_m
/// (0: sharp box). Requires edgeRadius_m <= min(halfExtents_m).
struct RoundedBoxShape {
  Vec3 halfExtents_m = Vec3::Zero();
  double edgeRadius_m = 0;
};
/// Barr superquadric: (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) <= 1, with semi-axes
/// (a, b, c) and shape exponents e1 (north-south), e2 (east-west), each in [0.1, 2]
/// (1, 1: ellipsoid; small: box-like).
struct SuperquadricShape {
  Vec3 semiAxes_m = Vec3::Zero();
  double exponentNorthSouth = 1;
  double exponentEastWest = 1;
};

using ShapeSpec = std::variant<SphereShape, EllipsoidShape, SpherocylinderShape,
                               RoundedCylinderShape, RoundedBoxShape, SuperquadricShape>;

/// Resolution of a level set.
struct LevelSetResolution {
  /// Voxels across the smallest dimension of the body (e.g. a sphere's diameter), >= 4.
  double voxelsAcross = 16;
  /// Half width of the narrow band, in voxels, >= 3 (mass properties smear over 2 voxels).
  double halfWidthVoxels = 3;
};

/// "sphere", "ellipsoid", ...
std::string shapeName(const ShapeSpec& shape);
/// Smallest dimension of the body (diameter, thickness, ...), m.
double smallestDimension(const ShapeSpec& shape);
/// Half extents of the body's bounding box in the body frame, m.
Vec3 boundingHalfExtents(const ShapeSpec& shape);
/// Throws InputError naming the shape and the size that is out of range.
void validateShape(const ShapeSpec& shape);
/// Signed distance of pBody to the surface, m. Exact for every shape but the superquadric, for
/// which it is the radial distance to the surface (zero on it, not a true distance elsewhere).
double shapeSignedDistance(const ShapeSpec& shape, const Vec3& pBody);

/// Builds the narrow-band level set: voxel size = smallestDimension / voxelsAcross. Sphere via
/// openvdb::tools::createLevelSetSphere; the others by sampling the exact signed distance in the
/// band; the superquadric by meshing its zero set, refining the mesh onto the exact surface and
/// openvdb::tools::meshToVolume. Throws InputError on bad sizes or resolution.
LevelSet buildLevelSet(const ShapeSpec& shape, const LevelSetResolution& resolution = {});

}  // namespace hfdib

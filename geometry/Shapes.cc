// Level sets of the analytic shapes: exact signed distance sampled in the narrow band.
#include "geometry/Shapes.h"

#include <fmt/format.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <array>
#include <cmath>
#include <vector>

#include "engine/Errors.h"
#include "geometry/BandSampling.h"
#include "geometry/ShapeDistance.h"
#include "geometry/VdbAccess.h"

namespace hfdib {

SpherocylinderShape SpherocylinderShape::fromAspectRatio(double diameter_m, double aspectRatio) {
  return {0.5 * diameter_m, (aspectRatio - 1.0) * diameter_m};
}

RoundedCylinderShape RoundedCylinderShape::platelet(double diameter_m, double aspectRatio) {
  const double thickness = aspectRatio * diameter_m;
  return {0.5 * diameter_m, thickness, 0.5 * std::min(thickness, diameter_m)};
}

namespace {

using detail::sampleBand;
using detail::symmetricBox;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

void requirePositive(const std::string& shape, const std::string& what, double value) {
  if (!(value > 0) || !std::isfinite(value))
    throw InputError(
        fmt::format("{}: {} must be a positive length in m (got {})", shape, what, value));
}

/// Superquadric: mesh the zero set of the radial distance (openvdb::tools::volumeToMesh), split
/// every triangle 1:16 with all vertices projected radially onto the exact surface
/// (p F(p)^(-e1/2)), then openvdb::tools::meshToVolume. The chordal error of the inscribed
/// triangles (edges ~h/4) is ~h^2 kappa / 128, far below the h^2 error of rebuilding from the
/// voxel mesh directly (about 1 % in volume at 16 voxels across).
openvdb::FloatGrid::Ptr superquadricLevelSet(const SuperquadricShape& s, double voxelSize,
                                             double halfWidthVoxels) {
  auto radial = sampleBand([&](const Vec3& p) { return shapeSignedDistance(s, p); },
                           symmetricBox(boundingHalfExtents(s)), voxelSize, halfWidthVoxels, false);
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*radial, points, triangles, quads, 0.0, 0.0);
  for (const auto& q : quads) {
    triangles.emplace_back(q[0], q[1], q[2]);
    triangles.emplace_back(q[0], q[2], q[3]);
  }
  auto project = [&](const Vec3& p) {
    const double xy = std::pow(std::abs(p.x() / s.semiAxes_m.x()), 2.0 / s.exponentEastWest) +
                      std::pow(std::abs(p.y() / s.semiAxes_m.y()), 2.0 / s.exponentEastWest);
    const double f = std::pow(xy, s.exponentEastWest / s.exponentNorthSouth) +
                     std::pow(std::abs(p.z() / s.semiAxes_m.z()), 2.0 / s.exponentNorthSouth);
    return Vec3(p * std::pow(f, -0.5 * s.exponentNorthSouth));
  };
  auto toVec = [](const openvdb::Vec3s& v) {  // grid units -> m
    return Vec3(Vec3(v.x(), v.y(), v.z()) * kGridLengthUnit_m);
  };
  const int split = 4;  // each triangle -> split^2 sub-triangles
  std::vector<openvdb::Vec3s> fine;
  std::vector<openvdb::Vec3I> fineTriangles;
  for (const auto& t : triangles) {
    const Vec3 v0 = toVec(points[t[0]]), v1 = toVec(points[t[1]]), v2 = toVec(points[t[2]]);
    const auto base = openvdb::Index32(fine.size());
    auto id = [&](int i, int j) { return base + openvdb::Index32(i * (split + 1) + j); };
    for (int i = 0; i <= split; ++i)
      for (int j = 0; j <= split; ++j) {
        const Vec3 p =
            project(v0 + (v1 - v0) * (double(i) / split) + (v2 - v0) * (double(j) / split));
        fine.emplace_back(float(p.x() / voxelSize), float(p.y() / voxelSize),
                          float(p.z() / voxelSize));
      }
    for (int i = 0; i < split; ++i)
      for (int j = 0; i + j < split; ++j) {
        fineTriangles.emplace_back(id(i, j), id(i + 1, j), id(i, j + 1));
        if (i + j + 1 < split)
          fineTriangles.emplace_back(id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
      }
  }
  // Index-space vertices; exact distances to the triangles (no renormalization pass, which shifts
  // the surface of a clean mesh by ~1e-4 relative).
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(fine,
                                                                                     fineTriangles);
  return openvdb::tools::meshToVolume<openvdb::FloatGrid>(
      adapter, radial->transform(), float(halfWidthVoxels), float(halfWidthVoxels),
      openvdb::tools::DISABLE_RENORMALIZATION);
}

}  // namespace

std::string shapeName(const ShapeSpec& shape) {
  return std::visit(Overloaded{[](const SphereShape&) { return "sphere"; },
                               [](const EllipsoidShape&) { return "ellipsoid"; },
                               [](const SpherocylinderShape&) { return "spherocylinder"; },
                               [](const RoundedCylinderShape&) { return "rounded_cylinder"; },
                               [](const RoundedBoxShape&) { return "rounded_box"; },
                               [](const SuperquadricShape&) { return "superquadric"; }},
                    shape);
}

double smallestDimension(const ShapeSpec& shape) {
  return std::visit(
      Overloaded{
          [](const SphereShape& s) { return 2 * s.radius_m; },
          [](const EllipsoidShape& s) { return 2 * s.semiAxes_m.minCoeff(); },
          [](const SpherocylinderShape& s) { return 2 * s.radius_m; },
          [](const RoundedCylinderShape& s) { return std::min(2 * s.radius_m, s.thickness_m); },
          [](const RoundedBoxShape& s) { return 2 * s.halfExtents_m.minCoeff(); },
          [](const SuperquadricShape& s) { return 2 * s.semiAxes_m.minCoeff(); }},
      shape);
}

Vec3 boundingHalfExtents(const ShapeSpec& shape) {
  return std::visit(
      Overloaded{[](const SphereShape& s) -> Vec3 { return Vec3::Constant(s.radius_m); },
                 [](const EllipsoidShape& s) -> Vec3 { return s.semiAxes_m; },
                 [](const SpherocylinderShape& s) -> Vec3 {
                   return {s.radius_m, s.radius_m, s.radius_m + 0.5 * s.cylinderLength_m};
                 },
                 [](const RoundedCylinderShape& s) -> Vec3 {
                   return {s.radius_m, s.radius_m, 0.5 * s.thickness_m};
                 },
                 [](const RoundedBoxShape& s) -> Vec3 { return s.halfExtents_m; },
                 [](const SuperquadricShape& s) -> Vec3 { return s.semiAxes_m; }},
      shape);
}

void validateShape(const ShapeSpec& shape) {
  const std::string name = shapeName(shape);
  std::visit(
      Overloaded{
          [&](const SphereShape& s) { requirePositive(name, "radius", s.radius_m); },
          [&](const EllipsoidShape& s) {
            for (int a = 0; a < 3; ++a) requirePositive(name, "semi-axis", s.semiAxes_m[a]);
          },
          [&](const SpherocylinderShape& s) {
            requirePositive(name, "radius", s.radius_m);
            if (!(s.cylinderLength_m >= 0))
              throw InputError(
                  fmt::format("{}: cylinder length must be >= 0 m (got {}; aspect "
                              "ratio must be >= 1)",
                              name, s.cylinderLength_m));
          },
          [&](const RoundedCylinderShape& s) {
            requirePositive(name, "radius", s.radius_m);
            requirePositive(name, "thickness", s.thickness_m);
            if (!(s.edgeRadius_m >= 0) ||
                s.edgeRadius_m > std::min(s.radius_m, 0.5 * s.thickness_m) * (1 + 1e-12))
              throw InputError(
                  fmt::format("{}: edge radius {} m must be in [0, min(radius, "
                              "thickness/2)]",
                              name, s.edgeRadius_m));
          },
          [&](const RoundedBoxShape& s) {
            for (int a = 0; a < 3; ++a) requirePositive(name, "half extent", s.halfExtents_m[a]);
            if (!(s.edgeRadius_m >= 0) || s.edgeRadius_m > s.halfExtents_m.minCoeff() * (1 + 1e-12))
              throw InputError(fmt::format("{}: edge radius {} m must be in [0, min half extent]",
                                           name, s.edgeRadius_m));
          },
          [&](const SuperquadricShape& s) {
            for (int a = 0; a < 3; ++a) requirePositive(name, "semi-axis", s.semiAxes_m[a]);
            for (double e : {s.exponentNorthSouth, s.exponentEastWest})
              if (!(e >= 0.1 && e <= 2.0))
                throw InputError(fmt::format("{}: exponent {} must be in [0.1, 2]", name, e));
          }},
      shape);
}

double shapeSignedDistance(const ShapeSpec& shape, const Vec3& p) {
  return std::visit(
      Overloaded{[&](const SphereShape& s) { return sdf::sphere(p, s.radius_m); },
                 [&](const EllipsoidShape& s) { return sdf::ellipsoid(p, s.semiAxes_m); },
                 [&](const SpherocylinderShape& s) {
                   return sdf::spherocylinder(p, s.radius_m, s.cylinderLength_m);
                 },
                 [&](const RoundedCylinderShape& s) {
                   return sdf::roundedCylinder(p, s.radius_m, s.thickness_m, s.edgeRadius_m);
                 },
                 [&](const RoundedBoxShape& s) {
                   return sdf::roundedBox(p, s.halfExtents_m, s.edgeRadius_m);
                 },
                 [&](const SuperquadricShape& s) {
                   return sdf::superquadricRadial(p, s.semiAxes_m, s.exponentNorthSouth,
                                                  s.exponentEastWest);
                 }},
      shape);
}

LevelSet buildLevelSet(const ShapeSpec& shape, const LevelSetResolution& resolution) {
  validateShape(shape);
  if (!(resolution.voxelsAcross >= 4 && resolution.voxelsAcross <= 2048))
    throw InputError(
        fmt::format("{}: voxels across the smallest dimension must be in [4, 2048] "
                    "(got {})",
                    shapeName(shape), resolution.voxelsAcross));
  if (!(resolution.halfWidthVoxels >= 3 && resolution.halfWidthVoxels <= 64))
    throw InputError(fmt::format("{}: narrow-band half width must be in [3, 64] voxels (got {})",
                                 shapeName(shape), resolution.halfWidthVoxels));
  const double voxelSize = smallestDimension(shape) / resolution.voxelsAcross;
  const double w = resolution.halfWidthVoxels;
  openvdb::FloatGrid::Ptr grid;
  if (const auto* s = std::get_if<SphereShape>(&shape)) {
    grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
        float(s->radius_m / kGridLengthUnit_m), openvdb::Vec3f(0.0f),
        float(voxelSize / kGridLengthUnit_m), float(w));
  } else if (const auto* q = std::get_if<SuperquadricShape>(&shape)) {
    grid = superquadricLevelSet(*q, voxelSize, w);
  } else {
    // Boxes: offset grid against the kink bias of grid-aligned edges (BandSampling.h). Cylinders
    // do not need it (their rims are circles; measured: centred is as accurate and converges at
    // order 2.3-2.9, offset only at 1.2 in the moments).
    const bool box = std::holds_alternative<RoundedBoxShape>(shape);
    grid = sampleBand([&](const Vec3& p) { return shapeSignedDistance(shape, p); },
                      symmetricBox(boundingHalfExtents(shape)), voxelSize, w, true,
                      box ? detail::kEdgeBodyOffsetVoxels : Vec3::Zero());
  }
  grid->setName(shapeName(shape));
  return levelSetFromVdb(grid);
}

}  // namespace hfdib

// Surface points with area weights and normals at a contact spacing ("virtual mesh").
#include "geometry/SurfaceSampling.h"

#include <fmt/format.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <vector>

#include "engine/Errors.h"
#include "geometry/VdbAccess.h"

namespace hfdib {
namespace {

/// p <- p - phi(p) grad(phi)(p), twice: onto the zero set up to the sampler's accuracy.
Vec3 projectToSurface(const LevelSetSampler& sampler, Vec3 p) {
  for (int iter = 0; iter < 2; ++iter) {
    const Vec3 g = sampler.gradient(p);
    const double norm2 = g.squaredNorm();
    if (norm2 <= 0) break;
    p -= sampler.distance(p) * g / norm2;
  }
  return p;
}

/// One projected sub-triangle, reduced to what the binning needs.
struct Piece {
  Vec3 centroid;
  double area;
};

}  // namespace

std::vector<SurfacePoint> sampleSurface(const LevelSet& levelSet, double spacing_m) {
  if (!(spacing_m > 0) || !std::isfinite(spacing_m))
    throw InputError(fmt::format(
        "surface sampling: spacing must be a positive length in m (got {})", spacing_m));
  const Aabb box = levelSet.bounds();
  const Vec3 extent = box.max - box.min;
  const double roughArea =
      2 * (extent.x() * extent.y() + extent.y() * extent.z() + extent.z() * extent.x());
  if (roughArea / (spacing_m * spacing_m) > 5e7)
    throw InputError(
        fmt::format("surface sampling: spacing {} m would give more than 5e7 points", spacing_m));
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*vdbGrid(levelSet), points, triangles, quads, 0.0, 0.0);
  std::vector<std::array<Vec3, 3>> faces;
  auto toVec = [&](openvdb::Index32 i) {
    return Vec3(Vec3(points[i].x(), points[i].y(), points[i].z()) * kGridLengthUnit_m);
  };
  for (const auto& t : triangles) faces.push_back({toVec(t[0]), toVec(t[1]), toVec(t[2])});
  for (const auto& q : quads) {
    faces.push_back({toVec(q[0]), toVec(q[1]), toVec(q[2])});
    faces.push_back({toVec(q[0]), toVec(q[2]), toVec(q[3])});
  }
  // Split and project every face in parallel; keep the pieces per face (deterministic order).
  std::vector<std::vector<Piece>> pieces(faces.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, faces.size(), 64), [&](const auto& range) {
    LevelSetSampler sampler(levelSet);
    for (std::size_t f = range.begin(); f != range.end(); ++f) {
      const auto& [v0, v1, v2] = faces[f];
      const double longest = std::max({(v1 - v0).norm(), (v2 - v1).norm(), (v0 - v2).norm()});
      const int split = std::max(1, int(std::ceil(longest / (0.5 * spacing_m))));
      std::vector<Vec3> grid((split + 1) * (split + 1));
      auto at = [&](int i, int j) -> Vec3& { return grid[i * (split + 1) + j]; };
      for (int i = 0; i <= split; ++i)
        for (int j = 0; i + j <= split; ++j)
          at(i, j) = projectToSurface(
              sampler, v0 + (v1 - v0) * (double(i) / split) + (v2 - v0) * (double(j) / split));
      auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        pieces[f].push_back({(a + b + c) / 3.0, 0.5 * (b - a).cross(c - a).norm()});
      };
      for (int i = 0; i < split; ++i)
        for (int j = 0; i + j < split; ++j) {
          add(at(i, j), at(i + 1, j), at(i, j + 1));
          if (i + j + 1 < split) add(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
        }
    }
  });
  // Bin by cube of edge spacing_m.
  struct Bin {
    double area = 0;
    Vec3 weighted = Vec3::Zero();
  };
  std::map<std::tuple<long, long, long>, Bin> bins;
  for (const auto& facePieces : pieces)
    for (const Piece& piece : facePieces) {
      const Vec3 cell = (piece.centroid / spacing_m).array().floor();
      Bin& bin = bins[{long(cell.x()), long(cell.y()), long(cell.z())}];
      bin.area += piece.area;
      bin.weighted += piece.area * piece.centroid;
    }
  std::vector<SurfacePoint> result;
  result.reserve(bins.size());
  LevelSetSampler sampler(levelSet);
  for (const auto& [key, bin] : bins) {
    if (bin.area <= 0) continue;
    SurfacePoint point;
    point.position_m = projectToSurface(sampler, bin.weighted / bin.area);
    point.normal = sampler.gradient(point.position_m).normalized();
    point.area_m2 = bin.area;
    result.push_back(point);
  }
  return result;
}

}  // namespace hfdib

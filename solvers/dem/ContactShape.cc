#include "solvers/dem/ContactShape.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "engine/Errors.h"
#include "geometry/MassProperties.h"

namespace hfdib::dem {
namespace {

/// The moments about the level set's own x, y, z axes, which the rigid-body update takes as the
/// principal axes. Not the sorted principal moments: an analytic shape keeps its natural frame
/// (a spherocylinder's axis is z, its smallest moment), so sorting would give a rod the axial
/// moment about a transverse axis (16 x too small at aspect ratio 5). A level set whose inertia
/// is not diagonal, or whose centroid is off the origin, is not in its body frame: refused.
Vec3 bodyFrameMoments(const std::string& name, const MassProperties& mass) {
  const Mat3& j = mass.inertia_m5;
  const double scale = j.trace();
  // Grid noise of the integration is ~1e-6 of the trace for the analytic shapes (symmetric about
  // the origin) and ~1e-4 for resampled meshes and VDB grids; a frame rotated by 1 degree gives
  // ~1e-2 for a rod.
  const double offDiagonal = std::max({std::abs(j(0, 1)), std::abs(j(0, 2)), std::abs(j(1, 2))});
  const double size = std::cbrt(mass.volume_m3);
  if (!(offDiagonal <= 1e-3 * scale) || !(mass.centroid_m.norm() <= 1e-3 * size))
    throw InputError(fmt::format(
        "shape '{}': the level set is not in its body frame (centroid ({:.3g}, {:.3g}, {:.3g}) m, "
        "largest off-diagonal inertia {:.3g} of the trace; allowed: 1e-3 of the size and of the "
        "trace). Move it to the centroid and principal axes first (geometry's toBodyFrame).",
        name, mass.centroid_m.x(), mass.centroid_m.y(), mass.centroid_m.z(),
        offDiagonal / scale));
  return j.diagonal();
}

}  // namespace

ContactShape makeContactShape(const std::string& name, const LevelSet& levelSet, double spacing) {
  if (levelSet.empty()) throw InputError("shape '" + name + "': empty level set");
  if (!(spacing > 0))
    throw InputError("shape '" + name + "': contact spacing must be > 0 (got " +
                     std::to_string(spacing) + ")");
  ContactShape shape;
  shape.name = name;
  shape.levelSet = levelSet;
  shape.spacing = spacing;
  if (DenseDistance d = DenseDistance::build(levelSet); d.valid())
    shape.dense = std::make_shared<const DenseDistance>(std::move(d));
  const MassProperties mass = computeMassProperties(levelSet);
  shape.volume = mass.volume_m3;
  shape.principalMoments = bodyFrameMoments(name, mass);

  // Clusters: cubes of 4 spacings (about 16 points of surface each), in a fixed (sorted) order.
  const std::vector<SurfacePoint> raw = sampleSurface(levelSet, spacing);
  const double cube = 4 * spacing;
  std::map<std::tuple<int, int, int>, std::vector<int>> bins;
  for (int i = 0; i < static_cast<int>(raw.size()); ++i) {
    const Vec3& p = raw[i].position_m;
    bins[{static_cast<int>(std::floor(p.x() / cube)), static_cast<int>(std::floor(p.y() / cube)),
          static_cast<int>(std::floor(p.z() / cube))}]
        .push_back(i);
  }
  shape.points.reserve(raw.size());
  for (const auto& [key, members] : bins) {
    PointCluster c;
    c.begin = static_cast<int>(shape.points.size());
    for (int i : members) {
      shape.points.push_back(raw[i]);
      c.centre += raw[i].position_m;
    }
    c.end = static_cast<int>(shape.points.size());
    c.centre /= static_cast<double>(members.size());
    for (int i : members) {
      c.radius = std::max(c.radius, (raw[i].position_m - c.centre).norm());
      shape.boundingRadius = std::max(shape.boundingRadius, raw[i].position_m.norm());
    }
    shape.clusters.push_back(c);
  }
  if (shape.points.empty()) throw InputError("shape '" + name + "': no surface points");
  return shape;
}

}  // namespace hfdib::dem

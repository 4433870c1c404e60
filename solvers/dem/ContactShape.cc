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
/// is not diagonal, or whose centroid is off the origin, is not in its body frame: refused (case
/// files never get here: DemCase re-frames a mesh whose resolved level set drifted).
Vec3 bodyFrameMoments(const std::string& name, const MassProperties& mass) {
  const BodyFrameError e = bodyFrameError(mass);
  if (!e.acceptable())
    throw InputError(fmt::format(
        "shape '{}': the level set is not in its body frame (centroid ({:.3g}, {:.3g}, {:.3g}) m "
        "= {:.3g} of the size, largest off-diagonal inertia {:.3g} of the trace; allowed: {}). "
        "Resample it with geometry's toBodyFrame first.",
        name, mass.centroid_m.x(), mass.centroid_m.y(), mass.centroid_m.z(), e.centroid,
        e.offDiagonal, kBodyFrameTolerance));
  return mass.inertia_m5.diagonal();
}

}  // namespace

ContactShape makeContactShape(const std::string& name, const LevelSet& levelSet, double spacing,
                              bool staticBody) {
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
  shape.principalMoments = staticBody ? Vec3(mass.inertia_m5.diagonal()) : bodyFrameMoments(name, mass);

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

// The faces several bodies cover, and the forcing's fade near other solid surfaces: box walls
// and other bodies (docs/METHOD.md, "Fade near other surfaces").
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>

#include "engine/Errors.h"
#include "solvers/coupling/BodyDistance.h"
#include "solvers/coupling/ImmersedBoundary.h"

namespace hfdib::coupling {
namespace {

constexpr float kFarDistance = std::numeric_limits<float>::infinity();

}  // namespace

void ImmersedBoundary::setGapFade(double freeCells, double fullCells) {
  if (!gapFadeValid(freeCells, fullCells))
    throw InputError(fmt::format("gap fade: need 0 <= free ({}) < full ({}) cells, or both 0 (off)",
                                 freeCells, fullCells));
  gapFree_ = freeCells * mac_.voxelSize();
  gapFull_ = fullCells * mac_.voxelSize();
  wallPlanes_.clear();
  if (gapFull_ <= 0) return;  // off: no face is faded, none looks for a wall
  const BlockTopology& topo = mac_.topology();
  for (int b = 0; b < 3; ++b) {
    if (topo.periodic()[b]) continue;
    for (int side = 0; side < 2; ++side) {
      const BoundaryType t = mac_.boundaryFace(2 * b + side).type;
      if (t == BoundaryType::Wall || t == BoundaryType::Inlet)
        wallPlanes_.push_back({b, side ? topo.cells()[b] * topo.voxelSize() : 0.0});
    }
  }
}

double ImmersedBoundary::boxWallDistance(const Vec3& x) const {
  double d = 1e300;
  for (const WallPlane& w : wallPlanes_) d = std::min(d, std::abs(x[w.axis] - w.position));
  return d;
}

double ImmersedBoundary::gapFactor(double d) const {
  // Why: in a gap thinner than about a cell the faces between the two surfaces are forced
  // towards both no-slip velocities, and the probes of the targets read the gap's own forced
  // faces (or none, beyond a wall), so the squeeze flow out of the gap is blocked: a sphere
  // settling onto a plane stopped at 0.33 cells (docs/VALIDATION.md). Fading the forcing there
  // leaves those faces to the fluid; the sub-grid lubrication force carries the squeeze below
  // the fade (coupling.lubrication_cutoff = the full-weight distance).
  if (gapFull_ <= 0) return 1.0;
  if (d <= gapFree_) return 0.0;
  return d >= gapFull_ ? 1.0 : (d - gapFree_) / (gapFull_ - gapFree_);
}

double ImmersedBoundary::pairGapFactor(double phiOwn, double phiOther) const {
  // Between two bodies the gap across a face is phiOwn + phiOther, and each body's share of it,
  // half, is its distance from the mid-plane, the plane the squeeze flow leaves by (for equal
  // spheres, exactly a free surface by symmetry). That half gap takes the place of the distance
  // to a box wall. The face's distance from the other surface alone (session 11) hardly faded
  // anything: when the mid-plane lies on a face plane, the faces carrying the outflow sit half
  // a cell from it, inside the bodies, and two spheres 0.4 cells apart met 3.7x the exact
  // resistance (docs/VALIDATION.md, two spheres squeezed together). The body's interior beyond
  // a cell's reach keeps its full weight.
  const double reach = cellReach(mac_.voxelSize());
  return phiOwn <= -reach ? 1.0 : gapFactor(0.5 * (phiOwn + phiOther));
}

namespace {

/// Radius about the body centre of a sphere holding the body's surface: exact for a sphere,
/// else the corner of the level set's box less its band.
double surfaceRadius(const ImmersedBody& body) {
  if (body.sphereRadius > 0) return body.sphereRadius;
  const Aabb box = body.levelSet.bounds();
  const double band = body.levelSet.halfWidth();
  Vec3 corner;
  for (int a = 0; a < 3; ++a)
    corner[a] = std::max(std::abs(box.min[a] + band), std::abs(box.max[a] - band));
  return corner.norm();
}

}  // namespace

std::vector<std::array<std::vector<float>, 3>> ImmersedBoundary::otherSurfaceDistances(
    const std::vector<ImmersedBody>& bodies) const {
  const BlockTopology& topo = mac_.topology();
  const double h = topo.voxelSize(), reach = cellReach(h);
  const double band = reach + gapFull_;
  const size_t n = bodies.size();
  std::vector<double> radius(n);
  for (size_t b = 0; b < n; ++b) radius[b] = surfaceRadius(bodies[b]);
  std::vector<std::array<std::vector<float>, 3>> out(n);
  // Each body's faces in parallel, its neighbours one by one (no two tasks write one list).
  // The O(N^2) test of the centres is ~1e5 distances for 300 bodies, below the covers' cost.
  tbb::parallel_for(size_t(0), n, [&](size_t self) {
    const ImmersedBody& me = bodies[self];
    // The faces that may fade: within a cell's reach inside this body, or outside it.
    std::array<std::vector<std::pair<size_t, Vec3>>, 3> candidates;
    double reachOut = 0;  // how far from this body's centre a covered face lies, at most
    for (int a = 0; a < 3; ++a) {
      const std::vector<CoveredFace>& faces = covers_[self].faces[a];
      out[self][a].assign(faces.size(), kFarDistance);
      for (size_t i = 0; i < faces.size(); ++i)
        if (faces[i].phi > -reach) {
          const Vec3 r(faces[i].r[0], faces[i].r[1], faces[i].r[2]);
          candidates[a].emplace_back(i, me.pose.position_m + r);
          reachOut = std::max(reachOut, r.norm());
        }
    }
    for (size_t other = 0; other < n; ++other) {
      if (other == self) continue;
      const ImmersedBody& it = bodies[other];
      // The other body's image nearest this one along the periodic axes.
      Vec3 centre = it.pose.position_m;
      for (int b = 0; b < 3; ++b)
        if (topo.periodic()[b]) {
          const double length = topo.cells()[b] * h;
          centre[b] -= length * std::round((centre[b] - me.pose.position_m[b]) / length);
        }
      const double within = radius[other] + band;  // a face farther from its centre is far
      if ((centre - me.pose.position_m).norm() > reachOut + within) continue;
      RigidPose pose = it.pose;
      pose.position_m = centre;
      std::unique_ptr<LevelSetSampler> sampler;
      if (!it.dense && !(it.sphereRadius > 0)) sampler = std::make_unique<LevelSetSampler>(it.levelSet);
      const BodyDistance field{sampler.get(), it.dense, it.sphereRadius};
      // Beyond its narrow band a level set reads its band's half-width, not the distance.
      const double known = it.sphereRadius > 0 ? band : std::min(band, it.levelSet.halfWidth());
      for (int a = 0; a < 3; ++a)
        for (const auto& [i, x] : candidates[a]) {
          if ((x - centre).squaredNorm() > within * within) continue;
          const double d = field.distance(pose.toBody(x));
          if (d < known) out[self][a][i] = std::min(out[self][a][i], static_cast<float>(d));
        }
    }
  });
  return out;
}

void ImmersedBoundary::assignSharedFaces(const std::vector<ImmersedBody>& bodies) {
  // A face covered by several bodies belongs to the one whose surface it is deepest inside
  // (smallest phi; the lower index on a tie): forcing it towards two targets made two nearly
  // touching free spheres (gap 0.6 h) unstable (docs/VALIDATION.md, rheometer). With the fade
  // on, each body's faces near another body's surface fade by the gap between them
  // (pairGapFactor; otherSurfaceDistances), whether or not that body covers them too.
  const bool fade = gapFull_ > 0;
  const auto other = fade ? otherSurfaceDistances(bodies)
                          : std::vector<std::array<std::vector<float>, 3>>();
  for (int a = 0; a < 3; ++a) {
    const size_t n = mac_.kind(a).size();
    if (ownerPhi_[a].size() != n) {
      ownerPhi_[a].assign(n, kFarDistance);
      owner_[a].assign(n, -1);
    }
    bool shared = false;
    for (size_t b = 0; b < covers_.size(); ++b)
      for (const CoveredFace& f : covers_[b].faces[a]) {
        shared = shared || owner_[a][f.face] >= 0;
        if (f.phi < ownerPhi_[a][f.face]) {
          ownerPhi_[a][f.face] = f.phi;
          owner_[a][f.face] = static_cast<int>(b);
        }
      }
    tbb::parallel_for(size_t(0), covers_.size(), [&](size_t b) {
      auto& faces = covers_[b].faces[a];
      if (fade)
        for (size_t i = 0; i < faces.size(); ++i)
          if (other[b][a][i] < kFarDistance)
            faces[i].weight = static_cast<float>(faces[i].weight * pairGapFactor(faces[i].phi, other[b][a][i]));
      if (shared)  // the owner keeps the face
        faces.erase(std::remove_if(faces.begin(), faces.end(),
                                   [&](const CoveredFace& f) {
                                     return owner_[a][f.face] != static_cast<int>(b);
                                   }),
                    faces.end());
    });
    for (const BodyCover& c : covers_)  // reset only what was touched (no O(grid) clear)
      for (const CoveredFace& f : c.faces[a]) {
        ownerPhi_[a][f.face] = kFarDistance;
        owner_[a][f.face] = -1;
      }
  }
}

}  // namespace hfdib::coupling

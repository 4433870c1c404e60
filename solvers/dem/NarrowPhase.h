#pragma once
// Level-set narrow phase: the contact regions between a body and another body or a wall.
//
// 1. Surface points of body A are tested in the other's signed distance, cluster by cluster:
//    a cluster is skipped when its bounding sphere misses the other's bounding sphere, or when
//    the distance at its centre exceeds its radius plus the margin (a signed distance is
//    1-Lipschitz). Points closer than the margin are candidates.
// 2. Candidates are grouped into regions (points within 2.5 spacings are linked): two non-convex
//    bodies touching in several places give several regions, each with its own force.
// 3. In each region the deepest candidate is refined on A's surface (projected descent with a
//    parabolic line search; points are kept on A's zero level set by Newton projection): the
//    overlap of a region is then independent of the point count, which only decides detection
//    (the node-based force, which diverges with node refinement, is not used).
// 4. Body pairs are symmetrised: B's points in A's field give the matching region from the other
//    side; overlap = mean of the two depths, normal = normalize(grad phi_A(x_B) - grad phi_B(x_A)),
//    point = midpoint. Walls are one-sided (the body's points in the wall's field).
// The effective radius for Hertz is 1/R* = (kappa_A + kappa_B)/2 from the mean curvatures
// (Laplacian of the signed distance) at the two deepest points, clamped to flat; DemSystem can
// replace it by Johnson's equivalent radius from the region's overlap volume (ContactLens.h).
#include <vector>

#include "geometry/LevelSet.h"
#include "solvers/dem/ContactShape.h"

namespace hfdib::dem {

/// A signed distance in world coordinates: a level set placed by a pose, or a plane (the solid
/// is the half-space normal . (x - point) < 0).
class DistanceField {
 public:
  DistanceField(const LevelSetSampler& sampler, const RigidPose& pose, double voxelSize,
                const DenseDistance* dense = nullptr)
      : sampler_(&sampler), dense_(dense), pose_(pose), h_(voxelSize) {}
  DistanceField(const Vec3& normal, const Vec3& point) : normal_(normal.normalized()), point_(point) {}

  double distance(const Vec3& world) const;
  /// A cheaper, less accurate distance (trilinear; error ~h^2/(6R)) for screening points.
  double screeningDistance(const Vec3& world) const;
  /// Unit outward normal (normalised gradient).
  Vec3 normal(const Vec3& world) const;
  /// Normal from central differences of distance() over half a voxel: smoother than the
  /// stencil gradient (which jumps at voxel faces by ~1e-3 rad at 16 voxels); for the final
  /// contact normal of a region.
  Vec3 smoothNormal(const Vec3& world) const;
  /// distance() and normal() from one stencil (the gradient of the same reconstruction).
  double distanceAndNormal(const Vec3& world, Vec3* normal) const;
  double voxelSize() const { return h_; }
  /// Mean curvature sum kappa_1 + kappa_2 = Laplacian of the distance (2/R for a sphere).
  double curvature(const Vec3& world) const;

 private:
  const LevelSetSampler* sampler_ = nullptr;
  const DenseDistance* dense_ = nullptr;  // used instead of the sampler when given
  RigidPose pose_;
  double h_ = 0;
  Vec3 normal_ = Vec3::UnitZ(), point_ = Vec3::Zero();
};

struct ContactRegion {
  Vec3 point = Vec3::Zero();   ///< world, where the force acts
  Vec3 normal = Vec3::UnitZ(); ///< unit, from A to B (A: the body, B: the other body or wall)
  double overlap = 0;          ///< > 0 penetrating, < 0 separated (within the margin)
  double effectiveRadius = 0;  ///< R*, m
  int points = 0;              ///< candidate points of the region (both sides)
  double flatness = 0;         ///< 0 Hertzian, 1 flat (a bed of springs), blended between
  double radiusCap = 0;        ///< largest R* the region may take (flat beyond)
};

struct NarrowPhaseOptions {
  double margin = 0;       ///< candidate points: distance < margin (>= one point spacing)
  double refineBelow = 0;  ///< regions are reported when closer than this (the adhesion range)
  int maxRefineIterations = 12;
};

/// Placed body: shape, pose, and a sampler of the shape's level set (one per thread).
struct PlacedBody {
  const ContactShape* shape = nullptr;
  RigidPose pose;
  const LevelSetSampler* sampler = nullptr;
  DistanceField field() const {
    return DistanceField(*sampler, pose, shape->levelSet.voxelSize(), shape->dense.get());
  }
};

/// Closed forms for exact spheres (DemOptions::closedFormSpheres): the region of two spheres
/// lies on their line of centres, overlap = r_a + r_b - |x_b - x_a|, the point midway through
/// the overlap, R* = r_a r_b / (r_a + r_b); a sphere on a plane has R* = r. Reported, like the
/// level-set regions, when the gap is below options.refineBelow. They replace the surface-point
/// search (72 % of a lubricated phi = 0.3 rheometer run) by a few flops per pair.
std::vector<ContactRegion> contactSphereSphere(const Vec3& centreA, double radiusA,
                                               const Vec3& centreB, double radiusB,
                                               const NarrowPhaseOptions& options);
/// A sphere and the plane through `point` with unit `normal` into the domain.
std::vector<ContactRegion> contactSpherePlane(const Vec3& centre, double radius,
                                              const Vec3& normal, const Vec3& point,
                                              const NarrowPhaseOptions& options);

/// Regions between body a and wall w (one-sided). wallCurvatureFlat: planes.
std::vector<ContactRegion> contactBodyWall(const PlacedBody& a, const DistanceField& wall,
                                           const NarrowPhaseOptions& options);
/// Regions between bodies a and b (symmetrised).
std::vector<ContactRegion> contactBodyBody(const PlacedBody& a, const PlacedBody& b,
                                           const NarrowPhaseOptions& options);

/// How far A must move along `direction` (a unit vector) to stop overlapping B: the smallest
/// shift after which contactBodyBody finds no penetrating region, by doubling from `start` and
/// bisecting to 1e-3 of the result. The level sets' distance stops at their band, so a deep
/// overlap reads about the band; this measures it. For reports (the initial-overlap check), not
/// for forces.
double clearanceAlong(const PlacedBody& a, const PlacedBody& b, const Vec3& direction,
                      double start, const NarrowPhaseOptions& options);


}  // namespace hfdib::dem

#pragma once
// The colloidal interaction of two bodies (laws: Colloid.h; method and errors: docs/COLLOIDS.md).
//
// Spheres: the closed forms of Colloid.h from the centre distance (exact radii, not the level
// set), a central force.
//
// Any other pair of level-set bodies: surface-element integration (SEI, Bhattacharjee &
// Elimelech 1997, J. Colloid Interface Sci. 193:273) of the plate-plate law: every element dA of
// body S's surface facing body O is a small plate at the gap h = phi_O(x) (O's signed distance)
// from O's local tangent plane; it carries the force
//     dF_S = P(h) cos(theta) dA grad phi_O(x),  cos(theta) = -n_S . grad phi_O
// (P: plate pressure, repulsive > 0) and the energy W(h) cos(theta) dA; O gets -dF_S at the
// nearest point x - h grad phi_O (collinear: angular momentum is conserved). For two spheres at
// small gaps this is Derjaguin's approximation. The pair is symmetrised (S = A and S = B,
// averaged), as the narrow phase does.
// Where: the surface points of S (ContactShape) closer than cutoff + one spacing to O are grouped
// into regions (linked within 2.5 spacings); each region is parametrised as a height field over
// the tangent plane at its point nearest to O (found by alternating projections), and integrated
// there by global adaptive cubature: square cells (root cells of `rootCell` contact spacings), each
// estimated by (2 M + T)/3 from its centre (M) and corners (T), the cell with the largest |M - T|
// split into four until the summed error is below `relativeTolerance` of the summed |force| or
// `maxCells` is reached. Samples are found on S's zero level set by Newton steps along the plane
// normal; samples whose surface normal turns away by more than ~78 degrees, that face away from O
// or lie beyond the cut-off carry nothing.
// Accuracy: limited by the level sets (their distance error ~ voxel^3 / R^2 on curved surfaces,
// exact on flat faces) and the cubature tolerance; docs/COLLOIDS.md gives the error against the
// sphere closed forms and against an exact-geometry reference.
#include "solvers/dem/Colloid.h"
#include "solvers/dem/NarrowPhase.h"

namespace hfdib::dem {

struct ColloidPairForce {
  Vec3 forceOnB = Vec3::Zero();   ///< N (on A: the opposite)
  Vec3 torqueOnA = Vec3::Zero();  ///< about A's centre, N m
  Vec3 torqueOnB = Vec3::Zero();  ///< about B's centre, N m
  double energy = 0;              ///< J
  double minimumGap = 1e300;      ///< smallest gap seen, m (spheres: exact)
  int samples = 0;                ///< surface samples evaluated (0: closed form)
  bool interacting = false;       ///< some part of the pair is within the cut-off
};

/// Spheres of radii ra, rb at centres xa, xb: the closed forms, zero beyond law.cutoff.
ColloidPairForce colloidSpheres(const ColloidLaw& law, const Vec3& xa, double ra, const Vec3& xb,
                                double rb);

/// A sphere (centre x, radius a) and a level-set body `surface`: the sphere-surface form of
/// Colloid.h with the gap phi(x) - a, the normal and the mean curvature of `surface` at the
/// nearest point x - phi n; a central force on the sphere, the opposite at that point on the
/// surface body. sphereIsB: the sphere is the pair's body B (forceOnB is then the sphere's).
/// Nothing where x lies beyond the surface's narrow band (it must exceed a + the cut-off).
ColloidPairForce colloidSphereSurface(const ColloidLaw& law, const Vec3& x, double a,
                                      const PlacedBody& surface, bool sphereIsB);

struct SurfaceIntegrationOptions {
  double relativeTolerance = 1e-3;  ///< of the summed |element forces| per region and side
  int maxCells = 12000;             ///< cells per region and side
  double rootCell = 2;              ///< root cells, in contact spacings
  int maxDepth = 14;                ///< halvings of a root cell
};

/// Two level-set bodies: symmetrised surface-element integration of the plate law.
ColloidPairForce colloidSurfaceIntegration(const ColloidLaw& law, const PlacedBody& a,
                                           const PlacedBody& b,
                                           const SurfaceIntegrationOptions& options = {});

}  // namespace hfdib::dem

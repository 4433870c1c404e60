#pragma once
// Colloidal forces inside the DEM (DemSystem::enableColloids; docs/COLLOIDS.md): per material a
// Hamaker constant and a zeta potential, per material pair an optional Hamaker override (else the
// combining rule A_12 = sqrt(A_11 A_22), Israelachvili ch. 13), one electrolyte for the scene.
// A scene that never calls enableColloids holds no ColloidModel and pays nothing.
//
// Each step a broad phase with the cut-off (a few Debye lengths) as margin finds the body pairs
// within it (the contact broad phase keeps its own margin, so these pairs cost no narrow phase);
// they are evaluated in parallel (spheres: closed forms; other shapes: surface-element
// integration, ColloidPairs.h) and summed serially in pair order (bitwise the same on any number
// of threads). A sphere facing a static body (fixed or prescribed: a filter wall) takes the
// sphere-surface form of Colloid.h from that body's level set (gap, normal and mean curvature at
// the nearest point), so a curved CT surface needs no surface integration. DEM walls (planes,
// level-set walls) have no colloidal forces: a wall that should attract is a fixed body.
//
// Time step: the laws are regularised by a minimum gap (Colloid.h), so the stiffest the pair
// force gets is |dF/dh| at h_min; the DEM step is also limited to (pi sqrt(m*/k)) /
// stepsPerContact (a half period of the pair oscillation in the well, like a contact duration).
// For alumina (E = 300 GPa) this is longer than the Hertz step already used, so the colloids do
// not shorten it; a fluid step is sub-stepped by DemSystem::advance as before.
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "solvers/dem/ColloidPairs.h"
#include "solvers/dem/ContactShape.h"

namespace hfdib::dem {

struct ColloidStatistics {
  std::size_t pairs = 0;         ///< body pairs within the cut-off in the last evaluation
  std::size_t bonded = 0;        ///< of them, pairs closer than 2 h_min (in the primary minimum)
  std::size_t samples = 0;       ///< surface samples of the surface integration
  double energy = 0;             ///< colloidal energy of the pairs within the cut-off, J
};

/// One pair to evaluate: body a, body b at its image b + shift.
struct ColloidBodyPair {
  int a = 0, b = 0;
  int shapeA = 0, shapeB = 0, materialA = 0, materialB = 0;
  RigidPose poseA, poseB;
  /// A static body (fixed or prescribed: a wall, e.g. from a CT scan) facing a sphere takes the
  /// sphere-surface form (sphereSurfaceForce) from its level set instead of the surface
  /// integration.
  bool staticA = false, staticB = false;
};

class ColloidModel {
 public:
  explicit ColloidModel(const ColloidOptions& options);
  ~ColloidModel();

  /// Hamaker constant A_ii (J, >= 0) and zeta potential (V) of material `material`.
  void setMaterial(int material, double hamaker_J, double zeta_V);
  /// Replaces the combined Hamaker constant of a material pair, J.
  void setPairHamaker(int materialA, int materialB, double hamaker_J);
  const ColloidOptions& options() const { return options_; }
  SurfaceIntegrationOptions& integration() { return integration_; }

  /// Builds the pair laws for `materials` materials and checks that the cut-off fits inside
  /// every shape's narrow band. Throws InputError naming the shape and the limit.
  void prepare(int materials, const std::vector<ContactShape>& shapes);
  const ColloidLaw& law(int materialA, int materialB) const;
  /// Largest cut-off over the pairs, m (0 before prepare).
  double cutoff() const { return cutoff_; }
  /// Half period of the stiffest pair oscillation, pi sqrt(m*/k) with k = |dF/dh| at h_min for
  /// spheres of the shapes' radii (bounding radii for other shapes: flat faces facing each other
  /// are stiffer), s; 1e300 for pairs without colloidal forces.
  double oscillationTime(int materialA, int materialB, const ContactShape& a,
                         const ContactShape& b, double effectiveMass) const;

  /// Forces of the given pairs, in parallel; results in pair order.
  std::vector<ColloidPairForce> evaluate(const std::vector<ColloidBodyPair>& pairs,
                                         const std::vector<ContactShape>& shapes) const;

 private:
  struct Samplers;
  ColloidOptions options_;
  SurfaceIntegrationOptions integration_;
  std::map<int, std::pair<double, double>> materials_;  // hamaker, zeta
  std::map<std::pair<int, int>, double> pairHamaker_;
  std::vector<ColloidLaw> laws_;
  int materialCount_ = 0;
  double cutoff_ = 0;
  std::unique_ptr<Samplers> samplers_;
};

}  // namespace hfdib::dem

#pragma once
// The DEM: rigid bodies of any shape (level sets with surface points), walls (planes and static
// level sets), material pairs and contact laws, and the time step.
//
// One step (velocity Verlet, kick-drift-kick, DLM rotation; see RigidBody.h):
//   1. half kick with the forces of the previous evaluation;
//   2. drift (positions wrapped into a periodic box);
//   3. forces at the new positions: broad phase (BroadPhase.h), narrow phase per pair and per
//      body-wall (NarrowPhase.h) in parallel, laws (ContactLaw.h) with velocities predicted to the
//      end of the step (v_half + dt/2 a_old: second-order damping and friction);
//   4. half kick.
// Forces are summed serially in pair order after the parallel narrow phase, so results are
// bitwise identical on any number of threads.
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "engine/Checkpoint.h"
#include "solvers/dem/BroadPhase.h"
#include "solvers/dem/ColloidModel.h"
#include "solvers/dem/ContactLaw.h"
#include "solvers/dem/ContactShape.h"
#include "solvers/dem/Lubrication.h"
#include "solvers/dem/RigidBody.h"

namespace hfdib::dem {

struct Motion;
struct WorkItem;
struct ItemRegions;
struct RegionResult;
struct NarrowPhaseOptions;

struct Wall {
  enum class Kind { Plane, LevelSet } kind = Kind::Plane;
  Vec3 normal = Vec3::UnitZ();  ///< plane: into the domain
  Vec3 point = Vec3::Zero();
  LevelSet levelSet;            ///< static level-set wall (solid: negative)
  RigidPose pose;
  int material = 0;
  /// plane: the velocity it slides at in its own plane (it stays in place): contacts and
  /// friction see the surface moving (a rheometer's plates). Set by the coupling from the box
  /// face the plane lies on.
  Vec3 velocity = Vec3::Zero();
};

struct DemOptions {
  NormalLaw law = NormalLaw::HertzMindlin;
  Vec3 gravity = Vec3::Zero();
  PeriodicBox box;
  int stepsPerContact = 50;         ///< DEM step = contact duration / this
  double referenceSpeed = 1.0;      ///< impact speed for the Hertz contact duration, m/s
  /// Skin of the incremental broad phase (PairCache), as a fraction of the smallest bounding
  /// radius; 0 rebuilds it every step. The contacts found do not depend on it.
  double broadPhaseSkin = 0.2;
  /// Lines across the overlap-volume (lens) integration of each Hertzian contact, which then
  /// takes Johnson's equivalent radius from the volume (ContactLens.h); 0: mean curvatures.
  int lensLines = 0;
  /// Exact spheres (ContactShape::sphereRadius > 0) meet each other and plane walls in closed
  /// form (contactSphereSphere / contactSpherePlane) instead of the level-set narrow phase, and
  /// the coupling's indicator takes their distance in closed form (ImmersedBody::sphereRadius).
  /// Off here (the library's tests validate the level-set path on spheres); case files turn it
  /// on by default (dem.exact_spheres).
  bool closedFormSpheres = false;
};

/// A near-contact: body a and body b (-1: wall `wall`; b's image at + shift), the unit normal
/// from a to b, the point midway through the gap, and the squeeze's damping c = dF/dv_n there
/// (Lubrication.h), N s/m: the force on b is -c n n^T (v_b - v_a) at the point, no torque.
/// c = 0 where only the tangential terms act (their cut-off beyond the squeeze's; GapResistance.h).
struct LubricationLink {
  int a = 0, b = -1, wall = -1;
  Vec3 shift = Vec3::Zero();  ///< b's periodic image at x_b + shift
  Vec3 normal = Vec3::UnitZ();
  Vec3 point = Vec3::Zero();
  double damping = 0;          ///< of the normal squeeze, dF/dv_n, N s/m
  double gap = 0;              ///< m (negative: in contact)
  double effectiveRadius = 0;  ///< R* of the region, m
};

struct StepStatistics {
  std::size_t candidatePairs = 0;
  std::size_t contacts = 0;        ///< regions with overlap > 0 (body-body and body-wall)
  std::size_t lubricated = 0;      ///< regions with a lubrication force (gap below the cut-off)
  double maxOverlapRatio = 0;      ///< max overlap / bounding radius of the smaller body
};

class DemSystem {
 public:
  explicit DemSystem(DemOptions options);
  ~DemSystem();

  int addShape(ContactShape shape);
  int addMaterial(const Material& material);
  /// Replaces the combined law of a material pair.
  void setPairLaw(int materialA, int materialB, const PairLaw& law);
  /// A body of `shape` and `material`; mass and inertia from the shape and the density.
  int addBody(int shape, int material, const Vec3& position, const Quat& orientation,
              BodyKind kind = BodyKind::Free);
  void addWall(const Wall& wall);
  /// Removes the bodies with remove[i] != 0 (remove: one entry per body) between steps, keeping
  /// the order of the others and their state: forces of the last evaluation, the contacts'
  /// springs between kept bodies. Returns, per old index, the new one (-1: removed). Bodies may
  /// also be added between steps (addBody); both are how an open scene (washcoating's inlet and
  /// outlet) changes its bodies.
  std::vector<int> removeBodies(const std::vector<char>& remove);
  const std::vector<Wall>& walls() const { return walls_; }
  /// Sliding velocity of plane wall w (its normal part is dropped).
  void setWallVelocity(size_t w, const Vec3& v) {
    walls_.at(w).velocity = v - v.dot(walls_[w].normal) * walls_[w].normal;
  }
  /// Switches colloidal forces on (ColloidModel.h, docs/COLLOIDS.md); set the materials' Hamaker
  /// constants and zeta potentials on the returned model. Without this call there are none.
  ColloidModel& enableColloids(const ColloidOptions& options);
  /// Sub-grid lubrication between near-contacting surfaces (Lubrication.h), set by the coupling
  /// (the fluid's viscosity, a cut-off of about one cell); off by default.
  void setLubrication(const LubricationOptions& options);
  const LubricationOptions& lubrication() const { return lubrication_; }
  /// The near-contacts across which lubrication `options` acts at the current poses (the
  /// contacts' broad and narrow phases): for a coupled solver that integrates the lubrication
  /// with the fluid (CoupledSystem) instead of in the DEM's sub-steps. Finalizes the system
  /// first if bodies, shapes or walls changed (as step() does).
  std::vector<LubricationLink> lubricationLinks(const LubricationOptions& options);
  const ColloidModel* colloids() const { return colloids_.get(); }
  const ColloidStatistics& colloidStatistics() const { return colloidStats_; }
  /// Rebuilds of the contact broad phase so far (its Verlet list; once per step with skin 0).
  long broadPhaseRebuilds() const;

  /// Prepares laws and caches; called by the first step (or explicitly after changes).
  void finalize();
  /// The state a run continues from bit for bit (bodies, time, the last forces, the contacts'
  /// springs; DemCheckpoint.cc) in group g of a checkpoint; restore: InputError on another
  /// body count.
  void save(CheckpointWriter& out, const std::string& g) const;
  void restore(const CheckpointReader& in, const std::string& g);
  /// One DEM step of dt.
  void step(double dt);
  /// Advances by dtOuter in sub-steps no longer than the stable DEM step; external forces and
  /// torques (per body, e.g. from the fluid) are held constant over the sub-steps. When no
  /// contact can occur within dtOuter (contactFree), it is one step: a settling suspension pays
  /// for the contact time scale only while bodies are close. Returns the number of sub-steps.
  int advance(double dtOuter, const std::vector<Vec3>* externalForce = nullptr,
              const std::vector<Vec3>* externalTorque = nullptr);

  /// DEM step: the shortest contact duration over every pair of body kinds present (shape and
  /// material, lightest mass of each) and every kind against every wall, / stepsPerContact.
  double stableTimeStep();
  double time() const { return time_; }
  const Vec3& gravity() const { return options_.gravity; }
  const DemOptions& options() const { return options_; }

  std::vector<RigidBody>& bodies() { return bodies_; }
  const std::vector<RigidBody>& bodies() const { return bodies_; }
  const std::vector<ContactShape>& shapes() const { return shapes_; }
  const StepStatistics& statistics() const { return stats_; }
  /// Contact (and colloidal) force and torque on each body from the last evaluation.
  const std::vector<Vec3>& contactForces() const { return force_; }
  const std::vector<Vec3>& contactTorques() const { return torque_; }
  /// First moment of the contact forces on each body from the last evaluation,
  /// sum (x_c - X) F_c^T (N m; colloidal forces not included): the contact part of the body's
  /// stresslet (its symmetric part), for the suspension stress of the rheometer.
  const std::vector<Mat3>& contactMoments() const { return contactMoment_; }
  /// Force of the contacts (and of the DEM's own lubrication) on each wall, averaged over the
  /// sub-steps of the last advance() (N; the rheometer's plates take it with the fluid's shear).
  const std::vector<Vec3>& meanWallForces() const { return meanWallForce_; }

  double kineticEnergy() const;
  /// -sum m g . x over free bodies.
  double potentialEnergy() const;
  /// Elastic energy stored in the contacts of the last evaluation (2/5 k delta^(5/2), 1/2 k delta^2).
  double elasticEnergy() const { return elastic_; }
  const PairLaw& pairLaw(int materialA, int materialB) const;

 private:
  struct Impl;
  void computeForces(double dt);
  std::vector<Motion> predictMotion(double dt) const;
  /// Body pairs (from `cache`, a Verlet list) and body-wall pairs within `margin`.
  std::vector<WorkItem> gatherWork(double margin, PairCache& cache) const;
  /// Candidate margin and refinement distance of the narrow phase (shape spacing, adhesion).
  NarrowPhaseOptions narrowPhaseOptions(double extraRange = 0) const;
  /// True when no two bodies and no body and plane wall can come within the contact margin over
  /// dt (bounded reach; no colloidal forces, no level-set walls): advance() then takes one step.
  bool contactFree(double dt) const;
  /// The narrow phase of one work item (closed form for exact spheres, else the level sets).
  ItemRegions itemRegions(const WorkItem& item, const NarrowPhaseOptions& options) const;
  std::vector<RegionResult> evaluateWork(const WorkItem& item, const std::vector<Motion>& motion,
                                         const NarrowPhaseOptions& options, double dt);
  void sumResults(const std::vector<WorkItem>& items,
                  const std::vector<std::vector<RegionResult>>& results);
  void wrapPeriodic();
  void addColloidForces();  // DemColloid.cc

  DemOptions options_;
  std::vector<ContactShape> shapes_;
  std::vector<Material> materials_;
  std::map<std::pair<int, int>, PairLaw> overrides_;
  std::vector<PairLaw> laws_;  // nMaterials^2
  std::vector<RigidBody> bodies_;
  std::vector<Wall> walls_;
  std::vector<Vec3> force_, torque_, extForce_, extTorque_;
  std::vector<Mat3> contactMoment_;
  std::vector<Vec3> wallForce_, meanWallForce_;  // on each wall: last sub-step, advance() mean
  StepStatistics stats_;
  double time_ = 0, elastic_ = 0;
  bool finalized_ = false;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<ColloidModel> colloids_;  // null: no colloidal forces, no cost
  ColloidStatistics colloidStats_;
  LubricationOptions lubrication_;
};

}  // namespace hfdib::dem

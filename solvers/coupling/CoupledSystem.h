#pragma once
// Resolved CFD-DEM: the fluid solver, the level-set DEM and the HFDIB coupling in one step.
//
// One coupled step of dt (docs/METHOD.md, "Immersed bodies"):
//   1. the indicator of every body is rebuilt at its current pose (ImmersedBoundary::project);
//   2. the fluid advances by dt; after its viscous predictor the direct forcing drives the
//      velocity inside the bodies to their rigid-body velocities and gives each body its
//      hydrodynamic force and torque (momentum exchange with the internal-fluid term);
//   3. the DEM advances by dt in sub-steps (contact time scale), the hydrodynamic load and the
//      buoyancy -rho_f V g held constant over them; the DEM adds the weight m g itself.
// Virtual mass (Schwarz, Kempe & Froehlich 2015, J. Comput. Phys. 281:591): the explicit load
// makes a body whose density is near or below the fluid's unstable (the internal-fluid term
// nearly cancels its inertia). With C = virtualMass, C rho_f V (a* - dU/dt) is added to the
// body's equation, a* = the acceleration the previous step's load gave (contacts left out), so
// that
//   (m + C rho_f V) dU/dt = F + m g + C rho_f V a*,
// and likewise for the rotation with the fluid inertia (rho_f / rho_p) I of the body's shape.
// The added terms cancel to O(dt) (a* = dU/dt at a steady or slowly changing motion); contacts
// act on the body's own mass.
// Measured (docs/VALIDATION.md): without it a neutrally buoyant sphere in shear blows up after
// about 600 steps at dt = tau / 4.
// Gravity is not a body force of the fluid: the fluid pressure is the dynamic pressure
// p - rho_f g . x, and the hydrostatic part reaches the bodies as the buoyancy term of step 3
// (so it is not counted twice). The fluid case must therefore have no body force along g.
#include <memory>
#include <vector>

#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/coupling/StaticWalls.h"
#include "solvers/coupling/VirtualMass.h"
#include "solvers/dem/DemSystem.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib::coupling {

/// Wall-clock seconds spent in the coupling's own parts, summed over steps.
struct CoupledTimings {
  double indicatorSeconds = 0;  ///< syncBodies + project
  double demSeconds = 0;        ///< DEM sub-steps
};

/// How a free body's velocity is advanced with the fluid.
enum class BodyUpdate {
  /// The forcing drives the fluid towards the body's start-of-step velocity; the DEM then
  /// advances the body with the load this gave (with the virtual mass, see above).
  Explicit,
  /// The forcing drives the fluid towards the velocity the body has at the end of the step,
  /// solved with the load it gives (ImmersedBoundary::implicitUpdate); no virtual mass. In the
  /// spirit of the rigidity constraint of Sharma & Patankar 2005 (J. Comput. Phys. 205:439):
  /// the fluid inside the body and the body move together, with no lag between them.
  Implicit,
};

/// DEM body i as the immersed boundary sees it: its shape's level set, pose and velocities.
ImmersedBody immersedBody(const dem::DemSystem& dem, size_t i);
/// The rotational relaxation time (rho_p / rho_f) r^2 / (15 nu) of DEM body i (r: its
/// volume-equivalent radius), s; 1e300 where the fluid has no viscosity. The explicit couplings'
/// step limits are in units of it.
double rotationalRelaxationTime(const dem::DemSystem& dem, size_t i, double fluidDensity,
                                double viscosity);
/// The largest body speed plus spin times bounding radius over the DEM's bodies, m/s.
double maxBodySpeed(const dem::DemSystem& dem);

class CoupledSystem {
 public:
  /// fluidDensity: kg/m^3 (the fluid solver's pressure is kinematic).
  /// virtualMass: the coefficient C above (0: the plain explicit coupling).
  CoupledSystem(FluidSolver& fluid, dem::DemSystem& dem, double fluidDensity,
                double virtualMass = kDefaultVirtualMass,
                BodyUpdate update = BodyUpdate::Explicit);
  static constexpr double kDefaultVirtualMass = 8.0;

  /// One coupled step; returns the number of DEM sub-steps. Fails loudly where the coupling is
  /// measured to be unstable: InputError for a free body with rho_p / rho_f below
  /// minDensityRatio(), SimulationError for dt above maxStepOverRelaxation() times a body's
  /// rotational relaxation time (rho_p / rho_f) r^2 / (15 nu).
  int step(double dt);
  /// Measured limits (docs/VALIDATION.md): explicit with the virtual mass, rho_p / rho_f >= 0.01
  /// and dt <= 1 tau; without it (C = 0), rho_p / rho_f >= 1 and dt <= 2 tau.
  /// Implicit update (BodyUpdate::Implicit): rho_p / rho_f >= 0.5 (0.35 blows up: the body
  /// takes the change of the fluid inside it times rho_f / rho_p) and dt <= 8 tau (within
  /// 0.1 %; 16 tau is 6.6 % off).
  double minDensityRatio() const {
    if (update_ == BodyUpdate::Implicit) return 0.5;
    return virtualMass_.coefficient() > 0 ? 0.01 : 1.0;
  }
  double maxStepOverRelaxation() const {
    if (update_ == BodyUpdate::Implicit) return 8.0;
    return virtualMass_.coefficient() > 0 ? 1.0 : 2.0;
  }

  /// The DEM's bodies changed between steps (DemSystem::removeBodies gave newOfOld; bodies added
  /// since are at the end): the coupling's per-body state follows them. Static bodies whose core
  /// is left out of the grid must keep their indices (they are never removed here).
  void renumberBodies(const std::vector<int>& newOfOld);
  /// Each body's hydrodynamic load: the forcing's, plus for a static body whose inside is left
  /// out of the fluid grid the pressure on the walls of that core (StaticWalls.h).
  const std::vector<HydroLoad>& hydroLoads() const { return loads_; }
  const ImmersedBoundary& immersedBoundary() const { return ib_; }
  /// The bodies as projected at the start of the last step: the loads' arms start from these
  /// centres.
  const std::vector<ImmersedBody>& immersedBodies() const { return bodies_; }
  /// Largest body speed times dt over the cell size, for the time-step rule (a body should move
  /// at most a fraction of a cell per fluid step).
  double bodyCourant(double dt) const;
  const CoupledTimings& timings() const { return timings_; }
  /// Sub-grid lubrication with the implicit update (BodyUpdate::Implicit only; the explicit
  /// update leaves it to the DEM's sub-steps, DemSystem::setLubrication): each step the DEM's
  /// near-contacts at the start-of-step poses become links whose squeeze forces at the
  /// end-of-step velocities are solved with the bodies' equations (ImmersedBoundary::Link) and
  /// are part of the hydrodynamic load handed to the DEM and of the stresslets. Held in the DEM's
  /// sub-steps, the fluid and the bodies agree on the velocity the lubrication gives; in the
  /// sub-steps (explicit, 0.5 m / c per sub-step) they did not, and at phi = 0.4 the bodies
  /// rattled at the step's frequency (a two-step oscillation, spins 100 x gamma/2).
  void setLubrication(const dem::LubricationOptions& options);
  const dem::LubricationOptions& lubrication() const { return lubrication_; }
  /// The forcing's fade near other surfaces (ImmersedBoundary::setGapFade).
  void setGapFade(double freeCells, double fullCells) { ib_.setGapFade(freeCells, fullCells); }
  /// Links of the last step.
  size_t lubricationLinkCount() const { return linkCount_; }
  /// The checks step(dt) makes before advancing (see step); callable up front, e.g. to reject a
  /// case before anything is written.
  void checkStability(double dt) const;
  /// Shortest rotational relaxation time (rho_p / rho_f) r^2 / (15 nu) over the free bodies, s
  /// (r: the volume-equivalent radius); 1e300 without free bodies or viscosity. step(dt) refuses
  /// dt > maxStepOverRelaxation() times this.
  double minRelaxationTime() const;
  /// What one step hands the next (the forcing's carried sources and inside momentum, the
  /// virtual mass's accelerations) in group g of a checkpoint (CouplingCheckpoint.cc); the fluid
  /// and the DEM are saved by their owners.
  void save(CheckpointWriter& out, const std::string& g) const;
  void restore(const CheckpointReader& in, const std::string& g);

 private:
  void syncBodies();
  /// The relaxation time of body i (1e300 where nu = 0).
  double relaxationTime(size_t i) const;

  FluidSolver& fluid_;
  dem::DemSystem& dem_;
  double density_;
  VirtualMass virtualMass_;  // the loads handed to the DEM (buoyancy, virtual-mass terms)
  BodyUpdate update_;
  ImmersedBoundary ib_;
  std::vector<ImmersedBody> bodies_;
  std::unique_ptr<StaticWalls> walls_;  // the cores of static bodies (none unless carved)
  std::vector<HydroLoad> loads_;
  CoupledTimings timings_;
  dem::LubricationOptions lubrication_;
  size_t linkCount_ = 0;
  /// The DEM's lubrication links at the current poses, for the immersed boundary.
  void linkBodies();
  /// Sets each plane DEM wall lying on a no-slip box face sliding at that face's velocity.
  void slideWallsWithTheBox();
};

}  // namespace hfdib::coupling

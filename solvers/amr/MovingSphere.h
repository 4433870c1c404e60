#pragma once
// A free rigid sphere on the composite (adaptive) grid: the HFDIB coupling of issue 5 carried
// over to CompositeFluid (issue 8).
//
// Each step (docs/ADAPTIVE.md, "Moving bodies"):
//  1. indicator: the leaves near the sphere get lambda, the plane-cut solid fraction of the leaf
//     with the curvature shift (sphereCellFraction), and the rigid-body target U + omega x r. Only
//     the finest cells in the sphere's bounding box are visited (cost of the body, not the grid).
//     A leaf the surface passes through must be of level 0; otherwise the body has left its
//     fine band and the step stops (SimulationError): the regrid buffer was too small.
//  2. the fluid steps with that direct forcing (CompositeFluid::setForcing);
//  3. the hydrodynamic load is the forcing's momentum exchange plus the rate of change of the
//     fluid momentum inside the body (Uhlmann 2005; Kempe & Froehlich 2012):
//       F = rho_f (-sum_c f_c + (I^n - I^(n-1)) / dt),  I = sum_c lambda_c V_c u_c,
//       T = rho_f (-sum_c r_c x f_c + (L^n - L^(n-1)) / dt),  L = sum_c lambda_c V_c r_c x u_c,
//     f_c = V_c (s_c + lambda_c (U_c - u*_c) / dt) the forcing per leaf with its carried source
//     s_c (CompositeFluid::setForcing), r_c the leaf's arm from the centre (its centre, or the
//     surface point for a probed leaf of the interpolated forcing); I and L are taken at the end of the
//     step, after the projection (the uniform solver takes them after the forcing, before its
//     projection), and L^(n-1) is moved to the new centre;
//  4. Newton-Euler, explicit: m dU/dt = F + (m - rho_f V) g (gravity is not a fluid body force:
//     the fluid pressure is the dynamic one and the hydrostatic part is the buoyancy), I_p
//     d omega/dt = T; the centre moves with the mean of the old and new velocity.
// The explicit internal-fluid term is stable for rho_p / rho_f > 1 (as for the uniform solver
// without virtual mass, docs/VALIDATION.md); lighter spheres are refused.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/AmrHierarchy.h"
#include "engine/Parameters.h"
#include "solvers/amr/CompositeFluid.h"

namespace hfdib {

/// How a sphere forces the leaves near its surface (docs/ADAPTIVE.md, "Moving bodies": measured
/// against Hasimoto's array drag, Lamb's torque and ten Cate's settling spheres).
enum class SphereForcingMode {
  /// Every leaf with lambda > 0 towards the rigid velocity at its centre, with weight lambda.
  /// With the carried source its fixed point slips on the partial leaves by dt (1 - lambda) F /
  /// lambda: the drag and the torque fall with dt (at 8 cells/D: array drag -10 / -16 % at
  /// nu dt / h^2 = 0.25 / 0.69, torque -17 % at 0.25). Default: the settling spheres were
  /// validated with it.
  Volume,
  /// Leaves with their centre inside: the rigid velocity. Level-0 leaves with their centre
  /// outside within half a diagonal (0 < phi < sqrt(3)/2 h): the probe target of ForcedLeaf (no
  /// slip at the surface itself, the uniform solver's ForcingMode::Interpolated on leaf
  /// centres), with the surface point as the torque arm. Every forced leaf has weight 1, so the
  /// carried source's fixed point meets the target exactly and does not depend on dt (array
  /// drag +3.8 / +3.3 %, torque -0.9 / -1.1 % from nu dt / h^2 = 0.25 to 2). The uniform solver's
  /// ramp of the weight outside (1 - phi / (sqrt(3)/2 h)) was measured here too and slips like
  /// the volume forcing (torque -7.6 / -13.9 %); it is not kept.
  Interpolated,
};

struct SphereForcing {
  std::vector<ForcedLeaf> forced;  ///< leaf, weight, target or probe
  std::vector<double> lambda;     ///< solid fraction per forced leaf (the inside momentum's weight)
  std::vector<Vec3d> arm;          ///< torque arm from the centre, m
};

/// The refinement criterion of a band of `band` metres on both sides of a sphere's surface
/// (surfaceBandCriterion with the distance | |x - centre| - radius |).
AmrHierarchy::Criterion sphereBandCriterion(const Vec3d& centre, double radius,
                                            double finestVoxel, double band);

/// The forcing of a sphere (centre, radius) moving with (velocity, spin) on the leaves of h.
/// Throws SimulationError when a leaf of level > 0 is cut by the surface.
SphereForcing sphereForcing(const AmrHierarchy& h, const Vec3d& centre, double radius,
                            const Vec3d& velocity, const Vec3d& spin,
                            SphereForcingMode mode = SphereForcingMode::Volume);

/// sum lambda V u and sum lambda V r x u (r from `centre`) over forced leaves of the hierarchy
/// `from`, with u taken on the new grid of `fluid` (after fluid.regridFrom): each old leaf's
/// volume mean of the new field (its own value where the leaf exists in both grids). For the
/// inside momentum of a body across a regrid, where the coarse leaves of its core may change.
void insideMomentumAcrossRegrid(const AmrHierarchy& from, const CompositeFluid& fluid,
                                const std::vector<ForcedLeaf>& forced,
                                const std::vector<double>& lambda, const Vec3d& centre, Vec3d& p,
                                Vec3d& l);

class MovingSphere {
 public:
  /// Densities in kg/m^3; gravity in m/s^2. InputError for rho_p / rho_f <= 1.
  MovingSphere(Vec3d centre, double radius, double particleDensity, double fluidDensity,
               Vec3d gravity);

  /// Step 1: the forcing on the fluid's current grid. Returns the number of forced leaves.
  size_t applyForcing(CompositeFluid& fluid);
  /// Steps 3 and 4, after fluid.step(dt) with the forcing of applyForcing.
  void advance(const CompositeFluid& fluid, double dt);
  /// After the fluid was regridded (fluid.regridFrom(old), which projects the transferred
  /// field): I and L of the last step's leaves and lambda taken again on the new grid, so that
  /// the next load differences two values of the same field over the same region rather than
  /// the projection's change (insideMomentumAcrossRegrid: a leaf of the body's core that the new
  /// grid refines or merges takes the new field's mean over it).
  void regridded(const CompositeFluid& old, const CompositeFluid& fluid);

  /// A prescribed motion: the velocity and spin stay as set; advance() still computes the load
  /// and moves the centre (e.g. a sphere spun at a given rate, to measure its torque).
  void prescribe(const Vec3d& velocity, const Vec3d& spin) {
    u_ = velocity;
    w_ = spin;
    prescribed_ = true;
  }

  void setForcingMode(SphereForcingMode mode) { mode_ = mode; }

  const Vec3d& centre() const { return x_; }
  const Vec3d& velocity() const { return u_; }
  const Vec3d& spin() const { return w_; }
  const Vec3d& force() const { return force_; }    ///< last hydrodynamic force, N
  const Vec3d& torque() const { return torque_; }  ///< last hydrodynamic torque, N m
  double radius() const { return r_; }

 private:
  /// Keeps I = p and L = l (taken about forcingCentre_) as the last step's, L moved to x_.
  void keepInside(const Vec3d& p, const Vec3d& l);

  Vec3d x_, u_{0, 0, 0}, w_{0, 0, 0};
  double r_, rhoP_, rhoF_;
  Vec3d g_;
  SphereForcing forcing_;                    // of the current step
  Vec3d forcingCentre_{0, 0, 0};             // the centre forcing_ was built at
  Vec3d inside_{0, 0, 0}, insideL_{0, 0, 0};  // I and L at the end of the last step
  Vec3d force_{0, 0, 0}, torque_{0, 0, 0};
  bool started_ = false;  // I and L exist
  bool prescribed_ = false;
  SphereForcingMode mode_ = SphereForcingMode::Volume;
};

}  // namespace hfdib

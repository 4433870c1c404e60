#pragma once
// The DEM's bodies on the composite (adaptive) grid: the HFDIB coupling of solvers/coupling/
// carried over to CompositeFluid for bodies of any shape (their level sets), any number of them,
// fixed, prescribed or free, with the DEM's contacts (issue 8). MovingSphere is the one-sphere
// form it generalises, and the same step (docs/ADAPTIVE.md, "Moving bodies"):
//  1. indicator (applyForcing): for each body, the leaves holding a finest cell of its bounding
//     box (across periodic faces: the leaves of its nearest image); a level-0 leaf gets lambda, the plane cut of the leaf by the tangent plane at its
//     centre with the curvature shift (the uniform indicator's rule, ImmersedBoundary.h), and
//     the rigid-body target U + omega x r at its centre; a coarser leaf wholly inside gets
//     lambda = 1. A coarser leaf the surface may pass through stops the step (SimulationError:
//     the body left its fine band). A leaf covered by several bodies is forced by the one it
//     lies deepest in (smallest phi). Volume forcing: weight lambda, with the carried source.
//  2. the fluid steps with that forcing;
//  3. each body's load, from its own leaves' forcing (and the carried source of the leaves it
//     has just left) and the change of the fluid momentum inside it (a leaf that passes from
//     one body to another between steps brings its carried source along: the total is kept,
//     the split between two touching bodies is off by that leaf's source for a step):
//       F = rho_f (-sum_c f_c + (I^n - I^(n-1)) / dt),  T likewise with the arms r_c x f_c;
//  4. the DEM advances by dt in sub-steps with the load and the buoyancy -rho_f V g held, and
//     adds the weight and the contacts.
// The explicit update takes the virtual mass of the uniform coupling (VirtualMass.h, coefficient
// C, default 8 from coupling.virtual_mass): with it free bodies down to rho_p / rho_f = 0.01 and
// dt up to 1 rotational relaxation time (the uniform coupling's measured limits; on this grid
// measured for rising spheres, docs/VALIDATION.md); without it (C = 0, as MovingSphere)
// rho_p / rho_f > 1 and dt up to 2 relaxation times.
//
// Refinement: bandCriterion(h, band) refines every cell that may hold a point within `band` of a
// body's surface, from a 1-Lipschitz lower bound of the distance (surfaceBandCriterion):
// max(min(|phi|, w) - delta, |x - X| - R - delta), w the level set's half width, delta one
// level-set voxel (its reconstruction error), R the bounding radius. Exact spheres
// (dem.exact_spheres) use | |x - X| - r |. The regrid is due when a surface point may have moved
// more than the buffer: |X - X_0| + R angle(q q_0^-1) over the bodies since markRegrid().
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "engine/AmrHierarchy.h"
#include "solvers/amr/CompositeFluid.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/coupling/VirtualMass.h"
#include "solvers/dem/DemSystem.h"

namespace hfdib {

/// One body's forced leaves of the current step.
struct BodyLeaves {
  std::vector<ForcedLeaf> forced;  ///< leaf, weight lambda, rigid target at its centre
  std::vector<double> lambda;
  std::vector<double> phi;         ///< signed distance of the leaf centre, m
};

/// Body b's forced leaves on h at its pose in `body` (coupling::immersedBody). Throws
/// SimulationError where a leaf of level > 0 may be cut by the surface.
BodyLeaves bodyLeaves(const AmrHierarchy& h, const coupling::ImmersedBody& body,
                      double boundingRadius, size_t b);

class CompositeBodies {
 public:
  /// fluidDensity in kg/m^3; virtualMass: C (0: none). InputError for a free body with
  /// rho_p / rho_f below minDensityRatio() (named "body i", as the uniform coupling's messages).
  CompositeBodies(dem::DemSystem& dem, double fluidDensity, double virtualMass = 0);

  /// Step 1 on the fluid's grid; returns the number of forced leaves.
  size_t applyForcing(CompositeFluid& fluid);
  /// Steps 3 and 4 after fluid.step(dt); returns the DEM's sub-steps.
  int advance(const CompositeFluid& fluid, double dt);
  /// After fluid.regridFrom(old): the inside momenta of the last step's leaves taken on the new
  /// grid (insideMomentumAcrossRegrid, as MovingSphere::regridded), and the leaves found again
  /// there as the owners of their carried source.
  void regridded(const CompositeFluid& old, const CompositeFluid& fluid);

  /// The box (m) and its periodic axes, for bandCriterion: along a periodic axis a body's band
  /// reaches across the faces (its nearest image). Default: no periodic axis.
  void setBox(const std::array<double, 3>& length, const std::array<bool, 3>& periodic) {
    length_ = length;
    periodic_ = periodic;
  }
  /// The refinement criterion of a band of `band` m around every body at its current pose.
  AmrHierarchy::Criterion bandCriterion(double finestVoxel, double band) const;
  /// Poses at the last regrid: the reference of surfaceTravel().
  void markRegrid();
  /// The farthest any surface point may have moved since markRegrid(), m.
  double surfaceTravel() const;

  /// Last hydrodynamic loads (force, torque; no first moment), one per body.
  const std::vector<coupling::HydroLoad>& loads() const { return loads_; }
  /// lambda per leaf of the fluid's grid from the last applyForcing (0 elsewhere).
  std::vector<double> solidFraction(size_t leafCount) const;
  /// Shortest rotational relaxation time (rho_p / rho_f) r^2 / (15 nu) of a free body, s.
  double minRelaxationTime(double viscosity) const;
  /// The measured limits (see the file comment): the lightest free body, rho_p / rho_f (with
  /// C = 0 the ratio must exceed it), and the longest step in rotational relaxation times.
  double minDensityRatio() const { return vm_.coefficient() > 0 ? 0.01 : 1.0; }
  double maxStepOverRelaxation() const { return vm_.coefficient() > 0 ? 1.0 : 2.0; }
  /// What the next step and regrid read, in group g of a checkpoint
  /// (CompositeBodiesCheckpoint.cc).
  void save(CheckpointWriter& out, const std::string& g) const;
  void restore(const CheckpointReader& in, const std::string& g);

 private:
  struct Inside {
    Vec3d p{0, 0, 0}, l{0, 0, 0};  ///< sum lambda V u and sum lambda V r x u
  };
  Inside insideMomentum(const CompositeFluid& fluid, size_t b, const Vec3d& centre) const;

  dem::DemSystem& dem_;
  double rhoF_;
  coupling::VirtualMass vm_;
  std::vector<BodyLeaves> leaves_;        // per body, this step's
  std::vector<size_t> offset_;            // where each body's leaves start in the fluid's list
  std::vector<Vec3d> forcingCentre_;      // each body's centre when leaves_ was built
  std::vector<Inside> inside_;            // at the end of the last step, about forcingCentre_
  std::unordered_map<int64_t, int> lastOwner_;  // leaf -> body of the last step's forcing
  std::vector<coupling::HydroLoad> loads_;
  std::array<double, 3> length_{};
  std::array<bool, 3> periodic_{};
  std::vector<Vec3> regridPosition_;
  std::vector<dem::Quat> regridOrientation_;
  bool started_ = false;
};

}  // namespace hfdib

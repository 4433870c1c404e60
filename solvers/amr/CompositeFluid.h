#pragma once
// Incompressible Navier-Stokes on a composite (adaptive) grid (issue 8).
//
// Unknowns: the velocity u_c at each leaf centre, the pressure p_c, and the normal velocity u_f
// on each composite face. The face velocities are projected exactly (CompositeGrid: D u_f = 0 on
// every leaf to the solver tolerance) and carry the advective fluxes; the centred velocities are
// corrected with the centred pressure gradient: an approximate projection (Almgren, Bell,
// Colella, Howell & Welcome 1998; Popinet 2003, Gerris). One step (dt):
//  1. N_c = (1/V_c) sum_f +-A_f u_f u_(f), u_(f) the advected value (`advection`: central,
//     upwind or van Leer-limited MUSCL; at a coarse-fine face one value per fine quarter, with
//     the coarse value moved sideways); Adams-Bashforth 2.
//  2. Crank-Nicolson viscous predictor with the flux-form operator A_v (the pressure operator's
//     faces, with walls and inlets as Dirichlet faces half a cell away and outlets as Neumann):
//     (V/dt + nu A_v/2) u* = (V/dt - nu A_v/2) u^n + nu b_wall + C(u^n) - V (AB2 N)
//                            + V (g - G_c p^n),
//     symmetric positive definite, solved by Jacobi-preconditioned CG (or MGPCG over the levels,
//     CompositeFluidSettings::momentumMultigrid). C is the explicit correction of A_v's
//     coarse-fine fluxes to the quadratic ones (viscousCorrection).
//  3. u_f* = I(u* + dt G_c p^n) - dt G_f p^n (I: face interpolation; inlets and walls take their
//     given normal velocity), A phi = -D u_f* / dt, u_f = u_f* - dt G_f phi,
//     u^(n+1)_c = u*_c - dt G_c phi, p^(n+1) = p^n + phi (incremental pressure).
//     At a coarse-fine face each fine leaf's quarter has its own u_f* (I with the coarse value
//     moved sideways to the fine leaf's line); the projection moves the 4 alike by the shared
//     face's gradient, so A is unchanged and D u_f = 0 holds on the fine leaves and the coarse
//     one. One shared normal velocity made the interface first order for the velocity (the
//     Taylor-Green error at 32/16 was 1.9x what it is with the quarters; docs/ADAPTIVE.md).
// G_c is the mean of a leaf's two face gradients along each axis (wall faces: zero gradient; a
// fine leaf behind a coarse face: the gradient through its own quarter, subFaceGradient). In a single-level hierarchy this is the collocated scheme of
// a uniform grid; the MAC FluidSolver stays the solver for uniform grids.
#include <array>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "engine/Checkpoint.h"
#include "solvers/amr/CompositeGrid.h"
#include "solvers/amr/CompositeMultigrid.h"

namespace hfdib {

struct CompositeFluidSettings {
  std::array<BoundaryFace, 6> faces{};  ///< types must match the grid's; wall/inlet velocities
  double viscosity = 0.01;              ///< kinematic, m^2/s
  Vec3d bodyForce{0, 0, 0};             ///< m/s^2
  /// Advected value at a face: "central" (distance-weighted mean of the two sides), "upwind"
  /// (first order) or "van_leer" (MUSCL with the van Leer limiter from the upwind leaf and the
  /// one behind it; first order where there is none behind it: a box face).
  std::string advection = "van_leer";
  /// Carry each forced leaf's forcing into the next step's viscous predictor (as the uniform
  /// solver's ImmersedBoundary::addSource): without it the implicit viscous solve lets the body's
  /// velocity relax towards the fluid's during the step, a slip that grows with nu dt / h^2.
  bool carryForcing = true;
  /// The viscous predictor's solver: conjugate gradients with the diagonal preconditioner
  /// (false, the default: the operator V / dt + nu A / 2 is diagonally dominant, and this is
  /// 14-28 % less CPU per run than the multigrid at nu dt / h^2 = 0.15-2, docs/BENCHMARKS.md) or
  /// MGPCG over the levels (true: for steps far beyond the diffusion limit).
  bool momentumMultigrid = false;
  /// Each fine leaf behind a coarse face has its own normal velocity through its quarter
  /// (true) rather than the shared face's one. The projection corrects the 4 quarters alike
  /// with the shared face's pressure gradient, so the pressure operator is unchanged (symmetric)
  /// and the coarse leaf sees their mean; each fine leaf sees its own.
  bool quarterVelocities = true;
  /// The viscous flux through each quarter of a coarse-fine face from the quadratic along the
  /// axis through the coarse value (moved sideways), the fine leaf and the value behind it,
  /// instead of the two-point difference of A_v between the coarse centre and the fine mean
  /// (first order at the face: the face is a fine cell from the one and half a cell from the
  /// other). A_v stays symmetric for the implicit solve; the difference is added explicitly
  /// from u^n (a deferred correction, exact at a steady state).
  bool viscousCorrection = true;
  double pressureTolerance = 1e-9;
  double momentumTolerance = 1e-10;
  int maxIterations = 300;
};

/// One leaf of a body's direct forcing (CompositeFluid::setForcing): u* <- u* + w (t - u*).
struct ForcedLeaf {
  int64_t leaf = -1;
  double weight = 0;       ///< w in (0, 1]
  Vec3d target{0, 0, 0};   ///< t, where the leaf has no probe
  /// With a probe, t is the quadratic along the outward normal through the body's velocity
  /// `surface` at x_s = x - phi n (s = 0) and the predictor's velocity at x_s + 1.5 h n and
  /// x_s + 2.5 h n (h the finest spacing): the no-slip condition at the surface itself, as the
  /// uniform solver's ForcingMode::Interpolated does for faces outside the surface.
  bool probe = false;
  double phi = 0;          ///< signed distance of the leaf centre from the surface (> 0), m
  Vec3d normal{0, 0, 0};   ///< outward unit normal
  Vec3d surface{0, 0, 0};  ///< the body's velocity at x_s, m/s
};

class CompositeFluid {
 public:
  CompositeFluid(std::shared_ptr<const CompositeGrid> grid, CompositeFluidSettings settings);
  ~CompositeFluid();

  /// Cell-centred velocity components (write them, then call projectInitial()).
  std::array<std::vector<double>, 3>& velocity() { return u_; }
  const std::array<std::vector<double>, 3>& velocity() const { return u_; }
  /// The normal velocity per face; at a coarse-fine face the mean of its 4 quarters.
  const std::vector<double>& faceVelocity() const { return uf_; }
  const std::vector<double>& pressure() const { return p_; }
  const CompositeGrid& grid() const { return *grid_; }

  /// Direct forcing towards a target velocity in the leaves a body covers: after the viscous
  /// predictor, u* <- u* + lambda (U - u*) on the listed leaves, lambda the solid fraction of
  /// the leaf. With carryForcing, the predictor's right-hand side also has V s, s the carried
  /// source of the previous step: s' = lambda (s + lambda (U - u*) / dt) on each forced leaf
  /// (the weight-times-total-forcing rule of the uniform solver, so that at a steady state the
  /// solid leaves meet U within the implicit solve itself). Call before each step (the leaves
  /// may change as a body moves). forcingRate() is the momentum the forcing gives the fluid per
  /// unit density and time, sum V (s + lambda (U - u*) / dt) over the carried and the forced
  /// leaves (m^4/s^2): minus the bodies' load.
  void setForcing(std::vector<int64_t> leaves, std::vector<double> lambda,
                  std::vector<Vec3d> target);
  /// The general form: each leaf with its own weight and target or probe (ForcedLeaf). The
  /// carried source is s' = w (s + w (t - u*) / dt).
  void setForcing(std::vector<ForcedLeaf> leaves);
  const Vec3d& forcingRate() const { return forcingRate_; }
  /// The same per forced leaf, in the order given to setForcing (V (s + lambda (U - u*) / dt)):
  /// for a moving body's torque. It leaves out the carried source of leaves no longer forced
  /// (in forcingRate()), a thin shell the body has just left.
  const std::vector<Vec3d>& forcingPerLeaf() const { return forcedRate_; }
  /// That thin shell: each leaf whose carried source acted in the last step's predictor but
  /// which was not forced in it, with V s (m^4/s^2). forcingRate() = the sum of
  /// forcingPerLeaf() and of these. For several bodies, each takes back its own leaves'.
  struct ReleasedLeaf {
    int64_t leaf = -1;
    Vec3d rate{0, 0, 0};
  };
  const std::vector<ReleasedLeaf>& releasedPerLeaf() const { return released_; }

  /// Face velocities from the centred ones, projected; the centred ones corrected.
  void projectInitial();
  /// Regridding: takes the state of `old` (another hierarchy of the same box) and projects it.
  /// A new leaf inside a coarser or equal old leaf takes its value (injection); a new leaf over
  /// finer old leaves takes their volume average. Both conserve sum V u exactly, and the
  /// projection conserves it too (the face gradients telescope). A face that exists in both
  /// grids keeps its velocity; the others are interpolated before the projection. The
  /// Adams-Bashforth history (the last advection term) and the pressure are transferred like
  /// the velocity.
  void regridFrom(const CompositeFluid& old);
  void step(double dt);

  /// |curl u| per leaf (1/s), from the centred gradients (zero-gradient at box faces).
  std::vector<double> vorticityMagnitude() const;

  double time() const { return time_; }
  int steps() const { return steps_; }
  /// max over leaves of |D u_f| / V (1/s): the face field's divergence after the last step.
  double maxDivergence() const;
  int lastPressureIterations() const { return pressureIterations_; }
  /// The state a restart needs (velocities, face velocities and quarters, pressure, the
  /// Adams-Bashforth history, the carried forcing, the pressure solve's initial guess, time and
  /// step; AdaptiveCheckpoint.cc) in group `group` of a checkpoint, for a fluid on the same
  /// hierarchy. restore throws InputError naming the file on a mismatch.
  void save(CheckpointWriter& out, const std::string& group) const;
  void restore(const CheckpointReader& in, const std::string& group);
  int lastMomentumIterations() const { return momentumIterations_; }

 private:
  /// regridFrom's face field: the old face velocity where the same face exists in both grids,
  /// interpolated from the transferred centres elsewhere.
  void transferFaces(const CompositeFluid& old);
  /// The direct forcing of the listed leaves on u* (setForcing), with the carried source.
  void applyForcing(std::array<std::vector<double>, 3>& uStar, double dt);
  /// Face velocities of the centred field u: uf per face and, for the coarse-fine faces, the
  /// deviations dq of the quarters from it (zero-sum; zero without quarterVelocities).
  void interpolateToFaces(const std::array<std::vector<double>, 3>& u, std::vector<double>& uf,
                          std::vector<std::array<double, 4>>& dq) const;
  /// dq of coarse-fine face i (its quarters' linear interpolation along the axis, with the
  /// coarse value moved sideways to each fine leaf's line, less the face's mean).
  std::array<double, 4> quarterDeviation(size_t i, const std::vector<double>& ua) const;
  /// D u with each fine leaf's own quarter: grid().divergence(uf) plus the deviations.
  void divergence(const std::vector<double>& uf, const std::vector<std::array<double, 4>>& dq,
                  std::vector<double>& div) const;
  /// One face of interpolateToFaces: the given velocity on walls and inlets, the leaf's on
  /// outlets, the linear interpolation along the axis elsewhere.
  double faceValue(const AmrHierarchy& h, const CompositeFace& f,
                   const std::array<std::vector<double>, 3>& u) const;
  /// G_c p, with gf = grid().gradient(p) (the face gradient the caller already has).
  void centredGradient(const std::vector<double>& p, const std::vector<double>& gf,
                       std::array<std::vector<double>, 3>& g) const;
  void advection(std::array<std::vector<double>, 3>& n) const;
  enum class Advection { Central, Upwind, VanLeer };
  double farUpwind(size_t leaf, int axis, bool upIsLo, const std::vector<double>& v,
                   double fallback) const;
  double advectedValue(const CompositeFace& f, bool fromLo, const std::vector<double>& v,
                       Advection mode) const;
  void coarseFineValues(size_t face, const std::array<double, 4>& flux, Advection mode,
                        int component, std::array<double, 4>& v) const;
  double faceBoundaryVelocity(const CompositeFace& f, int component) const;
  void project(std::vector<double>& ufStar, const std::vector<std::array<double, 4>>& dq,
               double dt, std::vector<double>& phi);
  void buildViscous(double dt);
  /// corr = nu (the consistent viscous fluxes - those of A_v) summed per leaf, for component v
  /// (viscousCorrection).
  void viscousCorrectionOf(const std::vector<double>& v, std::vector<double>& corr) const;

  std::shared_ptr<const CompositeGrid> grid_;
  CompositeFluidSettings s_;
  CompositeMultigrid pressureSolver_;
  CompositeGrid::Matrix viscous_;          // A_v (flux form, Dirichlet walls)
  CompositeGrid::Matrix momentum_;         // V / dt + nu A_v / 2 when solved by Jacobi-CG
  std::array<std::vector<double>, 3> wallRhs_;  // b_wall per component (A_v u - b_wall = -V lap u)
  std::unique_ptr<CompositeMultigrid> momentumSolver_;
  double momentumDt_ = 0;   // dt the momentum multigrid was built for
  double operatorDt_ = 0;   // dt of the current viscous operator
  std::array<std::vector<double>, 3> u_, nPrev_;
  std::vector<double> uf_, p_;
  std::vector<double> phiPrev_;  // the last projection's increment: the next solve's initial guess
  /// The coarse-fine faces (their indices) and, per face, its place in that list (-1: none).
  std::vector<size_t> cfFaces_;
  std::vector<int64_t> cfSlot_;
  std::vector<std::array<double, 4>> dq_;  // the quarters' deviations, per coarse-fine face
  /// The predictor's velocity at x (trilinear over the finest cells' centres, each taking the
  /// value of the leaf that holds it; periodic axes wrap, corners beyond a wall are left out:
  /// a zero-gradient value within half a cell of a wall, SimulationError beyond).
  Vec3d sample(const std::array<std::vector<double>, 3>& u, const Vec3d& x) const;
  /// The target of a forced leaf from the predictor u* (its probe, if it has one).
  Vec3d forcingTarget(const ForcedLeaf& f, const std::array<std::vector<double>, 3>& uStar) const;

  std::vector<ForcedLeaf> forced_;
  std::vector<Vec3d> forcedRate_;
  std::array<std::vector<double>, 3> carry_;  // s per leaf (m/s^2), non-zero on carriedLeaves_
  std::vector<int64_t> carriedLeaves_;
  std::vector<ReleasedLeaf> released_;
  Vec3d forcingRate_{0, 0, 0};
  double time_ = 0, dtPrev_ = 0;
  int steps_ = 0, pressureIterations_ = 0, momentumIterations_ = 0;
  bool haveHistory_ = false;  // an Adams-Bashforth history exists (false after a regrid)
};

}  // namespace hfdib

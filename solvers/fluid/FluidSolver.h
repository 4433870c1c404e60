#pragma once
// Incompressible Navier-Stokes on a sparse MAC grid:
//   du/dt + div(u u) - nu Laplacian(u) = -grad p + g,   div u = 0
// Time stepping (Kim & Moin 1985 with incremental pressure correction, rotational form,
// Timmermans et al. 1996): Adams-Bashforth 2 (variable step) for advection, Crank-Nicolson for
// viscosity (implicit, so dt is set by advection), then a projection solved by MGPCG.
// See docs/METHOD.md for the full algorithm.
#include <array>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "engine/Checkpoint.h"
#include "solvers/fluid/FluidCase.h"
#include "solvers/fluid/MacGrid.h"
#include "solvers/fluid/PoissonMultigrid.h"

namespace hfdib {

struct StepStats {
  int pressureIterations = 0;
  double pressureResidual = 0;
  int momentumIterations = 0;
  double maxDivergence = 0;  ///< max |div u| after projection, 1/s
  double secondsAdvection = 0, secondsViscous = 0, secondsForcing = 0, secondsPressure = 0,
         secondsTotal = 0;
};

class FluidSolver {
 public:
  explicit FluidSolver(const FluidCase& fluidCase);

  /// Advances the flow by dt seconds. Throws SimulationError if a linear solve fails.
  const StepStats& step(double dt);

  /// A forcing applied to the predicted velocity u* after the viscous predictor and before the
  /// projection (the immersed-boundary direct forcing, solvers/coupling/); none by default.
  using Forcing = std::function<void(FaceField& u, double dt)>;
  void setForcing(Forcing forcing) { forcing_ = std::move(forcing); }
  /// A source added to the right-hand side of the viscous predictor, rhs += dt s (the
  /// immersed-boundary forcing of the previous step, so that the implicit viscous solve already
  /// sees the no-slip surface); none by default.
  using Source = std::function<void(FaceField& rhs, double dt)>;
  void setSource(Source source) { source_ = std::move(source); }

  /// Largest |u_a| over active faces and boundary speeds, per component (m/s).
  Vec3d maxVelocity() const { return mac_.maxVelocity(u_); }
  /// Largest stable/accurate step: advective CFL number cfl, viscous number nu dt / h^2 <= dMax,
  /// for velocity maxima maxVel (from maxVelocity()).
  double stableTimeStep(double cfl, double diffusionMax, const Vec3d& maxVel) const;
  /// CFL number of a step dt: dt (|u|max + |v|max + |w|max) / h.
  double cflNumber(double dt, const Vec3d& maxVel) const;

  /// Sets the velocity on unknown faces from a function of position (m) and component, then
  /// computes the consistent initial pressure.
  void setVelocity(const std::function<double(int, double, double, double)>& velocity);

  double kineticEnergy() const;  ///< J (density * 1/2 sum u^2 dV)
  double maxDivergence() const;  ///< 1/s
  Vec3d wallShearStress(int face) const;  ///< Pa, mean tangential traction on a wall face
  /// Pa, the wall's mean traction over the last step as the momentum balance used it: the
  /// Crank-Nicolson mean of the flux at the start of the step and after the viscous predictor
  /// (before the forcing). Differs from wallShearStress(face) where the forcing moves the faces
  /// next to the wall (a body within a cell of it).
  Vec3d stepWallShearStress(int face) const;
  const StepStats& lastStep() const { return stats_; }
  bool finite(std::string* field) const;

  const FluidCase& fluidCase() const { return case_; }
  const MacGrid& mac() const { return mac_; }
  const BlockTopology& topology() const { return *topo_; }
  const FaceField& velocity() const { return u_; }
  const std::vector<double>& pressureKinematic() const { return p_; }
  double time() const { return time_; }
  long stepCount() const { return steps_; }
  const PoissonMultigrid& pressureSolver() const { return *poisson_; }
  size_t memoryBytes() const;

  /// Writes the full solver state into `group` of a checkpoint (a restart continues bit for bit).
  void save(CheckpointWriter& out, const std::string& group) const;
  /// Reads a state written by save for the same grid; InputError on a mismatch.
  void restore(const CheckpointReader& in, const std::string& group);

  /// Velocity component a at cell centres (average of the two faces), for output.
  std::vector<double> cellCentredVelocity(int a) const;

 private:
  void solveInitialPressure();
  int solveViscous(double a, const FaceField& rhs, FaceField& delta);
  static std::shared_ptr<BlockTopology> buildTopology(const FluidCase& c);

  FluidCase case_;
  Forcing forcing_;
  Source source_;
  std::shared_ptr<BlockTopology> topo_;
  MacGrid mac_;
  std::unique_ptr<PoissonMultigrid> poisson_;
  FaceField u_, advPrev_, adv_, work_, rhs_, delta_, cgDirection_, cgProduct_;
  std::vector<double> p_, phi_, div_, poissonRhs_;
  mutable std::vector<double> divScratch_;  // for maxDivergence()
  double time_ = 0, dtPrev_ = 0;
  long steps_ = 0;
  StepStats stats_;
  std::array<Vec3d, 6> stepWallShear_{};  // stepWallShearStress, kinematic
};

}  // namespace hfdib

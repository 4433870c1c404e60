#pragma once
// Pieces of the time loop shared by `hfdib run` (solvers/Simulation.cc) and the validation
// harness (tests/validation/FluidHarness.h), so that both advance a case the same way.
#include <string>

#include "engine/RunControl.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib {

/// The next time step: time.dt_fixed, or the CFL / viscous-number limit for the velocity maxima
/// maxVel (FluidSolver::maxVelocity()), capped by time.dt_max and the time left to time.end.
double chooseTimeStep(const FluidSolver& s, const TimeControl& tc, const Vec3d& maxVel);

/// A step of at most dt that leaves no sliver before time.end: the remaining time when it is
/// within dt, half of it when it exceeds dt by less than 0.1 % (never more than dt, so no
/// stability limit is passed). Call it last, after every limit on dt.
double stepBeforeEnd(double dt, double remaining);

/// A step whose velocity afterwards gives a Courant number dt (|u| + |v| + |w|)max / h above
/// this has blown up: the explicit advection is stable below 1 (time.cfl <= 1), so a flow that
/// far beyond it is growing without bound even while it is still finite.
inline constexpr double kBlowUpCourant = 100;
/// SimulationError naming the step, the Courant number and the last good snapshot when the
/// step of dt just taken left a Courant number above kBlowUpCourant.
void checkBlowUp(const FluidSolver& s, double dt, const std::string& lastGood);

/// Steadiness max |u(n+1) - u(n)| h / (dt U^2), measured against the previous step's velocity.
class SteadyMonitor {
 public:
  explicit SteadyMonitor(const FluidSolver& s) : previous_(s.velocity()) {}
  /// Call after each step of size dt; U is the reference speed.
  double update(const FluidSolver& s, double dt, double U);

 private:
  FaceField previous_;
};

}  // namespace hfdib

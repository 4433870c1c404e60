#include "run/StepRule.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/Errors.h"
#include "engine/ParallelOps.h"

namespace hfdib {

double chooseTimeStep(const FluidSolver& s, const TimeControl& tc, const Vec3d& maxVel) {
  const double remaining = tc.endTime - s.time();
  double dt = tc.dtFixed > 0 ? tc.dtFixed : s.stableTimeStep(tc.cfl, tc.diffusionMax, maxVel);
  dt = std::min({dt, tc.dtMax, remaining});
  if (!std::isfinite(dt)) dt = std::min(tc.dtMax, remaining);
  return stepBeforeEnd(dt, remaining);
}

void checkBlowUp(const FluidSolver& s, double dt, const std::string& lastGood) {
  const double courant = s.cflNumber(dt, s.maxVelocity());
  if (!(courant > kBlowUpCourant)) return;
  throw SimulationError(fmt::format(
      "step {} (t = {:.6g} s): the flow blew up (Courant number dt (|u| + |v| + |w|)max / h = "
      "{:.3g} after the step, above {}; the explicit advection is stable below 1); stopping. "
      "Last good snapshot: {}. Reduce time.cfl or time.dt_fixed.",
      s.stepCount(), s.time(), courant, kBlowUpCourant, lastGood));
}

double stepBeforeEnd(double dt, double remaining) {
  // No sliver of a last step: where time.end is a step count off by round-off (0.004 s in steps
  // of 3.4722222e-6 s leaves 2.6e-11 s), that step's impulse over its dt made the forcing's
  // load 2500 times too large in the last row of bodies.csv. The last two steps share the time.
  if (remaining <= dt) return remaining;
  return remaining - dt < 1e-3 * dt ? 0.5 * remaining : dt;
}

double SteadyMonitor::update(const FluidSolver& s, double dt, double U) {
  double change = 0;
  for (int a = 0; a < 3; ++a)
    change = std::max(change, parallelMax(previous_[a].size(), [&](size_t c) {
                        return std::abs(s.velocity()[a][c] - previous_[a][c]);
                      }));
  previous_ = s.velocity();
  return change / dt * s.topology().voxelSize() / (U * U);
}

}  // namespace hfdib

#pragma once
// Shared driver for the fluid validation cases: builds a case from overrides of the defaults and
// advances it with the same time-step rule as `hfdib run`.
#include <array>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <string>

#include <fmt/format.h>

#include "run/StepRule.h"
#include "run/Simulation.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib::test {

inline FluidCase fluidCase(std::initializer_list<std::string> overrides) {
  ParameterSet p = makeParameterSet();
  for (const auto& o : overrides) p.applyOverride(o);
  return fluidCaseFromParameters(p);
}

/// Plane Couette flow: cells and box size (m), x and y periodic, walls at z = 0 / size_z moving
/// at -wallSpeed / 2 and +wallSpeed / 2 along x, kinematic viscosity nu, both solver
/// tolerances `tolerance`.
inline ParameterSet planeCouetteParameters(const std::array<int, 3>& cells,
                                           const std::array<double, 3>& size, double nu,
                                           double wallSpeed, double tolerance) {
  ParameterSet p = makeParameterSet();
  for (const std::string& o :
       {fmt::format("domain.cells=[{},{},{}]", cells[0], cells[1], cells[2]),
        fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", size[0], size[1], size[2]),
        fmt::format("fluid.viscosity={}", nu), std::string("boundary.x_min.type=periodic"),
        std::string("boundary.x_max.type=periodic"), std::string("boundary.y_min.type=periodic"),
        std::string("boundary.y_max.type=periodic"), std::string("boundary.z_min.type=wall"),
        std::string("boundary.z_max.type=wall"),
        fmt::format("boundary.z_min.velocity=[{:.17g},0,0]", -0.5 * wallSpeed),
        fmt::format("boundary.z_max.velocity=[{:.17g},0,0]", 0.5 * wallSpeed),
        fmt::format("pressure.tolerance={}", tolerance),
        fmt::format("momentum.tolerance={}", tolerance)})
    p.applyOverride(o);
  return p;
}

struct AdvanceResult {
  double maxDivergenceScaled = 0;  ///< max over steps of max|div u| h / U
  long steps = 0;
  double wallSeconds = 0;
  int maxPressureIterations = 0;
};

/// Advances to endTime with the time-step rule of `hfdib run` (dtFixed > 0: fixed steps; else
/// CFL/viscous-number limited). Stops early when the steadiness max|du| h / (dt U^2) drops below
/// steadyTolerance (if > 0), measured as `hfdib run` does.
inline AdvanceResult advance(FluidSolver& s, double endTime, double velocityScale, double cfl,
                             double diffusionMax, double dtFixed = 0, double steadyTolerance = 0,
                             long progressEvery = 0) {
  AdvanceResult r;
  const auto start = std::chrono::steady_clock::now();
  const double h = s.topology().voxelSize();
  TimeControl tc;
  tc.endTime = endTime;
  tc.cfl = cfl;
  tc.diffusionMax = diffusionMax;
  tc.dtFixed = dtFixed;
  SteadyMonitor steady(s);
  while (s.time() < endTime * (1 - 1e-12)) {
    const double dt = chooseTimeStep(s, tc, s.maxVelocity());
    const StepStats& st = s.step(dt);
    ++r.steps;
    r.maxDivergenceScaled = std::max(r.maxDivergenceScaled, st.maxDivergence * h / velocityScale);
    r.maxPressureIterations = std::max(r.maxPressureIterations, st.pressureIterations);
    if (progressEvery > 0 && r.steps % progressEvery == 0)
      std::printf("  step %ld t %.4f dt %.3e p-iter %d\n", r.steps, s.time(), dt,
                  st.pressureIterations);
    if (steadyTolerance > 0) {
      const double steadiness = steady.update(s, dt, velocityScale);
      if (progressEvery > 0 && r.steps % progressEvery == 0)
        std::printf("  steadiness %.3e (stops below %.1e)\n", steadiness, steadyTolerance);
      if (steadiness < steadyTolerance) break;
    }
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace hfdib::test

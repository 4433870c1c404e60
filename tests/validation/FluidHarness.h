#pragma once
// Shared driver for the fluid validation cases: builds a case from overrides of the defaults and
// advances it with the same time-step rule as `hfdib run`.
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <string>

#include "solvers/Simulation.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib::test {

inline FluidCase fluidCase(std::initializer_list<std::string> overrides) {
  ParameterSet p = makeParameterSet();
  for (const auto& o : overrides) p.applyOverride(o);
  return fluidCaseFromParameters(p);
}

struct AdvanceResult {
  double maxDivergenceScaled = 0;  ///< max over steps of max|div u| h / U
  long steps = 0;
  double wallSeconds = 0;
  int maxPressureIterations = 0;
};

/// Advances to endTime (dtFixed > 0: fixed steps; else CFL/viscous-number limited). Stops early
/// when max|du| * h / (dt U^2) < steadyTolerance (if > 0).
inline AdvanceResult advance(FluidSolver& s, double endTime, double velocityScale, double cfl,
                             double diffusionMax, double dtFixed = 0, double steadyTolerance = 0,
                             long progressEvery = 0) {
  AdvanceResult r;
  const auto start = std::chrono::steady_clock::now();
  const double h = s.topology().voxelSize();
  FaceField prev = s.velocity();
  while (s.time() < endTime * (1 - 1e-12)) {
    double dt = dtFixed > 0 ? dtFixed : s.stableTimeStep(cfl, diffusionMax);
    dt = std::min(dt, endTime - s.time());
    const StepStats& st = s.step(dt);
    ++r.steps;
    r.maxDivergenceScaled = std::max(r.maxDivergenceScaled, st.maxDivergence * h / velocityScale);
    r.maxPressureIterations = std::max(r.maxPressureIterations, st.pressureIterations);
    if (progressEvery > 0 && r.steps % progressEvery == 0)
      std::printf("  step %ld t %.4f dt %.3e p-iter %d\n", r.steps, s.time(), dt,
                  st.pressureIterations);
    if (steadyTolerance > 0) {
      double change = 0;
      for (int a = 0; a < 3; ++a)
        for (size_t c = 0; c < prev[a].size(); ++c)
          change = std::max(change, std::abs(s.velocity()[a][c] - prev[a][c]));
      prev = s.velocity();
      if (change * h / (dt * velocityScale * velocityScale) < steadyTolerance) break;
      if (progressEvery > 0 && r.steps % progressEvery == 0)
        std::printf("  steadiness %.3e (stops below %.1e)\n",
                    change * h / (dt * velocityScale * velocityScale), steadyTolerance);
    }
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace hfdib::test

// Fluid step benchmark: lid-driven cavity in a box, or the same box with the fluid restricted to
// the inscribed sphere (a sparse region). Prints one table row: case, cells, threads, seconds per
// step (median), ns per fluid cell per step, pressure and viscous iterations per step, the split
// advection / viscous / pressure (% of the step), peak memory, solver bytes per fluid cell.
//
//   bench_fluid_step CASE N THREADS [STEPS]   CASE = cavity | sphere
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "run/Simulation.h"
#include "solvers/fluid/FluidSolver.h"

using namespace hfdib;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s cavity|sphere N THREADS [STEPS]\n", argv[0]);
    return 2;
  }
  const std::string name = argv[1];
  const int n = std::atoi(argv[2]);
  const int threads = std::atoi(argv[3]);
  const int steps = argc > 4 ? std::atoi(argv[4]) : 10;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  ParameterSet p = makeParameterSet();
  const std::string nn = std::to_string(n);
  p.applyOverride("domain.cells=[" + nn + "," + nn + "," + nn + "]");
  p.applyOverride("domain.size=[1,1,1]");
  p.applyOverride("boundary.z_min.type=wall");
  p.applyOverride("boundary.z_max.type=wall");
  p.applyOverride("fluid.viscosity=0.001");  // Re = 1000
  if (name == "sphere") {
    p.applyOverride("domain.region=sphere");
    // The lid does not touch a sphere: drive the flow with a body force instead.
    p.applyOverride("fluid.body_force=[1,0.5,0]");
  } else {
    p.applyOverride("boundary.y_max.velocity=[1,0,0]");  // the cavity's lid
  }
  const auto setupStart = std::chrono::steady_clock::now();
  FluidSolver s(fluidCaseFromParameters(p));
  const double setup =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - setupStart).count();
  // Warm up: start the flow (the first steps from rest have a trivial pressure problem).
  const double dt = 0.5 / n;
  for (int i = 0; i < 3; ++i) s.step(dt);
  std::vector<double> times;
  double iters = 0, visc = 0, tAdv = 0, tVisc = 0, tPres = 0, tTot = 0;
  for (int i = 0; i < steps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const StepStats& st = s.step(dt);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    iters += st.pressureIterations;
    visc += st.momentumIterations;
    tAdv += st.secondsAdvection;
    tVisc += st.secondsViscous;
    tPres += st.secondsPressure;
    tTot += st.secondsTotal;
  }
  std::sort(times.begin(), times.end());
  const double median = times[times.size() / 2];
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  const double peakMiB = double(ru.ru_maxrss) / 1024.0;
  const double cells = double(s.topology().fluidCount());
  std::printf("| %s | %d^3 | %.0f | %.2f | %d | %.4f | %.1f | %.1f | %.1f | %.0f/%.0f/%.0f | %.0f | %.0f | "
              "%.2f |\n",
              name.c_str(), n, cells, cells / double(s.topology().cellCount()), threads, median, 1e9 * median / cells, iters / steps,
              visc / steps, 100 * tAdv / tTot, 100 * tVisc / tTot, 100 * tPres / tTot, peakMiB,
              double(s.memoryBytes()) / cells, setup);
  return 0;
}

// Benchmark of the coupled step (HFDIB + DEM): N spheres settling in a closed box at C cells per
// diameter; seconds per fluid step split into fluid (advection, viscous, pressure), indicator
// projection, forcing and DEM, at the given thread count.
// Usage: bench_coupled_settling N CELLS_PER_D THREADS STEPS
// The spheres (D = 1 mm, rho_p = 2500, water-like fluid nu = 1e-6, rho_f = 1000) are placed on a
// jittered lattice at solid fraction ~0.1 and released at rest.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "geometry/Shapes.h"
#include "run/Simulation.h"
#include "solvers/coupling/CoupledSystem.h"

using namespace hfdib;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc < 5) {
    fmt::print(stderr, "usage: bench_coupled_settling N CELLS_PER_D THREADS STEPS [settle] [exact]\n"
                       "  settle: DEM walls on the six box faces; runs until every body is slower\n"
                       "  than 1 mm/s (at most STEPS steps), printing progress\n"
                       "  exact: the spheres in closed form (contacts and indicator; what case\n"
                       "  files do by default, dem.exact_spheres), else from their level sets\n");
    return 2;
  }
  const int n = std::stoi(argv[1]), threads = std::stoi(argv[3]);
  int steps = std::stoi(argv[4]);
  const double cpd = std::stod(argv[2]);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const double D = 1e-3, h = D / cpd, pitch = 1.75 * D;  // lattice at solid fraction ~0.1
  int perRow = 2;
  while (perRow * perRow * perRow < n) ++perRow;
  const double side = perRow * pitch + 0.5 * D;
  const int cells = static_cast<int>(std::ceil(side / h / 8)) * 8;
  ParameterSet p = makeParameterSet();
  p.applyOverride(fmt::format("domain.cells=[{},{},{}]", cells, cells, cells));
  p.applyOverride(fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", cells * h, cells * h, cells * h));
  p.applyOverride("fluid.viscosity=1e-6");
  p.applyOverride("fluid.density=1000");
  for (const char* f : {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"}) {
    p.applyOverride(fmt::format("boundary.{}.type=wall", f));
    p.applyOverride(fmt::format("boundary.{}.velocity=[0,0,0]", f));
  }
  auto t0 = Clock::now();
  FluidSolver fluid(fluidCaseFromParameters(p));
  auto flag = [&](const char* name) {
    for (int k = 5; k < argc; ++k)
      if (std::string(argv[k]) == name) return true;
    return false;
  };
  dem::DemOptions o;
  o.closedFormSpheres = flag("exact");
  o.gravity = Vec3(0, 0, -9.81);
  o.referenceSpeed = 0.2;
  dem::DemSystem dem(o);
  dem::ContactShape sphere = dem::makeContactShape(
      "sphere", buildLevelSet(SphereShape{0.5 * D}, coupling::couplingResolution(cpd)), D / 16);
  sphere.sphereRadius = 0.5 * D;
  const int shape = dem.addShape(std::move(sphere));
  dem::Material m;
  m.density = 2500;
  const int mat = dem.addMaterial(m);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.1 * D, 0.1 * D);
  for (int k = 0; k < n; ++k) {
    const int i = k % perRow, j = (k / perRow) % perRow, l = k / (perRow * perRow);
    dem.addBody(shape, mat,
                Vec3((i + 0.5) * pitch + 0.25 * D + jitter(rng), (j + 0.5) * pitch + 0.25 * D + jitter(rng),
                     (l + 0.5) * pitch + 0.25 * D + jitter(rng)),
                dem::Quat::Identity());
  }
  const bool settle = flag("settle");
  if (settle)  // a closed box for the bodies too: the fluid walls do not stop them
    for (int a = 0; a < 3; ++a) {
      dem.addWall({dem::Wall::Kind::Plane, Vec3::Unit(a), Vec3::Zero(), {}, {}, mat});
      dem.addWall({dem::Wall::Kind::Plane, -Vec3::Unit(a), Vec3::Constant(cells * h), {}, {}, mat});
    }
  coupling::CoupledSystem coupled(fluid, dem, 1000);
  const double setup = std::chrono::duration<double>(Clock::now() - t0).count();
  // dt as `hfdib run` chooses it for a coupled case: at most a quarter of the rotational
  // relaxation time (rho_p / rho_f) R^2 / (15 nu), no body moving more than half a cell,
  // |v| dt + a dt^2 / 2 <= h / 2 with a = (1 - rho_f / rho_p) g ...
  const double dtTau = 0.25 * 2.5 * 0.25 * D * D / (15 * 1e-6);
  const double accel = (1 - 1000.0 / 2500.0) * 9.81;
  double fluidS = 0, forcingS = 0, total = 0;
  long sub = 0;
  for (int s = 0; s < steps; ++s) {
    double vmax = 0;
    for (const dem::RigidBody& b : dem.bodies()) vmax = std::max(vmax, b.state.velocity.norm());
    // ... and a fluid CFL number of 0.5 (the fluid keeps moving after the bodies stop).
    const Vec3d uf = fluid.maxVelocity();
    const double ufMax = std::max({uf[0], uf[1], uf[2], 1e-12});
    const double dt = std::min({dtTau, (-vmax + std::sqrt(vmax * vmax + accel * h)) / accel,
                                0.5 * h / ufMax});
    const auto ts = Clock::now();
    const int substeps = coupled.step(dt);
    sub += substeps;
    if (settle) {
      double speed = 0, zMean = 0;
      for (const dem::RigidBody& b : dem.bodies()) {
        speed = std::max(speed, b.state.velocity.norm());
        zMean += b.state.position.z() / dem.bodies().size();
      }
      if (s % 50 == 0)
        fmt::print("  step {} t {:.4f} s dt {:.2e} max speed {:.3e} m/s mean z {:.3f} mm, DEM sub-steps "
                   "{}, wall {:.0f} s\n", s, fluid.time(), dt, speed, 1e3 * zMean, substeps,
                   std::chrono::duration<double>(Clock::now() - t0).count());
      std::fflush(stdout);
      if (s > 10 && speed < 1e-3) {
        fmt::print("settled: step {}, t {:.4f} s, wall {:.0f} s\n", s, fluid.time(),
                   std::chrono::duration<double>(Clock::now() - t0).count());
        steps = s + 1;
        total += std::chrono::duration<double>(Clock::now() - ts).count();
        break;
      }
    }
    total += std::chrono::duration<double>(Clock::now() - ts).count();
    const StepStats& st = fluid.lastStep();
    fluidS += st.secondsTotal - st.secondsForcing;
    forcingS += st.secondsForcing;
  }
  const coupling::CoupledTimings& ct = coupled.timings();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  fmt::print("| spheres | cells/D | cells | threads | s per step | fluid | indicator | forcing | DEM "
             "| coupling share | DEM sub-steps per step | setup s | peak MiB |\n");
  fmt::print("| {} | {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.1f} % | {:.0f} | {:.1f} | {:.0f} |\n",
             n, cpd, static_cast<long>(cells) * cells * cells, threads, total / steps,
             fluidS / steps, ct.indicatorSeconds / steps, forcingS / steps, ct.demSeconds / steps,
             100 * (total - fluidS) / total, double(sub) / steps, setup, ru.ru_maxrss / 1024.0);
  return 0;
}

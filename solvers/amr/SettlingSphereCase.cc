#include "solvers/amr/SettlingSphereCase.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <memory>

#include "engine/Errors.h"
#include "solvers/amr/CompositeFluid.h"
#include "solvers/amr/MovingSphere.h"

namespace hfdib {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct Setup {
  std::array<int, 3> cells{};
  double h = 0;
  CompositeFluidSettings settings;
  std::array<BoundaryType, 6> types{};
};

Setup makeSetup(const SettlingSphereCase& c) {
  Setup s;
  s.h = c.diameter / c.cellsPerDiameter;
  for (int a = 0; a < 3; ++a) {
    s.cells[a] = int(std::lround(c.box[a] / s.h));
    if (std::abs(s.cells[a] * s.h - c.box[a]) > 1e-9 * c.box[a])
      throw InputError(fmt::format(
          "settling sphere: the box edge {} m is not a whole number of cells of {} m ({} cells "
          "per diameter)",
          c.box[a], s.h, c.cellsPerDiameter));
  }
  for (int f = 0; f < 6; ++f) {
    s.settings.faces[f].type = BoundaryType::Wall;
    s.types[f] = BoundaryType::Wall;
  }
  s.settings.viscosity = c.viscosity;
  s.settings.advection = c.advection;
  s.settings.pressureTolerance = 1e-8;
  s.settings.momentumTolerance = 1e-8;
  return s;
}

/// The fluid on a hierarchy whose level 0 covers bandCells + bufferCells around the sphere at x.
std::unique_ptr<CompositeFluid> fluidAround(const SettlingSphereCase& c, const Setup& s,
                                            const Vec3d& x) {
  auto band = sphereBandCriterion(x, 0.5 * c.diameter, s.h, (c.bandCells + c.bufferCells) * s.h);
  auto hier = AmrHierarchy::build(s.cells, {false, false, false}, s.h, c.levels, band);
  return std::make_unique<CompositeFluid>(std::make_shared<CompositeGrid>(hier, s.types),
                                          s.settings);
}

double distance(const Vec3d& a, const Vec3d& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

SettlingSphereResult runSettlingSphere(const SettlingSphereCase& c) {
  const auto t0 = Clock::now();
  const std::clock_t cpu0 = std::clock();
  const Setup s = makeSetup(c);
  if (!(c.bufferCells > 0) || !(c.bandCells >= 1))
    throw InputError(fmt::format("settling sphere: band {} and buffer {} cells (need band >= 1, "
                                 "buffer > 0)",
                                 c.bandCells, c.bufferCells));
  const double r = 0.5 * c.diameter;
  MovingSphere sphere(c.release, r, c.particleDensity, c.fluidDensity, {0, 0, -c.gravity});
  if (c.forcing != "volume" && c.forcing != "interpolated")
    throw InputError(fmt::format("settling sphere: forcing \"{}\" (allowed: volume, interpolated)",
                                 c.forcing));
  sphere.setForcingMode(c.forcing == "volume" ? SphereForcingMode::Volume
                                              : SphereForcingMode::Interpolated);
  Vec3d regridAt = c.release;
  auto fluid = fluidAround(c, s, regridAt);
  fluid->projectInitial();
  // Explicit coupling: dt at most a quarter of the rotational relaxation time (as the uniform
  // solver's validation) and the Courant number on the expected speed.
  const double tau = c.particleDensity / c.fluidDensity * r * r / (15 * c.viscosity);
  const double dt = std::min(0.25 * tau, c.courant * s.h / c.referenceSpeed);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(
      c.trajectoryCsv.empty() ? nullptr : std::fopen(c.trajectoryCsv.c_str(), "w"), &std::fclose);
  std::FILE* traj = file.get();
  if (!c.trajectoryCsv.empty() && !traj)
    throw InputError(fmt::format("settling sphere: cannot write {}", c.trajectoryCsv));
  if (traj) std::fprintf(traj, "t_s,z_m,w_m_s,leaves\n");
  SettlingSphereResult res;
  const auto t1 = Clock::now();
  res.setupSeconds = seconds(t0, t1);
  double leafSum = 0;
  while (sphere.centre()[2] > 1.5 * c.diameter && fluid->time() < c.endTime) {
    if (c.levels > 1 && distance(sphere.centre(), regridAt) > c.bufferCells * s.h) {
      const auto r0 = Clock::now();
      regridAt = sphere.centre();
      auto next = fluidAround(c, s, regridAt);
      next->regridFrom(*fluid);
      sphere.regridded(*fluid, *next);
      fluid = std::move(next);
      ++res.regrids;
      res.regridSeconds += seconds(r0, Clock::now());
    }
    const auto s0 = Clock::now();
    sphere.applyForcing(*fluid);
    fluid->step(dt);
    sphere.advance(*fluid, dt);
    res.stepSeconds += seconds(s0, Clock::now());
    ++res.steps;
    leafSum += double(fluid->grid().cellCount());
    res.maxSpeed = std::max(res.maxSpeed, -sphere.velocity()[2]);
    res.maxDivergence =
        std::max(res.maxDivergence, fluid->maxDivergence() * s.h / c.referenceSpeed);
    if (traj)
      std::fprintf(traj, "%.6g,%.8g,%.8g,%zu\n", fluid->time(), sphere.centre()[2],
                   -sphere.velocity()[2], fluid->grid().cellCount());
    if (!std::isfinite(sphere.velocity()[2]))
      throw SimulationError(fmt::format("settling sphere: velocity not finite at step {}",
                                        res.steps));
  }
  res.time = fluid->time();
  res.meanLeaves = res.steps ? leafSum / res.steps : 0;
  res.leavesPerLevel = fluid->grid().hierarchy().leavesPerLevel();
  res.cpuSeconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  return res;
}

SettlingSphereCase tenCate2002(const std::string& name) {
  // tencate2002_settling.csv: case, rho_f (kg/m^3), mu_f (Pa s), u_inf (m/s).
  struct Row { const char* name; double rhoF, mu, uInf; };
  constexpr Row kRows[] = {{"E1", 970, 0.373, 0.038}, {"E2", 965, 0.212, 0.060},
                           {"E3", 962, 0.113, 0.091}, {"E4", 960, 0.058, 0.128}};
  for (const Row& r : kRows)
    if (name == r.name) {
      SettlingSphereCase c;
      c.fluidDensity = r.rhoF;
      c.viscosity = r.mu / r.rhoF;
      c.referenceSpeed = r.uInf;
      return c;
    }
  throw InputError(fmt::format("ten Cate case \"{}\" (allowed: E1, E2, E3, E4)", name));
}

}  // namespace hfdib

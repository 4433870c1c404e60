#include "solvers/amr/AdaptiveRun.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "engine/AmrOutput.h"
#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/RunControl.h"
#include "engine/Version.h"
#include "solvers/RunOutput.h"
#include "solvers/amr/AdaptiveCheckpoint.h"
#include "solvers/amr/AdaptiveRunParts.h"
#include "solvers/amr/CompositeFluid.h"
#include "solvers/amr/Regrid.h"
#include "solvers/fluid/ParallelOps.h"

namespace hfdib {

void declareRefinementParameters(ParameterSet& p) {
  p.declareInt("refinement.levels", 1, 1, 6, "",
               "Levels of the adaptive fluid grid (cells h, 2h, 4h, ...; h = domain.size / "
               "domain.cells). 1: the uniform MAC solver. > 1: the composite-grid solver "
               "(docs/ADAPTIVE.md); domain.cells must then be multiples of 2^(levels - 1).");
  p.declareReal("refinement.band_cells", 4, 1, 64, "cells",
                "Width, in finest cells, of the finest-level band around the refined surfaces "
                "(refinement.walls).");
  p.declareBool("refinement.walls", false,
                "Refine a band of refinement.band_cells next to the no-slip walls and inlets of "
                "the box.");
  p.declareVec3("refinement.box_lo", {0, 0, 0}, -1e6, 1e6, "m",
                "Low corner of a box kept at the finest level (none while box_hi <= box_lo).");
  p.declareVec3("refinement.box_hi", {0, 0, 0}, -1e6, 1e6, "m",
                "High corner of the finest-level box.");
  p.declareReal("refinement.vorticity", 0, 0, 1e12, "1/s",
                "Keep the cells where |curl u| exceeds this at the finest level, following the "
                "flow: the grid is rebuilt every refinement.regrid_every steps and the state "
                "moved onto it (conservatively, then projected). 0: off.");
  p.declareInt("refinement.regrid_every", 10, 1, 1000000, "steps",
               "Steps between regrids when refinement.vorticity > 0.");
  p.declareBool("refinement.bodies", true,
                "Coupled runs (case.solver = \"coupled\"): refine a band of "
                "refinement.band_cells around every body's surface, following the bodies: the grid "
                "is rebuilt when a surface point may have moved refinement.buffer_cells.");
  p.declareReal("refinement.buffer_cells", 2, 0.25, 64, "cells",
                "Coupled runs: the finest level covers band_cells + buffer_cells around each "
                "body at a regrid, and the next regrid comes when a surface point may have moved "
                "buffer_cells (finest cells), so no body leaves its band of band_cells.");
}

bool adaptiveRequested(const ParameterSet& params) {
  return params.getInt("refinement.levels") > 1;
}

namespace adaptive {

AmrHierarchy::Criterion criterionFromParameters(const ParameterSet& params, const FluidCase& fc,
                                                bool bodiesRefined) {
  const double h = fc.voxelSize, band = params.getReal("refinement.band_cells") * h;
  const Vec3d lo = params.getVec3("refinement.box_lo"), hi = params.getVec3("refinement.box_hi");
  const bool box = hi[0] > lo[0] && hi[1] > lo[1] && hi[2] > lo[2];
  std::array<bool, 6> wall{};
  bool anyWall = false;
  if (params.getBool("refinement.walls"))
    for (int f = 0; f < 6; ++f) {
      wall[f] = fc.faces[f].type == BoundaryType::Wall || fc.faces[f].type == BoundaryType::Inlet;
      anyWall = anyWall || wall[f];
    }
  if (!box && !anyWall && params.getReal("refinement.vorticity") <= 0 && !bodiesRefined)
    throw InputError(fmt::format(
        "refinement.levels = {} but nothing is refined: set refinement.walls = true (with "
        "no-slip walls or inlets in the box), a refinement.box_lo < refinement.box_hi or "
        "refinement.vorticity > 0",
        params.getInt("refinement.levels")));
  const std::array<double, 3> L{fc.cells[0] * h, fc.cells[1] * h, fc.cells[2] * h};
  auto wallDistance = [=](const std::array<double, 3>& x) {
    double d = 1e300;
    for (int f = 0; f < 6; ++f)
      if (wall[f]) d = std::min(d, f % 2 ? L[f / 2] - x[f / 2] : x[f / 2]);
    return d;
  };
  auto nearWall = surfaceBandCriterion(wallDistance, h, band);
  return [=](int level, const Coord3& c) {
    const double s = h * double(1 << level);
    if (anyWall && nearWall(level, c)) return true;
    if (!box) return false;
    for (int a = 0; a < 3; ++a)
      if (!(c[a] * s < hi[a] && (c[a] + 1) * s > lo[a])) return false;
    return true;
  };
}

std::array<BoundaryType, 6> types(const FluidCase& fc) {
  std::array<BoundaryType, 6> t;
  for (int f = 0; f < 6; ++f) t[f] = fc.faces[f].type;
  return t;
}

CompositeFluidSettings settingsFromCase(const FluidCase& fc) {
  CompositeFluidSettings s;
  s.faces = fc.faces;
  s.viscosity = fc.viscosity;
  s.bodyForce = fc.bodyForce;
  s.advection = fc.advection;
  s.pressureTolerance = fc.pressureTolerance;
  s.momentumTolerance = fc.momentumTolerance;
  s.maxIterations = std::max(fc.pressureMaxIterations, fc.momentumMaxIterations);
  return s;
}

void setInitialField(CompositeFluid& fluid, const FluidCase& fc) {
  if (fc.initial == "taylor_green") {
    const AmrHierarchy& h = fluid.grid().hierarchy();
    const double kx = 2 * M_PI / (fc.cells[0] * fc.voxelSize);
    const double ky = 2 * M_PI / (fc.cells[1] * fc.voxelSize);
    for (size_t c = 0; c < h.leafCount(); ++c) {
      const auto x = h.centre(c);
      fluid.velocity()[0][c] = fc.initialVelocity * std::sin(kx * x[0]) * std::cos(ky * x[1]);
      fluid.velocity()[1][c] = -fc.initialVelocity * std::cos(kx * x[0]) * std::sin(ky * x[1]);
    }
  }
  fluid.projectInitial();
}

Vec3d maxSpeeds(const CompositeFluid& fluid) {
  Vec3d m{0, 0, 0};
  const size_t n = fluid.grid().cellCount();
  for (int a = 0; a < 3; ++a)
    m[a] = parallelMax(n, [&](size_t c) { return std::abs(fluid.velocity()[a][c]); });
  return m;
}

double timeStep(const TimeControl& tc, const FluidCase& fc, const Vec3d& m, double timeLeft) {
  double dt = tc.dtFixed;
  if (dt <= 0) {
    double speed = m[0] + m[1] + m[2];
    for (const auto& f : fc.faces)
      speed = std::max(speed, std::abs(f.velocity[0]) + std::abs(f.velocity[1]) +
                                  std::abs(f.velocity[2]));
    dt = speed > 0 ? tc.cfl * fc.voxelSize / speed : tc.dtMax;
    dt = std::min(dt, tc.diffusionMax * fc.voxelSize * fc.voxelSize / fc.viscosity);
  }
  dt = std::min({dt, tc.dtMax, timeLeft});
  if (!std::isfinite(dt) || dt <= 0)
    throw SimulationError(fmt::format("adaptive run: time step {} (not finite or not positive)", dt));
  return dt;
}

double kineticEnergy(const CompositeFluid& fluid, double density) {
  const auto& vol = fluid.grid().volumes();
  const auto& u = fluid.velocity();
  return deterministicSum(vol.size(), [&](size_t c) {
    return 0.5 * density * vol[c] * (u[0][c] * u[0][c] + u[1][c] * u[1][c] + u[2][c] * u[2][c]);
  });
}

std::string writeFields(const CompositeFluid& fluid, const FluidCase& fc, const std::string& dir,
                        int& snapshot, const std::vector<ScalarFieldRef>& extra) {
  const std::string path = fmt::format("{}/fields_{:05d}.vdb", dir, snapshot++);
  std::vector<double> p = fluid.pressure();
  for (double& v : p) v *= fc.density;
  const auto& u = fluid.velocity();
  std::vector<ScalarFieldRef> scalars{{"pressure", &p}};
  scalars.insert(scalars.end(), extra.begin(), extra.end());
  writeAmrVdb(path, fluid.grid().hierarchy(), scalars,
              {{"velocity", {&u[0], &u[1], &u[2]}}});
  return path;
}

void logGrid(const AmrHierarchy& h, const CompositeGrid& grid, const FluidCase& fc) {
  std::string per;
  for (size_t n : h.leavesPerLevel()) per += fmt::format(" {}", n);
  const size_t uniform = size_t(fc.cells[0]) * fc.cells[1] * fc.cells[2];
  logger().info("composite grid: {} leaves (per level, finest first:{}), {:.1f}x fewer than the "
                "uniform {} x {} x {}; {} faces",
                h.leafCount(), per, double(uniform) / h.leafCount(), fc.cells[0], fc.cells[1],
                fc.cells[2], grid.faces().size());
}

void checkCase(const ParameterSet& params, const RunOptions& options, const FluidCase& fc,
               const TimeControl& tc) {
  if (!options.restartPath.empty() && params.getString("case.solver") != "fluid")
    throw InputError("--restart: coupled runs on the adaptive grid (refinement.levels > 1) have "
                     "no checkpoints yet");
  if (fc.region != "box")
    throw InputError(fmt::format("domain.region = \"{}\": adaptive-grid runs (refinement.levels "
                                 "> 1) support the box only",
                                 fc.region));
  if (tc.endTime <= 0 && tc.maxSteps == 0)
    throw InputError("time.end = 0 and time.max_steps = 0: nothing to run");
  const int levels = int(params.getInt("refinement.levels"));
  const int unit = 1 << (levels - 1);
  for (int a = 0; a < 3; ++a)
    if (fc.cells[a] % unit != 0)
      throw InputError(fmt::format(
          "domain.cells = [{}, {}, {}]: with refinement.levels = {} each count must be a "
          "multiple of 2^(levels - 1) = {} ({} along {} is not)",
          fc.cells[0], fc.cells[1], fc.cells[2], levels, unit, fc.cells[a], "xyz"[a]));
}

}  // namespace adaptive

using namespace adaptive;

RunSummary runAdaptiveCase(const ParameterSet& params, const RunOptions& options) {
  const FluidCase fc = fluidCaseFromParameters(params);
  const TimeControl tc = timeControlFromParameters(params);
  const OutputControl oc = outputControlFromParameters(params);
  checkCase(params, options, fc, tc);
  const int levels = int(params.getInt("refinement.levels"));
  logger().info("HFDIB-VDB {} | case {} | adaptive grid, {} levels", HFDIB_VERSION,
                options.caseSource, levels);
  const std::array<bool, 3> periodic{fc.periodic(0), fc.periodic(1), fc.periodic(2)};
  const auto staticCriterion = criterionFromParameters(params, fc, false);
  const bool restarted = !options.restartPath.empty();
  int snapshot = 0;
  double nextSnapshot = oc.fieldsInterval > 0 ? oc.fieldsInterval : 1e300;
  std::unique_ptr<CompositeFluid> fluidPtr;
  if (restarted) {
    fluidPtr = readAdaptiveCheckpoint(options.restartPath, fc.cells, periodic, fc.voxelSize,
                                      levels, types(fc), settingsFromCase(fc), snapshot,
                                      nextSnapshot);
    logger().info("restarted from {} at step {}, t = {:.6g} s", options.restartPath,
                  fluidPtr->steps(), fluidPtr->time());
  } else {
    auto h = AmrHierarchy::build(fc.cells, periodic, fc.voxelSize, levels, staticCriterion);
    fluidPtr = std::make_unique<CompositeFluid>(std::make_shared<CompositeGrid>(h, types(fc)),
                                                settingsFromCase(fc));
    setInitialField(*fluidPtr, fc);
  }
  auto hier = fluidPtr->grid().hierarchyPtr();
  logGrid(*hier, fluidPtr->grid(), fc);
  RunSummary summary;
  summary.fluidCells = hier->leafCount();
  const double vorticity = params.getReal("refinement.vorticity");
  const long regridEvery = params.getInt("refinement.regrid_every");
  double regridSeconds = 0;
  int regrids = 0;
  // Rebuilds the grid on the static criteria and the current vorticity, and moves the state.
  auto regrid = [&]() {
    const auto t0 = std::chrono::steady_clock::now();
    fluidPtr = regridOnVorticity(*fluidPtr, staticCriterion, vorticity, types(fc),
                                 settingsFromCase(fc));
    const auto h = fluidPtr->grid().hierarchyPtr();
    hier = h;
    regridSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++regrids;
    logger().debug("regrid at step {}: {} leaves", fluidPtr->steps(), h->leafCount());
  };
  if (options.dryRun) {
    logger().info("dry run: case is valid");
    return summary;
  }
  const std::string& dir = options.outputDir;
  detail::prepareRunFolder(params, options);
  if (oc.xdmf) logger().info("adaptive runs write VDB snapshots only (output.xdmf is ignored)");
  CsvSeries series(dir + "/series.csv",
                   {"step", "time", "dt", "cfl", "kinetic_energy", "max_divergence_h_over_U",
                    "pressure_iterations", "momentum_iterations", "leaves"},
                   restarted);
  ProgressReporter progress(tc.endTime);
  const double h = fc.voxelSize;
  const std::string checkpointPath = dir + "/checkpoint.bin";
  auto lastCheckpoint = std::chrono::steady_clock::now();
  std::string lastGood = "none";
  Vec3d m = maxSpeeds(*fluidPtr);
  while (!(tc.maxSteps > 0 && fluidPtr->steps() >= tc.maxSteps) &&
         tc.endTime - fluidPtr->time() > 1e-12 * std::max(1.0, tc.endTime)) {
    if (vorticity > 0 && fluidPtr->steps() > 0 && fluidPtr->steps() % regridEvery == 0) regrid();
    CompositeFluid& fluid = *fluidPtr;
    const double U = detail::referenceSpeed(fc, m);
    const double dt = timeStep(tc, fc, m, tc.endTime - fluid.time());
    std::array<std::vector<double>, 3> before;
    if (tc.steadyTolerance > 0) before = fluid.velocity();
    try {
      fluid.step(dt);
    } catch (const SimulationError& e) {
      throw SimulationError(fmt::format("{} (t = {:.6g} s); stopping. Last good snapshot: {}. "
                                        "Reduce time.cfl or time.dt_fixed.",
                                        e.what(), fluid.time(), lastGood));
    }
    m = maxSpeeds(fluid);
    const double cfl = (m[0] + m[1] + m[2]) * dt / h;
    const double div = fluid.maxDivergence() * h / U;
    if (fluid.steps() % oc.seriesEvery == 0)
      series.append({double(fluid.steps()), fluid.time(), dt, cfl,
                     kineticEnergy(fluid, fc.density), div,
                     double(fluid.lastPressureIterations()),
                     double(fluid.lastMomentumIterations()), double(hier->leafCount())});
    if (fluid.steps() % oc.progressEvery == 0)
      progress.report(fluid.steps(), fluid.time(), dt, cfl, div, fluid.lastPressureIterations());
    if (fluid.time() >= nextSnapshot - 1e-12 * nextSnapshot) {
      lastGood = writeFields(fluid, fc, dir, snapshot);
      nextSnapshot += oc.fieldsInterval;
    }
    if (oc.checkpointSeconds > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - lastCheckpoint).count() >=
            oc.checkpointSeconds) {
      writeAdaptiveCheckpoint(checkpointPath, fluid, snapshot, nextSnapshot);
      lastCheckpoint = std::chrono::steady_clock::now();
      logger().info("checkpoint written at step {} ({})", fluid.steps(), checkpointPath);
    }
    if (tc.steadyTolerance > 0) {  // max |du| / dt h / U^2, as the uniform solver
      double change = 0;
      for (int a = 0; a < 3; ++a)
        change = std::max(change, parallelMax(before[a].size(), [&](size_t c) {
                            return std::abs(fluid.velocity()[a][c] - before[a][c]);
                          }));
      if (change / dt * h / (U * U) < tc.steadyTolerance) {
        logger().info("steady state reached at step {} (t = {:.6g} s)", fluid.steps(),
                      fluid.time());
        break;
      }
    }
  }
  const CompositeFluid& fluid = *fluidPtr;
  lastGood = writeFields(fluid, fc, dir, snapshot);
  if (oc.checkpointSeconds > 0)
    writeAdaptiveCheckpoint(checkpointPath, fluid, snapshot, nextSnapshot);
  summary.steps = fluid.steps();
  summary.time = fluid.time();
  summary.wallSeconds = progress.wallSeconds();
  if (regrids > 0)
    logger().info("{} regrids (every {} steps on |curl u| > {:.4g} 1/s), {:.2f} s: {:.1f} % of "
                  "the run; {} leaves at the end",
                  regrids, regridEvery, vorticity, regridSeconds,
                  100 * regridSeconds / std::max(1e-9, summary.wallSeconds), hier->leafCount());
  logger().info("done: {} steps, t = {:.6g} s, wall {:.2f} s ({:.3f} us per leaf per step); "
                "fields in {}",
                summary.steps, summary.time, summary.wallSeconds,
                summary.steps ? 1e6 * summary.wallSeconds / double(summary.steps) /
                                    double(hier->leafCount())
                              : 0.0,
                lastGood);
  return summary;
}

}  // namespace hfdib

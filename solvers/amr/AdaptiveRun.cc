#include "solvers/amr/AdaptiveRun.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/AmrOutput.h"
#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/RunControl.h"
#include "engine/Version.h"
#include "solvers/RunOutput.h"
#include "solvers/amr/CompositeFluid.h"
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
}

bool adaptiveRequested(const ParameterSet& params) {
  return params.getInt("refinement.levels") > 1;
}

namespace {

AmrHierarchy::Criterion criterionFromParameters(const ParameterSet& params, const FluidCase& fc) {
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
  if (!box && !anyWall)
    throw InputError(fmt::format(
        "refinement.levels = {} but nothing is refined: set refinement.walls = true (with "
        "no-slip walls or inlets in the box) or a refinement.box_lo < refinement.box_hi",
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

}  // namespace

RunSummary runAdaptiveCase(const ParameterSet& params, const RunOptions& options) {
  if (!options.restartPath.empty())
    throw InputError("--restart: adaptive-grid runs (refinement.levels > 1) have no "
                     "checkpoints yet");
  const FluidCase fc = fluidCaseFromParameters(params);
  if (fc.region != "box")
    throw InputError(fmt::format("domain.region = \"{}\": adaptive-grid runs (refinement.levels "
                                 "> 1) support the box only",
                                 fc.region));
  const TimeControl tc = timeControlFromParameters(params);
  const OutputControl oc = outputControlFromParameters(params);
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

  logger().info("HFDIB-VDB {} | case {} | adaptive grid, {} levels", HFDIB_VERSION,
                options.caseSource, levels);
  auto hier = AmrHierarchy::build(fc.cells, {fc.periodic(0), fc.periodic(1), fc.periodic(2)},
                                  fc.voxelSize, levels, criterionFromParameters(params, fc));
  auto grid = std::make_shared<CompositeGrid>(hier, types(fc));
  CompositeFluidSettings s;
  s.faces = fc.faces;
  s.viscosity = fc.viscosity;
  s.bodyForce = fc.bodyForce;
  s.advection = fc.advection;
  s.pressureTolerance = fc.pressureTolerance;
  s.momentumTolerance = fc.momentumTolerance;
  s.maxIterations = std::max(fc.pressureMaxIterations, fc.momentumMaxIterations);
  CompositeFluid fluid(grid, s);
  const auto per = hier->leavesPerLevel();
  std::string perText;
  for (size_t l = 0; l < per.size(); ++l) perText += fmt::format(" {}", per[l]);
  const size_t uniformCells = size_t(fc.cells[0]) * fc.cells[1] * fc.cells[2];
  logger().info("composite grid: {} leaves (per level, finest first:{}), {:.1f}x fewer than the "
                "uniform {} x {} x {}; {} faces",
                hier->leafCount(), perText, double(uniformCells) / hier->leafCount(), fc.cells[0],
                fc.cells[1], fc.cells[2], grid->faces().size());
  RunSummary summary;
  summary.fluidCells = hier->leafCount();
  if (fc.initial == "taylor_green") {
    const double kx = 2 * M_PI / (fc.cells[0] * fc.voxelSize);
    const double ky = 2 * M_PI / (fc.cells[1] * fc.voxelSize);
    for (size_t c = 0; c < hier->leafCount(); ++c) {
      const auto x = hier->centre(c);
      fluid.velocity()[0][c] = fc.initialVelocity * std::sin(kx * x[0]) * std::cos(ky * x[1]);
      fluid.velocity()[1][c] = -fc.initialVelocity * std::cos(kx * x[0]) * std::sin(ky * x[1]);
    }
  }
  fluid.projectInitial();
  if (options.dryRun) {
    logger().info("dry run: case is valid");
    return summary;
  }
  const std::string& dir = options.outputDir;
  detail::prepareRunFolder(params, options);
  CsvSeries series(dir + "/series.csv",
                   {"step", "time", "dt", "cfl", "kinetic_energy", "max_divergence_h_over_U",
                    "pressure_iterations", "momentum_iterations"});
  int snapshot = 0;
  auto writeFields = [&]() {
    const std::string path = fmt::format("{}/fields_{:05d}.vdb", dir, snapshot++);
    std::vector<double> p = fluid.pressure();
    for (double& v : p) v *= fc.density;
    const auto& u = fluid.velocity();
    writeAmrVdb(path, *hier, {{"pressure", &p}}, {{"velocity", {&u[0], &u[1], &u[2]}}});
    return path;
  };
  ProgressReporter progress(tc.endTime);
  const double h = fc.voxelSize;
  double nextSnapshot = oc.fieldsInterval > 0 ? oc.fieldsInterval : 1e300;
  std::string lastGood = "none";
  const auto& vol = grid->volumes();
  auto maxSpeeds = [&]() {
    Vec3d m{0, 0, 0};
    for (int a = 0; a < 3; ++a)
      m[a] = parallelMax(hier->leafCount(), [&](size_t c) { return std::abs(fluid.velocity()[a][c]); });
    return m;
  };
  Vec3d m = maxSpeeds();
  while (!(tc.maxSteps > 0 && fluid.steps() >= tc.maxSteps) &&
         tc.endTime - fluid.time() > 1e-12 * std::max(1.0, tc.endTime)) {
    const double U = detail::referenceSpeed(fc, m);
    double dt = tc.dtFixed;
    if (dt <= 0) {
      double speed = m[0] + m[1] + m[2];
      for (const auto& f : fc.faces)
        speed = std::max(speed, std::abs(f.velocity[0]) + std::abs(f.velocity[1]) +
                                    std::abs(f.velocity[2]));
      dt = speed > 0 ? tc.cfl * h / speed : tc.dtMax;
      dt = std::min(dt, tc.diffusionMax * h * h / fc.viscosity);
    }
    dt = std::min({dt, tc.dtMax, tc.endTime - fluid.time()});
    try {
      fluid.step(dt);
    } catch (const SimulationError& e) {
      throw SimulationError(fmt::format("{} (t = {:.6g} s); stopping. Last good snapshot: {}. "
                                        "Reduce time.cfl or time.dt_fixed.",
                                        e.what(), fluid.time(), lastGood));
    }
    m = maxSpeeds();
    const double cfl = (m[0] + m[1] + m[2]) * dt / h;
    const double div = fluid.maxDivergence() * h / U;
    if (fluid.steps() % oc.seriesEvery == 0) {
      double ke = 0;
      for (size_t c = 0; c < vol.size(); ++c)
        for (int a = 0; a < 3; ++a) ke += 0.5 * fc.density * vol[c] * std::pow(fluid.velocity()[a][c], 2);
      series.append({double(fluid.steps()), fluid.time(), dt, cfl, ke, div,
                     double(fluid.lastPressureIterations()),
                     double(fluid.lastMomentumIterations())});
    }
    if (fluid.steps() % oc.progressEvery == 0)
      progress.report(fluid.steps(), fluid.time(), dt, cfl, div, fluid.lastPressureIterations());
    if (fluid.time() >= nextSnapshot - 1e-12 * nextSnapshot) {
      lastGood = writeFields();
      nextSnapshot += oc.fieldsInterval;
    }
  }
  lastGood = writeFields();
  summary.steps = fluid.steps();
  summary.time = fluid.time();
  summary.wallSeconds = progress.wallSeconds();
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

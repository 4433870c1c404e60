// The coupled run behind `hfdib run` (case.solver = "coupled"): set-up and checks, the time
// step, the loop and its outputs (series.csv, bodies.csv, body_names.csv, fields_NNNNN.*).
#include "run/CoupledRun.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <regex>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/RunControl.h"
#include "engine/Version.h"
#include "run/BodySeries.h"
#include "run/RunOutput.h"
#include "run/StepRule.h"
#include "run/TimeLoop.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/dem/DemCase.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib {
namespace fs = std::filesystem;

void declareCoupledParameters(ParameterSet& p) {
  p.declareReal("coupling.max_body_cells", 0.5, 0.01, 2.0, "cells",
                "Coupled runs, automatic step (time.dt_fixed = 0): the farthest a body may travel "
                "in one fluid step, in fluid cells: (v + omega r) dt + a dt^2 / 2 with v, omega "
                "its speeds, r its bounding radius and a the buoyancy-reduced gravity (1 - rho_f "
                "/ rho_p) g; applied besides time.cfl and time.dt_max.");
  p.declareReal("coupling.diffusion_max", detail::kCouplingDiffusionDefault, 0.01,
                detail::kCouplingDiffusionMax, "-",
                "Coupled runs, automatic step: at most this viscous number nu dt / h^2 (besides "
                "time.diffusion_max, which fluid runs use alone). The forcing reaches its steady "
                "state over steps, at a rate of about 1 / (nu dt / h^2) per step: in Stokes flow "
                "through a dense array of spheres the drag is steady within 0.1 % after 200 steps "
                "at 4, 400 steps at 16, is 1.4 % off after 400 steps at 100 and diverges at 1000 "
                "(docs/VALIDATION.md). A time.dt_fixed above 16 is refused.");
  p.declareReal("coupling.virtual_mass", coupling::CoupledSystem::kDefaultVirtualMass, 0.0, 20.0, "-",
                "Coupled runs: the virtual-mass coefficient C of the body update (Schwarz, Kempe "
                "& Froehlich 2015): C rho_f V (a* - dU/dt) is added to each free body's equation, "
                "a* its acceleration over the previous step, which stabilises bodies near or "
                "below the fluid's density; 0 switches it off (docs/METHOD.md).");
  p.declareChoice("coupling.body_update", "explicit", {"explicit", "implicit"},
                  "Coupled runs: how free bodies move with the fluid. explicit: the forcing drives "
                  "the fluid towards each body's velocity at the start of the step and the body "
                  "then takes the load this gave (with coupling.virtual_mass). implicit: the "
                  "forcing drives the fluid towards the velocity the body has at the end of the "
                  "step, solved together with the load (no lag between body and fluid; "
                  "coupling.virtual_mass is not used; docs/METHOD.md).");
  p.declareReal("coupling.relaxation_fraction", 0.25, 0.01, 8.0, "-",
                "Coupled runs, automatic step: at most this fraction of the shortest rotational "
                "relaxation time (rho_p / rho_f) r^2 / (15 nu) of a free body (r: its "
                "volume-equivalent radius). Steps above 1 of it (2 with coupling.virtual_mass = "
                "0, 8 with coupling.body_update = \"implicit\") are unstable or inaccurate and "
                "refused (a fixed time.dt_fixed there is an input error); the validation cases "
                "use 0.25, the rheometer 0.5 (2 is stable there with the implicit update but "
                "16 % low in eta_r at phi = 0.3).");
  p.declareBool("coupling.static_cells_inactive", true,
                "Coupled runs: cells deeper than 1.5 fluid cells inside a fixed body are left out of "
                "the fluid grid (no unknowns; the band around its surface keeps lambda and the "
                "forcing, and its force adds the pressure on the walls of the core). false: the "
                "fictitious domain everywhere, as for moving bodies.");
  p.declareBool("coupling.lubrication", false,
                "Coupled runs: sub-grid lubrication between near-contacting surfaces (the normal "
                "squeeze force 6 pi mu R*^2 v_n (1/h - 1/h_c) below the cut-off gap h_c, which "
                "the grid does not resolve; solvers/dem/Lubrication.h, docs/RHEOLOGY.md).");
  p.declareReal("coupling.lubrication_cutoff", 0.75, 0.1, 4.0, "cells",
                "Coupled runs with coupling.lubrication: the cut-off gap h_c in fluid cells. 0.75 "
                "(= coupling.gap_full_cells) is calibrated on a sphere settling onto a plane at 8 "
                "cells/D: within 10 % of Brenner's exact drag from h = 1.5 a to 0.02 a; between "
                "two spheres within 5.2 % of the exact resistance below 0.5 cells of gap "
                "(docs/VALIDATION.md).");
  p.declareReal("coupling.gap_free_cells", 0.25, 0.0, 4.0, "cells",
                "Coupled runs: faces closer than this to another solid surface are not forced; "
                "their forcing grows linearly to full weight at coupling.gap_full_cells. The "
                "distance is the face's from a no-slip box wall, or half the gap across the face "
                "between two bodies. Without the fade the faces of a sub-cell gap, forced towards "
                "both surfaces, block the squeeze flow (a sphere stopped 0.33 cells from a "
                "plane; two spheres 0.4 cells apart met 3.7x their exact resistance). 0 and 0: "
                "off.");
  p.declareReal("coupling.gap_full_cells", 0.75, 0.0, 4.0, "cells",
                "Coupled runs: the distance from another solid surface beyond which faces are "
                "forced at full weight (see coupling.gap_free_cells; must exceed it).");
  p.declareReal("coupling.lubrication_min_gap", 0.005, 1e-4, 0.1, "-",
                "Coupled runs with coupling.lubrication: the gap below which the force saturates "
                "(roughness), as a fraction of the effective radius R*.");
  p.declareBool("coupling.lubrication_tangential", false,
                "Coupled runs with coupling.lubrication and coupling.body_update = \"implicit\": "
                "also the tangential and rotational lubrication of the gap, the log(h_c / h) "
                "terms of the two-sphere resistance (Jeffrey & Onishi 1984; at a wall Goldman, "
                "Cox & Brenner 1967), below their own cut-off "
                "coupling.lubrication_tangential_cutoff (solvers/dem/GapResistance.h). For "
                "non-spherical bodies the bounding radii stand in for the local ones. Off: at "
                "phi = 0.3-0.4 it overshoots the KD band (docs/VALIDATION.md).");
  p.declareReal("coupling.lubrication_tangential_cutoff", 0.5, 0.05, 4.0, "cells",
                "Coupled runs with coupling.lubrication_tangential: the cut-off gap of the "
                "tangential terms in fluid cells. The resolved flow, with the forcing's fade, "
                "carries the tangential resistance closer to contact than the squeeze. 0.5 is "
                "fitted on a sphere sliding along a wall at 8 cells/D (0.44-0.51 cells from gaps "
                "of 0.4-0.1 cells; then within 3 % of Goldman, Cox & Brenner; "
                "docs/VALIDATION.md). Between two bodies: "
                "coupling.lubrication_tangential_cutoff_pair.");
  p.declareReal("coupling.lubrication_tangential_cutoff_pair", 1.0, 0.05, 4.0, "cells",
                "Coupled runs with coupling.lubrication_tangential: the tangential terms' cut-off "
                "gap between two bodies, in fluid cells. 1.0 is fitted on two spheres sliding "
                "past and rolling against each other at 8 cells/D (0.94-1.07 cells from gaps of "
                "0.4-0.1 cells for the sliding force and the couples; then within 5 % of the "
                "exact two-sphere resistance; docs/VALIDATION.md). The forcing's fade between "
                "two surfaces frees more of the gap than at a wall.");
}

CouplingParameters couplingParameters(const ParameterSet& p) {
  CouplingParameters c;
  c.maxBodyCells = p.getReal("coupling.max_body_cells");
  c.relaxationFraction = p.getReal("coupling.relaxation_fraction");
  c.diffusionMax = p.getReal("coupling.diffusion_max");
  c.virtualMass = p.getReal("coupling.virtual_mass");
  c.implicitUpdate = p.getString("coupling.body_update") == "implicit";
  c.staticCellsInactive = p.getBool("coupling.static_cells_inactive");
  c.gapFreeCells = p.getReal("coupling.gap_free_cells");
  c.gapFullCells = p.getReal("coupling.gap_full_cells");
  c.lubrication = p.getBool("coupling.lubrication");
  c.lubricationCutoffCells = p.getReal("coupling.lubrication_cutoff");
  c.lubricationMinGap = p.getReal("coupling.lubrication_min_gap");
  c.lubricationTangential = p.getBool("coupling.lubrication_tangential");
  c.tangentialCutoffCells = p.getReal("coupling.lubrication_tangential_cutoff");
  c.tangentialCutoffPairCells = p.getReal("coupling.lubrication_tangential_cutoff_pair");
  return c;
}

dem::LubricationOptions CouplingParameters::lubricationFor(double dynamicViscosity,
                                                           double voxelSize) const {
  dem::LubricationOptions o{dynamicViscosity, lubricationCutoffCells * voxelSize,
                            lubricationMinGap, lubricationTangential,
                            tangentialCutoffCells * voxelSize};
  o.pairTangentialCutoff = tangentialCutoffPairCells * voxelSize;
  return o;
}

dem::LubricationOptions lubricationOptions(const ParameterSet& p, double dynamicViscosity,
                                           double voxelSize) {
  return couplingParameters(p).lubricationFor(dynamicViscosity, voxelSize);
}

namespace detail {

/// The coupling's messages name bodies by index ("body 3"); this names them by their table
/// ("body.ball", "pour.grains[3]"), with where the body was given in front and the keys of the
/// densities at the end if withWhere.
std::string nameBodies(const std::string& message, const dem::DemCase& dc, bool withWhere) {
  static const std::regex body("body ([0-9]+)");
  std::smatch m;
  if (!std::regex_search(message, m, body)) return message;
  const size_t i = std::stoul(m[1].str());
  if (i >= dc.bodies().size()) return message;
  const dem::DemBodyInfo& info = dc.bodies()[i];
  const std::string named = m.prefix().str() + info.name + m.suffix().str();
  if (!withWhere) return named;
  return info.where + named +
         fmt::format(" (rho_p: material.{}.density, rho_f: fluid.density)", info.material);
}

/// Gravity acts on the bodies only (weight in the DEM, buoyancy from the coupling).
void checkNoFluidGravity(const ParameterSet& p, const FluidCase& fc) {
  const Vec3d g = p.getVec3("dem.gravity"), f = fc.bodyForce;
  const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (gn == 0) return;
  const double along = (f[0] * g[0] + f[1] * g[1] + f[2] * g[2]) / gn;
  if (std::abs(along) <= 1e-12 * gn) return;
  throw InputError(p.originPrefix("fluid.body_force") +
                   fmt::format("fluid.body_force = [{}, {}, {}] has a component {:.4g} m/s^2 along "
                               "dem.gravity = [{}, {}, {}]: in a coupled run gravity acts on the "
                               "bodies only (their weight and the buoyancy -rho_f V g), the fluid "
                               "pressure is the dynamic one (docs/METHOD.md, 'Immersed bodies'); "
                               "set fluid.body_force to 0 along gravity",
                               f[0], f[1], f[2], along, g[0], g[1], g[2]));
}

dem::ShapeResolution couplingShapes(double h, double bandCells) {
  return [h, bandCells](double smallest) {
    const double across = smallest / h;
    if (!(across >= 2))
      throw InputError(fmt::format(
          "its smallest dimension {:.4g} m is {:.3g} fluid cells of {:.4g} m; a coupled body needs "
          "at least 2 cells across (6 or more for its drag, docs/VALIDATION.md): refine "
          "domain.cells or enlarge the shape",
          smallest, across, h));
    LevelSetResolution res = coupling::couplingResolution(across);
    res.halfWidthVoxels = std::max(res.halfWidthVoxels, 2 * bandCells);  // voxels of h / 2
    return res;
  };
}

double travelLimitedStep(double v, double a, double reach) {
  // v t + a t^2 / 2 = reach, in the form without cancellation (also for a = 0).
  const double denominator = v + std::sqrt(v * v + 2 * a * reach);
  return denominator > 0 ? 2 * reach / denominator : 1e300;
}

/// Every shape's band covers the cell half-diagonal; every body starts inside the fluid box.
void checkCoupledGeometry(const ParameterSet& p, const FluidCase& fc, const dem::DemCase& dc) {
  const double h = fc.voxelSize, reach = 0.5 * std::sqrt(3.0) * h;
  const dem::DemSystem& dem = dc.system();
  for (const dem::ContactShape& s : dem.shapes())
    if (s.levelSet.halfWidth() < reach) {
      const std::string o = p.groupOrigin("shape", s.name);
      throw InputError(fmt::format(
          "{}[shape.{}]: its level-set narrow band ({:.3g} m) is narrower than the fluid cell "
          "half-diagonal sqrt(3)/2 h = {:.3g} m that the coupling needs (a vdb shape keeps its "
          "voxels: write it with a band of at least 2 h = {:.3g} m)",
          o.empty() ? "" : o + ": ", s.name, s.levelSet.halfWidth(), reach, 2 * h));
    }
  for (size_t i = 0; i < dem.bodies().size(); ++i) {
    const Vec3& x = dem.bodies()[i].state.position;
    for (int a = 0; a < 3; ++a)
      if (!(x[a] > 0 && x[a] < fc.cells[a] * h))
        throw InputError(fmt::format(
            "{}{}: its centre [{}, {}, {}] m is outside the fluid box [0, {}] x [0, {}] x [0, {}] m "
            "(domain.size)",
            dc.bodies()[i].where, dc.bodies()[i].name, x[0], x[1], x[2],
            fc.cells[0] * h, fc.cells[1] * h, fc.cells[2] * h));
  }
  checkBodiesInsideFaces(fc, dc);
}

void checkBodiesInsideFaces(const FluidCase& fc, const dem::DemCase& dc) {
  const dem::DemSystem& dem = dc.system();
  const double h = fc.voxelSize;
  for (size_t i = 0; i < dem.bodies().size(); ++i) {
    const dem::RigidBody& body = dem.bodies()[i];
    const dem::ContactShape& shape = dem.shapes()[body.shape];
    // The body's farthest reach beyond each face: its surface points (an exact sphere: its
    // radius), in the world frame.
    std::array<double, 6> beyond{};
    beyond.fill(-1e300);
    auto reach = [&](const Vec3& x) {
      for (int a = 0; a < 3; ++a) {
        beyond[2 * a] = std::max(beyond[2 * a], -x[a]);
        beyond[2 * a + 1] = std::max(beyond[2 * a + 1], x[a] - fc.cells[a] * h);
      }
    };
    if (shape.sphereRadius > 0) {
      for (int a = 0; a < 3; ++a)
        for (const double side : {-1.0, 1.0})
          reach(body.state.position + side * shape.sphereRadius * Vec3::Unit(a));
    } else {
      for (const SurfacePoint& sp : shape.points)
        reach(body.state.position + body.state.orientation * sp.position_m);
    }
    for (int f = 0; f < 6; ++f) {
      if (fc.faces[f].type == BoundaryType::Periodic) continue;
      // A body may touch the face, or press into it by a contact's overlap (the rheometer's
      // seeding leaves up to 0.002 cells against its plates): a tenth of a cell, which the grid
      // does not resolve, is allowed; a body through the face is refused.
      if (beyond[f] <= kFaceOverlapCells * h) continue;
      // A fixed body that a driver marks as cut by the box (a filter wall cut by the domain)
      // may reach through a no-slip face: the part beyond it is solid either way.
      if (dc.bodies()[i].cutByBox && body.kind == dem::BodyKind::Fixed &&
          fc.faces[f].type == BoundaryType::Wall)
        continue;
      throw InputError(fmt::format(
          "{}{}: it reaches {:.4g} m ({:.3g} fluid cells) through the box face boundary.{} "
          "(a {} face): a coupled body must start inside the fluid box. Move it at least that "
          "far in, or make the face periodic",
          dc.bodies()[i].where, dc.bodies()[i].name, beyond[f], beyond[f] / h, kFaceNames[f],
          fc.faces[f].type == BoundaryType::Wall    ? "no-slip wall"
          : fc.faces[f].type == BoundaryType::Inlet ? "velocity inlet"
                                                    : "pressure outlet"));
    }
  }
}

double diffusionLimitedStep(const FluidCase& fc, double diffusionMax) {
  return fc.kinematicViscosity > 0 ? diffusionMax * fc.voxelSize * fc.voxelSize / fc.kinematicViscosity : 1e300;
}

void checkFixedStepDiffusion(const ParameterSet& p, const FluidCase& fc, double dt) {
  const double number = fc.kinematicViscosity * dt / (fc.voxelSize * fc.voxelSize);
  if (number <= kCouplingDiffusionMax) return;
  throw InputError(p.originPrefix("time.dt_fixed") +
                   fmt::format("time.dt_fixed = {} s gives nu dt / h^2 = {:.4g}, above {}: the "
                               "immersed bodies' forcing converges over steps at a rate of about "
                               "1 / (nu dt / h^2) and is measured to lag or diverge beyond it "
                               "(coupling.diffusion_max, docs/VALIDATION.md); use at most {:.4g} s",
                               dt, number, kCouplingDiffusionMax,
                               kCouplingDiffusionMax * fc.voxelSize * fc.voxelSize / fc.kinematicViscosity));
}

double reducedGravity(const dem::DemSystem& dem, double rhoF) {
  double a = 0;
  for (const dem::RigidBody& b : dem.bodies()) {
    if (!b.movesFreely()) continue;
    const double rhoP = b.mass / dem.shapes()[b.shape].volume;
    a = std::max(a, std::abs(1 - rhoF / rhoP) * dem.gravity().norm());
  }
  return a;
}

/// Free bodies stay finite and inside the fluid box along its walled axes.
void checkBodyStates(const dem::DemCase& dc, const FluidCase& fc, long step, double t,
                     const std::string& lastGood) {
  const auto& bodies = dc.system().bodies();
  const double h = fc.voxelSize;
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (!bodies[i].movesFreely()) continue;
    const dem::BodyState& s = bodies[i].state;
    const std::string& name = dc.bodies()[i].name;
    if (!s.position.allFinite() || !s.velocity.allFinite() || !s.angularMomentum.allFinite())
      throw SimulationError(fmt::format("step {} (t = {:.6g} s): the state of {} became NaN/Inf; "
                                        "stopping. Last good snapshot: {}. Lower the time step.",
                                        step, t, name, lastGood));
    for (int a = 0; a < 3; ++a) {
      const double length = fc.cells[a] * h;
      if (fc.periodic(a) || (s.position[a] >= 0 && s.position[a] <= length)) continue;
      throw SimulationError(fmt::format(
          "step {} (t = {:.6g} s): {} left the fluid box along {} (centre at {:.4g} m, box [0, "
          "{:.4g}] m); stopping. Last good snapshot: {}. Keep the bodies in with DEM walls "
          "([wall.NAME], e.g. kind = \"box\" over the domain)",
          step, t, name, "xyz"[a], s.position[a], length, lastGood));
    }
  }
}

}  // namespace detail

namespace {

/// A coupled case, built and checked. Destroyed in reverse order: the coupling first.
struct CoupledRun {
  FluidCase fc;
  TimeControl tc;
  OutputControl oc;
  CouplingParameters cc;
  std::unique_ptr<dem::DemCase> dem;
  std::unique_ptr<FluidSolver> fluid;
  std::unique_ptr<coupling::CoupledSystem> coupled;
  double maxAcceleration = 0;  ///< largest buoyancy-reduced gravity of a free body, m/s^2
};


CoupledRun buildCoupledRun(const ParameterSet& p, const RunOptions& options,
                           const CoupledRunHooks& hooks) {
  CoupledRun r;
  r.fc = fluidCaseFromParameters(p);
  r.tc = timeControlFromParameters(p);
  r.oc = outputControlFromParameters(p);
  r.cc = couplingParameters(p);
  if (r.tc.endTime <= 0 && r.tc.maxSteps == 0)
    throw InputError("time.end = 0 and time.max_steps = 0: nothing to run");
  detail::checkNoFluidGravity(p, r.fc);
  r.dem = std::make_unique<dem::DemCase>(p, fs::path(options.caseSource).parent_path().string(),
                                         detail::couplingShapes(r.fc.voxelSize));
  // Sub-grid lubrication: solved with the bodies' equations under the implicit update
  // (CoupledSystem::setLubrication), in the DEM's sub-steps under the explicit one.
  const bool implicit = r.cc.implicitUpdate;
  const dem::LubricationOptions lubrication =
      r.cc.lubrication ? r.cc.lubricationFor(r.fc.density * r.fc.kinematicViscosity, r.fc.voxelSize)
                       : dem::LubricationOptions{};
  if (lubrication.tangential && !implicit)
    throw InputError(fmt::format("{}coupling.lubrication_tangential = true needs "
                                 "coupling.body_update = \"implicit\" (the DEM's explicit "
                                 "sub-steps apply the normal squeeze only)",
                                 p.originPrefix("coupling.lubrication_tangential")));
  if (!implicit) r.dem->system().setLubrication(lubrication);
  if (hooks.placeBodies) hooks.placeBodies(*r.dem);
  detail::checkCoupledGeometry(p, r.fc, *r.dem);
  if (r.cc.staticCellsInactive) {
    std::vector<coupling::ImmersedBody> fixed;
    const dem::DemSystem& dem = r.dem->system();
    for (size_t i = 0; i < dem.bodies().size(); ++i)
      if (dem.bodies()[i].kind == dem::BodyKind::Fixed)
        fixed.push_back(coupling::immersedBody(dem, i));
    if (!fixed.empty()) r.fc.solid = coupling::staticSolidCells(fixed, r.fc.voxelSize);
  }
  r.fluid = std::make_unique<FluidSolver>(r.fc);
  if (r.fc.solid)
    logger().info("coupling: {} fluid cells; the cores of the fixed bodies are left out",
                  r.fluid->topology().fluidCount());
  r.coupled = std::make_unique<coupling::CoupledSystem>(
      *r.fluid, r.dem->system(), r.fc.density, r.cc.virtualMass,
      implicit ? coupling::BodyUpdate::Implicit : coupling::BodyUpdate::Explicit);
  if (implicit) r.coupled->setLubrication(lubrication);
  const double gapFree = r.cc.gapFreeCells, gapFull = r.cc.gapFullCells;
  if (!coupling::ImmersedBoundary::gapFadeValid(gapFree, gapFull))
    throw InputError(fmt::format("{}coupling.gap_free_cells = {} must be below "
                                 "coupling.gap_full_cells = {} (or both 0: no fade)",
                                 p.originPrefix("coupling.gap_full_cells"), gapFree, gapFull));
  r.coupled->setGapFade(gapFree, gapFull);
  if (r.cc.relaxationFraction > r.coupled->maxStepOverRelaxation())
    throw InputError(fmt::format(
        "{}coupling.relaxation_fraction = {} exceeds {}, the longest stable step in relaxation "
        "times for coupling.body_update = \"{}\" (docs/VALIDATION.md)",
        p.originPrefix("coupling.relaxation_fraction"), r.cc.relaxationFraction,
        r.coupled->maxStepOverRelaxation(), implicit ? "implicit" : "explicit"));
  r.maxAcceleration = detail::reducedGravity(r.dem->system(), r.fc.density);
  return r;
}

/// time.dt_fixed, or the fluid's automatic step (time.cfl, time.diffusion_max) limited by the
/// bodies' travel (coupling.max_body_cells) and their relaxation (coupling.relaxation_fraction);
/// always capped by time.dt_max and the time left.
double coupledTimeStep(const CoupledRun& r, const Vec3d& maxVel) {
  const double dt = chooseTimeStep(*r.fluid, r.tc, maxVel);
  if (r.tc.dtFixed > 0) return dt;
  const double h = r.fc.voxelSize, reach = r.cc.maxBodyCells * h;
  const double v = r.coupled->bodyCourant(1.0) * h, a = r.maxAcceleration;
  const double travel = detail::travelLimitedStep(v, a, reach);
  return stepBeforeEnd(
      std::min({dt, travel, r.cc.relaxationFraction * r.coupled->minRelaxationTime(),
                detail::diffusionLimitedStep(r.fc, r.cc.diffusionMax)}),
      r.tc.endTime - r.fluid->time());
}

/// The coupling's limits checked before anything is written: a light body is an input error
/// naming it; so is a fixed step above the stability limit.
void checkStabilityUpFront(const ParameterSet& p, const CoupledRun& r, double dt) {
  if (r.tc.dtFixed > 0) detail::checkFixedStepDiffusion(p, r.fc, r.tc.dtFixed);
  try {
    r.coupled->checkStability(dt);
  } catch (const InputError& e) {
    throw InputError(detail::nameBodies(e.what(), *r.dem, true));
  } catch (const SimulationError& e) {
    if (r.tc.dtFixed <= 0) throw;
    throw InputError(p.originPrefix("time.dt_fixed") +
                     fmt::format("time.dt_fixed = {} s: {}", r.tc.dtFixed,
                                 detail::nameBodies(e.what(), *r.dem, false)));
  }
}

void logSetup(const ParameterSet& p, const CoupledRun& r) {
  const BlockTopology& topo = r.fluid->topology();
  logger().info("coupled fluid + DEM: grid {} x {} x {} cells, h = {:.4g} m, {} fluid cells in {} "
                "leaves; fluid density {} kg/m^3, viscosity {} m^2/s",
                r.fc.cells[0], r.fc.cells[1], r.fc.cells[2], r.fc.voxelSize, topo.fluidCount(),
                topo.leafCount(), r.fc.density, r.fc.kinematicViscosity);
  r.dem->logSetup();
  const double tau = r.coupled->minRelaxationTime();
  logger().info("coupling: shapes' level sets at voxel h/2 = {:.4g} m; shortest rotational "
                "relaxation time {:.4g} s; step {}",
                0.5 * r.fc.voxelSize, tau,
                r.tc.dtFixed > 0 ? fmt::format("time.dt_fixed = {} s", r.tc.dtFixed)
                                 : fmt::format("automatic (time.cfl = {}, coupling.max_body_cells "
                                               "= {}, at most {:.4g} s)",
                                               r.tc.cfl, r.cc.maxBodyCells,
                                               r.cc.relaxationFraction * tau));
  if (p.getReal("dem.time_step") > 0)
    logger().warn("dem.time_step is not used in coupled runs: the DEM sub-steps each fluid step "
                  "at its stable step");
  if (r.tc.steadyTolerance > 0) logger().warn("time.steady_tolerance is not used in coupled runs");
  if (p.getBool("output.scene_vdb"))
    logger().warn("output.scene_vdb is not written by coupled runs (the fields' `solid` grid "
                  "shows the bodies)");
}

/// Solid fraction per cell: the mean of the indicator lambda over the cell's six faces (faces
/// covered by the last fluid step's indicator), capped at 1 where bodies touch.
std::vector<double> solidFraction(const coupling::ImmersedBoundary& ib, const BlockTopology& t) {
  std::vector<double> solid(t.cellCount(), 0.0);
  for (const coupling::BodyCover& cover : ib.covers())
    for (int a = 0; a < 3; ++a)
      for (const coupling::CoveredFace& f : cover.faces[a]) {
        const double w = f.lambda / 6.0;
        solid[f.face] += w;  // face f is the low a-face of cell f ...
        Coord3 g = t.cellCoord(f.face);
        g[a] -= 1;  // ... and the high a-face of the cell below it
        const int64_t below = t.cellIndex(g[0], g[1], g[2]);
        if (below >= 0) solid[below] += w;
      }
  for (double& s : solid) s = std::min(s, 1.0);
  return solid;
}

/// The coupled kind of the one time loop (run/TimeLoop.h); the rheometer adds its hooks.
class CoupledStepper : public run::Stepper {
 public:
  CoupledStepper(CoupledRun& r, const CoupledRunHooks& hooks, const std::string& dir)
      : r_(r), hooks_(hooks), dir_(dir), snapshots_(dir, r.oc) {
    maxVel_ = r_.fluid->maxVelocity();
  }

  std::string kind() const override { return hooks_.kind.empty() ? "coupled" : hooks_.kind; }
  long steps() const override { return r_.fluid->stepCount(); }
  double time() const override { return r_.fluid->time(); }
  double stepLimit(const TimeControl&) override { return coupledTimeStep(r_, maxVel_); }
  run::StepReport step(double dt) override {
    FluidSolver& fluid = *r_.fluid;
    cfl_ = fluid.cflNumber(dt, maxVel_);
    sub_ = r_.coupled->step(dt);
    subSteps_ += sub_;
    if (hooks_.step) hooks_.step(fluid, *r_.coupled, dt);
    if (hooks_.changeBodies) hooks_.changeBodies(fluid, *r_.dem, *r_.coupled);
    maxVel_ = fluid.maxVelocity();
    U_ = detail::referenceSpeed(r_.fc, maxVel_);
    const StepStats& st = fluid.lastStep();
    return {cfl_, st.maxDivergence * r_.fc.voxelSize / U_, st.pressureIterations, ""};
  }
  // The coupling's message carries the advice (CoupledSystem::step).
  std::string describe(const std::string& m) const override {
    return detail::nameBodies(m, *r_.dem, false);
  }
  std::string advice() const override { return ""; }
  void check(double dt, const std::string& lastGood) override {
    FluidSolver& fluid = *r_.fluid;
    std::string badField;
    if (!fluid.finite(&badField))
      throw SimulationError(fmt::format(
          "step {} (t = {:.6g} s): field '{}' became NaN/Inf; stopping. Last good snapshot: {}. "
          "Reduce time.cfl, coupling.max_body_cells or time.dt_fixed.",
          fluid.stepCount(), fluid.time(), badField, lastGood));
    checkBlowUp(fluid, dt, lastGood);
    detail::checkBodyStates(*r_.dem, r_.fc, fluid.stepCount(), fluid.time(), lastGood);
  }

  std::vector<std::string> appendedFiles() const override {
    if (!hooks_.bodySeries) return {"series.csv"};
    return {"series.csv", "bodies.csv"};
  }
  void openOutputs(bool append) override {
    series_.emplace(dir_ + "/series.csv", r_.fc, append,
                    std::vector<std::string>{"body_courant", "dem_substeps"});
    if (!hooks_.bodySeries) return;
    bodies_.emplace(dir_ + "/bodies.csv", append);
    if (append) return;
    r_.dem->writeBodyNames(dir_);
    bodies_->append(time(), r_.dem->system(), r_.coupled->hydroLoads());
  }
  void writeRow(double dt) override {
    series_->append(*r_.fluid, dt, cfl_, U_, {r_.coupled->bodyCourant(dt), double(sub_)});
    if (bodies_) bodies_->append(time(), r_.dem->system(), r_.coupled->hydroLoads());
  }
  std::string writeSnapshot(int index) override {
    const std::vector<double> solid =
        solidFraction(r_.coupled->immersedBoundary(), r_.fluid->topology());
    const std::string path = snapshots_.write(*r_.fluid, index, {{"solid", &solid}});
    double volume = 0;
    for (double s : solid) volume += s;
    logger().debug("snapshot {}: solid volume on the grid {:.5g} m^3", path,
                   volume * std::pow(r_.fc.voxelSize, 3));
    return path;
  }
  void save(CheckpointWriter& out) const override {
    r_.fluid->save(out, "fluid");
    r_.dem->system().save(out, "dem");
    r_.coupled->save(out, "coupling");
    out.putInt("run/dem_substeps", subSteps_);
    if (hooks_.save) hooks_.save(out);
  }
  void restore(const CheckpointReader& in) override {
    r_.fluid->restore(in, "fluid");
    r_.dem->system().restore(in, "dem");
    r_.coupled->restore(in, "coupling");
    subSteps_ = long(in.integer("run/dem_substeps"));
    if (hooks_.restore) hooks_.restore(in);
    maxVel_ = r_.fluid->maxVelocity();
  }
  void finish(RunSummary& summary) override {
    if (hooks_.finish) hooks_.finish(dir_);
    summary.fluidCells = r_.fluid->topology().fluidCount();
    const coupling::CoupledTimings& ct = r_.coupled->timings();
    logger().info("done: {} steps, t = {:.6g} s, wall {:.2f} s (indicator {:.2f} s, DEM {:.2f} s "
                  "in {} sub-steps); {}fields in {}",
                  summary.steps, summary.time, summary.wallSeconds, ct.indicatorSeconds,
                  ct.demSeconds, subSteps_,
                  hooks_.bodySeries ? fmt::format("bodies in {}/bodies.csv, ", dir_) : "",
                  summary.lastSnapshot);
  }

 private:
  CoupledRun& r_;
  const CoupledRunHooks& hooks_;
  std::string dir_;
  detail::SnapshotWriter snapshots_;
  std::optional<detail::SeriesWriter> series_;
  std::optional<detail::BodySeries> bodies_;
  Vec3d maxVel_{0, 0, 0};
  double cfl_ = 0, U_ = 1;
  int sub_ = 0;
  long subSteps_ = 0;
};

}  // namespace

RunSummary runCoupledCase(const ParameterSet& params, const RunOptions& options,
                          const CoupledRunHooks& hooks) {
  logger().info("HFDIB-VDB {} | case {}", HFDIB_VERSION, options.caseSource);
  CoupledRun r = buildCoupledRun(params, options, hooks);
  if (hooks.start) hooks.start(*r.fluid, r.dem->system());
  logSetup(params, r);
  const double dt0 = coupledTimeStep(r, r.fluid->maxVelocity());
  checkStabilityUpFront(params, r, dt0);
  if (options.dryRun) {
    const double demStep = r.dem->stableTimeStep();
    logger().info("dry run: case is valid; {} bodies, first time step {:.4g} s, DEM sub-steps {}",
                  r.dem->bodies().size(), dt0,
                  demStep > 1e100 ? std::string("one per fluid step (no contact partners)")
                                  : fmt::format("of at most {:.4g} s", demStep));
    RunSummary summary;
    summary.fluidCells = r.fluid->topology().fluidCount();
    return summary;
  }
  CoupledStepper stepper(r, hooks, options.outputDir);
  return run::runTimeLoop(stepper, r.tc, r.oc, params, options);
}

}  // namespace hfdib

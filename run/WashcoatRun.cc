// The washcoating run (case.solver = "washcoat"): a coupled run whose hooks place the filter
// wall as a fixed body, feed the slurry at the inlet, take out what reaches the outlet, find the
// deposited particles and keep the mass balance (docs/WASHCOAT.md).
#include "run/WashcoatRun.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <sstream>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "run/CoupledRun.h"
#include "run/WashcoatScene.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/dem/DemCase.h"
#include "solvers/dem/DemSystem.h"
#include "solvers/fluid/FluidCase.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib::washcoat {

namespace fs = std::filesystem;

void declareWashcoatParameters(ParameterSet& p) {
  p.declareString("washcoat.wall_file", "",
                  "Washcoat runs: the filter wall, a level-set .vdb (negative: solid), e.g. "
                  "'hfdib ct2vdb' output; relative to the case file's folder (required).");
  p.declareString("washcoat.wall_grid", "wall", "Washcoat runs: the wall's grid name in the file.");
  p.declareVec3("washcoat.wall_offset", {0, 0, 0}, -1e9, 1e9, "m",
                "Washcoat runs: where the low corner of the wall file's volume (its first "
                "voxel's low corner: the file origin less half a voxel) is placed in the fluid "
                "box; the flow runs along +z from the inlet at z = 0.");
  p.declareString("washcoat.wall_material", "",
                  "Washcoat runs: the [material.NAME] of the wall (contact, adhesion, colloidal "
                  "forces; required).");
  p.declareString("washcoat.particle_material", "",
                  "Washcoat runs: the [material.NAME] of the slurry's particles (required; "
                  "alumina: density 3950 kg/m^3).");
  p.declareReal("washcoat.d50", 3e-6, 1e-9, 1, "m",
                "Washcoat runs: volume median diameter of the slurry's particles (spheres).");
  p.declareReal("washcoat.spread", 1.5, 1, 4, "-",
                "Washcoat runs: geometric standard deviation of the lognormal size distribution "
                "(1: one size).");
  p.declareReal("washcoat.d10", 0, 0, 1, "m",
                "Washcoat runs: smallest diameter injected (0: the lognormal's d10, d50 spread^-1.28).");
  p.declareReal("washcoat.d90", 0, 0, 1, "m",
                "Washcoat runs: largest diameter injected (0: the lognormal's d90, d50 spread^1.28).");
  p.declareInt("washcoat.size_classes", 6, 1, 32, "-",
               "Washcoat runs: sphere sizes the distribution is split into (bins equal in ln d).");
  p.declareReal("washcoat.solids_fraction", 0.02, 0, 0.3, "-",
                "Washcoat runs: volume fraction of particles in the fed slurry (injected at the "
                "rate the superficial velocity carries them).");
  p.declareInt("washcoat.seed", 1, 0, 4294967295LL, "-",
               "Washcoat runs: seed of the injected sizes and positions.");
  p.declareReal("washcoat.injection_start", 0, 0, 1e12, "s",
                "Washcoat runs: time before the feed starts (the clean wall's flow develops; its "
                "pressure drop is the clean-wall figure).");
  p.declareInt("washcoat.injection_every", 5, 1, 1000000, "steps",
               "Washcoat runs: fluid steps between injections, removals, deposit checks and rows "
               "of washcoat_series.csv.");
  p.declareChoice("washcoat.deposition", "contact", {"contact", "stick"},
                  "Washcoat runs: 'contact': particles move under the fluid, contact (with the "
                  "materials' adhesion) and colloidal forces, and count as deposited while they "
                  "touch the wall or a deposited particle and are slower than washcoat.rest_speed; "
                  "'stick': a particle stops for good on its first touch (a comparison model, "
                  "not physics).");
  p.declareReal("washcoat.rest_speed", 0.01, 0, 1, "-",
                "Washcoat runs: deposited particles are slower than this fraction of the "
                "superficial velocity.");
  p.declareReal("washcoat.contact_gap", 0.02, 0, 0.5, "-",
                "Washcoat runs: a particle touches a surface when its gap is below this fraction "
                "of its diameter.");
  p.declareInt("washcoat.profile_bins", 10, 1, 1000, "-",
               "Washcoat runs: depth bins across the wall in profile.csv.");
}

namespace {

WashcoatSetup readSetup(const ParameterSet& p, const std::string& caseDir) {
  WashcoatSetup s;
  const std::string file = p.getString("washcoat.wall_file");
  if (file.empty())
    throw InputError("washcoat.wall_file is not set: a washcoat run needs the wall's level set "
                     "(.vdb; 'hfdib synthwall' then 'hfdib ct2vdb' make one)");
  s.wallFile = fs::path(file).is_absolute() ? file : (fs::path(caseDir) / file).string();
  s.wallGrid = p.getString("washcoat.wall_grid");
  const Vec3d o = p.getVec3("washcoat.wall_offset");
  s.wallOffset = Vec3(o[0], o[1], o[2]);
  for (const char* key : {"washcoat.wall_material", "washcoat.particle_material"})
    if (p.getString(key).empty())
      throw InputError(fmt::format("{} is not set (the name of a [material.NAME] table)", key));
  s.wallMaterial = p.getString("washcoat.wall_material");
  s.particleMaterial = p.getString("washcoat.particle_material");
  s.sizes.d50 = p.getReal("washcoat.d50");
  s.sizes.spread = p.getReal("washcoat.spread");
  s.sizes.d10 = p.getReal("washcoat.d10");
  s.sizes.d90 = p.getReal("washcoat.d90");
  s.sizes.classes = int(p.getInt("washcoat.size_classes"));
  s.classes = sizeClasses(s.sizes);
  s.solidsFraction = p.getReal("washcoat.solids_fraction");
  s.seed = std::uint64_t(p.getInt("washcoat.seed"));
  s.injectionStart = p.getReal("washcoat.injection_start");
  s.injectionEvery = p.getInt("washcoat.injection_every");
  s.stick = p.getString("washcoat.deposition") == "stick";
  s.restSpeed = p.getReal("washcoat.rest_speed");
  s.contactGap = p.getReal("washcoat.contact_gap");
  s.bins = int(p.getInt("washcoat.profile_bins"));

  // The flow: +z from a velocity inlet at z = 0 to a pressure outlet at z = L, periodic across.
  const FluidCase fc = fluidCaseFromParameters(p);
  if (fc.faces[4].type != BoundaryType::Inlet || !(fc.faces[4].velocity[2] > 0))
    throw InputError(fmt::format(
        "{}washcoat runs push the slurry along +z: boundary.z_min.type must be \"inlet\" with "
        "boundary.z_min.velocity = [0, 0, U], U > 0 the superficial velocity",
        p.originPrefix("boundary.z_min.type")));
  if (fc.faces[5].type != BoundaryType::Outlet)
    throw InputError(fmt::format("{}washcoat runs need boundary.z_max.type = \"outlet\"",
                                 p.originPrefix("boundary.z_max.type")));
  s.superficialVelocity = fc.faces[4].velocity[2];
  s.h = fc.voxelSize;
  for (int a = 0; a < 3; ++a) s.box[a] = fc.cells[a] * fc.voxelSize;
  s.viscosity = fc.kinematicViscosity * fc.density;
  s.fluidDensity = fc.density;
  for (int a = 0; a < 2; ++a) s.periodic[a] = fc.periodic(a);
  const double dMax = s.sizes.d90;
  for (int a = 0; a < 2; ++a)
    if (dMax > 0.5 * s.box[a])
      throw InputError(fmt::format(
          "washcoat.d90 = {:.4g} m: particles larger than half the channel across ({:.4g} m "
          "along {}) do not fit the inlet; use a wider domain.size or smaller particles",
          dMax, s.box[a], "xy"[a]));
  const double dMin = s.classes.front().diameter;
  if (dMin < 4 * s.h)
    throw InputError(fmt::format(
        "washcoat.d10 = {:.4g} m is below 4 fluid cells ({:.4g} m): the smallest particle a "
        "resolved run can carry on cells of {:.4g} m; raise washcoat.d10 or refine domain.cells",
        dMin, 4 * s.h, s.h));
  return s;
}

}  // namespace

RunSummary runWashcoatCase(const ParameterSet& params, const RunOptions& options) {
  if (!options.restartPath.empty() && !options.dryRun)
    throw InputError("washcoat runs cannot be restarted yet: their particles come and go, and "
                     "the checkpoint does not hold them; run again from the start");
  const std::string caseDir = fs::path(options.caseSource).parent_path().string();
  auto scene = std::make_shared<WashcoatScene>(readSetup(params, caseDir), options.outputDir);
  CoupledRunHooks hooks;
  hooks.kind = "washcoat";
  hooks.bodySeries = false;
  hooks.placeBodies = [scene](dem::DemCase& dc) { scene->placeWall(dc); };
  hooks.start = [scene](FluidSolver& f, dem::DemSystem& d) { scene->start(f, d); };
  hooks.changeBodies = [scene](FluidSolver& f, dem::DemCase& dc, coupling::CoupledSystem& c) {
    scene->afterStep(f, dc, c);
  };
  // The report reads the DEM's bodies, which live as long as the coupled run: written from its
  // finish hook, not after it returns.
  hooks.finish = [scene](const std::string& d) { scene->finish(d); };
  return runCoupledCase(params, options, hooks);
}

}  // namespace hfdib::washcoat

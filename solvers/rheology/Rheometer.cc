#include "solvers/rheology/Rheometer.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "engine/SteadyStatistics.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/dem/DemCase.h"
#include "solvers/dem/DemCasePour.h"
#include "solvers/dem/DemSystem.h"
#include "solvers/fluid/FluidSolver.h"
#include "solvers/rheology/Seeding.h"

namespace hfdib::rheology {

void declareRheometerParameters(ParameterSet& p) {
  p.declareString("rheometer.shape", "",
                  "Rheology runs: the [shape.NAME] of the suspended bodies (required).");
  p.declareString("rheometer.material", "",
                  "Rheology runs: the [material.NAME] of the bodies and of the plates' DEM walls "
                  "(required; its density should match fluid.density: neutrally buoyant).");
  p.declareReal("rheometer.volume_fraction", 0.1, 0.0, 0.6, "-",
                "Rheology runs: solid volume fraction of the suspension (the bodies placed is "
                "the nearest whole number; the achieved fraction is reported). 0: the fluid alone.");
  p.declareReal("rheometer.shear_rate", 1.0, 1e-12, 1e12, "1/s",
                "Rheology runs: the plates z = 0 and z = H move at -/+ shear_rate H / 2 along x.");
  p.declareReal("rheometer.strain", 10.0, 1e-3, 1e6, "-",
                "Rheology runs: total strain shear_rate x time to run (sets time.end).");
  p.declareInt("rheometer.seed", 1, 0, 4294967295LL, "-",
               "Rheology runs: seed of the random positions and orientations of the bodies.");
  p.declareInt("rheometer.max_tries", 100000, 1, 100000000, "-",
               "Rheology runs: random positions tried per body (random sequential addition of "
               "bounding spheres) before the fraction is reported as not reachable.");
  p.declareChoice("rheometer.seeding", "auto", {"auto", "rsa", "compress"},
                  "Rheology runs: how the bodies are placed. rsa: random sequential addition of "
                  "bounding spheres in the gap (a [pour.rheometer] table; jams near phi = 0.38 "
                  "for spheres, far lower for elongated shapes); compress: random sequential "
                  "addition into a taller box, then DEM compression to the gap in stages "
                  "(solvers/rheology/Seeding.h; spheres beyond 0.5); auto: rsa below "
                  "volume_fraction 0.25, compress from it.");
}

namespace {

/// The keys and tables the rheometer writes itself may not come from the case.
void refuseOwnedKeys(const ParameterSet& p) {
  const char* prefixes[] = {"boundary.", "dem.periodic_", "dem.box_", "dem.gravity", "time.end",
                            "initial."};
  for (const ParamSpec& s : p.specs())
    for (const char* prefix : prefixes)
      if (s.key.rfind(prefix, 0) == 0 && p.isSet(s.key))
        throw InputError(p.originPrefix(s.key) + fmt::format(
            "key '{}' is set by the rheometer in a rheology case (case.solver = \"rheology\": "
            "plates at z_min / z_max, periodic x and y, time.end = rheometer.strain / "
            "rheometer.shear_rate); remove it", s.key));
  for (const char* group : {"pour", "body", "wall"})
    if (!p.groupInstances(group).empty()) {
      const std::string& name = p.groupInstances(group).front();
      const std::string o = p.groupOrigin(group, name);
      throw InputError(fmt::format(
          "{}[{}.{}]: a rheology case places its bodies and plate walls itself (rheometer.shape, "
          "rheometer.volume_fraction); remove the [{}.*] tables",
          o.empty() ? "" : o + ": ", group, name, group));
    }
}

void requireTable(const ParameterSet& p, const std::string& key, const std::string& group) {
  const std::string& name = p.getString(key);
  const auto& names = p.groupInstances(group);
  if (name.empty() || std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(p.originPrefix(key) + fmt::format("key '{}' = \"{}\" names no [{}.NAME] table (the "
                                              "case has: {})",
                                              key, name, group, known.empty() ? "none" : known));
  }
}

}  // namespace

RheometerSetup configureRheometer(ParameterSet& p) {
  if (p.getString("case.solver") != "rheology")
    throw InputError("configureRheometer: case.solver is not \"rheology\"");
  refuseOwnedKeys(p);
  const double phi = p.getReal("rheometer.volume_fraction");
  if (phi > 0) {
    requireTable(p, "rheometer.shape", "shape");
    requireTable(p, "rheometer.material", "material");
  }
  RheometerSetup s;
  const std::string& seeding = p.getString("rheometer.seeding");
  s.compress = phi > 0 && (seeding == "compress" || (seeding == "auto" && phi >= 0.25));
  const Vec3d size = p.getVec3("domain.size");
  s.lengthX = size[0];
  s.lengthY = size[1];
  s.gap = size[2];
  s.shearRate = p.getReal("rheometer.shear_rate");
  s.plateSpeed = 0.5 * s.shearRate * s.gap;
  s.density = p.getReal("fluid.density");
  s.viscosity = p.getReal("fluid.viscosity");
  s.strain = p.getReal("rheometer.strain");
  if (!(s.viscosity > 0))
    throw InputError(p.originPrefix("fluid.viscosity") + "fluid.viscosity = 0: a rheometer needs a viscous "
                                                "fluid");
  auto set = [&p](const std::string& key, const std::string& value) {
    p.applyOverride(key + "=" + value);
  };
  for (const char* face : {"x_min", "x_max", "y_min", "y_max"})
    set(fmt::format("boundary.{}.type", face), "\"periodic\"");
  set("boundary.z_min.type", "\"wall\"");
  set("boundary.z_max.type", "\"wall\"");
  set("boundary.z_min.velocity", fmt::format("[{:.17g}, 0, 0]", -s.plateSpeed));
  set("boundary.z_max.velocity", fmt::format("[{:.17g}, 0, 0]", s.plateSpeed));
  set("dem.periodic_x", "true");
  set("dem.periodic_y", "true");
  set("dem.box_lo", "[0, 0, 0]");
  set("dem.box_hi", fmt::format("[{:.17g}, {:.17g}, {:.17g}]", s.lengthX, s.lengthY, s.gap));
  set("dem.gravity", "[0, 0, 0]");
  set("time.end", fmt::format("{:.17g}", s.strain / s.shearRate));
  if (!p.isSet("dem.reference_speed"))  // impacts at about the plates' relative speed
    set("dem.reference_speed", fmt::format("{:.17g}", 2 * s.plateSpeed));
  if (phi > 0) {
    // New tables cannot come from --set overrides: they are read as generated TOML.
    const std::string& material = p.getString("rheometer.material");
    std::string toml = fmt::format(
        "[wall.rheometer_bottom]\nkind = \"plane\"\nnormal = [0, 0, 1]\npoint = [0, 0, 0]\n"
        "material = \"{0}\"\n"
        "[wall.rheometer_top]\nkind = \"plane\"\nnormal = [0, 0, -1]\npoint = [0, 0, {1:.17g}]\n"
        "material = \"{0}\"\n",
        material, s.gap);
    if (!s.compress)  // compress: the bodies are added to the built DemCase (placeByCompression)
      toml += fmt::format(
          "[pour.rheometer]\nshape = \"{1}\"\nmaterial = \"{0}\"\nvolume_fraction = {2:.17g}\n"
          "lo = [0, 0, 0]\nhi = [{4:.17g}, {5:.17g}, {3:.17g}]\nseed = {6}\nmax_tries = {7}\n",
          material, p.getString("rheometer.shape"), phi, s.gap, s.lengthX, s.lengthY,
          p.getInt("rheometer.seed"), p.getInt("rheometer.max_tries"));
    p.readString(toml, "rheometer (generated from rheometer.*)");
  }
  return s;
}

SeedingResult placeByCompression(dem::DemCase& demCase, const ParameterSet& p,
                                 const RheometerSetup& setup) {
  const std::string& shapeName = p.getString("rheometer.shape");
  const auto& shapes = demCase.system().shapes();
  const auto shape = std::find_if(shapes.begin(), shapes.end(), [&](const dem::ContactShape& c) {
    return c.name == shapeName;
  });
  if (shape == shapes.end())
    throw InputError(p.originPrefix("rheometer.shape") + fmt::format("rheometer.shape = \"{}\": no such "
                                                            "shape in the DEM", shapeName));
  const double phi = p.getReal("rheometer.volume_fraction");
  SeedingRequest q;
  q.lengthX = setup.lengthX;
  q.lengthY = setup.lengthY;
  q.gap = setup.gap;
  q.count = dem::bodiesForVolumeFraction(phi, setup.volume(), shape->volume);
  q.seed = static_cast<std::uint64_t>(p.getInt("rheometer.seed"));
  q.maxTries = p.getInt("rheometer.max_tries");
  if (q.count < 1)
    throw InputError(p.originPrefix("rheometer.volume_fraction") + fmt::format(
        "rheometer.volume_fraction = {} of the gap ({:.4g} m^3) is less than one body of "
        "[shape.{}] ({:.4g} m^3)", phi, setup.volume(), shapeName, shape->volume));
  SeedingResult r;
  try {
    r = seedByCompression(*shape, q);
  } catch (const InputError& e) {
    throw InputError(p.originPrefix("rheometer.volume_fraction") + e.what());
  }
  std::vector<std::pair<dem::Vec3, dem::Quat>> poses;
  for (const BodyPose& b : r.poses) poses.emplace_back(b.position, b.orientation);
  demCase.addBodies(shapeName, p.getString("rheometer.material"), poses, "rheometer",
                    p.originPrefix("rheometer.volume_fraction"));
  return r;
}

double wallViscosity(const RheometerSetup& s, double tauBottom, double tauTop) {
  // The fluid drags the slow bottom plate forwards (+x) and the fast top plate backwards.
  return 0.5 * (tauBottom - tauTop) / (s.density * s.viscosity * s.shearRate);
}

double stressletViscosity(const RheometerSetup& s, const std::vector<coupling::HydroLoad>& loads,
                          const std::vector<dem::Mat3>& contactMoments) {
  double sxz = 0;
  for (const coupling::HydroLoad& l : loads) sxz += 0.5 * (l.moment(0, 2) + l.moment(2, 0));
  for (const dem::Mat3& m : contactMoments) sxz += 0.5 * (m(0, 2) + m(2, 0));
  return 1 + sxz / (s.volume() * s.density * s.viscosity * s.shearRate);
}

}  // namespace hfdib::rheology

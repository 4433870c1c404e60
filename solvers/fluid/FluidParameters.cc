#include <fmt/format.h>

#include <cmath>

#include "engine/Errors.h"
#include "solvers/fluid/FluidCase.h"

namespace hfdib {

void declareFluidParameters(ParameterSet& p) {
  p.declareInt3("domain.cells", {32, 32, 8}, 1, 4096, "-",
                "Number of cells of the box along x, y, z.");
  p.declareVec3("domain.size", {1.0, 1.0, 0.25}, 1e-9, 1e9, "m",
                "Edge lengths of the box along x, y, z; cells must come out cubic.");
  p.declareChoice("domain.region", "box", {"box", "sphere"},
                  "Fluid region inside the box: the whole box, or the sphere inscribed in it "
                  "(cells outside are solid walls, not in the grid).");
  p.declareReal("fluid.density", 1.0, 1e-12, 1e12, "kg/m^3", "Fluid density.");
  p.declareReal("fluid.viscosity", 0.01, 0.0, 1e6, "m^2/s", "Kinematic viscosity.");
  p.declareVec3("fluid.body_force", {0, 0, 0}, -1e9, 1e9, "m/s^2",
                "Constant body force per unit mass (gravity, or a driving pressure gradient / "
                "density).");
  p.declareChoice("fluid.advection", "van_leer", {"central", "van_leer"},
                  "Convective flux: 'central' (second order, kinetic-energy conserving, unbounded) "
                  "or 'van_leer' (second-order upwind-biased MUSCL with van Leer limiter, "
                  "bounded).");
  for (int f = 0; f < 6; ++f) {
    const std::string base = std::string("boundary.") + kFaceNames[f];
    p.declareChoice(base + ".type", f >= 4 ? "periodic" : "wall",
                    {"wall", "periodic", "inlet", "outlet"},
                    "Boundary condition on this box face: no-slip (moving) wall, periodic (both "
                    "faces of the axis), velocity inlet, or pressure outlet (p = 0).");
    p.declareVec3(base + ".velocity", {0, 0, 0}, -1e6, 1e6, "m/s",
                  "Wall velocity (tangential components only) or inlet velocity.");
  }
  p.declareReal("pressure.tolerance", 1e-6, 1e-14, 1e-1, "-",
                "Relative residual at which the pressure Poisson solve (MGPCG) stops.");
  p.declareInt("pressure.max_iterations", 100, 1, 100000, "-",
               "Iteration limit of the pressure solve; reaching it is reported as an error.");
  p.declareReal("momentum.tolerance", 1e-6, 1e-14, 1e-1, "-",
                "Relative residual of the implicit (Crank-Nicolson) viscous solves.");
  p.declareInt("momentum.max_iterations", 500, 1, 100000, "-",
               "Iteration limit of the viscous solves.");
  p.declareChoice("initial.velocity", "rest", {"rest", "taylor_green"},
                  "Initial velocity: fluid at rest, or the Taylor-Green vortex "
                  "u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky) with k = 2 pi / size_x.");
  p.declareReal("initial.amplitude", 1.0, 0.0, 1e6, "m/s", "Amplitude U of the initial field.");
}

FluidCase fluidCaseFromParameters(const ParameterSet& p) {
  FluidCase c;
  const Vec3i n = p.getInt3("domain.cells");
  const Vec3d size = p.getVec3("domain.size");
  for (int a = 0; a < 3; ++a) c.cells[a] = int(n[a]);
  c.voxelSize = size[0] / double(n[0]);
  for (int a = 1; a < 3; ++a) {
    const double h = size[a] / double(n[a]);
    if (std::abs(h - c.voxelSize) > 1e-6 * c.voxelSize)
      throw InputError(fmt::format(
          "domain.size / domain.cells must give cubic cells: {} / {} = {} m along x but {} / {} "
          "= {} m along {}",
          size[0], n[0], c.voxelSize, size[a], n[a], h, "xyz"[a]));
  }
  c.region = p.getString("domain.region");
  c.density = p.getReal("fluid.density");
  c.kinematicViscosity = p.getReal("fluid.viscosity");
  c.bodyForce = p.getVec3("fluid.body_force");
  c.advection = p.getString("fluid.advection");
  for (int f = 0; f < 6; ++f) {
    const std::string base = std::string("boundary.") + kFaceNames[f];
    const std::string t = p.getString(base + ".type");
    auto& face = c.faces[f];
    face.type = t == "wall"       ? BoundaryType::Wall
                : t == "periodic" ? BoundaryType::Periodic
                : t == "inlet"    ? BoundaryType::Inlet
                                  : BoundaryType::Outlet;
    face.velocity = p.getVec3(base + ".velocity");
    const int axis = f / 2;
    if (face.type == BoundaryType::Wall && face.velocity[axis] != 0)
      throw InputError(fmt::format("{}.velocity = [{}, {}, {}]: a wall moves tangentially only; its "
                                   "{} component must be 0",
                                   base, face.velocity[0], face.velocity[1], face.velocity[2],
                                   "xyz"[axis]));
    if (face.type != BoundaryType::Wall && face.type != BoundaryType::Inlet)
      face.velocity = {0, 0, 0};
  }
  for (int a = 0; a < 3; ++a) {
    const bool lo = c.faces[2 * a].type == BoundaryType::Periodic;
    const bool hi = c.faces[2 * a + 1].type == BoundaryType::Periodic;
    if (lo != hi)
      throw InputError(fmt::format("boundary.{}.type and boundary.{}.type: periodic must be set on "
                                   "both faces of the {} axis",
                                   kFaceNames[2 * a], kFaceNames[2 * a + 1], "xyz"[a]));
    if (lo && c.cells[a] < 2)
      throw InputError(fmt::format("domain.cells: a periodic axis needs at least 2 cells ({} has {})",
                                   "xyz"[a], c.cells[a]));
  }
  c.pressureTolerance = p.getReal("pressure.tolerance");
  c.pressureMaxIterations = int(p.getInt("pressure.max_iterations"));
  c.momentumTolerance = p.getReal("momentum.tolerance");
  c.momentumMaxIterations = int(p.getInt("momentum.max_iterations"));
  c.initial = p.getString("initial.velocity");
  c.initialVelocity = p.getReal("initial.amplitude");
  return c;
}

}  // namespace hfdib

#pragma once
// The fluid part of a case: domain box, boundary conditions per box face, fluid properties and
// solver settings, converted from the case-file parameters and checked physically.
#include <array>
#include <functional>
#include <string>

#include "engine/Parameters.h"

namespace hfdib {

enum class BoundaryType { Wall, Periodic, Inlet, Outlet };

/// One box face. velocity: wall velocity (tangential only) or inlet velocity, m/s.
struct BoundaryFace {
  BoundaryType type = BoundaryType::Wall;
  Vec3d velocity{0, 0, 0};
};

/// Box faces in the order x-, x+, y-, y+, z-, z+.
inline constexpr const char* kFaceNames[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};

struct FluidCase {
  std::array<int, 3> cells{32, 32, 8};
  double voxelSize = 1.0 / 32;              ///< cell edge, m
  std::string region = "box";               ///< fluid region inside the box: "box" or "sphere"
  /// Cells (i, j, k) left out of the fluid grid: the inside of static bodies (coupling:
  /// staticSolidCells); empty: none. Their faces towards the fluid become walls at rest.
  std::function<bool(int, int, int)> solid;
  std::array<BoundaryFace, 6> faces{};
  double density = 1;                       ///< kg/m^3
  double kinematicViscosity = 0.01;         ///< nu, m^2/s (fluid.viscosity)
  Vec3d bodyForce{0, 0, 0};                 ///< m/s^2 (gravity or pressure gradient / density)
  std::string advection = "van_leer";       ///< "central" or "van_leer"
  double pressureTolerance = 1e-6;          ///< relative residual of the Poisson solve
  int pressureMaxIterations = 100;
  double momentumTolerance = 1e-6;          ///< relative residual of the Helmholtz solves
  int momentumMaxIterations = 200;
  std::string initial = "rest";             ///< "rest" or "taylor_green"
  double initialVelocity = 1;               ///< amplitude of the initial field, m/s

  bool periodic(int axis) const { return faces[2 * axis].type == BoundaryType::Periodic; }
  std::array<bool, 6> openFaces() const {
    std::array<bool, 6> o{};
    for (int f = 0; f < 6; ++f) o[f] = faces[f].type == BoundaryType::Outlet;
    return o;
  }
};

/// Declares the keys of the domain, fluid, boundary and pressure tables.
void declareFluidParameters(ParameterSet& params);
/// Builds the fluid case; throws InputError for inconsistent settings (naming the keys).
FluidCase fluidCaseFromParameters(const ParameterSet& params);

}  // namespace hfdib

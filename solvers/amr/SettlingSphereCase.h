#pragma once
// A sphere settling in a closed box on an adaptive (or one-level) composite grid, with the fine
// band following it: the moving-body case of the adaptive grid (issue 8) and its speed-accuracy
// chart. Defaults: ten Cate et al. (2002, Phys. Fluids 14:4012) case E4 (d = 15 mm, rho_p =
// 1120, rho_f = 960 kg/m^3, nu = 6.04e-5 m^2/s, box 100 x 100 x 160 mm, released at rest at
// (50, 50, 127.5) mm; ../shared/reference/tencate2002_settling.csv).
//
// Level 0 covers a band of bandCells + bufferCells finest cells on both sides of the surface
// around the sphere's position at the last regrid. The case regrids (new hierarchy, grid and
// solvers; CompositeFluid::regridFrom) as soon as the sphere has moved bufferCells finest cells
// from that position, so the surface never comes closer than bandCells to coarser leaves (a
// one-level grid never regrids).
// The run stops when the centre is 1.5 D above the floor (as the uniform-grid validation) or at
// endTime; the terminal velocity is the largest settling speed reached.
#include <array>
#include <string>
#include <vector>

namespace hfdib {

struct SettlingSphereCase {
  double diameter = 0.015;       ///< m
  double particleDensity = 1120; ///< kg/m^3
  double fluidDensity = 960;     ///< kg/m^3
  double viscosity = 0.058 / 960; ///< kinematic, m^2/s
  double gravity = 9.81;         ///< m/s^2, along -z
  std::array<double, 3> box{0.1, 0.1, 0.16};         ///< m, no-slip walls
  std::array<double, 3> release{0.05, 0.05, 0.1275};  ///< m
  int cellsPerDiameter = 6;      ///< on level 0; the box must be a whole number of cells
  int levels = 1;
  double bandCells = 4;
  double bufferCells = 2;
  double courant = 0.4;          ///< dt = min(courant h / referenceSpeed, tau / 4)
  double referenceSpeed = 0.128; ///< m/s, the expected settling speed
  double endTime = 3;            ///< s
  std::string advection = "van_leer";
  /// "volume" or "interpolated" (SphereForcingMode).
  std::string forcing = "volume";
  std::string trajectoryCsv;     ///< t, z, w per step when not empty
};

struct SettlingSphereResult {
  double maxSpeed = 0;     ///< m/s, the largest settling speed
  double time = 0;         ///< s, at the stop
  int steps = 0, regrids = 0;
  double meanLeaves = 0;   ///< leaves averaged over the steps
  std::vector<size_t> leavesPerLevel;  ///< of the last grid
  double setupSeconds = 0, stepSeconds = 0, regridSeconds = 0;  ///< wall clock
  double cpuSeconds = 0;   ///< all threads, the whole run
  /// max over steps of |D u_f| / V times h / referenceSpeed: mass conservation on the grids
  double maxDivergence = 0;
};

SettlingSphereResult runSettlingSphere(const SettlingSphereCase& c);

/// The experiment of ten Cate et al. (2002), cases E1-E4 (../shared/reference/
/// tencate2002_settling.csv): fluid density and viscosity, and the measured terminal velocity
/// u_inf as referenceSpeed. InputError for other names.
SettlingSphereCase tenCate2002(const std::string& name);

}  // namespace hfdib

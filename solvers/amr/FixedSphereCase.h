#pragma once
// A fixed sphere in a uniform stream on an adaptive (or one-level) composite grid: the case the
// adaptive-grid validation and its speed-accuracy benchmark share (issue 8).
//
// Box (in diameters D = 1) with an inlet at x = 0 (velocity U = 1), an outlet at x = L and
// periodic sides; the sphere centre 2.5 D behind the inlet, on the box axis. Level 0 covers a
// band of `bandCells` finest cells on both sides of the surface (surfaceBandCriterion); the
// sphere is a direct-forcing solid on the leaves it covers (lambda = the plane-cut solid fraction
// of the leaf with the curvature shift of the HFDIB indicator, VolumeFraction.h). The drag is
// the forcing's momentum rate, averaged over the last fifth of the run.
#include <array>
#include <string>
#include <vector>

namespace hfdib {

struct FixedSphereCase {
  double reynolds = 20;
  int cellsPerDiameter = 8;            ///< on level 0
  std::array<double, 3> box{8, 4, 4};  ///< in diameters
  double endTime = 15;                 ///< in D / U
  double courant = 0.5;                ///< dt = courant h / U on level 0
  int levels = 1;
  double bandCells = 6;
  /// Wake refinement: the square prism of half-width D behind the sphere's centre, this long
  /// (in D), is kept at level 1 (2 h) or finer; 0: none.
  double wakeLength = 0;
  std::string advection = "van_leer";
};

struct FixedSphereResult {
  double dragCoefficient = 0;
  size_t cells = 0;
  std::vector<size_t> cellsPerLevel;
  int steps = 0;
  double setupSeconds = 0;  ///< hierarchy, grid, operators, multigrid set-up
  double stepSeconds = 0;   ///< all the fluid steps
};

FixedSphereResult runFixedSphere(const FixedSphereCase& c);

}  // namespace hfdib

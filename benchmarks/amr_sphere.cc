// Speed against accuracy of the adaptive grid (issue 8): the fixed sphere at Re 20 on uniform
// grids of several resolutions and on adaptive grids of several band widths. Prints a table and
// writes CSV rows (case, cells/D, levels, band, C_D, cells per level, set-up and step seconds)
// to the file named by the first argument (default amr_sphere.csv); scripts/plot_amr_sphere.py
// draws docs/amr_speed_accuracy.png from it. The error reference is the finest uniform grid.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "solvers/amr/FixedSphereCase.h"

using namespace hfdib;

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "amr_sphere.csv";
  const std::string advection = argc > 2 ? argv[2] : "central";
  struct Run { int cpd, levels; double band; };
  // Bands in finest cells: 6 at 8/D, 9 at 12/D and 12 at 16/D are the same 0.75 D.
  const Run runs[] = {{6, 1, 0},  {8, 1, 0},  {12, 1, 0}, {16, 1, 0},  {8, 3, 4},  {8, 3, 6},
                      {12, 3, 6}, {12, 3, 9}, {16, 3, 8}, {16, 3, 12}, {16, 4, 12}};
  FILE* f = std::fopen(out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 4;
  }
  std::fprintf(f, "cells_per_diameter,levels,band_cells,cd,cells,cells_per_level,steps,"
                  "setup_s,step_s\n");
  std::printf("cpd levels band     C_D      cells  steps  setup s   step s  s/step\n");
  for (const Run& r : runs) {
    FixedSphereCase c;
    c.reynolds = 20;
    c.advection = advection;
    c.cellsPerDiameter = r.cpd;
    c.levels = r.levels;
    c.bandCells = r.band;
    // The box must be a multiple of 2^(levels - 1) cells: 8 x 4 x 4 D works for 6..16 cells/D.
    const FixedSphereResult res = runFixedSphere(c);
    std::string per;
    for (size_t k = 0; k < res.cellsPerLevel.size(); ++k)
      per += (k ? " " : "") + std::to_string(res.cellsPerLevel[k]);
    std::printf("%3d %6d %4.0f  %.5f %9zu %6d %8.2f %8.1f %7.3f\n", r.cpd, r.levels, r.band,
                res.dragCoefficient, res.cells, res.steps, res.setupSeconds, res.stepSeconds,
                res.stepSeconds / res.steps);
    std::fprintf(f, "%d,%d,%g,%.6f,%zu,%s,%d,%.3f,%.3f\n", r.cpd, r.levels, r.band,
                 res.dragCoefficient, res.cells, per.c_str(), res.steps, res.setupSeconds,
                 res.stepSeconds);
    std::fflush(f);
    std::fflush(stdout);
  }
  std::fclose(f);
  return 0;
}

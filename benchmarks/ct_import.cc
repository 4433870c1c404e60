// CT import benchmark: writes a synthetic N^3 8-bit filter wall (cordierite 200/12: porosity
// 0.475, mean pore chord 13.5 um, 1 um voxels) as a multi-page TIFF, then imports it as
// `hfdib ct2vdb` does (streamed slices -> BoolGrid -> level set + report). Prints one table row:
// N, voxels, import s, peak resident memory of the import (MiB), porosity, mean pore chord.
// The generator runs in its own process first (its dense volume would otherwise count in the
// peak memory of the import).
//
//   bench_ct_import generate N DIR ; bench_ct_import import N DIR
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "geometry/CtImport.h"
#include "geometry/SyntheticWall.h"

using namespace hfdib;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s generate|import N DIR\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  const int n = std::atoi(argv[2]);
  const std::string dir = argv[3];
  const std::string path = dir + "/bench_wall_" + std::to_string(n) + ".tif";
  SyntheticWallSpec spec;
  spec.dims = {n, n, n};
  spec.voxelSize_m = 1e-6;
  spec.porosity = 0.475;
  spec.meanPoreChord_m = 13.5e-6;
  if (mode == "generate") {
    writeSyntheticWallTiff(path, spec);
    return 0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto reader = openVolume(path, spec.voxelSize_m);
  WallReport report;
  const LevelSet wall = segmentWall(*reader, {}, &report);
  writeWallVdb(dir + "/bench_wall_" + std::to_string(n) + ".vdb", wall);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  std::printf("| %d^3 8-bit TIFF | %.3g | %.1f | %.0f | %.4f | %.2f |\n", n, double(n) * n * n,
              seconds, double(ru.ru_maxrss) / 1024.0, report.porosityVoxels,
              1e6 * report.meanPoreChord_m);
  return 0;
}

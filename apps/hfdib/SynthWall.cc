#include "apps/hfdib/SynthWall.h"

#include <memory>
#include <vector>

#include "engine/Log.h"
#include "geometry/SyntheticWall.h"

namespace hfdib {

std::function<int()> addSynthWallCommand(CLI::App& app) {
  struct Options {
    std::string output;
    std::vector<int> voxels{128, 128, 128};
    SyntheticWallSpec spec;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "synthwall", "Write a synthetic filter wall (overlapping grains) as an 8-bit TIFF stack");
  cmd->add_option("-o,--output", o->output, "Output multi-page .tif")->required();
  cmd->add_option("--voxels", o->voxels, "Voxels along x, y, z")
      ->expected(3)
      ->check(CLI::Range(8, 4096));
  cmd->add_option("--voxel-size", o->spec.voxelSize_m, "Voxel edge in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--porosity", o->spec.porosity, "Target porosity")->check(CLI::Range(0.01, 0.99));
  cmd->add_option("--pore-size", o->spec.meanPoreChord_m, "Target mean pore chord in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->spec.seed, "Random seed");
  return [cmd, o]() -> int {
    if (!*cmd) return -1;
    for (int a = 0; a < 3; ++a) o->spec.dims[a] = o->voxels[a];
    const double written = writeSyntheticWallTiff(o->output, o->spec);
    logger().info("{}: {} x {} x {} voxels of {:.3g} m, grain radius {:.3g} m, porosity {:.4f} "
                  "(target {:.4f}), target mean pore chord {:.3g} m, specific surface {:.4g} 1/m",
                  o->output, o->spec.dims[0], o->spec.dims[1], o->spec.dims[2],
                  o->spec.voxelSize_m, grainRadiusFor(o->spec), written, o->spec.porosity,
                  o->spec.meanPoreChord_m, expectedSpecificSurface(o->spec));
    return 0;
  };
}

}  // namespace hfdib

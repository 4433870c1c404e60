#include "apps/hfdib/SynthWall.h"

#include <memory>
#include <string>
#include <vector>

#include "engine/Log.h"
#include "geometry/SyntheticWall.h"

namespace hfdib {

std::function<int()> addSynthWallCommand(CLI::App& app) {
  struct Options {
    std::string output, section;
    std::vector<int> voxels{128, 128, 128};
    WallSectionSpec spec;
  };
  auto o = std::make_shared<Options>();
  SyntheticWallSpec& wall = o->spec.wall;
  auto* cmd = app.add_subcommand(
      "synthwall", "Write a synthetic filter wall (overlapping grains) as an 8-bit TIFF stack");
  cmd->add_option("-o,--output", o->output, "Output multi-page .tif")->required();
  cmd->add_option("--voxels", o->voxels,
                  "Voxels along x, y, z (with --section, z follows from --thickness and --channel)")
      ->expected(3)
      ->check(CLI::Range(8, 4096));
  cmd->add_option("--voxel-size", wall.voxelSize_m, "Voxel edge in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--porosity", wall.porosity, "Target porosity")->check(CLI::Range(0.01, 0.99));
  cmd->add_option("--pore-size", wall.meanPoreChord_m, "Target mean pore chord in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", wall.seed, "Random seed");
  cmd->add_option("--section", o->section,
                  "Washcoating wall section along z: 'open' (a large pore through the wall) or "
                  "'closed' (the same pore capped by a dense skin at the inlet face, z low)")
      ->check(CLI::IsMember({"open", "closed"}));
  cmd->add_option("--thickness", o->spec.thickness_m, "Section: wall thickness in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--channel", o->spec.channel_m,
                  "Section: free channel layer above and below the wall in metres")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--large-pore", o->spec.largePoreDiameter_m,
                  "Section: diameter of the large pore in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--skin", o->spec.skinThickness_m, "Closed section: skin thickness in metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--skin-pore-size", o->spec.skinPoreSize_m,
                  "Closed section: mean pore chord of a permeable skin in metres (finer grains "
                  "at the wall's porosity: the carrier passes, particles larger than the pores "
                  "do not); default 0: a dense skin")
      ->check(CLI::NonNegativeNumber);
  return [cmd, o]() -> int {
    if (!*cmd) return -1;
    SyntheticWallSpec& s = o->spec.wall;
    for (int a = 0; a < 3; ++a) s.dims[a] = o->voxels[a];
    if (!o->section.empty()) {
      o->spec.closed = o->section == "closed";
      const WallSectionReport r = writeWallSectionTiff(o->output, o->spec);
      logger().info("{}: {} wall section, {} x {} x {} voxels of {:.3g} m, wall slices [{}, {}) "
                    "(inlet at {}), large pore {:.3g} m, grain radius {:.3g} m; porosity {:.4f} "
                    "(wall {:.4f})",
                    o->output, o->section, r.dims[0], r.dims[1], r.dims[2], s.voxelSize_m,
                    r.wallBegin, r.wallEnd, r.wallBegin, o->spec.largePoreDiameter_m,
                    grainRadiusFor(s), r.porosityAll, r.porosityWall);
      return 0;
    }
    const double written = writeSyntheticWallTiff(o->output, s);
    logger().info("{}: {} x {} x {} voxels of {:.3g} m, grain radius {:.3g} m, porosity {:.4f} "
                  "(target {:.4f}), target mean pore chord {:.3g} m, specific surface {:.4g} 1/m",
                  o->output, s.dims[0], s.dims[1], s.dims[2], s.voxelSize_m, grainRadiusFor(s),
                  written, s.porosity, s.meanPoreChord_m, expectedSpecificSurface(s));
    return 0;
  };
}

}  // namespace hfdib

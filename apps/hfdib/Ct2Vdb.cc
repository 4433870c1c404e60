#include "apps/hfdib/Ct2Vdb.h"

#include <array>
#include <memory>
#include <vector>
#include <string>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "geometry/CtImport.h"

namespace hfdib {

std::function<int()> addCt2VdbCommand(CLI::App& app) {
  struct Options {
    std::string input, output;
    double voxelSize = 0, spacingUnit = 1e-3;
    int threshold = -1, halfWidth = 3;
    bool solidDark = false;
    size_t minIsland = 0, minPore = 0;
    std::vector<int> crop;
    int resample = 1;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("ct2vdb", "Convert a CT scan of a porous wall to a VDB level set");
  cmd->add_option("input", o->input,
                  "Folder of .tif slices, a multi-page .tif, or a .mhd header with its raw file")
      ->required();
  cmd->add_option("-o,--output", o->output, "Output .vdb (grids 'wall' and 'density')")
      ->required();
  cmd->add_option("--voxel-size", o->voxelSize,
                  "Voxel edge in metres (required for TIFF; overrides the .mhd spacing)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--spacing-unit", o->spacingUnit,
                  "Unit of .mhd ElementSpacing in metres (default 1e-3: millimetres)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threshold", o->threshold, "Grey value separating solid and pore (-1: Otsu)")
      ->check(CLI::Range(-1, 65535));
  cmd->add_flag("--solid-dark", o->solidDark, "Solid is darker than pores (default: brighter)");
  cmd->add_option("--min-island", o->minIsland,
                  "Remove solid islands smaller than this many voxels (0: keep all)");
  cmd->add_option("--min-pore", o->minPore,
                  "Fill closed pores smaller than this many voxels (0: keep all)");
  cmd->add_option("--half-width", o->halfWidth, "Narrow-band half width in voxels")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--crop", o->crop, "Crop box x0 y0 z0 x1 y1 z1 in input voxels ([lo, hi))")
      ->expected(6);
  cmd->add_option("--resample", o->resample, "Average every F^3 voxels into one (F >= 1)")
      ->check(CLI::Range(1, 64));
  return [cmd, o]() -> int {
    if (!*cmd) return -1;
    auto reader = openVolume(o->input, o->voxelSize, o->spacingUnit);
    if (!o->crop.empty() || o->resample > 1) {
      std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
      if (!o->crop.empty())
        for (int a = 0; a < 3; ++a) lo[a] = o->crop[a], hi[a] = o->crop[3 + a];
      reader = cropAndResample(std::move(reader), lo, hi, o->resample);
    }
    SegmentationOptions seg;
    seg.threshold = o->threshold;
    seg.solidIsBright = !o->solidDark;
    seg.halfWidthVoxels = o->halfWidth;
    seg.minIslandVoxels = o->minIsland;
    seg.minClosedPoreVoxels = o->minPore;
    WallReport report;
    const LevelSet wall = segmentWall(*reader, seg, &report);
    writeWallVdb(o->output, wall);
    const auto& d = report.info.dims;
    logger().info("{}: {} x {} x {} voxels of {:.4g} m, threshold {}{}; porosity {:.4f} (voxels) "
                  "{:.4f} (level set); specific surface {:.4g} 1/m; mean pore chord {:.4g} m; {} "
                  "islands and {} closed pores removed; {:.2f} s -> {}",
                  o->input, d[0], d[1], d[2], report.info.voxelSize_m, report.threshold,
                  report.otsu ? " (Otsu)" : "", report.porosityVoxels, report.porosityLevelSet,
                  report.specificSurface_per_m, report.meanPoreChord_m, report.islandsRemoved,
                  report.poresFilled,
                  report.seconds, o->output);
    return 0;
  };
}

}  // namespace hfdib

#include "apps/hfdib/Ct2Vdb.h"

#include <fmt/format.h>

#include <array>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "geometry/CtImport.h"

namespace hfdib {
namespace {

std::string jsonList(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += fmt::format("{}{:.6g}", i ? ", " : "", v[i]);
  return out + "]";
}

std::string jsonEscaped(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return out;
}

/// The import report as JSON (lengths in metres; pore_size_distribution.volume_fraction[i]: pore
/// volume fraction with local thickness in [i, i + 1) voxel_size_m).
void writeJsonReport(const std::string& path, const std::string& input, const WallReport& r) {
  std::ofstream out(path);
  if (!out) throw IoError(fmt::format("cannot write report '{}'", path));
  const auto& d = r.info.dims;
  const PoreSizeDistribution& p = r.poreSizes;
  std::vector<double> chords(r.poreChordHistogram.begin(), r.poreChordHistogram.end());
  out << fmt::format(
      "{{\n  \"input\": \"{}\",\n  \"dims\": [{}, {}, {}],\n  \"voxel_size_m\": {:.6g},\n"
      "  \"threshold\": {},\n  \"otsu\": {},\n  \"porosity_voxels\": {:.6g},\n"
      "  \"porosity_level_set\": {:.6g},\n  \"specific_surface_per_m\": {:.6g},\n"
      "  \"mean_pore_chord_m\": {:.6g},\n  \"pore_chord_histogram_x\": {},\n"
      "  \"islands_removed\": {},\n  \"closed_pores_filled\": {},\n  \"seconds\": {:.3f},\n",
      jsonEscaped(input), d[0], d[1], d[2], r.info.voxelSize_m, r.threshold, r.otsu, r.porosityVoxels,
      r.porosityLevelSet, r.specificSurface_per_m, r.meanPoreChord_m, jsonList(chords),
      r.islandsRemoved, r.poresFilled, r.seconds);
  out << fmt::format(
      "  \"pore_size_distribution\": {{\n    \"computed\": {},\n    \"method\": \"local thickness "
      "(maximal inscribed spheres), volume weighted\",\n    \"dims\": [{}, {}, {}],\n"
      "    \"coarsening\": {},\n    \"voxel_size_m\": {:.6g},\n    \"porosity\": {:.6g},\n"
      "    \"d10_m\": {:.6g},\n    \"d50_m\": {:.6g},\n    \"d90_m\": {:.6g},\n"
      "    \"mean_m\": {:.6g},\n    \"max_m\": {:.6g},\n"
      "    \"percolation_diameter_m\": [{:.6g}, {:.6g}, {:.6g}],\n"
      "    \"volume_fraction\": {},\n    \"seconds\": {:.3f}\n  }}\n}}\n",
      p.computed, p.dims[0], p.dims[1], p.dims[2], p.coarsening, p.voxelSize_m, p.porosity,
      p.d10_m, p.d50_m, p.d90_m, p.mean_m, p.max_m, p.percolationDiameter_m[0],
      p.percolationDiameter_m[1], p.percolationDiameter_m[2], jsonList(p.volumeFraction),
      p.seconds);
  if (!out) throw IoError(fmt::format("cannot write report '{}'", path));
}

}  // namespace

std::function<int()> addCt2VdbCommand(CLI::App& app) {
  struct Options {
    std::string input, output, report;
    bool noPsd = false;
    std::size_t psdMaxVoxels = std::size_t(256) * 256 * 256;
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
                  "Folder of .tif slices, a multi-page .tif, a MetaImage .mhd/.mha or an NRRD .nhdr")
      ->required();
  cmd->add_option("-o,--output", o->output, "Output .vdb (grids 'wall' and 'density'; lengths in metres for voxels from 25 um, "
                  "in micrometres below, as metadata length_unit_m says)")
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
  cmd->add_option("--report", o->report, "Also write the report as JSON to this file");
  cmd->add_flag("--no-psd", o->noPsd, "Skip the local-thickness pore-size distribution");
  cmd->add_option("--psd-max-voxels", o->psdMaxVoxels,
                  "Pore-size distribution on the scan coarsened by an integer factor to at most "
                  "this many voxels (default 256^3; 0: full resolution)");
  return [cmd, o]() -> int {
    if (!*cmd) return -1;
    // The volume as read, cropped and resampled by `factor`.
    auto open = [&](int factor) {
      auto reader = openVolume(o->input, o->voxelSize, o->spacingUnit);
      if (o->crop.empty() && factor == 1) return reader;
      std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
      if (!o->crop.empty())
        for (int a = 0; a < 3; ++a) lo[a] = o->crop[a], hi[a] = o->crop[3 + a];
      return cropAndResample(std::move(reader), lo, hi, factor);
    };
    auto reader = open(1);
    // A level set needs a representable voxel: 1 nm to 1 m (OpenVDB refuses a zero scale).
    const double voxel = reader->info().voxelSize_m;
    if (!(voxel >= 1e-9 && voxel <= 1.0))
      throw InputError(fmt::format(
          "'{}': voxel size {:.4g} m is outside [1e-09, 1] m; set --voxel-size (metres) or "
          "--spacing-unit (the unit of the .mhd spacing, default 1e-3) so that it is",
          o->input, voxel));
    SegmentationOptions seg;
    seg.threshold = o->threshold;
    seg.solidIsBright = !o->solidDark;
    seg.halfWidthVoxels = o->halfWidth;
    seg.minIslandVoxels = o->minIsland;
    seg.minClosedPoreVoxels = o->minPore;
    seg.poreSizeDistribution = !o->noPsd;
    seg.psdMaxVoxels = o->psdMaxVoxels;
    if (o->resample > 1) {
      // Resampling must leave the pores resolved: at least kMinPoreVoxels voxels across the
      // mean pore chord (the mean intercept length the report gives), measured at the input's
      // resolution in two streamed passes before the resampling.
      constexpr double kMinPoreVoxels = 3;
      const double chord = meanPoreChordVoxels(*reader, seg);
      if (!(chord / o->resample >= kMinPoreVoxels)) {
        const int largest = int(chord / kMinPoreVoxels);
        throw InputError(fmt::format(
            "'{}': --resample {} leaves {:.3g} voxels across the mean pore chord ({:.4g} m, "
            "{:.3g} voxels of {:.4g} m as read); at least {} are needed: {}",
            o->input, o->resample, chord / o->resample, chord * voxel, chord, voxel,
            kMinPoreVoxels,
            largest >= 2 ? fmt::format("use --resample {} or less", largest)
                         : std::string("do not resample this scan")));
      }
      reader = open(o->resample);
    }
    WallReport report;
    const LevelSet wall = segmentWall(*reader, seg, &report);
    const double unit_m = writeWallVdb(o->output, wall);
    const auto& d = report.info.dims;
    logger().info("{}: {} x {} x {} voxels of {:.4g} m, threshold {}{}; porosity {:.4f} (voxels) "
                  "{:.4f} (level set); specific surface {:.4g} 1/m; mean pore chord {:.4g} m; {} "
                  "islands and {} closed pores removed; {:.2f} s -> {} (lengths in {})",
                  o->input, d[0], d[1], d[2], report.info.voxelSize_m, report.threshold,
                  report.otsu ? " (Otsu)" : "", report.porosityVoxels, report.porosityLevelSet,
                  report.specificSurface_per_m, report.meanPoreChord_m, report.islandsRemoved,
                  report.poresFilled, report.seconds, o->output,
                  unit_m == 1.0 ? "m" : "um: OpenVDB holds voxels under 25 um only in a smaller "
                                        "unit; metadata length_unit_m = 1e-06");
    const PoreSizeDistribution& p = report.poreSizes;
    if (p.computed)
      logger().info("pore sizes (local thickness, volume weighted) on {} x {} x {} voxels of "
                    "{:.4g} m (coarsened x{}): d10 {:.4g} m, d50 {:.4g} m, d90 {:.4g} m, mean "
                    "{:.4g} m, max {:.4g} m; percolation diameter x {:.4g} y {:.4g} z {:.4g} m; "
                    "{:.2f} s",
                    p.dims[0], p.dims[1], p.dims[2], p.voxelSize_m, p.coarsening, p.d10_m,
                    p.d50_m, p.d90_m, p.mean_m, p.max_m, p.percolationDiameter_m[0],
                    p.percolationDiameter_m[1], p.percolationDiameter_m[2], p.seconds);
    if (!o->report.empty()) writeJsonReport(o->report, o->input, report);
    return 0;
  };
}

}  // namespace hfdib

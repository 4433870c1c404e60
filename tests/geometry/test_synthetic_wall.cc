// Synthetic filter wall -> TIFF stack -> CT importer, end to end, against the Boolean-model closed
// forms of the generator (porosity, mean pore chord, specific surface) for the two substrates of
// ../shared/reference/filter_walls.md closest to washcoating studies.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "engine/Errors.h"
#include "geometry/CtImport.h"
#include "geometry/SyntheticWall.h"
#include "tests/support/ValidationSummary.h"

using namespace hfdib;

namespace {

struct Substrate {
  const char* name;
  double porosity;     // filter_walls.md
  double poreSize_m;   // mean pore size, filter_walls.md
};

void runSubstrate(const Substrate& sub) {
  SyntheticWallSpec spec;
  spec.dims = {256, 256, 256};
  spec.voxelSize_m = 0.5e-6;  // 0.5 um voxels, the fine end of filter-wall micro-CT (0.5-2 um)
  spec.porosity = sub.porosity;
  spec.meanPoreChord_m = sub.poreSize_m;
  const std::string path = test::validationDir("synthetic_wall") + "/" + sub.name + ".tif";
  const double written = writeSyntheticWallTiff(path, spec);
  auto reader = openVolume(path, spec.voxelSize_m);
  WallReport report;
  segmentWall(*reader, {}, &report);
  const double phiErr = std::abs(report.porosityVoxels - spec.porosity);
  // Mean chord target from the generator's grain radius and the realised porosity (the Poisson
  // scatter of the grain count moves both together: l_p = 4 r / (3 ln(1/phi))).
  const double chordRef = 4 * grainRadiusFor(spec) / (3 * std::log(1 / written));
  const double chordErr = std::abs(report.meanPoreChord_m / chordRef - 1);
  const double svRatio = report.specificSurface_per_m / expectedSpecificSurface(spec);
  std::printf("%s: grain radius %.2f um; porosity written %.4f, imported %.4f (target %.3f); mean "
              "pore chord %.2f um (Boolean model at that porosity %.2f); S_v %.4g 1/m (Boolean model %.4g)\n",
              sub.name, 1e6 * grainRadiusFor(spec), written, report.porosityVoxels, spec.porosity,
              1e6 * report.meanPoreChord_m, 1e6 * chordRef,
              report.specificSurface_per_m, expectedSpecificSurface(spec));
  // Tolerances: the 128 um sample holds ~10^3 grains, so the realised porosity of the Poisson
  // process scatters by ~0.01 (1/sqrt of the grain count, times phi ln(1/phi)): 0.02 absolute.
  // Mean chord: pore chords of the Boolean model are exponentially distributed, so the fraction
  // shorter than one voxel (lost to the segmentation) is 1 - exp(-h / l_p) ~ 4 % here, which
  // lengthens the estimate by about as much: 5 %. S_v from the level set of a voxelised wall:
  // 15 % (the same unresolved throats, and the staircase that the level set only partly smooths).
  const std::string c = fmt::format("synthetic_wall_{}", sub.name);
  test::recordValidation(c, "porosity_abs_error", phiErr, 0, 0.02, "-", phiErr <= 0.02);
  test::recordValidation(c, "mean_pore_chord_rel_error", chordErr, 0, 0.05, "-", chordErr <= 0.05);
  test::recordValidation(c, "specific_surface_over_boolean_model", svRatio, 1, 0.15, "-",
                         std::abs(svRatio - 1) <= 0.15);
  EXPECT_LE(phiErr, 0.02);
  EXPECT_LE(chordErr, 0.05);
  EXPECT_NEAR(svRatio, 1.0, 0.15);
  EXPECT_FALSE(report.poreChordHistogram.empty());
}

}  // namespace

TEST(GeometrySyntheticWall, CordieriteDieselFilter) { runSubstrate({"cordierite_200_12", 0.475, 13.5e-6}); }
TEST(GeometrySyntheticWall, SiliconCarbideFilter) { runSubstrate({"sic", 0.47, 12e-6}); }

TEST(GeometrySyntheticWall, CropAndResampleKeepPorosity) {
  // Crop: the porosity of the cropped import must equal the pore fraction of the same box counted
  // directly in the written slices (exact). Resampling x2: averaging 2^3 blocks and thresholding
  // (majority) loses solid and pore features thinner than 2 voxels; for grains of 6 voxels radius
  // that moves the porosity by a few per cent: within 0.03 of the full-resolution value.
  SyntheticWallSpec spec;
  spec.dims = {128, 128, 128};
  spec.voxelSize_m = 1e-6;
  spec.porosity = 0.5;
  spec.meanPoreChord_m = 12e-6;
  const std::string path = test::validationDir("synthetic_wall") + "/crop_resample.tif";
  const double written = writeSyntheticWallTiff(path, spec);
  WallReport full, cropped, coarse;
  { auto r = openVolume(path, 1e-6); segmentWall(*r, {}, &full); }
  {
    auto r = cropAndResample(openVolume(path, 1e-6), {32, 32, 32}, {96, 96, 96}, 1);
    EXPECT_EQ(r->info().dims[0], 64);
    segmentWall(*r, {}, &cropped);
  }
  {
    auto r = cropAndResample(openVolume(path, 1e-6), {0, 0, 0}, {0, 0, 0}, 2);
    EXPECT_EQ(r->info().dims[2], 64);
    EXPECT_DOUBLE_EQ(r->info().voxelSize_m, 2e-6);
    segmentWall(*r, {}, &coarse);
  }
  std::printf("porosity: written %.4f, full %.4f, crop 64^3 %.4f, resampled x2 %.4f\n", written,
              full.porosityVoxels, cropped.porosityVoxels, coarse.porosityVoxels);
  ASSERT_TRUE(full.threshold > 40 && full.threshold <= 200);  // grey levels 40 (pore), 200
  EXPECT_NEAR(full.porosityVoxels, written, 1e-12);  // the importer recovers the voxels exactly
  double poreInBox = 0;
  {
    auto r = openVolume(path, 1e-6);
    std::vector<std::uint16_t> slice;
    for (int z = 32; z < 96; ++z) {
      r->readSlice(z, slice);
      for (int y = 32; y < 96; ++y)
        for (int x = 32; x < 96; ++x) poreInBox += slice[size_t(y) * 128 + x] < full.threshold;
    }
  }
  EXPECT_NEAR(cropped.porosityVoxels, poreInBox / (64.0 * 64 * 64), 1e-12);
  EXPECT_NEAR(coarse.porosityVoxels, written, 0.03);
  EXPECT_THROW(cropAndResample(openVolume(path, 1e-6), {0, 0, 100}, {10, 10, 200}, 1), InputError);
  EXPECT_THROW(cropAndResample(openVolume(path, 1e-6), {0, 0, 0}, {0, 0, 0}, 0), InputError);
}

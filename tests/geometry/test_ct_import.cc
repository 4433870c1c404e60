// CT import: readers (raw + .mhd, TIFF multi-page and folder), errors on bad input (unit), and the
// segmented wall of a synthetic volume against closed forms (validation).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <tiffio.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <tuple>
#include <vector>

#include "engine/Errors.h"
#include "geometry/CtImport.h"
#include "geometry/MassProperties.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

namespace fs = std::filesystem;

/// Synthetic scan: n^3 voxels of solid (200) with one spherical pore (40) of radius r voxels.
struct Scan {
  int n = 40;
  double r = 12;
  double cx = 20.3, cy = 19.6, cz = 20.1;
  bool features = false;  // a solid island (r 2) in the pore, a closed pore (r 2) in the solid
  bool island(int x, int y, int z) const {
    return features && (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) < 4.0;
  }
  bool smallPore(int x, int y, int z) const {
    return features &&
           (x - 6.2) * (x - 6.2) + (y - 6.7) * (y - 6.7) + (z - 33.1) * (z - 33.1) < 4.0;
  }
  bool pore(int x, int y, int z) const {
    const bool big = (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) < r * r;
    return (big && !island(x, y, z)) || smallPore(x, y, z);
  }
  std::size_t count(bool (Scan::*predicate)(int, int, int) const) const {
    std::size_t n3 = 0;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) n3 += (this->*predicate)(x, y, z);
    return n3;
  }
  std::uint16_t value(int x, int y, int z) const { return pore(x, y, z) ? 40 : 200; }
  std::size_t poreVoxels() const {
    std::size_t count = 0;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) count += pore(x, y, z);
    return count;
  }
};

std::string dir(const std::string& name) {
  const std::string d = test::validationDir("geometry/ct/" + name);
  return d;
}

void writeMhd(const Scan& s, const std::string& folder, const std::string& type, long extraBytes) {
  std::ofstream(folder + "/scan.mhd")
      << "ObjectType = Image\nNDims = 3\nDimSize = " << s.n << " " << s.n << " " << s.n
      << "\nElementSpacing = 0.01 0.01 0.01\n"
      << "ElementType = " << type << "\nElementDataFile = scan.raw\n";
  std::ofstream raw(folder + "/scan.raw", std::ios::binary);
  std::vector<char> bytes;
  for (int z = 0; z < s.n; ++z)
    for (int y = 0; y < s.n; ++y)
      for (int x = 0; x < s.n; ++x) bytes.push_back(char(s.value(x, y, z)));
  bytes.resize(std::size_t(long(bytes.size()) + extraBytes));
  raw.write(bytes.data(), std::streamsize(bytes.size()));
}

/// 16-bit TIFF pages (one file, or one file per slice when perSlice).
void writeTiff(const Scan& s, const std::string& folder, bool perSlice, int badSlice = -1) {
  TIFF* tif = nullptr;
  for (int z = 0; z < s.n; ++z) {
    if (perSlice || z == 0)
      tif = TIFFOpen(
          (perSlice ? fmt::format("{}/slice_{:03d}.tif", folder, z) : folder + "/stack.tif")
              .c_str(),
          "w");
    const int width = z == badSlice ? s.n + 1 : s.n;
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, width);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, s.n);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 1);
    std::vector<std::uint16_t> row(width);
    for (int y = 0; y < s.n; ++y) {
      for (int x = 0; x < width; ++x)
        row[x] = std::uint16_t(s.value(std::min(x, s.n - 1), y, z) * 100);
      TIFFWriteScanline(tif, row.data(), std::uint32_t(y));
    }
    if (perSlice)
      TIFFClose(tif);
    else
      TIFFWriteDirectory(tif);
  }
  if (!perSlice) TIFFClose(tif);
}

TEST(GeometryCtUnit, OtsuSplitsTwoPeaks) {
  std::vector<std::uint64_t> histogram(256, 0);
  histogram[40] = 1000;
  histogram[200] = 3000;
  const int t = otsuThreshold(histogram);
  EXPECT_GT(t, 40);
  EXPECT_LE(t, 200);
}

TEST(GeometryCtUnit, AllReadersGiveTheSameSolid) {
  const Scan scan;
  const std::size_t solid = std::size_t(scan.n) * scan.n * scan.n - scan.poreVoxels();
  const std::string mhd = dir("mhd"), stack = dir("stack"), folder = dir("folder");
  writeMhd(scan, mhd, "MET_UCHAR", 0);
  writeTiff(scan, stack, false);
  writeTiff(scan, folder, true);
  for (const auto& [path, voxelSize] :
       {std::pair{mhd + "/scan.mhd", 0.0}, std::pair{stack + "/stack.tif", 1e-5},
        std::pair{folder, 1e-5}}) {
    auto reader = openVolume(path, voxelSize);
    EXPECT_EQ(reader->info().dims[2], scan.n) << path;
    EXPECT_NEAR(reader->info().voxelSize_m, 1e-5, 1e-12) << path;  // .mhd: 0.01 mm
    WallReport report;
    segmentWall(*reader, {}, &report);
    EXPECT_TRUE(report.otsu);
    EXPECT_EQ(report.solidVoxels, solid) << path;  // exact: noise-free two-phase data
  }
}

TEST(GeometryCtUnit, IslandsRemovedClosedPoresFilledAndVdbWritten) {
  Scan scan;
  scan.features = true;
  const std::string folder = dir("features");
  writeMhd(scan, folder, "MET_UCHAR", 0);
  auto reader = openVolume(folder + "/scan.mhd");
  SegmentationOptions options;
  options.minIslandVoxels = 100;      // the island has ~33 voxels, the wall ~56 000
  options.minClosedPoreVoxels = 100;  // the small pore ~33, the big one ~7 000
  WallReport report;
  const LevelSet wall = segmentWall(*reader, options, &report);
  EXPECT_EQ(report.islandsRemoved, 1u);
  EXPECT_EQ(report.islandVoxelsRemoved, scan.count(&Scan::island));
  EXPECT_EQ(report.poresFilled, 1u);
  EXPECT_EQ(report.poreVoxelsFilled, scan.count(&Scan::smallPore));
  const std::size_t all = std::size_t(scan.n) * scan.n * scan.n;
  EXPECT_EQ(report.solidVoxels, all - scan.count(&Scan::pore) - scan.count(&Scan::island) +
                                    scan.count(&Scan::smallPore));
  const std::string path = folder + "/wall.vdb";
  writeWallVdb(path, wall);
  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  EXPECT_TRUE(file.hasGrid("wall"));
  EXPECT_TRUE(file.hasGrid("density"));
  auto density = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("density"));
  file.close();
  ASSERT_TRUE(density);
  EXPECT_EQ(density->getGridClass(), openvdb::GRID_FOG_VOLUME);
  // Deep in the solid (voxel 6, 34, 6: 5+ voxels from the faces and the pores, beyond the 3-voxel
  // band) the fog density is 1; in the big pore it is 0.
  auto accessor = density->getConstAccessor();
  EXPECT_FLOAT_EQ(accessor.getValue(openvdb::Coord(6, 34, 6)), 1.0f);
  EXPECT_FLOAT_EQ(accessor.getValue(openvdb::Coord(20, 20, 28)), 0.0f);
  EXPECT_NO_THROW(LevelSet::read(path, "wall"));
}

TEST(GeometryCtUnit, WallVdbLengthsInMetresWhereOpenVdbAllows) {
  // Voxels from 25 um up are stored in metres (what Houdini, Blender and vdb_print read as the
  // size); smaller ones in micrometres, as the metadata say. Both read back to the same wall.
  const Scan scan;
  const std::string folder = dir("units");
  writeMhd(scan, folder, "MET_UCHAR", 0);
  for (const auto& [voxel, fileVoxel, unit] :
       {std::tuple{1e-4, 1e-4, "m"}, std::tuple{1e-5, 10.0, "um"}}) {
    auto reader = openVolume(folder + "/scan.mhd", voxel);
    const LevelSet wall = segmentWall(*reader);
    const std::string path = fmt::format("{}/wall_{}.vdb", folder, unit);
    EXPECT_DOUBLE_EQ(writeWallVdb(path, wall), std::string(unit) == "m" ? 1.0 : 1e-6);
    openvdb::initialize();
    openvdb::io::File file(path);
    file.open();
    for (const char* name : {"wall", "density"}) {
      auto grid = file.readGrid(name);
      EXPECT_NEAR(grid->voxelSize()[0], fileVoxel, 1e-9 * fileVoxel) << name;
      EXPECT_EQ(grid->metaValue<std::string>("length_unit"), unit) << name;
    }
    auto levelSet = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("wall"));
    file.close();
    EXPECT_NEAR(levelSet->background(), 3 * fileVoxel, 1e-6 * fileVoxel);  // 3-voxel band
    const LevelSet back = LevelSet::read(path, "wall");
    EXPECT_NEAR(back.voxelSize(), voxel, 1e-12 * voxel);
    EXPECT_NEAR(computeMassProperties(back).volume_m3, computeMassProperties(wall).volume_m3,
                1e-5 * computeMassProperties(wall).volume_m3);
  }
}

TEST(GeometryCtUnit, BadInputsAreInputErrors) {
  const Scan scan;
  const std::string truncated = dir("truncated"), longer = dir("longer"), floaty = dir("float");
  writeMhd(scan, truncated, "MET_UCHAR", -100);
  writeMhd(scan, longer, "MET_UCHAR", 7);
  writeMhd(scan, floaty, "MET_FLOAT", 0);
  auto message = [](const std::string& path, double voxel = 0) {
    try {
      openVolume(path, voxel);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(truncated + "/scan.mhd").find("truncated"), std::string::npos);
  EXPECT_NE(message(longer + "/scan.mhd").find("too long"), std::string::npos);
  EXPECT_NE(message(floaty + "/scan.mhd").find("unsupported ElementType"), std::string::npos);
  const std::string mixed = dir("mixed");
  writeTiff(scan, mixed, true, 5);
  EXPECT_NE(message(mixed, 1e-5).find("slice 5"), std::string::npos) << message(mixed, 1e-5);
  const std::string stack = dir("stack");
  writeTiff(scan, stack, false);
  EXPECT_NE(message(stack + "/stack.tif").find("voxel size"), std::string::npos);
  EXPECT_THROW(openVolume(dir("stack") + "/none.mhd"), IoError);
  // A uniform scan has nothing to segment.
  Scan uniform;
  uniform.r = 0;
  const std::string flat = dir("flat");
  writeMhd(uniform, flat, "MET_UCHAR", 0);
  auto reader = openVolume(flat + "/scan.mhd");
  EXPECT_THROW(segmentWall(*reader), InputError);
}

TEST(GeometryCtValidation, SphericalPorePorosityAndSurface) {
  // Porosity: the voxel count against 4/3 pi r^3 / n^3 (digitisation of a 12-voxel sphere: 1 %),
  // and the level set's volume against the voxel count (interface on voxel faces: 1 %).
  // Specific surface: the wall's zero set lies on the voxel faces between solid and pore, and its
  // marching-cubes mesh chamfers the stairs (a raw staircase would give 3/2 of 4 pi r^2); for a
  // 12-voxel pore it is asserted within 5 % of 4 pi r^2 per inner-box volume.
  const Scan scan;
  const std::string mhd = dir("validation");
  writeMhd(scan, mhd, "MET_UCHAR", 0);
  auto reader = openVolume(mhd + "/scan.mhd");
  WallReport report;
  segmentWall(*reader, {}, &report);
  const double n3 = std::pow(scan.n, 3), pi = std::numbers::pi;
  const double exactPorosity = 4.0 / 3.0 * pi * std::pow(scan.r, 3) / n3;
  const int inner = scan.n - 6;  // the box less the 3-voxel band at each face
  const double exactSurface = 4 * pi * scan.r * scan.r / (std::pow(inner, 3) * 1e-5);
  const double porosityError = std::abs(report.porosityVoxels / exactPorosity - 1);
  const double levelSetError = std::abs(report.porosityLevelSet / report.porosityVoxels - 1);
  const double surfaceRatio = report.specificSurface_per_m / exactSurface;
  fmt::print(
      "ct pore: threshold {} (Otsu), porosity {:.5f} (exact {:.5f}, level set {:.5f}), "
      "specific surface ratio {:.3f}, {:.3f} s\n",
      report.threshold, report.porosityVoxels, exactPorosity, report.porosityLevelSet, surfaceRatio,
      report.seconds);
  test::recordValidation("geometry_ct_spherical_pore", "porosity_rel_error", porosityError, 0, 1e-2,
                         "-", porosityError <= 1e-2);
  test::recordValidation("geometry_ct_spherical_pore", "levelset_vs_voxel_porosity", levelSetError,
                         0, 1e-2, "-", levelSetError <= 1e-2);
  test::recordValidation("geometry_ct_spherical_pore", "specific_surface_ratio", surfaceRatio, 1,
                         0.05, "-", std::abs(surfaceRatio - 1) <= 0.05);
  test::printTiming("geometry_ct_spherical_pore", "segment_seconds_40cubed", report.seconds, 0,
                         0, "s", true);
  EXPECT_LE(porosityError, 1e-2);
  EXPECT_LE(levelSetError, 1e-2);
  EXPECT_NEAR(surfaceRatio, 1.0, 0.05);
}

/// 8-bit raw + .mhd of a dims volume (1 um voxels): pore (40) where pore(x, y, z), else 200.
std::string writeMhdVolume(const std::string& name, const std::array<int, 3>& n,
                           const std::function<bool(int, int, int)>& pore) {
  const std::string folder = dir(name);
  std::ofstream(folder + "/scan.mhd")
      << "ObjectType = Image\nNDims = 3\nDimSize = " << n[0] << " " << n[1] << " " << n[2]
      << "\nElementSpacing = 0.001 0.001 0.001\nElementType = MET_UCHAR\nElementDataFile = scan.raw\n";
  std::vector<char> bytes;
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) bytes.push_back(char(pore(x, y, z) ? 40 : 200));
  std::ofstream(folder + "/scan.raw", std::ios::binary)
      .write(bytes.data(), std::streamsize(bytes.size()));
  return folder + "/scan.mhd";
}

/// Brute force references on a small random mask: exact EDT (all solid voxels) and local thickness
/// (every pore voxel a ball centre, no ridge filter).
TEST(GeometryCtUnit, DistanceAndLocalThicknessMatchBruteForce) {
  PoreMask mask;
  mask.dims = {18, 15, 13};
  mask.voxelSize_m = 1e-6;
  std::uint32_t state = 12345;
  auto random = [&] { return (state = state * 1664525u + 1013904223u) >> 8; };
  for (int i = 0; i < 18 * 15 * 13; ++i) mask.pore.push_back(random() % 100 < 85);
  const auto d2 = squaredDistanceToSolid(mask);
  const auto thickness = localThicknessSquaredRadius(mask);
  std::vector<std::array<int, 4>> voxels;  // x, y, z, pore
  for (int z = 0; z < 13; ++z)
    for (int y = 0; y < 15; ++y)
      for (int x = 0; x < 18; ++x) voxels.push_back({x, y, z, mask.pore[mask.index(x, y, z)]});
  auto dist2 = [](const std::array<int, 4>& a, const std::array<int, 4>& b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
           (a[2] - b[2]) * (a[2] - b[2]);
  };
  std::vector<int> exact(voxels.size(), 1 << 30);
  for (std::size_t i = 0; i < voxels.size(); ++i)
    for (const auto& s : voxels)
      if (!s[3]) exact[i] = std::min(exact[i], dist2(voxels[i], s));
  int distanceMismatches = 0, thicknessMismatches = 0;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    distanceMismatches += d2[i] != exact[i];
    int best = 0;
    for (std::size_t c = 0; c < voxels.size(); ++c)
      if (voxels[c][3] && dist2(voxels[i], voxels[c]) < exact[c]) best = std::max(best, exact[c]);
    thicknessMismatches += thickness[i] != best;
  }
  EXPECT_EQ(distanceMismatches, 0);
  EXPECT_EQ(thicknessMismatches, 0);
}

struct TwoSizeResult {
  double peakLarge, peakSmall, fractionLarge, maxDiameter;
};

/// One pore of radius 12 voxels and eight of radius 6 (equal volumes: 12^3 = 8 6^3), apart in
/// solid, centres shifted by `offset` voxels from voxel centres; PSD peaks and the volume
/// fraction with D >= 18 voxels (between the two peaks).
TwoSizeResult twoSphereSizes(const std::string& name, const std::array<double, 3>& offset) {
  struct Ball { double x, y, z, r; };
  std::vector<Ball> balls{{18, 31, 32, 12}};
  for (double x : {45, 60})
    for (double y : {16, 45})
      for (double z : {16, 46}) balls.push_back({x, y, z, 6});
  for (auto& b : balls) b.x += offset[0], b.y += offset[1], b.z += offset[2];
  const std::string mhd = writeMhdVolume(name, {72, 64, 64}, [&](int x, int y, int z) {
    for (const auto& b : balls)
      if ((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) + (z - b.z) * (z - b.z) < b.r * b.r)
        return true;
    return false;
  });
  auto reader = openVolume(mhd);
  WallReport report;
  segmentWall(*reader, {}, &report);
  const PoreSizeDistribution& psd = report.poreSizes;
  EXPECT_TRUE(psd.computed);
  EXPECT_EQ(psd.coarsening, 1);
  auto peak = [&](int lo, int hi) {  // centre (voxels) of the largest bin in [lo, hi)
    int best = lo;
    for (int b = lo; b < hi && b < int(psd.volumeFraction.size()); ++b)
      if (psd.volumeFraction[b] > psd.volumeFraction[best]) best = b;
    return best + 0.5;
  };
  TwoSizeResult r{peak(18, 40), peak(1, 18), 0, psd.max_m / psd.voxelSize_m};
  for (std::size_t b = 18; b < psd.volumeFraction.size(); ++b) r.fractionLarge += psd.volumeFraction[b];
  fmt::print("psd spheres ({}): peaks {:.1f} and {:.1f} voxels (24, 12); largest D {:.2f}; volume "
             "fraction D >= 18: {:.4f} (0.5); d10 {:.2f} d50 {:.2f} d90 {:.2f} mean {:.2f} um; "
             "{:.3f} s\n",
             name, r.peakLarge, r.peakSmall, r.maxDiameter, r.fractionLarge, 1e6 * psd.d10_m,
             1e6 * psd.d50_m, 1e6 * psd.d90_m, 1e6 * psd.mean_m, psd.seconds);
  return r;
}

TEST(GeometryCtValidation, PoreSizeDistributionOfTwoSphereSizes) {
  // Closed form: two peaks at D = 24 and 12 voxels holding half the pore volume each.
  // Centres on voxel centres: the largest voxel-centred ball has r = R (the nearest solid voxel
  // centre), D = 2 R - 1, i.e. the bins [23, 24) and [11, 12): within 1 voxel. Volume fraction:
  // pore voxels near a sphere's staircase surface are reached only by smaller balls, but nearly
  // all stay above / below the split at D = 18; the digitised volumes (lattice points strictly
  // inside) differ from 4/3 pi R^3 by < 1 % for R = 6: 0.03.
  const TwoSizeResult onGrid = twoSphereSizes("psd_spheres", {0, 0, 0});
  const std::string c = "geometry_ct_psd_two_spheres";
  test::recordValidation(c, "peak_diameter_large_voxels", onGrid.peakLarge, 24, 1, "voxel",
                         std::abs(onGrid.peakLarge - 24) <= 1);
  test::recordValidation(c, "peak_diameter_small_voxels", onGrid.peakSmall, 12, 1, "voxel",
                         std::abs(onGrid.peakSmall - 12) <= 1);
  test::recordValidation(c, "volume_fraction_large", onGrid.fractionLarge, 0.5, 0.03, "-",
                         std::abs(onGrid.fractionLarge - 0.5) <= 0.03);
  EXPECT_NEAR(onGrid.peakLarge, 24, 1);
  EXPECT_NEAR(onGrid.peakSmall, 12, 1);
  EXPECT_NEAR(onGrid.fractionLarge, 0.5, 0.03);
  // Centres off the voxel grid by (0.3, 0.6, 0.2): ball centres are voxel centres, so the best
  // one sits |offset| = 0.7 from the sphere's centre and its radius drops by up to that much:
  // D >= 2 R - 1 - 2 |offset| = 2 R - 2.4, i.e. the bin 2 R - 3 at worst: 3 voxels from 2 R.
  const TwoSizeResult offGrid = twoSphereSizes("psd_spheres_offset", {0.3, 0.6, 0.2});
  const std::string o = "geometry_ct_psd_two_spheres_off_grid";
  test::recordValidation(o, "peak_diameter_large_voxels", offGrid.peakLarge, 24, 3, "voxel",
                         std::abs(offGrid.peakLarge - 24) <= 3);
  test::recordValidation(o, "peak_diameter_small_voxels", offGrid.peakSmall, 12, 3, "voxel",
                         std::abs(offGrid.peakSmall - 12) <= 3);
  test::recordValidation(o, "volume_fraction_large", offGrid.fractionLarge, 0.5, 0.03, "-",
                         std::abs(offGrid.fractionLarge - 0.5) <= 0.03);
  EXPECT_NEAR(offGrid.peakLarge, 24, 3);
  EXPECT_NEAR(offGrid.peakSmall, 12, 3);
  EXPECT_NEAR(offGrid.fractionLarge, 0.5, 0.03);
}

TEST(GeometryCtValidation, PoreSizeOfSlabGap) {
  // A gap of w voxels between two solid plates (normal z) spanning the box: every pore voxel has
  // local thickness w (odd w: exactly; even w: w - 1, the ball must centre on a voxel). The gap
  // connects the x and y faces with a ball of diameter w; nothing connects the z faces.
  for (int w : {9, 10}) {
    const std::string mhd = writeMhdVolume(fmt::format("psd_slab_{}", w), {40, 36, w + 8},
                                           [&](int, int, int z) { return z >= 4 && z < 4 + w; });
    auto reader = openVolume(mhd);
    WallReport report;
    segmentWall(*reader, {}, &report);
    const PoreSizeDistribution& psd = report.poreSizes;
    ASSERT_TRUE(psd.computed);
    double within = 0;
    for (int b = w - 1; b <= w && b < int(psd.volumeFraction.size()); ++b)
      within += psd.volumeFraction[b];
    const double h = psd.voxelSize_m;
    fmt::print("slab w = {}: fraction with D in [w - 1, w]: {:.4f}; d10 {:.2f} d90 {:.2f} voxels; "
               "percolation x {:.2f} y {:.2f} z {:.2f} voxels\n",
               w, within, psd.d10_m / h, psd.d90_m / h, psd.percolationDiameter_m[0] / h,
               psd.percolationDiameter_m[1] / h, psd.percolationDiameter_m[2] / h);
    test::recordValidation(fmt::format("geometry_ct_psd_slab_w{}", w), "fraction_within_1_voxel",
                           within, 1, 0, "-", within == 1.0);
    EXPECT_DOUBLE_EQ(within, 1.0);
    EXPECT_GE(psd.d10_m / h, w - 1 - 1e-9);
    EXPECT_LE(psd.d90_m / h, w + 1e-9);
    EXPECT_NEAR(psd.percolationDiameter_m[0] / h, w, 1 + 1e-9);
    EXPECT_NEAR(psd.percolationDiameter_m[1] / h, w, 1 + 1e-9);
    EXPECT_EQ(psd.percolationDiameter_m[2], 0.0);
  }
}

}  // namespace
}  // namespace hfdib

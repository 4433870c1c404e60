#include "geometry/SyntheticWall.h"

#include <fmt/format.h>
#include <tiffio.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/Errors.h"

namespace hfdib {

double grainRadiusFor(const SyntheticWallSpec& s) {
  return 0.75 * s.meanPoreChord_m * std::log(1.0 / s.porosity);  // l_p = 4 r / (3 ln(1/phi))
}

double expectedSpecificSurface(const SyntheticWallSpec& s) {
  return 3 * s.porosity * std::log(1.0 / s.porosity) / grainRadiusFor(s);
}

namespace {

void checkSpec(const SyntheticWallSpec& s) {
  if (!(s.porosity > 0 && s.porosity < 1) || s.meanPoreChord_m <= 0 || s.voxelSize_m <= 0)
    throw InputError(fmt::format("synthetic wall: porosity {} must be in (0, 1), pore size {} m and "
                                 "voxel size {} m positive",
                                 s.porosity, s.meanPoreChord_m, s.voxelSize_m));
  if (grainRadiusFor(s) / s.voxelSize_m < 1.5)
    throw InputError(fmt::format("synthetic wall: grain radius {:.2f} voxels is under 1.5; use a "
                                 "smaller voxel size",
                                 grainRadiusFor(s) / s.voxelSize_m));
}

/// Boolean model of solid grains into solid (dims of s) for slices z in [zBegin, zEnd): Poisson
/// centres in that slab grown by the grain radius (grains centred outside also cut it).
void addGrains(const SyntheticWallSpec& s, int zBegin, int zEnd, std::vector<std::uint8_t>& solid) {
  const double r = grainRadiusFor(s) / s.voxelSize_m;  // in voxels
  const auto& n = s.dims;
  const double lo[3] = {-r, -r, zBegin - r}, size[3] = {n[0] + 2 * r, n[1] + 2 * r,
                                                         zEnd - zBegin + 2 * r};
  const double density = std::log(1.0 / s.porosity) / (4.0 / 3.0 * M_PI * r * r * r);
  std::mt19937_64 rng(s.seed);
  double grown = 1;  // multiplied in this order: the same draws as before sections existed
  for (int a = 0; a < 3; ++a) grown *= size[a];
  const size_t count = std::poisson_distribution<size_t>(density * grown)(rng);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (size_t g = 0; g < count; ++g) {
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = lo[a] + unit(rng) * size[a];
    int from[3], to[3];
    const int end[3] = {n[0], n[1], zEnd}, begin[3] = {0, 0, zBegin};
    for (int a = 0; a < 3; ++a) {
      from[a] = std::max(begin[a], int(std::floor(c[a] - r)));
      to[a] = std::min(end[a] - 1, int(std::ceil(c[a] + r)));
    }
    for (int z = from[2]; z <= to[2]; ++z)
      for (int y = from[1]; y <= to[1]; ++y)
        for (int x = from[0]; x <= to[0]; ++x) {
          const double dx = x + 0.5 - c[0], dy = y + 0.5 - c[1], dz = z + 0.5 - c[2];
          if (dx * dx + dy * dy + dz * dz < r * r) solid[(size_t(z) * n[1] + y) * n[0] + x] = 1;
        }
  }
}

/// 8-bit multi-page TIFF of a dense solid mask; returns its pore fraction.
double writeTiff(const std::string& path, const SyntheticWallSpec& s,
                 const std::vector<std::uint8_t>& solid) {
  const auto& n = s.dims;
  TIFF* tif = TIFFOpen(path.c_str(), "w");
  if (!tif) throw IoError(fmt::format("cannot write TIFF '{}'", path));
  size_t pore = 0;
  std::vector<std::uint8_t> row(n[0]);
  for (int z = 0; z < n[2]; ++z) {
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, n[0]);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, n[1]);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, n[1]);
    TIFFSetField(tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
    TIFFSetField(tif, TIFFTAG_PAGENUMBER, z, n[2]);
    for (int y = 0; y < n[1]; ++y) {
      for (int x = 0; x < n[0]; ++x) {
        const bool isSolid = solid[(size_t(z) * n[1] + y) * n[0] + x];
        row[x] = isSolid ? s.solidGrey : s.poreGrey;
        pore += !isSolid;
      }
      if (TIFFWriteScanline(tif, row.data(), uint32_t(y), 0) < 0) {
        TIFFClose(tif);
        throw IoError(fmt::format("error while writing TIFF '{}'", path));
      }
    }
    TIFFWriteDirectory(tif);
  }
  TIFFClose(tif);
  return double(pore) / double(solid.size());
}

}  // namespace

double writeSyntheticWallTiff(const std::string& path, const SyntheticWallSpec& s) {
  checkSpec(s);
  std::vector<std::uint8_t> solid(size_t(s.dims[0]) * s.dims[1] * s.dims[2], 0);
  addGrains(s, 0, s.dims[2], solid);
  return writeTiff(path, s, solid);
}

WallSectionReport writeWallSectionTiff(const std::string& path, const WallSectionSpec& spec) {
  SyntheticWallSpec s = spec.wall;
  checkSpec(s);
  const double h = s.voxelSize_m;
  WallSectionReport report;
  const int wall = int(std::lround(spec.thickness_m / h)), margin = int(std::lround(spec.channel_m / h));
  const double poreRadius = 0.5 * spec.largePoreDiameter_m / h;
  const int skin = spec.closed ? int(std::lround(spec.skinThickness_m / h)) : 0;
  if (wall < 4 || margin < 0 || poreRadius < 1 || 2 * poreRadius > std::min(s.dims[0], s.dims[1]) ||
      skin >= wall || (spec.closed && skin < 1))
    throw InputError(fmt::format(
        "wall section: thickness {} voxels must be >= 4, the large pore ({:.1f} voxels across) "
        "between 2 voxels and the {} x {} section, the skin ({} voxels) at least 1 voxel and "
        "thinner than the wall",
        wall, 2 * poreRadius, s.dims[0], s.dims[1], skin));
  s.dims[2] = wall + 2 * margin;
  report.dims = s.dims;
  report.wallBegin = margin;
  report.wallEnd = margin + wall;
  std::vector<std::uint8_t> solid(size_t(s.dims[0]) * s.dims[1] * s.dims[2], 0);
  addGrains(s, report.wallBegin, report.wallEnd, solid);
  // A permeable skin: its own grain model (finer grains, same porosity, another seed).
  std::vector<std::uint8_t> skinSolid;
  if (spec.closed && spec.skinPoreSize_m > 0) {
    SyntheticWallSpec fine = s;
    fine.meanPoreChord_m = spec.skinPoreSize_m;
    fine.seed = s.seed + 1;
    checkSpec(fine);
    skinSolid.assign(solid.size(), 0);
    addGrains(fine, report.wallBegin, report.wallBegin + skin, skinSolid);
  }
  // The large pore: a cylinder along the wall normal through the whole wall, centred laterally;
  // closed: a dense skin over the inlet face (z = wallBegin) caps it.
  const double cx = 0.5 * s.dims[0], cy = 0.5 * s.dims[1];
  size_t wallPore = 0;
  for (int z = report.wallBegin; z < report.wallEnd; ++z)
    for (int y = 0; y < s.dims[1]; ++y)
      for (int x = 0; x < s.dims[0]; ++x) {
        auto& v = solid[(size_t(z) * s.dims[1] + y) * s.dims[0] + x];
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        if (dx * dx + dy * dy < poreRadius * poreRadius) v = 0;
        if (z < report.wallBegin + skin)
          v = skinSolid.empty() ? 1 : skinSolid[(size_t(z) * s.dims[1] + y) * s.dims[0] + x];
        wallPore += !v;
      }
  report.porosityWall = double(wallPore) / (double(wall) * s.dims[0] * s.dims[1]);
  report.porosityAll = writeTiff(path, s, solid);
  return report;
}

}  // namespace hfdib

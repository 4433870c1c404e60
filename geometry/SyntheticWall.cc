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

double writeSyntheticWallTiff(const std::string& path, const SyntheticWallSpec& s) {
  if (!(s.porosity > 0 && s.porosity < 1) || s.meanPoreChord_m <= 0 || s.voxelSize_m <= 0)
    throw InputError(fmt::format("synthetic wall: porosity {} must be in (0, 1), pore size {} m and "
                                 "voxel size {} m positive",
                                 s.porosity, s.meanPoreChord_m, s.voxelSize_m));
  const double r = grainRadiusFor(s) / s.voxelSize_m;  // in voxels
  if (r < 1.5)
    throw InputError(fmt::format("synthetic wall: grain radius {:.2f} voxels is under 1.5; use a "
                                 "smaller voxel size",
                                 r));
  const auto& n = s.dims;
  // Grains whose centres lie within r of the box also cut it: sample the box grown by r.
  double grown = 1;
  for (int a = 0; a < 3; ++a) grown *= n[a] + 2 * r;
  const double density = std::log(1.0 / s.porosity) / (4.0 / 3.0 * M_PI * r * r * r);
  std::mt19937_64 rng(s.seed);
  const size_t count = std::poisson_distribution<size_t>(density * grown)(rng);
  std::vector<std::uint8_t> solid(size_t(n[0]) * n[1] * n[2], 0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (size_t g = 0; g < count; ++g) {
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = -r + unit(rng) * (n[a] + 2 * r);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, int(std::floor(c[a] - r)));
      hi[a] = std::min(n[a] - 1, int(std::ceil(c[a] + r)));
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const double dx = x + 0.5 - c[0], dy = y + 0.5 - c[1], dz = z + 0.5 - c[2];
          if (dx * dx + dy * dy + dz * dz < r * r) solid[(size_t(z) * n[1] + y) * n[0] + x] = 1;
        }
  }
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

}  // namespace hfdib

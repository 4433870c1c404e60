#pragma once
// Synthetic porous filter walls for testing the CT importer end to end: a Boolean model of
// overlapping solid spherical grains (centres a Poisson process), written as an 8-bit multi-page
// TIFF stack like a micro-CT scan (solid bright, pores dark).
//
// Closed forms of the Boolean model with grain radius r and number density n (Serra 1982;
// Torquato 2002, ch. 3): porosity phi = exp(-n 4/3 pi r^3), specific surface
// S_v = 3 phi ln(1/phi) / r, mean pore chord l_p = 4 phi / S_v = 4 r / (3 ln(1/phi)).
#include <array>
#include <cstdint>
#include <string>

namespace hfdib {

struct SyntheticWallSpec {
  std::array<int, 3> dims{128, 128, 128};  ///< voxels along x, y, z (z = slice)
  double voxelSize_m = 1e-6;
  double porosity = 0.5;                    ///< target, in (0, 1)
  double meanPoreChord_m = 15e-6;           ///< target mean pore size (mean pore chord)
  std::uint32_t seed = 1;
  std::uint8_t solidGrey = 200, poreGrey = 40;
};

/// Grain radius that gives the target mean pore chord at the target porosity.
double grainRadiusFor(const SyntheticWallSpec& spec);
/// Boolean-model closed forms for the spec (the generator's targets).
double expectedSpecificSurface(const SyntheticWallSpec& spec);

/// Writes the wall as an 8-bit multi-page TIFF (one page per z slice). Returns the porosity of the
/// written voxels. Throws InputError for an impossible spec, IoError if the file cannot be written.
double writeSyntheticWallTiff(const std::string& path, const SyntheticWallSpec& spec);

}  // namespace hfdib

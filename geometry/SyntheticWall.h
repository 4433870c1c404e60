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

/// A wall section for washcoating runs (Blazek et al. 2021, Chem. Eng. J. 409:128057: a section
/// with a large open pore takes the catalyst inside the wall, a closed one on top). Along z: a
/// free channel layer (pore), the wall slab (grain model of `wall`, faces flat), a free channel
/// layer. One large cylindrical pore along z, centred in x and y, crosses the whole wall; closed:
/// a dense skin of skinThickness_m over the whole inlet face (z = wallBegin) caps it, so no pore
/// connects the two faces (a permeable skin with skinPoreSize_m: its pores only). wall.dims[2] is
/// replaced by the slab and the two channels.
struct WallSectionSpec {
  SyntheticWallSpec wall;
  double thickness_m = 300e-6;         ///< wall slab along z
  double channel_m = 16e-6;            ///< free layer above and below the wall
  double largePoreDiameter_m = 50e-6;  ///< the large pore channel through the wall
  bool closed = false;
  double skinThickness_m = 10e-6;  ///< closed sections only
  /// Closed sections: the skin's own mean pore chord (a grain model at the wall's porosity, its
  /// grains finer), so that the carrier passes and particles larger than its pores do not (the
  /// real closed structure); 0: a dense skin with no through-flow.
  double skinPoreSize_m = 0;
};

struct WallSectionReport {
  std::array<int, 3> dims{0, 0, 0};
  int wallBegin = 0, wallEnd = 0;  ///< slices [wallBegin, wallEnd) are the wall (inlet at begin)
  double porosityWall = 0;         ///< pore fraction of the wall slab
  double porosityAll = 0;          ///< pore fraction of the written volume
};

/// Writes the section as an 8-bit multi-page TIFF. Throws InputError for an impossible spec (wall
/// under 4 voxels, large pore under 2 voxels or wider than the section, skin not within the wall).
WallSectionReport writeWallSectionTiff(const std::string& path, const WallSectionSpec& spec);

}  // namespace hfdib

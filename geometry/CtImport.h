#pragma once
// CT volumes (TIFF stacks, raw volumes behind .mhd/.mha/.nhdr headers) streamed slice by slice
// and segmented into a porous-wall level set (solid = inside). The library side of `hfdib ct2vdb` (apps/hfdib/Ct2Vdb.cc).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geometry/LevelSet.h"
#include "geometry/PoreSize.h"

namespace hfdib {

/// Size and sampling of a volume.
struct VolumeInfo {
  std::array<int, 3> dims{0, 0, 0};  // voxels along x, y, z (z = slice index)
  double voxelSize_m = 0;            // cubic voxels
  int bitsPerSample = 8;             // 8 or 16
  std::string source;
};

/// Reads one z slice at a time (row-major, x fastest), so memory stays at one slice.
class SliceReader {
 public:
  virtual ~SliceReader() = default;
  virtual const VolumeInfo& info() const = 0;
  /// Slice z in [0, dims[2]) as 16-bit values (8-bit data widened). Throws IoError / InputError.
  virtual void readSlice(int z, std::vector<std::uint16_t>& values) = 0;
};

/// Opens a volume: a folder of .tif/.tiff slices (sorted by name), a multi-page .tif/.tiff, a
/// MetaImage header (.mhd with its data file, .mha with the data after the header; MET_UCHAR or
/// MET_USHORT, either byte order, HeaderSize, zlib CompressedData), or a detached NRRD header
/// .nhdr (type uchar/ushort, encoding raw or gzip, spacings or space directions, byte skip; see
/// RawVolume.h). voxelSize_m > 0 overrides the header; MetaImage ElementSpacing and NRRD spacings
/// are read in mhdSpacingUnit_m (MetaImage files from scanners are in mm). TIFF has no reliable
/// spacing: voxelSize_m is then required.
/// Throws InputError (slices of different sizes, header and file size disagree, truncated file,
/// unsupported bit depth, layout, channel count or rotation, missing voxel size) or IoError.
std::unique_ptr<SliceReader> openVolume(const std::string& path, double voxelSize_m = 0,
                                        double mhdSpacingUnit_m = 1e-3);

/// Crop and resampling of a volume, applied while streaming: the box [lo, hi) in voxels of the
/// input (hi = 0 on an axis: to the end), then every `factor`^3 block averaged into one voxel
/// (voxel size x factor). Slices are read one block of `factor` at a time, so memory stays at
/// `factor` slices. Throws InputError for an empty box, a box outside the volume, or factor < 1.
std::unique_ptr<SliceReader> cropAndResample(std::unique_ptr<SliceReader> input,
                                             const std::array<int, 3>& lo,
                                             const std::array<int, 3>& hi, int factor);

/// Otsu's threshold (Otsu 1979, maximise the between-class variance w0 w1 (mu0 - mu1)^2) of a
/// histogram; returns t such that values >= t form the upper class.
int otsuThreshold(const std::vector<std::uint64_t>& histogram);

struct SegmentationOptions {
  int threshold = -1;  // solid if value >= threshold (or <= when solidIsBright is false); -1: Otsu
  bool solidIsBright = true;  // CT: dense material attenuates more
  int halfWidthVoxels = 3;
  /// Solid components (face-connected) with fewer voxels are removed (floating islands); 0: keep.
  std::size_t minIslandVoxels = 0;
  /// Pore components not touching the scan's faces with fewer voxels are filled; 0: keep.
  std::size_t minClosedPoreVoxels = 0;
  /// Pore-size distribution from local thickness (maximal inscribed spheres, PoreSize.h) on the
  /// cleaned segmentation, coarsened by an integer factor to at most psdMaxVoxels voxels (memory:
  /// ~20 bytes per analysed voxel, freed before the level set is built; 0: no coarsening).
  bool poreSizeDistribution = true;
  std::size_t psdMaxVoxels = std::size_t(256) * 256 * 256;
};

struct WallReport {
  VolumeInfo info;
  int threshold = 0;
  bool otsu = false;
  std::size_t solidVoxels = 0;  // after island removal and pore filling
  std::size_t islandsRemoved = 0, islandVoxelsRemoved = 0;
  std::size_t poresFilled = 0, poreVoxelsFilled = 0;
  double porosityVoxels = 0;         // pore voxels / all voxels
  double porosityLevelSet = 0;       // 1 - level-set volume / box volume
  double specificSurface_per_m = 0;  // wall surface area / box volume, from the level set
  /// Mean pore chord (mean intercept length of the pore phase along x, y and z lines):
  /// 2 * pore length / number of pore-solid transitions (stereological estimator, unbiased by
  /// the scan's edges). For pores it equals 4 porosity / specific surface (Cauchy-Crofton).
  double meanPoreChord_m = 0;
  /// Lengths (in voxels) of the complete pore chords along x: count of chords of length i + 1.
  std::vector<std::uint64_t> poreChordHistogram;
  /// Local-thickness pore-size distribution (computed = false when disabled), with the
  /// resolution it was computed at and the percolation diameters along x, y, z.
  PoreSizeDistribution poreSizes;
  double seconds = 0;
};

/// The solid/pore threshold of the options: options.threshold, or Otsu's over the volume's
/// histogram (one streamed pass) when it is -1.
int segmentationThreshold(SliceReader& reader, const SegmentationOptions& options);

/// Mean pore chord (WallReport::meanPoreChord_m) in voxels of the raw segmentation at the
/// threshold of the options (no island removal or pore filling): two streamed passes, memory of
/// one slice. For checking a resampling before it is done.
double meanPoreChordVoxels(SliceReader& reader, const SegmentationOptions& options);

/// Segments the volume (two streamed passes: histogram for Otsu, then the solid topology into an
/// OpenVDB BoolGrid) and converts it with openvdb::tools::topologyToLevelSet (interface on the
/// voxel faces between solid and pore, no closing or smoothing). Throws InputError on an empty or
/// full segmentation.
LevelSet segmentWall(SliceReader& reader, const SegmentationOptions& options = {},
                     WallReport* report = nullptr);

/// Writes the wall as grid `wall` (level set) and, for Blender and Houdini, grid `density` (fog
/// volume: 1 inside the solid, ramping to 0 across the band; openvdb::tools::sdfToFogVolume).
/// Lengths are in metres for voxels from 25 um up, in micrometres below (OpenVDB cannot hold
/// smaller voxels in metres), as the grids' `length_unit_m` / `length_unit` metadata say. Returns
/// that unit in metres. Throws IoError.
double writeWallVdb(const std::string& path, const LevelSet& wall);

}  // namespace hfdib

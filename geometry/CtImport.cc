// CT volume readers (TIFF here; raw volumes behind headers in RawVolume.cc), Otsu threshold and
// wall segmentation into a level set.
#include "geometry/CtImport.h"

#include <fmt/format.h>
#include <openvdb/tools/Clip.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/TopologyToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tiffio.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "engine/Errors.h"
#include "engine/VdbFile.h"
#include "geometry/MassProperties.h"
#include "geometry/RawVolume.h"
#include "geometry/VdbAccess.h"

namespace hfdib {
namespace {

namespace fs = std::filesystem;

/// Slices from TIFF pages: one multi-page file, or one page per file of a folder.
class TiffReader final : public SliceReader {
 public:
  TiffReader(std::vector<std::string> files, double voxelSize_m) : files_(std::move(files)) {
    TIFFSetWarningHandler(nullptr);
    if (!(voxelSize_m > 0))
      throw InputError(fmt::format(
          "'{}': TIFF stacks need the voxel size (m) from the command line", files_.front()));
    info_.voxelSize_m = voxelSize_m;
    info_.source =
        files_.size() == 1 ? files_.front() : fs::path(files_.front()).parent_path().string();
    if (files_.size() == 1) {
      TIFF* tif = open(files_.front());
      int pages = 0;
      do {
        checkPage(tif, files_.front(), pages);
        ++pages;
      } while (TIFFReadDirectory(tif));
      TIFFClose(tif);
      info_.dims[2] = pages;
    } else {
      for (std::size_t z = 0; z < files_.size(); ++z) {
        TIFF* tif = open(files_[z]);
        checkPage(tif, files_[z], int(z));
        TIFFClose(tif);
      }
      info_.dims[2] = int(files_.size());
    }
  }
  const VolumeInfo& info() const override { return info_; }
  void readSlice(int z, std::vector<std::uint16_t>& values) override {
    const bool multiPage = files_.size() == 1;
    const std::string& name = multiPage ? files_.front() : files_[z];
    TIFF* tif = open(name);
    if (multiPage && !TIFFSetDirectory(tif, tdir_t(z))) {
      TIFFClose(tif);
      throw IoError(fmt::format("'{}': cannot read page {}", name, z));
    }
    const int width = info_.dims[0];
    values.resize(std::size_t(width) * info_.dims[1]);
    std::vector<unsigned char> line(TIFFScanlineSize(tif));
    for (int y = 0; y < info_.dims[1]; ++y) {
      if (TIFFReadScanline(tif, line.data(), std::uint32_t(y)) < 0) {
        TIFFClose(tif);
        throw IoError(fmt::format("'{}': truncated at row {} of slice {}", name, y, z));
      }
      for (int x = 0; x < width; ++x)
        values[std::size_t(y) * width + x] =
            info_.bitsPerSample == 8 ? line[x]
                                     : reinterpret_cast<const std::uint16_t*>(line.data())[x];
    }
    TIFFClose(tif);
  }

 private:
  static TIFF* open(const std::string& name) {
    // A TIFF starts with "II*\0" or "MM\0*" (BigTIFF: 43 for 42); anything else is bad input,
    // not an I/O error, and libtiff's own message is not shown.
    std::ifstream in(name, std::ios::binary);
    if (!in) throw IoError(fmt::format("cannot open '{}'", name));
    unsigned char magic[4] = {0, 0, 0, 0};
    in.read(reinterpret_cast<char*>(magic), 4);
    const bool little = magic[0] == 'I' && magic[1] == 'I' && (magic[2] == 42 || magic[2] == 43) &&
                        magic[3] == 0;
    const bool big = magic[0] == 'M' && magic[1] == 'M' && magic[2] == 0 &&
                     (magic[3] == 42 || magic[3] == 43);
    if (!little && !big)
      throw InputError(fmt::format("'{}' is not a TIFF file (no TIFF header)", name));
    TIFFSetErrorHandler(nullptr);
    TIFF* tif = TIFFOpen(name.c_str(), "r");
    if (!tif) throw InputError(fmt::format("'{}' is not a readable TIFF file", name));
    return tif;
  }
  void checkPage(TIFF* tif, const std::string& name, int z) {
    std::uint32_t width = 0, height = 0;
    std::uint16_t bits = 0, samples = 1;
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &height);
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
    const bool tiled = TIFFIsTiled(tif) != 0;
    if ((bits != 8 && bits != 16) || samples != 1 || tiled) {
      TIFFClose(tif);
      throw InputError(
          fmt::format("'{}' slice {}: unsupported layout ({} bits, {} samples{}); need "
                      "8- or 16-bit grey, strips",
                      name, z, bits, samples, tiled ? ", tiled" : ""));
    }
    if (z == 0) {
      info_.dims[0] = int(width);
      info_.dims[1] = int(height);
      info_.bitsPerSample = bits;
    } else if (int(width) != info_.dims[0] || int(height) != info_.dims[1] ||
               bits != info_.bitsPerSample) {
      TIFFClose(tif);
      throw InputError(fmt::format("'{}' slice {} is {}x{} at {} bits, slice 0 is {}x{} at {} bits",
                                   name, z, width, height, bits, info_.dims[0], info_.dims[1],
                                   info_.bitsPerSample));
    }
  }
  std::vector<std::string> files_;
  VolumeInfo info_;
};

/// Face-connected components of mask with fewer than minVoxels voxels (and, if interiorOnly, not
/// touching the scan box): removed from mask and returned as one grid, with their count.
openvdb::BoolGrid::Ptr takeSmallComponents(openvdb::BoolGrid& mask, std::size_t minVoxels,
                                           const openvdb::CoordBBox& scan, bool interiorOnly,
                                           std::size_t* components) {
  auto taken = openvdb::BoolGrid::create(false);
  *components = 0;
  if (minVoxels == 0) return taken;
  std::vector<openvdb::BoolTree::Ptr> parts;
  openvdb::tools::extractActiveVoxelSegmentMasks(mask.tree(), parts);
  for (const auto& part : parts) {
    if (part->activeVoxelCount() >= minVoxels) continue;
    openvdb::CoordBBox box;
    part->evalActiveVoxelBoundingBox(box);
    const bool touches = box.min().x() <= scan.min().x() || box.min().y() <= scan.min().y() ||
                         box.min().z() <= scan.min().z() || box.max().x() >= scan.max().x() ||
                         box.max().y() >= scan.max().y() || box.max().z() >= scan.max().z();
    if (interiorOnly && touches) continue;
    taken->tree().topologyUnion(*part);
    ++*components;
  }
  mask.tree().topologyDifference(taken->tree());
  return taken;
}

}  // namespace

namespace {

class CropResampleReader final : public SliceReader {
 public:
  CropResampleReader(std::unique_ptr<SliceReader> in, const std::array<int, 3>& lo,
                     const std::array<int, 3>& hi, int factor)
      : in_(std::move(in)), lo_(lo), factor_(factor) {
    const VolumeInfo& src = in_->info();
    info_ = src;
    if (factor < 1)
      throw InputError(fmt::format("{}: resampling factor {} must be >= 1", src.source, factor));
    for (int a = 0; a < 3; ++a) {
      const int end = hi[a] > 0 ? hi[a] : src.dims[a];
      if (lo[a] < 0 || end > src.dims[a] || end - lo[a] < factor)
        throw InputError(fmt::format(
            "{}: crop [{}, {}) along {} is empty or outside the volume's 0..{} voxels (or "
            "thinner than the resampling factor {})",
            src.source, lo[a], end, "xyz"[a], src.dims[a], factor));
      info_.dims[a] = (end - lo[a]) / factor;
    }
    info_.voxelSize_m = src.voxelSize_m * factor;
  }
  const VolumeInfo& info() const override { return info_; }
  void readSlice(int z, std::vector<std::uint16_t>& values) override {
    const int nx = info_.dims[0], ny = info_.dims[1], srcNx = in_->info().dims[0];
    std::vector<std::uint32_t> sum(size_t(nx) * ny, 0);
    for (int dz = 0; dz < factor_; ++dz) {
      in_->readSlice(lo_[2] + z * factor_ + dz, slice_);
      for (int y = 0; y < ny * factor_; ++y)
        for (int x = 0; x < nx * factor_; ++x)
          sum[size_t(y / factor_) * nx + x / factor_] +=
              slice_[size_t(lo_[1] + y) * srcNx + lo_[0] + x];
    }
    const std::uint32_t count = std::uint32_t(factor_) * factor_ * factor_;
    values.resize(sum.size());
    for (size_t i = 0; i < sum.size(); ++i) values[i] = std::uint16_t((sum[i] + count / 2) / count);
  }

 private:
  std::unique_ptr<SliceReader> in_;
  std::array<int, 3> lo_;
  int factor_;
  VolumeInfo info_;
  std::vector<std::uint16_t> slice_;
};

}  // namespace

std::unique_ptr<SliceReader> cropAndResample(std::unique_ptr<SliceReader> input,
                                             const std::array<int, 3>& lo,
                                             const std::array<int, 3>& hi, int factor) {
  return std::make_unique<CropResampleReader>(std::move(input), lo, hi, factor);
}

std::unique_ptr<SliceReader> openVolume(const std::string& path, double voxelSize_m,
                                        double mhdSpacingUnit_m) {
  if (!fs::exists(path)) throw IoError(fmt::format("'{}' does not exist", path));
  auto isTiff = [](const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".tif" || ext == ".tiff";
  };
  if (fs::is_directory(path)) {
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(path))
      if (entry.is_regular_file() && isTiff(entry.path())) files.push_back(entry.path().string());
    if (files.empty())
      throw InputError(fmt::format("folder '{}' holds no .tif/.tiff slices", path));
    std::sort(files.begin(), files.end());
    return std::make_unique<TiffReader>(files, voxelSize_m);
  }
  if (isTiff(path))
    return std::make_unique<TiffReader>(std::vector<std::string>{path}, voxelSize_m);
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".mhd" || ext == ".mha") return openMetaImage(path, voxelSize_m, mhdSpacingUnit_m);
  if (ext == ".nhdr") return openNrrd(path, voxelSize_m, mhdSpacingUnit_m);
  throw InputError(fmt::format(
      "'{}': unsupported volume (a folder of TIFF slices, .tif/.tiff, .mhd, .mha or .nhdr)",
      path));
}

int otsuThreshold(const std::vector<std::uint64_t>& histogram) {
  double total = 0, sum = 0;
  for (std::size_t v = 0; v < histogram.size(); ++v) {
    total += double(histogram[v]);
    sum += double(v) * double(histogram[v]);
  }
  double weight0 = 0, sum0 = 0, best = -1;
  int threshold = 0;
  for (std::size_t t = 1; t < histogram.size(); ++t) {  // class 0: values < t
    weight0 += double(histogram[t - 1]);
    sum0 += double(t - 1) * double(histogram[t - 1]);
    const double weight1 = total - weight0;
    if (weight0 == 0 || weight1 == 0) continue;
    const double mean0 = sum0 / weight0, mean1 = (sum - sum0) / weight1;
    const double between = weight0 * weight1 * (mean0 - mean1) * (mean0 - mean1);
    if (between > best) {
      best = between;
      threshold = int(t);
    }
  }
  return threshold;
}

namespace {

// One pass over the solid's z slices: the pore chords (WallReport::meanPoreChord_m) and, if
// asked, the coarsened pore mask for the local-thickness pore-size distribution.
void measurePores(const openvdb::BoolGrid& solid, const VolumeInfo& info,
                  const SegmentationOptions& options, WallReport& report) {
  const auto& n = info.dims;
  PoreChordCounter chords(n);
  std::unique_ptr<CoarsePoreMaskBuilder> coarse;
  if (options.poreSizeDistribution)
    coarse = std::make_unique<CoarsePoreMaskBuilder>(
        n, info.voxelSize_m, coarseningFactor(n, options.psdMaxVoxels));
  auto acc = solid.getConstAccessor();
  std::vector<std::uint8_t> slice(std::size_t(n[0]) * n[1]);
  for (int z = 0; z < n[2]; ++z) {
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x)
        slice[std::size_t(y) * n[0] + x] = acc.isValueOn(openvdb::Coord(x, y, z));
    chords.addSlice(slice);
    if (coarse) coarse->addSlice(slice);
  }
  report.meanPoreChord_m = chords.meanChordVoxels() * info.voxelSize_m;
  report.poreChordHistogram = chords.histogramX();
  if (!coarse) return;
  const int factor = coarse->factor();
  report.poreSizes = poreSizeDistribution(coarse->take());
  report.poreSizes.coarsening = factor;
}

}  // namespace

int segmentationThreshold(SliceReader& reader, const SegmentationOptions& options) {
  if (options.threshold >= 0) return options.threshold;
  const VolumeInfo& info = reader.info();
  std::vector<std::uint16_t> slice;
  std::vector<std::uint64_t> histogram(std::size_t(1) << info.bitsPerSample, 0);
  for (int z = 0; z < info.dims[2]; ++z) {
    reader.readSlice(z, slice);
    for (std::uint16_t v : slice) ++histogram[std::min<std::size_t>(v, histogram.size() - 1)];
  }
  return otsuThreshold(histogram);
}

double meanPoreChordVoxels(SliceReader& reader, const SegmentationOptions& options) {
  const int threshold = segmentationThreshold(reader, options);
  const auto& n = reader.info().dims;
  PoreChordCounter chords(n);
  std::vector<std::uint16_t> slice;
  std::vector<std::uint8_t> solid(std::size_t(n[0]) * n[1]);
  for (int z = 0; z < n[2]; ++z) {
    reader.readSlice(z, slice);
    for (std::size_t i = 0; i < solid.size(); ++i)
      solid[i] = options.solidIsBright ? slice[i] >= threshold : slice[i] <= threshold;
    chords.addSlice(solid);
  }
  return chords.meanChordVoxels();
}

LevelSet segmentWall(SliceReader& reader, const SegmentationOptions& options,
                     WallReport* reportOut) {
  const auto start = std::chrono::steady_clock::now();
  const VolumeInfo& info = reader.info();
  WallReport report;
  report.info = info;
  std::vector<std::uint16_t> slice;
  report.threshold = segmentationThreshold(reader, options);
  report.otsu = options.threshold < 0;
  auto solid = openvdb::BoolGrid::create(false);
  solid->setTransform(
      openvdb::math::Transform::createLinearTransform(info.voxelSize_m / kGridLengthUnit_m));
  auto accessor = solid->getAccessor();
  for (int z = 0; z < info.dims[2]; ++z) {
    reader.readSlice(z, slice);
    for (int y = 0; y < info.dims[1]; ++y)
      for (int x = 0; x < info.dims[0]; ++x) {
        const int v = slice[std::size_t(y) * info.dims[0] + x];
        if (options.solidIsBright ? v >= report.threshold : v <= report.threshold) {
          accessor.setValueOn(openvdb::Coord(x, y, z), true);
        }
      }
  }
  const double voxels = double(info.dims[0]) * info.dims[1] * info.dims[2];
  const openvdb::CoordBBox scan(
      openvdb::Coord(0), openvdb::Coord(info.dims[0] - 1, info.dims[1] - 1, info.dims[2] - 1));
  auto islands =
      takeSmallComponents(*solid, options.minIslandVoxels, scan, false, &report.islandsRemoved);
  report.islandVoxelsRemoved = islands->activeVoxelCount();
  if (options.minClosedPoreVoxels > 0) {
    auto pores = openvdb::BoolGrid::create(false);
    pores->denseFill(scan, true, true);
    pores->tree().topologyDifference(solid->tree());
    auto closed =
        takeSmallComponents(*pores, options.minClosedPoreVoxels, scan, true, &report.poresFilled);
    report.poreVoxelsFilled = closed->activeVoxelCount();
    solid->tree().topologyUnion(closed->tree());
  }
  report.solidVoxels = solid->activeVoxelCount();
  if (report.solidVoxels == 0 || double(report.solidVoxels) == voxels)
    throw InputError(fmt::format("'{}': empty segmentation at threshold {} ({} of {} voxels solid)",
                                 info.source, report.threshold, report.solidVoxels, voxels));
  measurePores(*solid, info, options, report);
  auto grid = openvdb::tools::topologyToLevelSet(*solid, options.halfWidthVoxels, 0, 0, 0);
  grid->setTransform(solid->transform().copy());
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName("wall");
  LevelSet wall = levelSetFromVdb(grid);
  const double h = info.voxelSize_m;
  report.porosityVoxels = 1.0 - double(report.solidVoxels) / voxels;
  report.porosityLevelSet = 1.0 - computeMassProperties(wall).volume_m3 / (voxels * h * h * h);
  // Specific surface: area of the zero isosurface (tools::volumeToMesh) inside the box less a
  // band of halfWidth voxels at each face (the cut faces of the scan are not wall surface), per
  // volume of that inner box. (topologyToLevelSet's distance is only approximately unit-gradient,
  // so the smeared-delta area is not used here.)
  // The mesh is built slab by slab along z (kSlab slices plus an overlap of 2 voxels on each
  // side, clipped out of the level set), so its memory stays bounded by one slab: a whole porous
  // wall meshed at once holds tens of millions of triangles. Each triangle is counted in the slab
  // that contains its centroid.
  constexpr int kSlab = 32;
  const double margin = options.halfWidthVoxels;
  auto insideInner = [&](const Vec3& c) {
    for (int a = 0; a < 3; ++a)
      if (c[a] < margin - 0.5 || c[a] > info.dims[a] - 0.5 - margin) return false;
    return true;
  };
  double areaVoxels = 0;  // in voxel units^2
  for (int z0 = 0; z0 < info.dims[2]; z0 += kSlab) {
    const double zLo = z0 - 0.5, zHi = std::min(z0 + kSlab, info.dims[2]) - 0.5;
    const openvdb::BBoxd slab(
        grid->transform().indexToWorld(openvdb::Vec3d(-4, -4, z0 - 2.5)),
        grid->transform().indexToWorld(openvdb::Vec3d(info.dims[0] + 4, info.dims[1] + 4,
                                                      z0 + kSlab + 2.5)));
    const auto part = openvdb::tools::clip(*grid, slab);
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*part, points, triangles, quads, 0.0, 0.0);
    auto index = [&](openvdb::Index32 i) {
      const openvdb::Vec3d ijk = part->transform().worldToIndex(openvdb::Vec3d(points[i]));
      return Vec3(ijk.x(), ijk.y(), ijk.z());
    };
    auto addTriangle = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
      const Vec3 centroid = (a + b + c) / 3.0;
      if (centroid.z() >= zLo && centroid.z() < zHi && insideInner(centroid))
        areaVoxels += 0.5 * (b - a).cross(c - a).norm();
    };
    for (const auto& t : triangles) addTriangle(index(t[0]), index(t[1]), index(t[2]));
    for (const auto& q : quads) {
      addTriangle(index(q[0]), index(q[1]), index(q[2]));
      addTriangle(index(q[0]), index(q[2]), index(q[3]));
    }
  }
  double innerVoxels = 1;
  for (int a = 0; a < 3; ++a) innerVoxels *= info.dims[a] - 2 * margin;
  report.specificSurface_per_m = areaVoxels / (innerVoxels * h);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (reportOut) *reportOut = report;
  return wall;
}

double writeWallVdb(const std::string& path, const LevelSet& wall) {
  openvdb::initialize();
  double unit_m = 1;
  openvdb::FloatGrid::Ptr levelSet = fileGrid(*vdbGrid(wall), &unit_m);
  levelSet->setName("wall");
  openvdb::FloatGrid::Ptr density = levelSet->deepCopy();
  openvdb::tools::sdfToFogVolume(*density);
  density->setName("density");
  writeVdbFileAtomic(path, {levelSet, density}, openvdb::MetaMap(), "wall");
  return unit_m;
}

}  // namespace hfdib

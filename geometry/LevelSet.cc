// LevelSet handle: OpenVDB grid wrapper, .vdb I/O and sampling.
#include "geometry/LevelSet.h"

#include <fmt/format.h>
#include <openvdb/tools/Interpolation.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <new>
#include <stdexcept>

#include "engine/Errors.h"
#include "engine/VdbFile.h"
#include "geometry/Triquadratic.h"
#include "geometry/VdbAccess.h"

namespace hfdib {

LevelSet::LevelSet(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

double LevelSet::voxelSize() const { return impl_->grid->voxelSize()[0] * kGridLengthUnit_m; }

double LevelSet::halfWidth() const { return double(impl_->grid->background()) * kGridLengthUnit_m; }

Aabb LevelSet::bounds() const {
  Aabb box;
  box.min = Vec3::Constant(1.0);
  box.max = Vec3::Constant(-1.0);
  const openvdb::CoordBBox ijk = impl_->grid->evalActiveVoxelBoundingBox();
  if (ijk.empty()) return box;
  const auto& xform = impl_->grid->transform();
  const openvdb::Vec3d lo = xform.indexToWorld(ijk.min()) * kGridLengthUnit_m;
  const openvdb::Vec3d hi = xform.indexToWorld(ijk.max()) * kGridLengthUnit_m;
  for (int a = 0; a < 3; ++a) {
    box.min[a] = lo[a];
    box.max[a] = hi[a];
  }
  return box;
}

std::size_t LevelSet::activeVoxelCount() const { return impl_->grid->activeVoxelCount(); }

std::size_t LevelSet::memoryBytes() const { return impl_->grid->memUsage(); }

openvdb::FloatGrid::Ptr fileGrid(const openvdb::FloatGrid& grid, double* unit_m) {
  openvdb::FloatGrid::Ptr copy = grid.deepCopy();
  const bool metres = grid.voxelSize()[0] * kGridLengthUnit_m >= kMinMetreVoxel_m;
  const double unit = metres ? 1.0 : kGridLengthUnit_m;
  const double factor = kGridLengthUnit_m / unit;
  if (factor != 1.0) {
    for (auto it = copy->tree().beginValueAll(); it; ++it) it.setValue(float(*it * factor));
    copy->tree().root().setBackground(float(grid.background() * factor), false);
    copy->transform().postScale(factor);
  }
  copy->insertMeta("length_unit_m", openvdb::DoubleMetadata(unit));
  copy->insertMeta("length_unit", openvdb::StringMetadata(metres ? "m" : "um"));
  if (unit_m) *unit_m = unit;
  return copy;
}

void LevelSet::write(const std::string& path, const std::string& gridName) const {
  openvdb::initialize();
  openvdb::FloatGrid::Ptr copy = fileGrid(*impl_->grid);
  copy->setName(gridName);
  writeVdbFileAtomic(path, {copy}, openvdb::MetaMap(), fmt::format("level set '{}'", gridName));
}

namespace {

/// OpenVDB allocates every length-prefixed string of a file's header (metadata names, types and
/// values; grid names and types) at the length the file claims, so a corrupt file can ask for
/// gigabytes before anything is checked. Walks the header as io::File does (file versions 222
/// on) and refuses a length beyond the file's end.
void checkVdbHeaderLengths(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // OpenVDB names the error
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  in.seekg(0);
  auto bad = [&](const std::string& what) {
    return InputError(fmt::format("'{}' is not a valid .vdb file ({})", path, what));
  };
  auto u32 = [&] {
    std::uint32_t v = 0;
    in.read(reinterpret_cast<char*>(&v), 4);
    if (!in) throw bad("truncated header");
    return v;
  };
  auto skip = [&](std::uint64_t n, const char* what) {
    const std::uint64_t at = std::uint64_t(in.tellg());
    if (n > size - at) throw bad(fmt::format("{} of {} bytes beyond the file's end", what, n));
    in.seekg(std::streamoff(at + n));
  };
  std::int64_t magic = 0;
  in.read(reinterpret_cast<char*>(&magic), 8);
  if (!in || magic != std::int64_t(openvdb::OPENVDB_MAGIC)) return;  // OpenVDB says what it is
  // Versions 222 on (OpenVDB 3 and later) share this layout; older files are refused.
  const std::uint32_t version = u32();
  if (version < 222)
    throw bad(fmt::format("file version {}; versions 222 and later (OpenVDB 3 on) are read",
                          version));
  skip(4 + 4, "library version");
  char offsets = 0;
  in.read(&offsets, 1);
  if (!in || !offsets) throw bad("grids without offsets (not written by OpenVDB 3 or later)");
  skip(36, "UUID");
  for (std::uint32_t n = u32(), i = 0; i < n; ++i) {  // file metadata
    skip(u32(), "metadata name");
    skip(u32(), "metadata type");
    skip(u32(), "metadata value");
  }
  const std::uint32_t grids = u32();
  for (std::uint32_t i = 0; i < grids; ++i) {
    skip(u32(), "grid name");
    skip(u32(), "grid type");
    skip(u32(), "grid instance parent");
    std::int64_t offsets[3] = {0, 0, 0};  // the grid's start, its blocks, its end
    in.read(reinterpret_cast<char*>(offsets), sizeof(offsets));
    if (!in || offsets[2] < 0 || std::uint64_t(offsets[2]) > size)
      throw bad("grid offsets beyond the file's end");
    in.seekg(std::streamoff(offsets[2]));  // the next descriptor follows the grid's data
  }
}

}  // namespace

LevelSet LevelSet::read(const std::string& path, const std::string& gridName) {
  openvdb::initialize();
  checkVdbHeaderLengths(path);
  openvdb::GridBase::Ptr base;
  try {
    openvdb::io::File file(path);
    file.open();
    if (!file.hasGrid(gridName)) {
      std::string names;
      for (auto it = file.beginName(); it != file.endName(); ++it) names += " '" + *it + "'";
      file.close();
      throw InputError(fmt::format("'{}' has no grid '{}' (grids:{})", path, gridName, names));
    }
    base = file.readGrid(gridName);
    file.close();
  } catch (const openvdb::Exception& e) {
    throw IoError(fmt::format("cannot read '{}': {}", path, e.what()));
  } catch (const std::bad_alloc&) {  // a corrupt block size in the tree's data
    throw InputError(fmt::format("'{}' is not a valid .vdb file (it asks for more memory than "
                                 "there is)",
                                 path));
  } catch (const std::length_error&) {
    throw InputError(fmt::format("'{}' is not a valid .vdb file (a length out of range)", path));
  }
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) throw InputError(fmt::format("grid '{}' in '{}' is not a float grid", gridName, path));
  // Files without the unit (from other tools) are taken to be in metres.
  double unit_m = 1.0;
  if (auto meta = grid->getMetadata<openvdb::DoubleMetadata>("length_unit_m"))
    unit_m = meta->value();
  if (!(unit_m > 0)) throw InputError(fmt::format("'{}': bad length_unit_m {}", path, unit_m));
  const double factor = unit_m / kGridLengthUnit_m;
  if (std::abs(factor - 1.0) > 1e-12) {
    for (auto it = grid->tree().beginValueAll(); it; ++it) it.setValue(float(*it * factor));
    grid->tree().root().setBackground(float(grid->background() * factor), false);
    grid->transform().postScale(factor);
    grid->insertMeta("length_unit_m", openvdb::DoubleMetadata(kGridLengthUnit_m));
  }
  return levelSetFromVdb(grid);
}

openvdb::FloatGrid::ConstPtr vdbGrid(const LevelSet& levelSet) { return levelSet.impl().grid; }

LevelSet levelSetFromVdb(openvdb::FloatGrid::Ptr grid) {
  if (!grid) throw InputError("null level-set grid");
  if (grid->getGridClass() != openvdb::GRID_LEVEL_SET)
    throw InputError(fmt::format("grid '{}' is not a level set (grid class '{}')", grid->getName(),
                                 openvdb::GridBase::gridClassToString(grid->getGridClass())));
  if (!grid->hasUniformVoxels() || !grid->transform().isLinear())
    throw InputError(
        fmt::format("grid '{}' must have cubic voxels and a linear transform", grid->getName()));
  auto impl = std::make_shared<LevelSet::Impl>();
  impl->grid = grid;
  return LevelSet(impl);
}

struct LevelSetSampler::Impl {
  explicit Impl(const openvdb::FloatGrid& g)
      : grid(g), accessor(g.getConstAccessor()), voxelSize(g.voxelSize()[0] * kGridLengthUnit_m) {}
  const openvdb::FloatGrid& grid;
  openvdb::FloatGrid::ConstAccessor accessor;
  double voxelSize;
};

LevelSetSampler::LevelSetSampler(const LevelSet& levelSet)
    : impl_(std::make_unique<Impl>(*levelSet.impl().grid)) {}

LevelSetSampler::~LevelSetSampler() = default;

double LevelSetSampler::distance(const Vec3& pBody) const {
  const Vec3 p = pBody / kGridLengthUnit_m;
  const openvdb::Vec3R ijk =
      impl_->grid.transform().worldToIndex(openvdb::Vec3R(p.x(), p.y(), p.z()));
  return double(openvdb::tools::QuadraticSampler::sample(impl_->accessor, ijk)) * kGridLengthUnit_m;
}

double LevelSetSampler::distanceAndGradient(const Vec3& pBody, Vec3* gradient) const {
  // geometry/Triquadratic.h on the 27 stencil values, which are read from one leaf when the
  // stencil lies inside it (about 42 % of points for 8^3 leaves), else through the accessor.
  const Vec3 p = pBody / kGridLengthUnit_m;
  const openvdb::Vec3d x =
      impl_->grid.transform().worldToIndex(openvdb::Vec3R(p.x(), p.y(), p.z()));
  const openvdb::Coord base(int(std::floor(x[0])), int(std::floor(x[1])), int(std::floor(x[2])));
  const openvdb::Coord lo = base.offsetBy(-1), hi = base.offsetBy(1);
  const double t[3] = {x[0] - base[0], x[1] - base[1], x[2] - base[2]};
  float v[3][3][3];
  const auto* leaf = ((lo[0] ^ hi[0]) | (lo[1] ^ hi[1]) | (lo[2] ^ hi[2])) & ~7
                         ? nullptr
                         : impl_->accessor.probeConstLeaf(lo);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        const openvdb::Coord c(lo[0] + i, lo[1] + j, lo[2] + k);
        v[i][j][k] = leaf ? leaf->getValue(c) : impl_->accessor.getValue(c);
      }
  Vec3 g;
  const double value = triquadratic(v, t, &g);
  // Index-space derivative -> per metre of body frame: values are in grid units (micrometres)
  // per voxel, so d(phi_m)/d(x_m) = d(v)/d(index) / voxelSize_gridUnits.
  if (gradient) *gradient = g / (impl_->voxelSize / kGridLengthUnit_m);
  return value * kGridLengthUnit_m;
}

double LevelSetSampler::distanceTrilinear(const Vec3& pBody) const {
  const Vec3 p = pBody / kGridLengthUnit_m;
  const openvdb::Vec3R ijk =
      impl_->grid.transform().worldToIndex(openvdb::Vec3R(p.x(), p.y(), p.z()));
  return double(openvdb::tools::BoxSampler::sample(impl_->accessor, ijk)) * kGridLengthUnit_m;
}

Vec3 LevelSetSampler::gradient(const Vec3& pBody) const {
  const double step = 0.5 * impl_->voxelSize;
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 plus = pBody, minus = pBody;
    plus[a] += step;
    minus[a] -= step;
    g[a] = (distance(plus) - distance(minus)) / (2.0 * step);
  }
  return g;
}

}  // namespace hfdib

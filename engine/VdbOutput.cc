// OpenVDB export of solver fields on a BlockTopology, and the atomic VDB file writer that every
// VDB output shares (engine/VdbFile.h).
#include <fmt/format.h>
#include <openvdb/openvdb.h>

#include "engine/Errors.h"
#include "engine/Output.h"
#include "engine/VdbFile.h"

namespace hfdib {
namespace {

openvdb::math::Transform::Ptr voxelTransform(const BlockTopology& topo) {
  // Cell (i,j,k) covers [i h, (i+1) h]; OpenVDB places voxel centres at index coordinates, so the
  // centre of cell (i,j,k) is at world (i + 1/2) h. Lengths in the file's unit (vdbLengthUnit).
  const double s = topo.voxelSize() / vdbLengthUnit(topo.voxelSize());
  auto xf = openvdb::math::Transform::createLinearTransform(s);
  xf->postTranslate(openvdb::Vec3d(0.5 * s));
  return xf;
}

template <typename GridT, typename ValueFn>
typename GridT::Ptr makeGrid(const BlockTopology& topo, const std::string& name, bool fluidOnly,
                             ValueFn&& value) {
  auto grid = GridT::create();
  grid->setName(name);
  grid->setTransform(voxelTransform(topo));
  tagLengthUnit(*grid, vdbLengthUnit(topo.voxelSize()));
  auto& tree = grid->tree();
  for (size_t l = 0; l < topo.leafCount(); ++l) {
    const Coord3& o = topo.leafOrigin(l);
    auto* leaf = tree.touchLeaf(openvdb::Coord(o[0], o[1], o[2]));
    for (int off = 0; off < kLeafCells; ++off) {
      const int64_t c = int64_t(l) * kLeafCells + off;
      if (fluidOnly && !topo.isFluid(c)) continue;
      leaf->setValueOn(openvdb::Index(off), value(c));
    }
  }
  tree.prune();
  return grid;
}

}  // namespace

void writeVdb(const std::string& path, const BlockTopology& topo,
              const std::vector<ScalarFieldRef>& scalars,
              const std::vector<StaggeredFieldRef>& staggered, const std::vector<double>* fog) {
  openvdb::initialize();
  openvdb::GridPtrVec grids;
  for (const auto& s : scalars)
    grids.push_back(makeGrid<openvdb::FloatGrid>(topo, s.name, true,
                                                 [&](int64_t c) { return float((*s.values)[c]); }));
  for (const auto& v : staggered) {
    auto g = makeGrid<openvdb::Vec3fGrid>(topo, v.name, false, [&](int64_t c) {
      return openvdb::Vec3f(float((*v.components[0])[c]), float((*v.components[1])[c]),
                            float((*v.components[2])[c]));
    });
    g->setGridClass(openvdb::GRID_STAGGERED);
    g->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
    grids.push_back(g);
  }
  if (fog) {
    auto g = makeGrid<openvdb::FloatGrid>(topo, "density", true,
                                          [&](int64_t c) { return float((*fog)[c]); });
    g->setGridClass(openvdb::GRID_FOG_VOLUME);
    grids.push_back(g);
  }
  writeVdbFileAtomic(path, grids);
}

void writeVdbFileAtomic(const std::string& path, const openvdb::GridPtrVec& grids,
                        const openvdb::MetaMap& meta, const std::string& what) {
  PendingFile pending(path);
  try {
    openvdb::io::File file(pending.tmp());
    file.write(grids, meta);
    file.close();
  } catch (const openvdb::Exception& e) {
    throw IoError(fmt::format("cannot write {} '{}': {}", what, path, e.what()));
  }
  pending.commit();
}

}  // namespace hfdib

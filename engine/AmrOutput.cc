#include "engine/AmrOutput.h"

#include <fmt/format.h>
#include <openvdb/openvdb.h>

#include "engine/VdbFile.h"

namespace hfdib {

namespace {

openvdb::math::Transform::Ptr levelTransform(const AmrHierarchy& h, int level) {
  // Lengths in the file's unit, from the finest level's voxel (vdbLengthUnit).
  const double s = h.voxelSize(level) / vdbLengthUnit(h.voxelSize(h.finestLevel()));
  auto xf = openvdb::math::Transform::createLinearTransform(s);
  xf->postTranslate(openvdb::Vec3d(0.5 * s));  // voxel (i,j,k) centred at (i + 1/2) s
  return xf;
}

}  // namespace

void writeAmrVdb(const std::string& path, const AmrHierarchy& h,
                 const std::vector<ScalarFieldRef>& scalars,
                 const std::vector<std::pair<std::string, std::array<const std::vector<double>*, 3>>>&
                     vectors) {
  openvdb::initialize();
  openvdb::GridPtrVec grids;
  for (int l = h.finestLevel(); l < h.levelCount(); ++l) {
    std::vector<openvdb::FloatGrid::Ptr> sg;
    std::vector<openvdb::Vec3fGrid::Ptr> vg;
    for (const auto& s : scalars) {
      sg.push_back(openvdb::FloatGrid::create(0.f));
      sg.back()->setName(fmt::format("{}_level{}", s.name, l));
      sg.back()->setTransform(levelTransform(h, l));
      tagLengthUnit(*sg.back(), vdbLengthUnit(h.voxelSize(h.finestLevel())));
    }
    for (const auto& v : vectors) {
      vg.push_back(openvdb::Vec3fGrid::create(openvdb::Vec3f(0.f)));
      vg.back()->setName(fmt::format("{}_level{}", v.first, l));
      vg.back()->setTransform(levelTransform(h, l));
      tagLengthUnit(*vg.back(), vdbLengthUnit(h.voxelSize(h.finestLevel())));
    }
    bool any = false;
    for (size_t c = 0; c < h.leafCount(); ++c) {
      const AmrLeaf& lf = h.leaf(c);
      if (lf.level != l) continue;
      any = true;
      const openvdb::Coord ijk(lf.cell[0], lf.cell[1], lf.cell[2]);
      for (size_t k = 0; k < scalars.size(); ++k)
        sg[k]->tree().setValueOn(ijk, float((*scalars[k].values)[c]));
      for (size_t k = 0; k < vectors.size(); ++k) {
        const auto& comp = vectors[k].second;
        vg[k]->tree().setValueOn(ijk, openvdb::Vec3f(float((*comp[0])[c]), float((*comp[1])[c]),
                                                     float((*comp[2])[c])));
      }
    }
    if (!any) continue;
    for (auto& g : sg) grids.push_back(g);
    for (auto& g : vg) grids.push_back(g);
  }
  writeVdbFileAtomic(path, grids);
}

}  // namespace hfdib

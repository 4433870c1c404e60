#pragma once
// Internal to geometry/: sampling a signed-distance function into a narrow-band OpenVDB level set.
// Includes OpenVDB and TBB; use from geometry/*.cc only.
#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "geometry/VdbAccess.h"

namespace hfdib::detail {

inline Aabb symmetricBox(const Vec3& halfExtents) { return {-halfExtents, halfExtents}; }

/// Voxel-centre offset (in voxels) for bodies with straight edges (boxes, polyhedra). Inside
/// such a body the signed distance is a min over faces, with kinks on the medial planes at the
/// edges. When two faces meeting at an edge sit at the same fraction of a voxel (a box whose
/// half extents are whole voxels, centred on a voxel centre, is the worst case) the medial plane
/// passes through voxel centres and biases the midpoint sum of the smeared Heaviside by ~0.06 h^2
/// per unit edge length (0.64 % of a 1.6 x 1.2 x 1 box at 10 voxels). Offsets of 0 or 1/2 keep
/// the lattice symmetric about the body centre (centroid exact) and move x and z by half a voxel
/// against y, so only the x-z edges can stay aligned. Measured at 10 voxels over four box sizes:
/// volume error <= 1.5e-3 (centred: up to 9.8e-3). Smooth shapes do not need it.
inline const Vec3 kEdgeBodyOffsetVoxels(0.5, 0.0, 0.5);

/// One 8^3 block of sampled values (a future OpenVDB leaf).
struct SampledBlock {
  openvdb::Coord origin;
  std::array<float, 512> value;
  std::array<bool, 512> active;
  bool any = false;
};

/// Samples signedDistance (m) on voxel centres i*h covering box (m) plus the band (stored in
/// kGridLengthUnit_m) and keeps
/// |phi| < band as active voxels (halfWidthVoxels * h); the others get -+band, then
/// tools::signedFloodFill signs the tiles. With lipschitz = true, whole 8^3 blocks whose centre is
/// farther than band + block half-diagonal from the surface are skipped (valid because a signed
/// distance is 1-Lipschitz). Voxel centres sit at (i + offsetVoxels) h.
template <class Distance>
openvdb::FloatGrid::Ptr sampleBand(const Distance& signedDistance, const Aabb& box,
                                   double voxelSize, double halfWidthVoxels, bool lipschitz,
                                   const Vec3& offsetVoxels = Vec3::Zero()) {
  const double band = halfWidthVoxels * voxelSize;
  openvdb::Coord lo, hi;
  for (int a = 0; a < 3; ++a) {
    const double reach = band + voxelSize;
    lo[a] = (int(std::floor((box.min[a] - reach) / voxelSize)) >> 3) << 3;
    hi[a] = int(std::ceil((box.max[a] + reach) / voxelSize));
  }
  std::vector<openvdb::Coord> origins;
  for (int i = lo[0]; i <= hi[0]; i += 8)
    for (int j = lo[1]; j <= hi[1]; j += 8)
      for (int k = lo[2]; k <= hi[2]; k += 8) origins.emplace_back(i, j, k);
  std::vector<SampledBlock> blocks(origins.size());
  const double skipDistance = band + 3.5 * std::sqrt(3.0) * voxelSize;
  tbb::parallel_for(std::size_t(0), origins.size(), [&](std::size_t b) {
    SampledBlock& block = blocks[b];
    block.origin = origins[b];
    const Vec3 o(origins[b].x(), origins[b].y(), origins[b].z());
    if (lipschitz &&
        std::abs(signedDistance(Vec3((o + offsetVoxels).array() + 3.5) * voxelSize)) > skipDistance)
      return;
    for (int n = 0; n < 512; ++n) {
      const Vec3 p = (o + offsetVoxels + Vec3(n >> 6, (n >> 3) & 7, n & 7)) * voxelSize;
      const double phi = signedDistance(p);
      block.active[n] = std::abs(phi) < band;
      block.value[n] =
          float((block.active[n] ? phi : (phi < 0 ? -band : band)) / kGridLengthUnit_m);
      block.any = block.any || block.active[n];
    }
  });
  auto grid = openvdb::FloatGrid::create(float(band / kGridLengthUnit_m));
  auto transform = openvdb::math::Transform::createLinearTransform(voxelSize / kGridLengthUnit_m);
  transform->postTranslate(openvdb::Vec3d(offsetVoxels.x(), offsetVoxels.y(), offsetVoxels.z()) *
                           (voxelSize / kGridLengthUnit_m));
  grid->setTransform(transform);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto& tree = grid->tree();
  for (const SampledBlock& block : blocks) {
    if (!block.any) continue;
    auto* leaf = tree.touchLeaf(block.origin);
    for (int n = 0; n < 512; ++n) {  // n = x*64 + y*8 + z: OpenVDB's leaf offset order
      if (block.active[n])
        leaf->setValueOn(openvdb::Index(n), block.value[n]);
      else
        leaf->setValueOff(openvdb::Index(n), block.value[n]);
    }
  }
  openvdb::tools::signedFloodFill(tree);
  return grid;
}

}  // namespace hfdib::detail

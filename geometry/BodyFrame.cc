// Level sets from signed-distance functions and .vdb files, resampled into the body frame.
#include "geometry/BodyFrame.h"

#include <fmt/format.h>

#include "engine/Errors.h"
#include "geometry/BandSampling.h"
#include "geometry/VdbAccess.h"

namespace hfdib {

LevelSet buildLevelSetFromDistance(const std::function<double(const Vec3&)>& signedDistance,
                                   const Aabb& box, double voxelSize_m, double halfWidthVoxels) {
  if (!(voxelSize_m > 0) || !(halfWidthVoxels >= 3) || box.empty())
    throw InputError(
        fmt::format("level set from a distance function: need a voxel size > 0 m "
                    "(got {}), a band >= 3 voxels (got {}) and a non-empty box",
                    voxelSize_m, halfWidthVoxels));
  auto grid = detail::sampleBand(signedDistance, box, voxelSize_m, halfWidthVoxels, true);
  grid->setName("distance_function");
  return levelSetFromVdb(grid);
}

BodyFrameLevelSet toBodyFrame(const LevelSet& input) {
  const MassProperties inInput = computeMassProperties(input);
  if (!(inInput.volume_m3 > 0))
    throw InputError("level set encloses no volume: cannot define its body frame");
  BodyFrameLevelSet body;
  body.bodyToInput.rotation = inInput.principalAxes;
  body.bodyToInput.position_m = inInput.centroid_m;
  // Body-frame box: the input's band box, rotated (its 8 corners) about the centroid.
  const Aabb box =
      mappedBounds(input.bounds(), [&](const Vec3& p) { return body.bodyToInput.toBody(p); });
  const double h = input.voxelSize();
  const double halfWidthVoxels = input.halfWidth() / h;
  // The clamped distance of the input is still 1-Lipschitz, so block skipping stays valid. One
  // sampler per block task (thread-local accessors).
  tbb::enumerable_thread_specific<std::unique_ptr<LevelSetSampler>> samplers(
      [&] { return std::make_unique<LevelSetSampler>(input); });
  auto distance = [&](const Vec3& pBody) {
    return samplers.local()->distance(body.bodyToInput.toWorld(pBody));
  };
  auto grid = detail::sampleBand(distance, box, h, halfWidthVoxels, true);
  grid->setName(vdbGrid(input)->getName());
  body.levelSet = levelSetFromVdb(grid);
  body.massProperties = computeMassProperties(body.levelSet);
  return body;
}

LevelSet translatedLevelSet(const LevelSet& input, const Vec3& shift_m) {
  // A shallow copy shares the tree; the transform is replaced, not changed in place (the copy
  // shares it too).
  openvdb::FloatGrid::Ptr grid = openvdb::ConstPtrCast<openvdb::FloatGrid>(vdbGrid(input))->copy();
  openvdb::math::Transform::Ptr xform = grid->transform().copy();
  const Vec3 shift = shift_m / kGridLengthUnit_m;
  xform->postTranslate(openvdb::Vec3d(shift.x(), shift.y(), shift.z()));
  grid->setTransform(xform);
  return levelSetFromVdb(grid);
}

BodyFrameLevelSet importVdbBody(const std::string& path, const std::string& gridName) {
  return toBodyFrame(LevelSet::read(path, gridName));
}

}  // namespace hfdib

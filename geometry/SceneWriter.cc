// Scene export for rendering: bodies resampled into the world frame and united, their fog volume,
// one point per body (OpenVDB points), the wall and caller-supplied fluid grids in one .vdb file.
#include "geometry/SceneWriter.h"

#include <fmt/format.h>
#include <openvdb/openvdb.h>
#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointDataGrid.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/PointIndexGrid.h>
#include <openvdb/tools/Prune.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "engine/Errors.h"
#include "engine/Output.h"
#include "engine/VdbFile.h"
#include "geometry/BandSampling.h"
#include "geometry/VdbAccess.h"

namespace hfdib {

struct SceneGrid::Impl {
  openvdb::GridBase::ConstPtr grid;
  double lengthUnit_m = 1;  // world unit of the grid's transform, m
};

template <typename GridPtr>
SceneGrid sceneGridFromVdb(const GridPtr& grid, double lengthUnit_m) {
  if (!grid) throw InputError("scene writer: null fluid grid");
  if (!(lengthUnit_m > 0))
    throw InputError(fmt::format("scene writer: fluid grid '{}': length unit must be > 0 m, got {}",
                                 grid->getName(), lengthUnit_m));
  auto impl = std::make_shared<SceneGrid::Impl>();
  impl->grid = grid;
  impl->lengthUnit_m = lengthUnit_m;
  return SceneGrid(impl);
}

#define HFDIB_SCENE_GRID(GridT)                                            \
  template SceneGrid sceneGridFromVdb(const openvdb::GridT::Ptr&, double); \
  template SceneGrid sceneGridFromVdb(const openvdb::GridT::ConstPtr&, double);
HFDIB_SCENE_GRID(GridBase)
HFDIB_SCENE_GRID(FloatGrid)
HFDIB_SCENE_GRID(DoubleGrid)
HFDIB_SCENE_GRID(Vec3SGrid)
HFDIB_SCENE_GRID(Vec3DGrid)
#undef HFDIB_SCENE_GRID

namespace {

/// Multiplies every value (voxels, tiles, background) of a grid by factor.
template <typename GridT>
void scaleValues(GridT& grid, double factor) {
  using ValueT = typename GridT::ValueType;
  for (auto it = grid.beginValueAll(); it; ++it) it.setValue(ValueT(it.getValue() * factor));
  grid.tree().root().setBackground(ValueT(grid.background() * factor), /*updateChildNodes=*/false);
}

/// Changes the world unit of a grid from `fromUnit_m` to `toUnit_m` (values are lengths when
/// valuesAreLengths). Throws InputError if OpenVDB rejects the resulting transform.
template <typename GridT>
void changeLengthUnit(GridT& grid, double fromUnit_m, double toUnit_m, bool valuesAreLengths) {
  const double factor = fromUnit_m / toUnit_m;
  if (factor != 1.0) {
    try {
      grid.transform().postScale(factor);
    } catch (const openvdb::Exception& e) {
      throw InputError(fmt::format(
          "scene writer: grid '{}' with voxels of {} m cannot be stored in a length unit of {} m "
          "(OpenVDB: {}); use a smaller SceneOptions::lengthUnit_m, e.g. 1e-6",
          grid.getName(), grid.voxelSize()[0] * fromUnit_m, toUnit_m, e.what()));
    }
    if (valuesAreLengths) scaleValues(grid, factor);
  }
  grid.insertMeta("length_unit_m", openvdb::DoubleMetadata(toUnit_m));
}

/// One body's level set sampled on the world lattice i * voxelSize (stored in kGridLengthUnit_m):
/// phi_world(x) = phi_body(pose^-1 x), triquadratic (LevelSetSampler), 1-Lipschitz block skip.
openvdb::FloatGrid::Ptr worldLevelSet(const SceneBody& body, double voxelSize_m,
                                      double halfWidthVoxels) {
  const Aabb box =
      mappedBounds(body.shape.bounds(), [&](const Vec3& p) { return body.pose.toWorld(p); });
  tbb::enumerable_thread_specific<std::unique_ptr<LevelSetSampler>> samplers(
      [&] { return std::make_unique<LevelSetSampler>(body.shape); });
  auto distance = [&](const Vec3& pWorld) {
    return samplers.local()->distance(body.pose.toBody(pWorld));
  };
  openvdb::FloatGrid::Ptr grid =
      detail::sampleBand(distance, box, voxelSize_m, halfWidthVoxels, true);
  // Where the sampler returns the body's clamp value +-halfWidth (not a distance; it also passes
  // |phi| < band by rounding when the bands are equal) the voxels become inactive +-background:
  // a scene band wider than the body's is cut to the body's, and no value is fake. Signs are
  // unchanged, so the flood fill stays valid.
  const float saturated = float(body.shape.halfWidth() / kGridLengthUnit_m) * (1.0f - 1e-5f);
  const float background = grid->background();
  if (saturated < background)
    for (auto leaf = grid->tree().beginLeaf(); leaf; ++leaf)
      for (openvdb::Index n = 0; n < openvdb::FloatTree::LeafNodeType::SIZE; ++n) {
        const float phi = leaf->getValue(n);
        if (leaf->isValueOn(n) && std::abs(phi) >= saturated)
          leaf->setValueOff(n, phi < 0 ? -background : background);
      }
  return grid;
}

/// CSG union of all bodies, by pairwise rounds (log2 N passes over the data, not N).
openvdb::FloatGrid::Ptr unionOfBodies(const std::vector<SceneBody>& bodies, double voxelSize_m,
                                      double halfWidthVoxels) {
  std::vector<openvdb::FloatGrid::Ptr> grids;
  grids.reserve(bodies.size());
  for (const SceneBody& body : bodies)
    grids.push_back(worldLevelSet(body, voxelSize_m, halfWidthVoxels));
  while (grids.size() > 1) {
    const std::size_t half = (grids.size() + 1) / 2;
    tbb::parallel_for(std::size_t(0), grids.size() / 2, [&](std::size_t i) {
      openvdb::tools::csgUnion(*grids[i], *grids[half + i]);
    });
    grids.resize(half);
  }
  openvdb::tools::pruneLevelSet(grids.front()->tree());
  return grids.front();
}

template <typename T, typename IndexTree>
void addPointAttribute(openvdb::points::PointDataTree& tree, const IndexTree& indexTree,
                       const std::string& name, const std::vector<T>& values) {
  openvdb::points::appendAttribute<T>(tree, name);
  openvdb::points::populateAttribute(tree, indexTree, name,
                                     openvdb::points::PointAttributeVector<T>(values));
}

/// Point grid `bodies`: P, id, orient (Quatf x, y, z, w), v, w, pscale, in the scene unit.
openvdb::GridBase::Ptr bodyPoints(const std::vector<SceneBody>& bodies, double lengthUnit_m) {
  std::vector<openvdb::Vec3d> positions;
  std::vector<int32_t> ids;
  std::vector<openvdb::math::Quat<float>> orientations;
  std::vector<openvdb::Vec3f> velocities, angularVelocities;
  std::vector<float> radii;
  std::map<const void*, double> radiusOfShape;  // instanced shapes: one scan per level set
  for (const SceneBody& body : bodies) {
    const Vec3 p = body.pose.position_m / lengthUnit_m;
    positions.emplace_back(p.x(), p.y(), p.z());
    ids.push_back(int32_t(body.id));
    Eigen::Quaterniond q(body.pose.rotation);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    orientations.emplace_back(float(q.x()), float(q.y()), float(q.z()), float(q.w()));
    const Vec3 v = body.velocity_m_s / lengthUnit_m;
    velocities.emplace_back(float(v.x()), float(v.y()), float(v.z()));
    const Vec3& w = body.angularVelocity_rad_s;
    angularVelocities.emplace_back(float(w.x()), float(w.y()), float(w.z()));
    const void* key = vdbGrid(body.shape).get();
    auto found = radiusOfShape.find(key);
    if (found == radiusOfShape.end())
      found = radiusOfShape.emplace(key, boundingRadius(body.shape)).first;
    radii.push_back(float(found->second / lengthUnit_m));
  }
  // Bucket voxel of about one body diameter (a few points per leaf at contact packing).
  const double maxRadius = radii.empty() ? 1.0 : *std::max_element(radii.begin(), radii.end());
  auto transform = openvdb::math::Transform::createLinearTransform(2.0 * std::max(maxRadius, 1e-3));
  const openvdb::points::PointAttributeVector<openvdb::Vec3d> positionArray(positions);
  auto indexGrid = openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(
      positionArray, *transform);
  auto grid = openvdb::points::createPointDataGrid<openvdb::points::NullCodec,
                                                   openvdb::points::PointDataGrid>(
      *indexGrid, positionArray, *transform);
  auto& tree = grid->tree();
  const auto& indexTree = indexGrid->tree();
  addPointAttribute(tree, indexTree, "id", ids);
  addPointAttribute(tree, indexTree, "orient", orientations);
  addPointAttribute(tree, indexTree, "v", velocities);
  addPointAttribute(tree, indexTree, "w", angularVelocities);
  addPointAttribute(tree, indexTree, "pscale", radii);
  grid->setName("bodies");
  grid->insertMeta("length_unit_m", openvdb::DoubleMetadata(lengthUnit_m));
  return grid;
}

/// Copies a caller's fluid grid into the scene unit (transform; vector values as velocities).
openvdb::GridBase::Ptr fluidGrid(const SceneGrid& handle, double lengthUnit_m) {
  if (handle.empty() || !handle.impl().grid)
    throw InputError("scene writer: empty fluid grid handle");
  const SceneGrid::Impl& in = handle.impl();
  openvdb::GridBase::Ptr copy = in.grid->deepCopyGrid();
  if (auto vec3s = openvdb::GridBase::grid<openvdb::Vec3SGrid>(copy))
    changeLengthUnit(*vec3s, in.lengthUnit_m, lengthUnit_m, true);
  else if (auto vec3d = openvdb::GridBase::grid<openvdb::Vec3DGrid>(copy))
    changeLengthUnit(*vec3d, in.lengthUnit_m, lengthUnit_m, true);
  else if (auto scalar = openvdb::GridBase::grid<openvdb::FloatGrid>(copy))
    changeLengthUnit(*scalar, in.lengthUnit_m, lengthUnit_m, false);
  else if (auto scalarD = openvdb::GridBase::grid<openvdb::DoubleGrid>(copy))
    changeLengthUnit(*scalarD, in.lengthUnit_m, lengthUnit_m, false);
  else
    throw InputError(
        fmt::format("scene writer: fluid grid '{}' has value type {}; expected a "
                    "float/double scalar or vec3 grid",
                    copy->getName(), copy->valueType()));
  return copy;
}

void checkInputs(const SceneFrame& frame, const SceneOptions& options) {
  if (!(options.lengthUnit_m > 0) || !(options.halfWidthVoxels >= 3) ||
      std::isnan(options.voxelSize_m))
    throw InputError(fmt::format(
        "scene writer: need lengthUnit_m > 0 (got {}), halfWidthVoxels >= 3 (got {}) and a "
        "voxel size in m (<= 0: the finest body voxel; got {})",
        options.lengthUnit_m, options.halfWidthVoxels, options.voxelSize_m));
  for (std::size_t b = 0; b < frame.bodies.size(); ++b)
    if (frame.bodies[b].shape.empty())
      throw InputError(
          fmt::format("scene writer: body {} (id {}) has no shape", b, frame.bodies[b].id));
  std::set<std::string> names = {"particles", "density", "bodies", "wall"};
  for (const SceneGrid& g : frame.fluid) {
    const std::string name = g.empty() || !g.impl().grid ? "" : g.impl().grid->getName();
    if (name.empty() || !names.insert(name).second)
      throw InputError(fmt::format(
          "scene writer: fluid grid name '{}' is empty or already used; reserved: particles, "
          "density, bodies, wall (name a fluid density e.g. 'fluid_density')",
          name));
  }
}

}  // namespace

double boundingRadius(const LevelSet& shape) {
  const openvdb::FloatGrid::ConstPtr grid = vdbGrid(shape);
  const openvdb::math::Transform& xf = grid->transform();
  double radius = 0;  // |x| - phi <= R everywhere (outside: the nearest surface point; inside:
                      // the ball of radius -phi about x lies in the body)
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    const double r = xf.indexToWorld(it.getCoord()).length() - double(*it);
    radius = std::max(radius, r);
  }
  return radius * kGridLengthUnit_m;
}

void writeSceneVdb(const std::string& path, const SceneFrame& frame, const SceneOptions& options) {
  openvdb::initialize();
  checkInputs(frame, options);
  const double unit = options.lengthUnit_m;
  openvdb::GridPtrVec grids;
  if (!frame.bodies.empty()) {
    double voxelSize = options.voxelSize_m;
    if (!(voxelSize > 0)) {
      voxelSize = frame.bodies.front().shape.voxelSize();
      for (const SceneBody& body : frame.bodies)
        voxelSize = std::min(voxelSize, body.shape.voxelSize());
    }
    openvdb::FloatGrid::Ptr particles =
        unionOfBodies(frame.bodies, voxelSize, options.halfWidthVoxels);
    particles->setName("particles");
    particles->setGridClass(openvdb::GRID_LEVEL_SET);
    changeLengthUnit(*particles, kGridLengthUnit_m, unit, true);
    grids.push_back(particles);
    if (options.writeDensity) {
      openvdb::FloatGrid::Ptr density = particles->deepCopy();
      openvdb::tools::sdfToFogVolume(*density);
      density->setName("density");
      grids.push_back(density);
    }
  }
  grids.push_back(bodyPoints(frame.bodies, unit));
  if (!frame.wall.empty()) {
    openvdb::FloatGrid::Ptr wall = vdbGrid(frame.wall)->deepCopy();
    wall->setName("wall");
    changeLengthUnit(*wall, kGridLengthUnit_m, unit, true);
    grids.push_back(wall);
  }
  for (const SceneGrid& g : frame.fluid) grids.push_back(fluidGrid(g, unit));

  openvdb::MetaMap meta;
  meta.insertMeta("time_s", openvdb::DoubleMetadata(frame.time_s));
  meta.insertMeta("length_unit_m", openvdb::DoubleMetadata(unit));
  meta.insertMeta("body_count", openvdb::Int64Metadata(int64_t(frame.bodies.size())));
  meta.insertMeta("velocity_unit", openvdb::StringMetadata("length_unit_m per second"));
  meta.insertMeta("creator", openvdb::StringMetadata("HFDIB-VDB writeSceneVdb"));
  writeVdbFileAtomic(path, grids, meta, "scene");
}

}  // namespace hfdib

// Polyhedron mass properties (divergence theorem) and mesh level sets (meshToVolume).
#include "geometry/TriangleMesh.h"

#include <fmt/format.h>
#include <openvdb/tools/MeshToVolume.h>

#include <cmath>

#include "engine/Errors.h"
#include "geometry/BandSampling.h"
#include "geometry/BodyFrame.h"
#include "geometry/MeshImport.h"
#include "geometry/VdbAccess.h"

namespace hfdib {

MassProperties polyhedronMassProperties(const TriangleMesh& mesh) {
  // Accumulate about a reference point (the vertex average) to limit cancellation.
  Vec3 reference = Vec3::Zero();
  for (const Vec3& v : mesh.vertices_m) reference += v;
  if (!mesh.vertices_m.empty()) reference /= double(mesh.vertices_m.size());
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices_m[t[0]] - reference, b = mesh.vertices_m[t[1]] - reference,
               c = mesh.vertices_m[t[2]] - reference;
    const double det = a.dot(b.cross(c));
    const Vec3 s = a + b + c;
    volume += det / 6;
    first += det / 24 * s;  // int x dV of the tetrahedron = V (a + b + c) / 4
    second +=
        det / 120 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(volume > 0))
    throw InputError(
        fmt::format("mesh encloses a non-positive volume ({} m^3): it is open or "
                    "oriented inward",
                    volume));
  MassProperties props;
  props.volume_m3 = volume;
  const Vec3 centroid = first / volume;
  props.centroid_m = centroid + reference;
  const Mat3 central = second - volume * centroid * centroid.transpose();
  props.inertia_m5 = central.trace() * Mat3::Identity() - central;
  principalFrame(props.inertia_m5, props.principalMoments_m5, props.principalAxes);
  return props;
}

namespace {

/// Makes the level set's own centroid and principal axes the body frame (see buildMeshBody).
void intoLevelSetFrame(MeshBody& body) {
  const BodyFrameError e = bodyFrameError(body.resolved);
  if (e.acceptable()) return;
  RigidPose newToOld;  // x_old = rotation x_new + position
  // Resampling moves sub-voxel features again: up to three passes until the axes hold.
  for (int pass = 0; pass < 3 && bodyFrameError(computeMassProperties(body.levelSet)).offDiagonal >
                                     kBodyFrameTolerance;
       ++pass) {
    const BodyFrameLevelSet reframed = toBodyFrame(body.levelSet);
    body.levelSet = reframed.levelSet;
    newToOld = RigidPose{newToOld.rotation * reframed.bodyToInput.rotation,
                         newToOld.toWorld(reframed.bodyToInput.position_m)};
  }
  body.frameRotation_rad = Eigen::AngleAxisd(newToOld.rotation).angle();
  // Resampling (or the thin features as first resolved) leaves the centroid off: a translation
  // of the grid moves the integrated centroid exactly.
  const Vec3 centroid = computeMassProperties(body.levelSet).centroid_m;
  body.levelSet = translatedLevelSet(body.levelSet, -centroid);
  newToOld.position_m += newToOld.rotation * centroid;
  body.frameShift_m = newToOld.position_m.norm();
  body.resolved = computeMassProperties(body.levelSet);
  for (Vec3& v : body.bodyMesh.vertices_m) v = newToOld.toBody(v);
  body.bodyToMesh = RigidPose{body.bodyToMesh.rotation * newToOld.rotation,
                              body.bodyToMesh.toWorld(newToOld.position_m)};
  body.exact = polyhedronMassProperties(body.bodyMesh);
}

}  // namespace

MeshBody buildMeshBody(const TriangleMesh& mesh, const LevelSetResolution& resolution) {
  if (mesh.triangles.empty()) throw InputError("mesh has no triangles");
  if (!(resolution.voxelsAcross >= 4 && resolution.halfWidthVoxels >= 3))
    throw InputError(
        fmt::format("mesh level set: need >= 4 voxels across (got {}) and a band of "
                    ">= 3 voxels (got {})",
                    resolution.voxelsAcross, resolution.halfWidthVoxels));
  const MassProperties inMesh = polyhedronMassProperties(mesh);
  MeshBody body;
  body.bodyToMesh.rotation = inMesh.principalAxes;
  body.bodyToMesh.position_m = inMesh.centroid_m;
  body.bodyMesh.triangles = mesh.triangles;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& v : mesh.vertices_m) {
    body.bodyMesh.vertices_m.push_back(body.bodyToMesh.toBody(v));
    lo = lo.cwiseMin(body.bodyMesh.vertices_m.back());
    hi = hi.cwiseMax(body.bodyMesh.vertices_m.back());
  }
  body.exact = polyhedronMassProperties(body.bodyMesh);
  const double voxelSize = (hi - lo).minCoeff() / resolution.voxelsAcross;
  if (!(voxelSize > 0)) throw InputError("mesh is flat: its smallest extent is zero");
  std::vector<openvdb::Vec3s> points;
  points.reserve(body.bodyMesh.vertices_m.size());
  // Voxel centres at (i + offset) h: polyhedra have edges (see BandSampling.h).
  const Vec3 offset = detail::kEdgeBodyOffsetVoxels;
  for (const Vec3& v : body.bodyMesh.vertices_m) {  // index space, as the mesh adapter expects
    const Vec3 ijk = v / voxelSize - offset;
    points.emplace_back(float(ijk.x()), float(ijk.y()), float(ijk.z()));
  }
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  // Exact distances to the triangles in the band. OpenVDB's default renormalization pass (an
  // eikonal smoothing against self-intersections, which the repair step has dealt with) moves
  // them by ~1e-4 relative in volume at any resolution, so it is disabled.
  const auto transform =
      openvdb::math::Transform::createLinearTransform(voxelSize / kGridLengthUnit_m);
  transform->postTranslate(openvdb::Vec3d(offset.x(), offset.y(), offset.z()) *
                           (voxelSize / kGridLengthUnit_m));
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(points,
                                                                                     triangles);
  const float band = float(resolution.halfWidthVoxels);  // voxel units
  auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(
      adapter, *transform, band, band, openvdb::tools::DISABLE_RENORMALIZATION);
  grid->setName("mesh");
  body.levelSet = levelSetFromVdb(grid);
  body.resolved = computeMassProperties(body.levelSet);
  intoLevelSetFrame(body);
  return body;
}

MeshBody importMeshBody(const std::string& path, const MeshImportOptions& options,
                        const LevelSetResolution& resolution, MeshReport* report) {
  return buildMeshBody(readMeshFile(path, options, report), resolution);
}

}  // namespace hfdib

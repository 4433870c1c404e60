#pragma once
// A closed triangle mesh (indexed), its exact mass properties, and meshes as level-set bodies.
#include <array>
#include <string>
#include <vector>

#include "geometry/MassProperties.h"
#include "geometry/Shapes.h"

namespace hfdib {

/// Indexed triangle mesh; vertices in m, triangles counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Vec3> vertices_m;
  std::vector<std::array<int, 3>> triangles;
};

/// Exact mass properties of the solid bounded by a closed, outward-oriented mesh, uniform unit
/// density, by the divergence theorem: the solid is a signed sum of tetrahedra (origin, v0, v1,
/// v2) with volume det[v0 v1 v2] / 6 and second moment
/// int x x^T dV = det/120 (v0 v0^T + v1 v1^T + v2 v2^T + s s^T), s = v0 + v1 + v2
/// (Tonon, "Explicit exact formulas for the 3-D tetrahedron inertia tensor", J. Math. Stat. 2004).
/// Throws InputError if the signed volume is not positive (open or inward-oriented mesh).
MassProperties polyhedronMassProperties(const TriangleMesh& mesh);

/// A mesh body in its body frame.
struct MeshBody {
  LevelSet levelSet;     // body frame: centred at the centroid, principal axes along x, y, z
  /// Of the polyhedron, in the body frame (centroid 0 and inertia diagonal, unless the frame had
  /// to follow the level set: then off by frameShift_m and frameRotation_rad).
  MassProperties exact;
  MassProperties resolved;  // of the level set (what the dynamics use), in the body frame
  /// Where the level set's own frame (thin or nearly symmetric features resolved at another
  /// centroid or other axes than the polyhedron's) had to be taken: the shift (m) and rotation
  /// (rad) from the polyhedron's frame; 0 when it was within kBodyFrameTolerance.
  double frameShift_m = 0, frameRotation_rad = 0;
  /// Body frame -> the mesh's own frame (x_mesh = rotation x_body + position): where the body
  /// sits in the file's coordinates.
  RigidPose bodyToMesh;
  TriangleMesh bodyMesh;  // the mesh transformed into the body frame
};

/// Moves the mesh into its body frame (centroid and principal axes from polyhedronMassProperties,
/// not the vertex average) and builds the level set with openvdb::tools::meshToVolume at
/// voxel size = smallest extent of the body-frame bounding box / voxelsAcross. If the level set's
/// own centroid or axes then differ from the polyhedron's by more than kBodyFrameTolerance
/// (features thinner than a voxel), the body frame becomes the level set's: resampled onto its
/// principal axes if those are off, and shifted onto its centroid by a translation of the grid
/// (no resampling, so the shift is exact); bodyToMesh and bodyMesh follow.
MeshBody buildMeshBody(const TriangleMesh& mesh, const LevelSetResolution& resolution = {});

}  // namespace hfdib

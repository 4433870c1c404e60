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
  MassProperties exact;  // of the polyhedron, in the body frame (centroid 0, inertia diagonal)
  /// Body frame -> the mesh's own frame (x_mesh = rotation x_body + position): where the body
  /// sits in the file's coordinates.
  RigidPose bodyToMesh;
  TriangleMesh bodyMesh;  // the mesh transformed into the body frame
};

/// Moves the mesh into its body frame (centroid and principal axes from polyhedronMassProperties,
/// not the vertex average) and builds the level set with openvdb::tools::meshToVolume at
/// voxel size = smallest extent of the body-frame bounding box / voxelsAcross.
MeshBody buildMeshBody(const TriangleMesh& mesh, const LevelSetResolution& resolution = {});

}  // namespace hfdib

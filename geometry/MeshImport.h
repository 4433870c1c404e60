#pragma once
// Reading surface meshes (STL ASCII/binary, OBJ, OFF, PLY) with CGAL, checking and repairing them.
// The CGAL code lives in MeshImport.cc only (its headers are slow and leak -frounding-math).
#include <string>
#include <vector>

#include "geometry/TriangleMesh.h"

namespace hfdib {

/// How far to go to make a mesh a closed, outward-oriented 2-manifold.
enum class MeshRepair {
  None,           // reject anything that is not closed and consistently oriented
  OrientAndFill,  // merge duplicate points, drop degenerate faces, orient, fill holes (default)
  AlphaWrap,      // replace the soup by its CGAL::alpha_wrap_3 (for meshes beyond repair:
                  // self-intersecting, non-manifold, with gaps); the wrap is closed and oriented.
                  // A wrap that is a hollow shell (an open surface wrapped on both sides) is
                  // refused (InputError), see MeshImport.cc refuseHollowWrap.
};

struct MeshImportOptions {
  /// Metres per mesh unit (e.g. 1e-3 for a mesh in mm), > 0.
  double scale_m_per_unit = 1.0;
  MeshRepair repair = MeshRepair::OrientAndFill;
  /// Alpha and offset of the wrap, relative to the bounding-box diagonal (CGAL's advice: 1/100
  /// of the diagonal for alpha, 1/30 of alpha for the offset). The wrap inflates the solid by
  /// about the offset.
  double alphaRelative = 0.01;
  double offsetRelative = 0.01 / 30;
};

/// What was found and done while reading.
struct MeshReport {
  std::size_t inputPoints = 0, inputPolygons = 0;
  bool closedAsRead = false;
  bool reoriented = false;
  std::size_t holesFilled = 0;
  bool alphaWrapped = false;
  std::vector<std::string> notes;  // one line per repair or finding
};

/// Reads a mesh file (format from the extension: .stl, .obj, .off, .ply), scales it to metres and
/// checks or repairs it as asked. Throws IoError if the file cannot be read, InputError (naming
/// the file and the defect) if the mesh is not closed or not orientable and cannot be repaired.
TriangleMesh readMeshFile(const std::string& path, const MeshImportOptions& options = {},
                          MeshReport* report = nullptr);

/// readMeshFile, then buildMeshBody: the mesh file as a level-set body in its body frame.
MeshBody importMeshBody(const std::string& path, const MeshImportOptions& options = {},
                        const LevelSetResolution& resolution = {}, MeshReport* report = nullptr);

}  // namespace hfdib

// CGAL mesh reading, checking and repair: the only translation unit that includes CGAL.
#include "geometry/MeshImport.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/polygon_mesh_to_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/boost/graph/helpers.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iterator>

#include "engine/Errors.h"

namespace hfdib {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<std::size_t>;
namespace PMP = CGAL::Polygon_mesh_processing;

/// Fills every hole of the mesh (boundary cycle) with a triangulation; returns how many.
std::size_t fillHoles(Mesh& mesh) {
  std::vector<Mesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(cycles));
  for (Mesh::Halfedge_index h : cycles) {
    std::vector<Mesh::Face_index> patch;
    PMP::triangulate_hole(mesh, h, std::back_inserter(patch));
  }
  return cycles.size();
}

/// Soup -> closed, outward-oriented triangle mesh; false and the reason if that fails.
bool soupToClosedMesh(std::vector<Point> points, std::vector<Polygon> polygons, bool repair,
                      Mesh& mesh, MeshReport& report, std::string& reason) {
  if (repair) {
    PMP::repair_polygon_soup(points, polygons);
    if (!PMP::orient_polygon_soup(points, polygons))
      report.notes.push_back("orienting the soup duplicated points at non-manifold edges");
  }
  // Faces of more than three vertices split into fans here, in the soup: CGAL's triangulate_faces
  // on the mesh wrote out of bounds on a fuzzed soup.
  std::vector<Polygon> triangles;
  triangles.reserve(polygons.size());
  for (const Polygon& f : polygons)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) triangles.push_back({f[0], f[k], f[k + 1]});
  polygons = std::move(triangles);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    reason =
        "its faces do not form an oriented 2-manifold (non-manifold or inconsistently "
        "oriented edges)";
    return false;
  }
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  // Degenerate faces can leave a connectivity on which CGAL's boundary walks never end (found by
  // fuzzing).
  if (!CGAL::is_valid_polygon_mesh(mesh)) {
    reason = "its faces do not form a valid mesh (degenerate or repeated faces)";
    return false;
  }
  report.closedAsRead = CGAL::is_closed(mesh);
  if (!report.closedAsRead) {
    if (!repair) {
      reason = "it is not closed (it has boundary edges)";
      return false;
    }
    report.holesFilled = fillHoles(mesh);
    report.notes.push_back(fmt::format("filled {} hole(s)", report.holesFilled));
    if (!CGAL::is_closed(mesh)) {
      reason = "it is not closed and its holes could not be filled";
      return false;
    }
  }
  if (!PMP::is_outward_oriented(mesh)) {
    if (!repair) {
      reason = "it is oriented inward";
      return false;
    }
    PMP::reverse_face_orientations(mesh);
    report.reoriented = true;
    report.notes.push_back("reversed the orientation (faces pointed inward)");
  }
  return true;
}

/// An open surface with holes wider than alpha is wrapped on both sides: the wrap is a hollow
/// shell about two offsets thick, not the solid. Refused when its volume is under half that of
/// the mesh with its holes capped (trusted only when the capped mesh bounds a volume and does not
/// intersect itself: overlapping or inward parts would count wrongly), or otherwise when its mean
/// thickness 2 V / A is under ten offsets.
void refuseHollowWrap(const std::string& path, const Mesh& wrap, const std::vector<Point>& points,
                      const std::vector<Polygon>& polygons, double offset) {
  const double volume = PMP::volume(wrap), area = PMP::area(wrap);
  Mesh capped;
  MeshReport ignored;
  std::string reason;
  const bool canCap = soupToClosedMesh(points, polygons, true, capped, ignored, reason) &&
                      PMP::does_bound_a_volume(capped) && !PMP::does_self_intersect(capped);
  const double cappedVolume = canCap ? PMP::volume(capped) : 0;
  const bool shell =
      canCap ? !(volume >= 0.5 * cappedVolume) : !(2 * volume / area >= 10 * offset);
  if (!shell) return;
  throw InputError(fmt::format(
      "mesh '{}': its alpha wrap is a hollow shell ({:.4g} cubic mesh units{}; mean thickness "
      "{:.3g} mesh units, offset {:.3g}): the mesh has holes wider than alpha, so "
      "the wrap followed both sides of its surface; {}",
      path, volume,
      canCap ? fmt::format(" against {:.4g} with the holes capped", cappedVolume) : "",
      2 * volume / area, offset,
      canCap ? "use repair = \"orient\" (caps the holes)"
             : "close the mesh's holes in a mesh editor (repair = \"orient\" cannot)"));
}

TriangleMesh toTriangleMesh(const Mesh& mesh, double scale) {
  TriangleMesh out;
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  PMP::polygon_mesh_to_polygon_soup(mesh, points, polygons);
  for (const Point& p : points)
    out.vertices_m.emplace_back(scale * p.x(), scale * p.y(), scale * p.z());
  for (const Polygon& f : polygons) {
    for (std::size_t k = 1; k + 1 < f.size(); ++k)  // fan (faces are triangles already)
      out.triangles.push_back({int(f[0]), int(f[k]), int(f[k + 1])});
  }
  return out;
}

}  // namespace

TriangleMesh readMeshFile(const std::string& path, const MeshImportOptions& options,
                          MeshReport* reportOut) {
  if (!(options.scale_m_per_unit > 0))
    throw InputError(fmt::format("mesh '{}': scale must be > 0 m per unit (got {})", path,
                                 options.scale_m_per_unit));
  if (!std::filesystem::exists(path)) throw IoError(fmt::format("mesh '{}' does not exist", path));
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  if (!CGAL::IO::read_polygon_soup(path, points, polygons) || polygons.empty())
    throw IoError(
        fmt::format("cannot read mesh '{}' (supported: .stl ASCII/binary, .obj, .off, "
                    ".ply)",
                    path));
  // CGAL's readers accept faces that name missing vertices and non-finite coordinates; its
  // repair then reads out of bounds.
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      throw InputError(fmt::format("mesh '{}': face {} has {} vertices (at least 3)", path, f + 1,
                                   polygons[f].size()));
    for (std::size_t v : polygons[f])
      if (v >= points.size())
        throw InputError(fmt::format("mesh '{}': face {} refers to vertex {}, but the file has {}",
                                     path, f + 1, v + 1, points.size()));
  }
  if (polygons.size() < 4)  // CGAL's hole filling can loop on such fragments
    throw InputError(fmt::format("mesh '{}' has {} face(s): a closed surface needs at least 4",
                                 path, polygons.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x()) || !std::isfinite(points[i].y()) ||
        !std::isfinite(points[i].z()))
      throw InputError(fmt::format("mesh '{}': vertex {} is not finite", path, i + 1));
  MeshReport report;
  report.inputPoints = points.size();
  report.inputPolygons = polygons.size();
  Mesh mesh;
  if (options.repair == MeshRepair::AlphaWrap) {
    const CGAL::Bbox_3 box = CGAL::bbox_3(points.begin(), points.end());
    const double diagonal =
        std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                  CGAL::square(box.zmax() - box.zmin()));
    std::vector<std::array<std::size_t, 3>> triangles;
    for (const Polygon& f : polygons)
      for (std::size_t k = 1; k + 1 < f.size(); ++k) triangles.push_back({f[0], f[k], f[k + 1]});
    CGAL::alpha_wrap_3(points, triangles, options.alphaRelative * diagonal,
                       options.offsetRelative * diagonal, mesh);
    report.alphaWrapped = true;
    report.notes.push_back(
        fmt::format("replaced by its alpha wrap (alpha {:.3g}, offset {:.3g} "
                    "mesh units)",
                    options.alphaRelative * diagonal, options.offsetRelative * diagonal));
    if (!CGAL::is_closed(mesh) || !PMP::is_outward_oriented(mesh))
      throw InputError(fmt::format("mesh '{}': alpha wrapping did not give a closed mesh", path));
    refuseHollowWrap(path, mesh, points, polygons, options.offsetRelative * diagonal);
  } else {
    std::string reason;
    const bool repair = options.repair == MeshRepair::OrientAndFill;
    if (!soupToClosedMesh(points, polygons, repair, mesh, report, reason))
      throw InputError(fmt::format("mesh '{}' cannot be used: {}; {}", path, reason,
                                   repair ? "try repair = alpha_wrap" : "enable repair"));
  }
  if (reportOut) *reportOut = report;
  return toTriangleMesh(mesh, options.scale_m_per_unit);
}

}  // namespace hfdib

// Mesh import: formats, closedness and orientation checks and repairs (unit), and the level set
// of a mesh against the polyhedron's exact mass properties (validation).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "engine/Errors.h"
#include "geometry/MeshImport.h"
#include "geometry/TriangleMesh.h"
#include "tests/geometry/ClosedForms.h"
#include "tests/geometry/MeshFiles.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib {
namespace {

const Mat3 kTilt = Eigen::AngleAxisd(0.6, Vec3(1, 2, -1).normalized()).toRotationMatrix();
const Vec3 kShift(3e-3, -1e-3, 2e-3);

TriangleMesh toMesh(const test::MeshData& data) { return {data.vertices, data.triangles}; }

std::string meshPath(const std::string& name) {
  return test::validationDir("geometry") + "/" + name;
}

TEST(GeometryMeshUnit, PolyhedronMassPropertiesOfABoxAreExact) {
  // Box 2 x 1.4 x 1 mm, tilted and shifted: the divergence theorem is exact for a polyhedron, so
  // only round-off remains (1e-12 relative).
  const test::MeshData box = test::transformed(test::boxMesh(2e-3, 1.4e-3, 1e-3), kTilt, kShift);
  const MassProperties p = polyhedronMassProperties(toMesh(box));
  const test::ClosedForm exact = test::boxClosedForm(2e-3, 1.4e-3, 1e-3);
  EXPECT_NEAR(p.volume_m3 / exact.volume, 1, 1e-12);
  EXPECT_NEAR((p.centroid_m - kShift).norm(), 0, 1e-15);
  // Ascending moments: about the long axis (x) the moment is the smallest.
  EXPECT_NEAR(p.principalMoments_m5[0] / exact.inertia[0], 1, 1e-10);
  EXPECT_NEAR(p.principalMoments_m5[2] / exact.inertia[2], 1, 1e-10);
  EXPECT_NEAR(std::abs(p.principalAxes.col(0).dot(kTilt.col(0))), 1, 1e-10);
}

TEST(GeometryMeshUnit, AllFormatsReadTheSameSolid) {
  const test::MeshData data = test::ellipsoidMesh(Vec3(1.0, 0.7, 0.5), 12, 24);  // in mm
  const double exact = polyhedronMassProperties(toMesh(data)).volume_m3 * 1e-9;
  struct Format {
    std::string name;
    void (*write)(const test::MeshData&, const std::string&);
    double tolerance;  // STL stores float32 vertices: 1e-6 relative
  };
  for (const Format& f :
       {Format{"off", test::writeOff, 1e-12}, Format{"obj", test::writeObj, 1e-12},
        Format{"ply", test::writePly, 1e-12}, Format{"stl", test::writeAsciiStl, 1e-6},
        Format{"binary.stl", test::writeBinaryStl, 1e-6}}) {
    const std::string path = meshPath("ellipsoid." + f.name);
    f.write(data, path);
    MeshReport report;
    const TriangleMesh mesh = readMeshFile(path, {1e-3}, &report);
    EXPECT_TRUE(report.closedAsRead) << f.name;
    EXPECT_EQ(mesh.triangles.size(), data.triangles.size()) << f.name;
    EXPECT_NEAR(polyhedronMassProperties(mesh).volume_m3 / exact, 1, f.tolerance) << f.name;
  }
}

TEST(GeometryMeshUnit, OpenMeshIsRejectedOrFilled) {
  test::MeshData data = test::ellipsoidMesh(Vec3(1.0, 0.7, 0.5), 12, 24);
  const double closedVolume = polyhedronMassProperties(toMesh(data)).volume_m3;
  data.triangles.erase(data.triangles.begin() + 40);
  const std::string path = meshPath("open.off");
  test::writeOff(data, path);
  try {
    readMeshFile(path, {1.0, MeshRepair::None});
    FAIL() << "an open mesh was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("open.off"), std::string::npos) << e.what();
  }
  MeshReport report;
  const TriangleMesh filled = readMeshFile(path, {1.0, MeshRepair::OrientAndFill}, &report);
  EXPECT_FALSE(report.closedAsRead);
  EXPECT_EQ(report.holesFilled, 1u);
  // The hole was one triangle of a smooth surface: the patch restores the volume to 1e-3.
  EXPECT_NEAR(polyhedronMassProperties(filled).volume_m3 / closedVolume, 1, 1e-3);
}

TEST(GeometryMeshUnit, InwardMeshIsRejectedOrReoriented) {
  test::MeshData data = test::boxMesh(2, 1.4, 1);
  for (auto& t : data.triangles) std::swap(t[1], t[2]);
  const std::string path = meshPath("inward.obj");
  test::writeObj(data, path);
  EXPECT_THROW(readMeshFile(path, {1.0, MeshRepair::None}), InputError);
  MeshReport report;
  const TriangleMesh fixed = readMeshFile(path, {1.0, MeshRepair::OrientAndFill}, &report);
  EXPECT_TRUE(report.reoriented);
  EXPECT_NEAR(polyhedronMassProperties(fixed).volume_m3, 2.8, 1e-12);
}

TEST(GeometryMeshUnit, AlphaWrapClosesABrokenSoup) {
  // A box 2 x 1.4 x 1 with a missing face (1.4 x 1) and one flipped face. Alpha wrapping with an
  // alpha ball larger than the hole (0.6 x diagonal 2.6 = 1.6, so the wrap spans the hole flat)
  // gives a closed, outward mesh offset from the input by t = 5e-4 x diagonal: its volume lies
  // between the box's and the box's dilated by t (Steiner), +0.2 % for the wrap's facets.
  test::MeshData data = test::boxMesh(2, 1.4, 1);
  data.triangles.erase(data.triangles.begin(), data.triangles.begin() + 2);
  std::swap(data.triangles[3][1], data.triangles[3][2]);
  const std::string path = meshPath("broken.off");
  test::writeOff(data, path);
  EXPECT_THROW(readMeshFile(path, {1.0, MeshRepair::None}), InputError);
  MeshImportOptions options{1.0, MeshRepair::AlphaWrap};
  options.alphaRelative = 0.6;
  options.offsetRelative = 5e-4;
  MeshReport report;
  const TriangleMesh wrapped = readMeshFile(path, options, &report);
  EXPECT_TRUE(report.alphaWrapped);
  const double volume = polyhedronMassProperties(wrapped).volume_m3;
  const double offset = 5e-4 * std::sqrt(4 + 1.96 + 1);
  const double dilated = test::roundedBoxVolume(2, 1.4, 1, offset);
  fmt::print(
      "alpha wrap of the broken box: volume {:.5f} (box 2.8, dilated box {:.5f}), {} "
      "triangles\n",
      volume, dilated, wrapped.triangles.size());
  EXPECT_GE(volume, 2.8);
  EXPECT_LE(volume, 1.002 * dilated);
}

TEST(GeometryMeshUnit, UnreadableFilesAreIoErrors) {
  EXPECT_THROW(readMeshFile(meshPath("missing.stl")), IoError);
  const std::string path = meshPath("garbage.off");
  std::ofstream(path) << "this is not a mesh\n";
  EXPECT_THROW(readMeshFile(path), IoError);
  EXPECT_THROW(readMeshFile(path, {-1.0}), InputError);
}

TEST(GeometryMeshValidation, LevelSetOfAMeshMatchesItsExactMassProperties) {
  // A UV ellipsoid with 96 x 192 facets (dihedral angles ~2 degrees), tilted and shifted: the body
  // frame must come back from the polyhedron's exact properties, and the level set's mass
  // properties must match the polyhedron's within the tolerances (volume 0.5 %, moments
  // 1 % at 10 voxels across the smallest dimension).
  const test::MeshData data =
      test::transformed(test::ellipsoidMesh(Vec3(1.0e-3, 0.7e-3, 0.5e-3), 96, 192), kTilt, kShift);
  std::vector<double> volumeErrors, momentErrors;
  const std::vector<double> resolutions{10, 20, 40};
  for (double n : resolutions) {
    const auto start = std::chrono::steady_clock::now();
    const MeshBody body = buildMeshBody(toMesh(data), {n, 3});
    const MassProperties ls = computeMassProperties(body.levelSet);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NEAR((body.bodyToMesh.position_m - kShift).norm(), 0, 1e-12);
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(std::abs(body.bodyToMesh.rotation.col(a).dot(kTilt.col(a))), 1, 1e-6);
    double momentError = 0;
    for (int a = 0; a < 3; ++a)
      momentError = std::max(
          momentError, std::abs(ls.principalMoments_m5[a] / body.exact.principalMoments_m5[a] - 1));
    volumeErrors.push_back(std::abs(ls.volume_m3 / body.exact.volume_m3 - 1));
    momentErrors.push_back(momentError);
    fmt::print(
        "mesh ellipsoid n={}: {} triangles, volume error {:.3e}, moment error {:.3e}, "
        "centroid {:.2e} h, {:.3f} s\n",
        n, data.triangles.size(), volumeErrors.back(), momentError,
        ls.centroid_m.norm() / body.levelSet.voxelSize(), seconds);
    const std::string name = "geometry_mesh_ellipsoid";
    test::recordValidation(name, fmt::format("volume_rel_error_n{}", n), volumeErrors.back(), 0,
                           5e-3, "-", volumeErrors.back() <= 5e-3);
    test::recordValidation(name, fmt::format("moment_rel_error_n{}", n), momentError, 0, 1e-2, "-",
                           momentError <= 1e-2);
    test::printTiming(name, fmt::format("mesh_to_levelset_seconds_n{}", n), seconds, 0, 0, "s",
                           true);
    // The level set's centroid is the body origin to a small fraction of a voxel.
    EXPECT_LE(ls.centroid_m.norm(), 0.02 * body.levelSet.voxelSize());
  }
  EXPECT_LE(volumeErrors[0], 5e-3);
  EXPECT_LE(momentErrors[0], 1e-2);
  const double pv = test::observedOrder(volumeErrors[0], volumeErrors[2], 10, 40);
  const double pm = test::observedOrder(momentErrors[0], momentErrors[2], 10, 40);
  fmt::print("mesh ellipsoid order 10->40: volume {:.2f}, moments {:.2f}\n", pv, pm);
  test::recordValidation("geometry_mesh_ellipsoid", "volume_order_n10_n40", pv, 2, 1.8, "-",
                         pv >= 1.8);
  test::recordValidation("geometry_mesh_ellipsoid", "moment_order_n10_n40", pm, 2, 1.8, "-",
                         pm >= 1.8);
  EXPECT_LT(volumeErrors[2], volumeErrors[0]);
}

TEST(GeometryMeshValidation, LargeMeshConversionTime) {
  // Issue 3 asks for the time to level-set a 100 000-triangle mesh at 64 voxels across. Recorded,
  // not asserted (a timing assertion is flaky on a shared machine); the volume is checked against
  // the polyhedron's (0.5 %, as above).
  const test::MeshData data = test::ellipsoidMesh(Vec3(1.0e-3, 0.7e-3, 0.5e-3), 226, 226);
  const auto start = std::chrono::steady_clock::now();
  const MeshBody body = buildMeshBody(toMesh(data), {64, 3});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double error =
      std::abs(computeMassProperties(body.levelSet).volume_m3 / body.exact.volume_m3 - 1);
  fmt::print("{} triangles at 64 voxels across: {:.2f} s, {} active voxels, volume error {:.2e}\n",
             data.triangles.size(), seconds, body.levelSet.activeVoxelCount(), error);
  test::printTiming("geometry_mesh_100k_triangles", "mesh_to_levelset_seconds_n64", seconds, 0,
                         0, "s", true);
  EXPECT_GE(data.triangles.size(), 100000u);
  EXPECT_LE(error, 5e-3);
}

}  // namespace
}  // namespace hfdib

// A flat mesh face resting on a plane: the cost of one narrow-phase call (contactBodyWall) against
// the number of surface points, for the thin-fin prism of tests/app/cases/thin_fin.obj (10 x 18 x
// 10 mm, its 100 mm^2 cap down, 1e-5 m into the plane) at contact spacings from 1/8 to 1/64 of
// its smallest dimension. Every point of the face is a candidate, so the grouping and refinement
// of the candidates decide the cost. Prints points, candidate points, regions, the median time
// of a call and the exponent between successive rows. Usage: bench_dem_flat_face MESH [REPEATS]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/MeshImport.h"
#include "solvers/dem/ContactShape.h"
#include "solvers/dem/NarrowPhase.h"

using namespace hfdib;
using namespace hfdib::dem;

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: bench_dem_flat_face MESH.obj [REPEATS]\n");
    return 2;
  }
  const int repeats = argc > 2 ? std::stoi(argv[2]) : 5;
  MeshImportOptions import;
  import.scale_m_per_unit = 1e-3;
  const MeshBody body = buildMeshBody(readMeshFile(argv[1], import), {16, 3});
  // Placed as in the file (its cap z = 0 down), 1e-5 m into the plane z = 0.
  RigidPose pose;
  pose.rotation = body.bodyToMesh.rotation;
  double lowest = 1e300;
  for (const Vec3& v : body.bodyMesh.vertices_m) lowest = std::min(lowest, (pose.rotation * v).z());
  pose.position_m = Vec3(0, 0, -lowest - 1e-5);
  double smallest = 1e300;
  {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Vec3& v : body.bodyMesh.vertices_m) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    smallest = (hi - lo).minCoeff();
  }
  const DistanceField floor(Vec3::UnitZ(), Vec3::Zero());
  fmt::print("| spacing / size | surface points | candidates | regions | median ms per call | "
             "exponent vs previous row |\n|---|---|---|---|---|---|\n");
  double previousPoints = 0, previousTime = 0;
  for (int denominator : {8, 16, 32, 64}) {
    const double spacing = smallest / denominator;
    const ContactShape shape = makeContactShape("fin", body.levelSet, spacing);
    const LevelSetSampler sampler(shape.levelSet);
    const PlacedBody placed{&shape, pose, &sampler};
    NarrowPhaseOptions npo;
    npo.margin = spacing;
    std::vector<double> times;
    std::size_t regions = 0, candidates = 0;
    for (const SurfacePoint& s : shape.points)
      candidates += (pose.toWorld(s.position_m).z() < spacing);
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      regions = contactBodyWall(placed, floor, npo).size();
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(times.begin(), times.end());
    const double median = times[times.size() / 2];
    const double points = double(shape.points.size());
    const std::string exponent =
        previousPoints > 0
            ? fmt::format("{:.2f}", std::log(median / previousTime) / std::log(points / previousPoints))
            : "-";
    fmt::print("| 1/{} | {} | {} | {} | {:.3f} | {} |\n", denominator, shape.points.size(),
               candidates, regions, 1e3 * median, exponent);
    previousPoints = points;
    previousTime = median;
  }
  return 0;
}

#include "solvers/amr/FixedSphereCase.h"

#include <chrono>
#include <algorithm>
#include <cmath>

#include "solvers/amr/CompositeFluid.h"
#include "solvers/coupling/VolumeFraction.h"

namespace hfdib {

FixedSphereResult runFixedSphere(const FixedSphereCase& su) {
  constexpr double kPi = 3.14159265358979323846;
  const double D = 1, R = 0.5, U = 1, h = D / su.cellsPerDiameter;
  const std::array<double, 3> c{2.5, 0.5 * su.box[1], 0.5 * su.box[2]};
  const std::array<int, 3> n{int(su.box[0] / h + 0.5), int(su.box[1] / h + 0.5),
                             int(su.box[2] / h + 0.5)};
  auto dist = [c](const std::array<double, 3>& x) {
    return std::sqrt((x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
                     (x[2] - c[2]) * (x[2] - c[2]));
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto band = surfaceBandCriterion(
      [&](const std::array<double, 3>& x) { return std::abs(dist(x) - R); }, h, su.bandCells * h);
  auto wake = [&](int level, const Coord3& cell) {
    if (su.wakeLength <= 0 || level < 2) return false;
    const double s = h * double(1 << level);
    // The cell's box against the cylinder's bounding box (x from the centre to wakeLength).
    const double x0 = cell[0] * s, x1 = x0 + s;
    if (x1 <= c[0] || x0 >= c[0] + su.wakeLength * D) return false;
    for (int a = 1; a < 3; ++a) {
      const double lo = cell[a] * s, hi = lo + s;
      if (hi <= c[a] - D || lo >= c[a] + D) return false;
    }
    return true;
  };
  auto hier = AmrHierarchy::build(n, {false, true, true}, h, su.levels,
                                  [&](int level, const Coord3& cell) {
                                    return band(level, cell) || wake(level, cell);
                                  });
  CompositeFluidSettings s;
  s.faces[0].type = BoundaryType::Inlet;
  s.faces[0].velocity = {U, 0, 0};
  s.faces[1].type = BoundaryType::Outlet;
  for (int f = 2; f < 6; ++f) s.faces[f].type = BoundaryType::Periodic;
  s.viscosity = U * D / su.reynolds;
  s.advection = su.advection;
  s.pressureTolerance = 1e-8;
  s.momentumTolerance = 1e-8;
  std::array<BoundaryType, 6> t;
  for (int f = 0; f < 6; ++f) t[f] = s.faces[f].type;
  CompositeFluid fluid(std::make_shared<CompositeGrid>(hier, t), s);
  // The solid: leaves inside the surface or within half a leaf diagonal of it.
  std::vector<int64_t> leaves;
  std::vector<double> lambda;
  for (size_t k = 0; k < hier->leafCount(); ++k) {
    const auto x = hier->centre(k);
    const double sz = hier->voxelSize(hier->leaf(k).level);
    const Eigen::Vector3d r(x[0] - c[0], x[1] - c[1], x[2] - c[2]);
    const double l = coupling::sphereCellFraction(r, r.norm(), R, sz);
    if (l == 0) continue;
    leaves.push_back(int64_t(k));
    lambda.push_back(l);
  }
  const size_t nForced = leaves.size();
  fluid.setForcing(std::move(leaves), std::move(lambda), std::vector<Vec3d>(nForced, {0, 0, 0}));
  for (size_t k = 0; k < hier->leafCount(); ++k) fluid.velocity()[0][k] = U;
  fluid.projectInitial();
  const auto t1 = std::chrono::steady_clock::now();
  const double dt = su.courant * h / U;
  const int steps = int(su.endTime / dt + 0.5);
  double drag = 0;
  int averaged = 0;
  const int window = std::max(1, steps / 5);  // the last fifth of the run
  for (int k = 0; k < steps; ++k) {
    fluid.step(dt);
    if (k >= steps - window) {
      drag += -fluid.forcingRate()[0];
      ++averaged;
    }
  }
  const auto t2 = std::chrono::steady_clock::now();
  FixedSphereResult r;
  r.dragCoefficient = (drag / averaged) / (0.5 * U * U * kPi * R * R);
  r.cells = hier->leafCount();
  r.cellsPerLevel = hier->leavesPerLevel();
  r.steps = steps;
  r.setupSeconds = std::chrono::duration<double>(t1 - t0).count();
  r.stepSeconds = std::chrono::duration<double>(t2 - t1).count();
  return r;
}

}  // namespace hfdib

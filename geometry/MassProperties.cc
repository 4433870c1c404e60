// Level-set mass properties: moment-corrected smeared Heaviside summed over the OpenVDB tree.
#include "geometry/MassProperties.h"

#include <fmt/format.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "engine/Errors.h"
#include "geometry/VdbAccess.h"

namespace hfdib {

double insideFraction(double phi_m, double epsilon_m) {
  const double s = phi_m / epsilon_m;
  if (s <= -1.0) return 1.0;
  if (s >= 1.0) return 0.0;
  const double s2 = s * s;
  // H(s) = 1/2 + 105/64 (s - 5 s^3/3 + 7 s^5/5 - 3 s^7/7)
  const double heaviside =
      0.5 + (105.0 / 64.0) * s * (1.0 + s2 * (-5.0 / 3.0 + s2 * (7.0 / 5.0 - s2 * 3.0 / 7.0)));
  return 1.0 - heaviside;
}

double smearedDelta(double phi_m, double epsilon_m) {
  const double s = phi_m / epsilon_m;
  if (s <= -1.0 || s >= 1.0) return 0.0;
  const double q = 1.0 - s * s;
  return (105.0 / 64.0) * q * q * (1.0 - 3.0 * s * s) / epsilon_m;
}

namespace {

/// Raw moments in index units: m0 = sum w, m1 = sum w i, m2 = sum w i i^T (i voxel index).
struct Moments {
  double m0 = 0;
  Vec3 m1 = Vec3::Zero();
  Mat3 m2 = Mat3::Zero();
  void add(double w, const Vec3& i) {
    m0 += w;
    m1 += w * i;
    m2 += w * i * i.transpose();
  }
  void add(const Moments& o) {
    m0 += o.m0;
    m1 += o.m1;
    m2 += o.m2;
  }
};

/// Moments of the voxel centres of an index box [lo, hi] (inclusive), each with weight 1.
Moments boxMoments(const openvdb::CoordBBox& box) {
  std::array<double, 3> s0, s1, s2;
  for (int a = 0; a < 3; ++a) {
    const double lo = box.min()[a], hi = box.max()[a], n = hi - lo + 1;
    s0[a] = n;
    s1[a] = n * (lo + hi) / 2;
    // sum_{i=lo}^{hi} i^2 = S(hi) - S(lo - 1), S(k) = k (k + 1) (2k + 1) / 6
    auto sq = [](double k) { return k * (k + 1) * (2 * k + 1) / 6; };
    s2[a] = sq(hi) - sq(lo - 1);
  }
  Moments m;
  m.m0 = s0[0] * s0[1] * s0[2];
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    m.m1[a] = s1[a] * s0[b] * s0[c];
    m.m2(a, a) = s2[a] * s0[b] * s0[c];
    m.m2(a, b) = m.m2(b, a) = s1[a] * s1[b] * s0[c];
  }
  return m;
}

}  // namespace

void principalFrame(const Mat3& inertia, Vec3& moments, Mat3& axes) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (inertia + inertia.transpose()));
  moments = eig.eigenvalues();
  axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
}

MassProperties computeMassProperties(const LevelSet& levelSet,
                                     const MassIntegrationOptions& options) {
  const openvdb::FloatGrid& grid = *vdbGrid(levelSet);
  const double h = levelSet.voxelSize();
  const double epsilon = options.smearingWidthVoxels * h;
  if (!(options.smearingWidthVoxels >= 1.0) || epsilon > levelSet.halfWidth() * (1 + 1e-6))
    throw InputError(
        fmt::format("mass properties: smearing width {} voxels must be >= 1 and not "
                    "exceed the narrow band ({} voxels)",
                    options.smearingWidthVoxels, levelSet.halfWidth() / h));
  // Leaves: per-leaf partial sums, then a serial sum in leaf order (same result on any thread
  // count).
  openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(grid.tree());
  std::vector<Moments> perLeaf(leaves.leafCount());
  tbb::parallel_for(std::size_t(0), leaves.leafCount(), [&](std::size_t n) {
    const auto& leaf = leaves.leaf(n);
    Moments m;
    for (auto it = leaf.cbeginValueAll(); it; ++it) {
      const double w = insideFraction(double(*it) * kGridLengthUnit_m, epsilon);
      if (w != 0.0) {
        const openvdb::Coord c = it.getCoord();
        m.add(w, Vec3(c.x(), c.y(), c.z()));
      }
    }
    perLeaf[n] = m;
  });
  Moments total;
  for (const Moments& m : perLeaf) total.add(m);
  // Interior tiles (inactive, negative) above the leaf level: every voxel fully inside.
  for (auto it = grid.tree().cbeginValueOff(); it; ++it) {
    if (it.isVoxelValue() || *it >= 0) continue;
    openvdb::CoordBBox box;
    it.getBoundingBox(box);
    total.add(boxMoments(box));
  }
  MassProperties props;
  if (total.m0 <= 0) return props;
  const double h3 = h * h * h;
  props.volume_m3 = total.m0 * h3;
  const Vec3 meanIndex = total.m1 / total.m0;
  // Voxel centres may sit at (i + offset) h (grids offset against kink bias, see Shapes.cc).
  const openvdb::Vec3d centroid =
      grid.transform().indexToWorld(openvdb::Vec3d(meanIndex.x(), meanIndex.y(), meanIndex.z()));
  props.centroid_m = Vec3(centroid.x(), centroid.y(), centroid.z()) * kGridLengthUnit_m;
  // Second moment about the centroid: S = h^5 (m2 - m0 c c^T) (index units, c in index units).
  const Mat3 second = (total.m2 - total.m0 * meanIndex * meanIndex.transpose()) * h3 * h * h;
  props.inertia_m5 = second.trace() * Mat3::Identity() - second;
  principalFrame(props.inertia_m5, props.principalMoments_m5, props.principalAxes);
  return props;
}

BodyFrameError bodyFrameError(const MassProperties& mass) {
  const Mat3& j = mass.inertia_m5;
  BodyFrameError e;
  e.offDiagonal =
      std::max({std::abs(j(0, 1)), std::abs(j(0, 2)), std::abs(j(1, 2))}) / j.trace();
  e.centroid = mass.centroid_m.norm() / std::cbrt(mass.volume_m3);
  return e;
}

bool BodyFrameError::acceptable() const {
  return centroid <= kBodyFrameTolerance && offDiagonal <= kBodyFrameTolerance;
}

}  // namespace hfdib

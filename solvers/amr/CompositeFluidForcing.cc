// CompositeFluid: the direct forcing of immersed bodies on the leaves (setForcing and the
// forcing step of the predictor, with its probes and carried source).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/Errors.h"
#include "solvers/amr/CompositeFluid.h"
#include "engine/ParallelOps.h"

namespace hfdib {

void CompositeFluid::applyForcing(std::array<std::vector<double>, 3>& uStar, double dt) {
  const auto& vol = grid_->volumes();
  forcingRate_ = {0, 0, 0};
  // The carried source of the last step acted on its leaves in the predictor.
  for (const int64_t c : carriedLeaves_)
    for (int a = 0; a < 3; ++a) forcingRate_[a] += vol[c] * carry_[a][c];
  // All targets from the unforced predictor first: a probe must not read a leaf already moved.
  std::vector<Vec3d> target(forced_.size());
  forEachIndex(forced_.size(), [&](size_t k) { target[k] = forcingTarget(forced_[k], uStar); });
  forcedRate_.assign(forced_.size(), Vec3d{0, 0, 0});
  std::vector<Vec3d> next(forced_.size());
  for (size_t k = 0; k < forced_.size(); ++k) {
    const int64_t c = forced_[k].leaf;
    const double w = forced_[k].weight;
    for (int a = 0; a < 3; ++a) {
      const double du = w * (target[k][a] - uStar[a][c]);
      uStar[a][c] += du;
      forcedRate_[k][a] = vol[c] * (carry_[a][c] + du / dt);
      forcingRate_[a] += vol[c] * du / dt;
      next[k][a] = w * (carry_[a][c] + du / dt);
    }
  }
  // The carried leaves not forced now: their source is the fluid's last from the body.
  released_.clear();
  if (!carriedLeaves_.empty()) {
    std::vector<int64_t> forcedNow(forced_.size());
    for (size_t k = 0; k < forced_.size(); ++k) forcedNow[k] = forced_[k].leaf;
    std::sort(forcedNow.begin(), forcedNow.end());
    for (const int64_t c : carriedLeaves_)
      if (!std::binary_search(forcedNow.begin(), forcedNow.end(), c))
        released_.push_back({c, {vol[c] * carry_[0][c], vol[c] * carry_[1][c],
                                 vol[c] * carry_[2][c]}});
  }
  for (const int64_t c : carriedLeaves_)
    for (int a = 0; a < 3; ++a) carry_[a][c] = 0;
  carriedLeaves_.clear();
  if (!s_.carryForcing) return;
  for (size_t k = 0; k < forced_.size(); ++k) {
    for (int a = 0; a < 3; ++a) carry_[a][forced_[k].leaf] = next[k][a];
    carriedLeaves_.push_back(forced_[k].leaf);
  }
}

Vec3d CompositeFluid::sample(const std::array<std::vector<double>, 3>& u, const Vec3d& x) const {
  const AmrHierarchy& h = grid_->hierarchy();
  const double h0 = h.voxelSize(0);
  int i0[3];
  double w[3];
  for (int b = 0; b < 3; ++b) {
    const double s = x[b] / h0 - 0.5;
    i0[b] = int(std::floor(s));
    w[b] = s - i0[b];
  }
  Vec3d sum{0, 0, 0};
  double weight = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int d[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
    Coord3 cell;
    double wc = 1;
    for (int b = 0; b < 3; ++b) {
      cell[b] = i0[b] + d[b];
      wc *= d[b] ? w[b] : 1 - w[b];
    }
    if (!h.wrapIntoBox(0, cell)) continue;
    const int64_t leaf = h.leafAtFinestCell(cell);
    for (int a = 0; a < 3; ++a) sum[a] += wc * u[a][size_t(leaf)];
    weight += wc;
  }
  // Corners beyond a wall are left out (a zero-gradient value there); a point with none left
  // lies more than half a cell beyond the box.
  if (!(weight > 0))
    throw SimulationError(fmt::format(
        "composite fluid: a forcing probe at ({:.6g}, {:.6g}, {:.6g}) m lies beyond the box (a "
        "body within 3.5 cells of a wall)",
        x[0], x[1], x[2]));
  for (double& v : sum) v /= weight;
  return sum;
}

Vec3d CompositeFluid::forcingTarget(const ForcedLeaf& f,
                                    const std::array<std::vector<double>, 3>& uStar) const {
  if (!f.probe) return f.target;
  const AmrHierarchy& h = grid_->hierarchy();
  const double s1 = 1.5 * h.voxelSize(0), s2 = 2.5 * h.voxelSize(0), p = f.phi;
  const auto x = h.centre(size_t(f.leaf));
  Vec3d p1, p2;
  for (int a = 0; a < 3; ++a) {
    const double xs = x[a] - p * f.normal[a];
    p1[a] = xs + s1 * f.normal[a];
    p2[a] = xs + s2 * f.normal[a];
  }
  const Vec3d u1 = sample(uStar, p1), u2 = sample(uStar, p2);
  // Lagrange weights of the nodes s1 and s2 at s = phi (the surface node takes the rest).
  const double l1 = p * (p - s2) / (s1 * (s1 - s2)), l2 = p * (p - s1) / (s2 * (s2 - s1));
  Vec3d t;
  for (int a = 0; a < 3; ++a)
    t[a] = f.surface[a] + (u1[a] - f.surface[a]) * l1 + (u2[a] - f.surface[a]) * l2;
  return t;
}

void CompositeFluid::setForcing(std::vector<int64_t> leaves, std::vector<double> lambda,
                                std::vector<Vec3d> target) {
  if (leaves.size() != lambda.size() || leaves.size() != target.size())
    throw InputError("composite fluid: forcing lists of different lengths");
  std::vector<ForcedLeaf> f(leaves.size());
  for (size_t k = 0; k < leaves.size(); ++k) {
    f[k].leaf = leaves[k];
    f[k].weight = lambda[k];
    f[k].target = target[k];
  }
  setForcing(std::move(f));
}

void CompositeFluid::setForcing(std::vector<ForcedLeaf> leaves) {
  for (const ForcedLeaf& f : leaves)
    if (f.leaf < 0 || size_t(f.leaf) >= grid_->cellCount() || !(f.weight > 0 && f.weight <= 1))
      throw InputError(fmt::format(
          "composite fluid: a forced leaf {} of {} with weight {} (allowed: a leaf of the grid, "
          "weight in (0, 1])",
          f.leaf, grid_->cellCount(), f.weight));
  forced_ = std::move(leaves);
}

}  // namespace hfdib

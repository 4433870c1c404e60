#include "solvers/amr/CompositeGrid.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "engine/Errors.h"
#include "engine/ParallelOps.h"

namespace hfdib {

CompositeGrid::CompositeGrid(std::shared_ptr<const AmrHierarchy> hierarchy,
                             const std::array<BoundaryType, 6>& boundary)
    : hierarchy_(std::move(hierarchy)) {
  for (int a = 0; a < 3; ++a) {
    const bool p = boundary[2 * a] == BoundaryType::Periodic;
    if (p != (boundary[2 * a + 1] == BoundaryType::Periodic) || p != hierarchy_->periodic()[a])
      throw InputError(fmt::format(
          "composite grid: the {} faces must both be periodic, as the hierarchy's axis, or "
          "neither",
          "xyz"[a]));
  }
  const size_t n = hierarchy_->leafCount();
  volume_.resize(n);
  for (size_t c = 0; c < n; ++c) {
    const double s = hierarchy_->voxelSize(hierarchy_->leaf(c).level);
    volume_[c] = s * s * s;
  }
  collectFaces(boundary);
  assemble();
}

bool CompositeGrid::faceOnSide(size_t c, int a, int side, const std::array<BoundaryType, 6>& boundary,
                               CompositeFace& f) const {
  const AmrHierarchy& h = *hierarchy_;
  const AmrLeaf& lf = h.leaf(c);
  const double s = h.voxelSize(lf.level);
  f = CompositeFace();
  f.axis = a;
  f.level = lf.level;
  f.area = s * s;
  auto& own = side ? f.lo : f.hi;
  auto& other = side ? f.hi : f.lo;
  (side ? f.nLo : f.nHi) = 1;
  own[0] = int64_t(c);
  Coord3 m = lf.cell;
  m[a] += side ? 1 : -1;
  if (!h.wrapIntoBox(lf.level, m)) {
    f.outlet = boundary[2 * a + side] == BoundaryType::Outlet;
    f.wall = !f.outlet;
    f.distance = 0.5 * s;
    f.box = 2 * a + side;
    return true;
  }
  const int64_t nb = h.lookup(lf.level, m);
  if (nb >= 0) {
    if (!side || nb == int64_t(c)) return false;  // recorded once, by the low leaf
    other[0] = nb;
    (side ? f.nHi : f.nLo) = 1;
    f.distance = s;
    return true;
  }
  if (nb != AmrHierarchy::kRefined) return false;  // a coarser leaf: it records the face
  // The 4 children of m on the face: index 2 m_a + (0 if m is above, 1 if below). 2:1 balance
  // makes them leaves; a refined child is reported by collectFaces (missing: -1).
  const int b = (a + 1) % 3, d = (a + 2) % 3;
  for (int q = 0; q < 4; ++q) {
    Coord3 ch;
    ch[a] = 2 * m[a] + (side ? 0 : 1);
    ch[b] = 2 * m[b] + (q >> 1);
    ch[d] = 2 * m[d] + (q & 1);
    other[q] = h.lookup(lf.level - 1, ch);
  }
  (side ? f.nHi : f.nLo) = 4;
  f.distance = 0.75 * s;  // coarse centre to the fine centres' plane
  return true;
}

void CompositeGrid::collectFaces(const std::array<BoundaryType, 6>& boundary) {
  const size_t n = hierarchy_->leafCount();
  // Each leaf records its box faces, its + faces towards leaves of its own level, and its faces
  // towards refined neighbours (with their 4 leaves); faces towards a coarser leaf are that
  // leaf's to record. Two passes (count, then fill at the prefix offsets), both parallel.
  std::vector<uint32_t> count(n + 1, 0);
  tbb::parallel_for(size_t(0), n, [&](size_t c) {
    CompositeFace f;
    for (int side = 0; side < 6; ++side) count[c + 1] += faceOnSide(c, side / 2, side % 2, boundary, f);
  });
  std::vector<size_t> offset(n + 1, 0);
  for (size_t c = 0; c < n; ++c) offset[c + 1] = offset[c] + count[c + 1];
  faces_.assign(offset[n], CompositeFace());
  tbb::parallel_for(size_t(0), n, [&](size_t c) {
    size_t k = offset[c];
    CompositeFace f;  // faceOnSide writes f even when c does not record the face
    for (int side = 0; side < 6; ++side)
      if (faceOnSide(c, side / 2, side % 2, boundary, f)) faces_[k++] = f;
  });
  for (size_t i = 0; i < faces_.size(); ++i) {
    const CompositeFace& f = faces_[i];
    hasOutlet_ = hasOutlet_ || f.outlet;
    if (!coarseFine(f)) continue;
    const auto& fine = f.nLo == 4 ? f.lo : f.hi;
    for (int64_t leaf : fine)
      if (leaf < 0)
        throw SimulationError(fmt::format(
            "composite grid: a level-{} leaf faces a refined cell whose children are refined "
            "again across {}: the hierarchy is not 2:1 balanced",
            f.level, "xyz"[f.axis]));
  }
  faceOf_.assign(6 * n, -1);
  for (size_t i = 0; i < faces_.size(); ++i) {
    const CompositeFace& f = faces_[i];
    for (int q = 0; q < f.nLo; ++q) faceOf_[6 * f.lo[q] + 2 * f.axis + 1] = int64_t(i);
    for (int q = 0; q < f.nHi; ++q) faceOf_[6 * f.hi[q] + 2 * f.axis] = int64_t(i);
  }
}

namespace {

void addFaceTerms(const CompositeFace& f, double k, std::vector<Eigen::Triplet<double>>& t) {
  // k w w^T with w = 1/n_lo on the low leaves, -1/n_hi on the high ones (a box face: one side).
  int64_t idx[8];
  double w[8];
  int m = 0;
  for (int q = 0; q < f.nLo; ++q) idx[m] = f.lo[q], w[m++] = 1.0 / f.nLo;
  for (int q = 0; q < f.nHi; ++q) idx[m] = f.hi[q], w[m++] = -1.0 / f.nHi;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) t.emplace_back(idx[i], idx[j], k * w[i] * w[j]);
}

}  // namespace

void CompositeGrid::assemble() {
  const size_t n = cellCount();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(6 * faces_.size());
  for (const CompositeFace& f : faces_)
    if (!f.wall) addFaceTerms(f, f.area / f.distance, t);
  laplacian_.resize(Eigen::Index(n), Eigen::Index(n));
  laplacian_.setFromTriplets(t.begin(), t.end());
  laplacian_.makeCompressed();
}

std::array<double, 3> CompositeGrid::faceCentre(size_t i) const {
  const CompositeFace& f = faces_[i];
  const bool fromLo = f.nLo == 1 && hierarchy_->leaf(f.lo[0]).level == f.level;
  auto x = hierarchy_->centre(fromLo ? f.lo[0] : f.hi[0]);  // a leaf of the face's size
  const double half = 0.5 * hierarchy_->voxelSize(f.level);
  x[f.axis] += fromLo ? half : -half;
  return x;
}

void CompositeGrid::divergence(const std::vector<double>& u, std::vector<double>& div) const {
  // A gather per leaf over its 6 faces (one per side), in parallel: the + face has the leaf on
  // its low side (outflow +), the - face on its high side.
  div.assign(cellCount(), 0.0);
  tbb::parallel_for(size_t(0), cellCount(), [&](size_t c) {
    double s = 0;
    for (int side = 0; side < 6; ++side) {
      const int64_t i = faceOf(c, side);
      if (i < 0) continue;
      const CompositeFace& f = faces_[i];
      s += (side & 1 ? f.area / f.nLo : -f.area / f.nHi) * u[i];
    }
    div[c] = s;
  });
}

void CompositeGrid::gradient(const std::vector<double>& p, std::vector<double>& g) const {
  g.resize(faces_.size());
  tbb::parallel_for(size_t(0), faces_.size(), [&](size_t i) {
    const CompositeFace& f = faces_[i];
    g[i] = f.wall ? 0.0 : (sideMean(f, true, p) - sideMean(f, false, p)) / f.distance;
  });
}

double CompositeGrid::coarseValueAtFine(size_t i, int q, const std::vector<double>& v) const {
  const CompositeFace& f = faces_[i];
  const bool fineHi = f.nHi == 4;
  const int64_t coarse = fineHi ? f.lo[0] : f.hi[0], fine = fineHi ? f.hi[q] : f.lo[q];
  const auto xc = hierarchy_->centre(coarse), xf = hierarchy_->centre(fine);
  double value = v[coarse];
  for (int t = 0; t < 3; ++t) {
    if (t == f.axis) continue;
    double m[2], d[2];
    bool has[2];
    for (int side = 0; side < 2; ++side) {
      const int64_t g = faceOf(size_t(coarse), 2 * t + side);
      has[side] = g >= 0 && faces_[g].box < 0;
      if (!has[side]) continue;
      m[side] = sideMean(faces_[g], side == 1, v);
      d[side] = faces_[g].distance;
    }
    const double delta = xf[t] - xc[t];
    if (has[0] && has[1]) {
      // The parabola through the two sides and the centre: its slope and curvature at the
      // centre (a linear move misses u'' delta^2 / 2, which across a parabolic profile is a
      // first-order flux error at the face).
      const double s0 = (v[coarse] - m[0]) / d[0], s1 = (m[1] - v[coarse]) / d[1];
      const double slope = (s1 * d[0] + s0 * d[1]) / (d[0] + d[1]);
      const double curvature = 2 * (s1 - s0) / (d[0] + d[1]);
      value += delta * slope + 0.5 * delta * delta * curvature;
    } else if (has[1]) {
      value += delta * (m[1] - v[coarse]) / d[1];
    } else if (has[0]) {
      value += delta * (v[coarse] - m[0]) / d[0];
    }
  }
  return value;
}

double CompositeGrid::subFaceGradient(size_t i, int q, const std::vector<double>& v) const {
  const CompositeFace& f = faces_[i];
  const double c = coarseValueAtFine(i, q, v);
  return f.nHi == 4 ? (v[f.hi[q]] - c) / f.distance : (c - v[f.lo[q]]) / f.distance;
}

void multiply(const CompositeGrid::Matrix& a, const std::vector<double>& x,
              std::vector<double>& y) {
  y.resize(size_t(a.rows()));
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* v = a.valuePtr();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(a.rows()), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i < r.end(); ++i) {
                        double s = 0;
                        for (int k = outer[i]; k < outer[i + 1]; ++k) s += v[k] * x[inner[k]];
                        y[i] = s;
                      }
                    });
}

PoissonSolveStats conjugateGradients(const CompositeGrid::Matrix& a, const std::vector<double>& b,
                                     std::vector<double>& x, double tolerance, int maxIterations,
                                     const Preconditioner& precondition) {
  const size_t n = b.size();
  x.resize(n, 0.0);
  std::vector<double> r(n), z(n), p(n), q(n);
  PoissonSolveStats stats;
  const double bnorm = std::sqrt(dot(b, b));
  if (bnorm == 0) {
    std::fill(x.begin(), x.end(), 0.0);
    stats.converged = true;
    return stats;
  }
  multiply(a, x, q);
  forEachIndex(n, [&](size_t i) { r[i] = b[i] - q[i]; });
  stats.relativeResidual = std::sqrt(dot(r, r)) / bnorm;
  if (stats.relativeResidual <= tolerance) {  // the initial guess is already the solution
    stats.converged = true;
    return stats;
  }
  precondition(r, z);
  p = z;
  double rz = dot(r, z);
  for (int it = 1; it <= maxIterations; ++it) {
    multiply(a, p, q);
    const double alpha = rz / dot(p, q);
    forEachIndex(n, [&](size_t i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    });
    stats.iterations = it;
    stats.relativeResidual = std::sqrt(dot(r, r)) / bnorm;
    if (stats.relativeResidual <= tolerance) {
      stats.converged = true;
      break;
    }
    precondition(r, z);
    const double rzNew = dot(r, z);
    const double beta = rzNew / rz;
    rz = rzNew;
    forEachIndex(n, [&](size_t i) { p[i] = z[i] + beta * p[i]; });
  }
  return stats;
}

PoissonSolveStats jacobiConjugateGradients(const CompositeGrid::Matrix& a,
                                           const std::vector<double>& b, std::vector<double>& x,
                                           double tolerance, int maxIterations) {
  const Eigen::VectorXd diagonal = a.diagonal();
  return conjugateGradients(a, b, x, tolerance, maxIterations,
                            [&](const std::vector<double>& r, std::vector<double>& z) {
                              forEachIndex(r.size(), [&](size_t i) {
                                z[i] = r[i] / diagonal[Eigen::Index(i)];
                              });
                            });
}

}  // namespace hfdib

#include "solvers/fluid/PoissonMultigrid.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <cmath>

#include <fmt/format.h>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/ParallelOps.h"

namespace hfdib {
namespace {

constexpr double kJacobiWeight = 6.0 / 7.0;  // optimal damping for the 7-point stencil
constexpr int kSweeps = 2;
constexpr int kProlongSide = 6;    // coarse cells per axis read by one fine leaf
constexpr int kRestrictSide = 18;  // fine cells per axis read by one coarse leaf

const Coord3 kDir[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

}  // namespace

struct PoissonMultigrid::Level {
  std::shared_ptr<const BlockTopology> topo;
  std::vector<float> diag;          // 0 for non-fluid cells
  // The V-cycle runs in single precision (mixed-precision preconditioning: half the memory
  // traffic); the conjugate-gradient iteration around it stays in double.
  std::vector<float> x, b, r, tmp;
  std::vector<int32_t> prolongSrc;  // per leaf of this level: 6^3 cells of the next coarser level
  std::vector<int32_t> restrictSrc; // per leaf of this level: 18^3 cells of the next finer level
  std::vector<float> prolongScale;  // 1 / (sum of trilinear weights of valid coarse cells)
};

struct PoissonMultigrid::CoarseSolver {
  std::vector<int64_t> cellOfUnknown;
  std::vector<int64_t> unknownOfCell;
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> chol;
};

PoissonMultigrid::~PoissonMultigrid() = default;

const BlockTopology& PoissonMultigrid::level(int l) const { return *levels_[l]->topo; }

PoissonMultigrid::PoissonMultigrid(std::shared_ptr<const BlockTopology> fine,
                                   const std::array<bool, 6>& openFaces, int maxCoarseCells)
    : open_(openFaces) {
  singular_ = true;
  for (bool o : openFaces) singular_ = singular_ && !o;

  std::shared_ptr<const BlockTopology> topo = fine;
  while (true) {
    auto level = std::make_unique<Level>();
    level->topo = topo;
    const size_t n = topo->cellCount();
    level->diag.assign(n, 0.f);
    level->x.assign(n, 0.f);
    level->b.assign(n, 0.f);
    level->r.assign(n, 0.f);
    level->tmp.assign(n, 0.f);
    forEachIndex(n, [&](size_t c) {
      if (!topo->isFluid(int64_t(c))) return;
      const Coord3 p = topo->cellCoord(int64_t(c));
      float d = 0;
      for (int f = 0; f < 6; ++f) {
        const int i = p[0] + kDir[f][0], j = p[1] + kDir[f][1], k = p[2] + kDir[f][2];
        if (topo->isFluid(topo->cellIndex(i, j, k))) d += 1;
        else if (!topo->insideBox(i, j, k) && open_[f]) d += 2;
      }
      level->diag[c] = d;
    });
    topo->halo(1);
    levels_.push_back(std::move(level));

    bool canCoarsen = topo->fluidCount() > size_t(maxCoarseCells);
    bool allOne = true;
    for (int a = 0; a < 3; ++a) {
      if (topo->periodic()[a] && topo->cells()[a] % 2 != 0) canCoarsen = false;
      if (topo->cells()[a] > 1) allOne = false;
    }
    if (!canCoarsen || allOne) break;
    topo = topo->coarsened();
  }

  // Transfer tables between consecutive levels.
  for (size_t l = 0; l + 1 < levels_.size(); ++l) {
    const BlockTopology& f = *levels_[l]->topo;
    const BlockTopology& c = *levels_[l + 1]->topo;
    auto& pro = levels_[l]->prolongSrc;
    constexpr int np = kProlongSide * kProlongSide * kProlongSide;
    pro.resize(f.leafCount() * np);
    forEachLeaf(f.leafCount(), [&](size_t leaf) {
      const Coord3& o = f.leafOrigin(leaf);
      int q = 0;
      for (int x = 0; x < kProlongSide; ++x)
        for (int y = 0; y < kProlongSide; ++y)
          for (int z = 0; z < kProlongSide; ++z)
            pro[leaf * np + q++] = int32_t(c.cellIndex(o[0] / 2 - 1 + x, o[1] / 2 - 1 + y,
                                                        o[2] / 2 - 1 + z));
    });
    auto& res = levels_[l + 1]->restrictSrc;
    constexpr int nr = kRestrictSide * kRestrictSide * kRestrictSide;
    res.resize(c.leafCount() * nr);
    forEachLeaf(c.leafCount(), [&](size_t leaf) {
      const Coord3& o = c.leafOrigin(leaf);
      int q = 0;
      for (int x = 0; x < kRestrictSide; ++x)
        for (int y = 0; y < kRestrictSide; ++y)
          for (int z = 0; z < kRestrictSide; ++z)
            res[leaf * nr + q++] = int32_t(f.cellIndex(2 * o[0] - 1 + x, 2 * o[1] - 1 + y,
                                                       2 * o[2] - 1 + z));
    });
  }

  // Trilinear weights that fall on non-fluid coarse cells (walls, solids) are dropped and the rest
  // renormalised, so the coarse correction extends to a Neumann wall with zero gradient instead
  // of decaying towards zero. Coarse cells beyond an open (p = 0) face keep their weight (value 0).
  for (size_t l = 0; l + 1 < levels_.size(); ++l) {
    const BlockTopology& f = *levels_[l]->topo;
    const BlockTopology& c = *levels_[l + 1]->topo;
    auto& scale = levels_[l]->prolongScale;
    scale.assign(f.cellCount(), 0.f);
    forEachIndex(f.cellCount(), [&](size_t cell) {
      if (!f.isFluid(int64_t(cell))) return;
      const Coord3 g = f.cellCoord(int64_t(cell));
      double sum = 0;
      for (int d = 0; d < 8; ++d) {
        Coord3 q;
        double w = 1;
        for (int a = 0; a < 3; ++a) {
          const bool nb = (d >> a) & 1;
          const int parent = g[a] >> 1;
          q[a] = nb ? ((g[a] & 1) ? parent + 1 : parent - 1) : parent;
          w *= nb ? 0.25 : 0.75;
        }
        bool valid = c.isFluid(c.cellIndex(q[0], q[1], q[2]));
        if (!valid && !c.insideBox(q[0], q[1], q[2]))
          for (int a = 0; a < 3; ++a)
            if (!c.periodic()[a] && (q[a] < 0 || q[a] >= c.cells()[a]))
              valid = open_[2 * a + (q[a] >= 0)];
        if (valid) sum += w;
      }
      scale[cell] = sum > 0 ? float(1.0 / sum) : 0.f;
    });
  }

  // Direct factorisation of the coarsest level.
  coarse_ = std::make_unique<CoarseSolver>();
  const Level& L = *levels_.back();
  const BlockTopology& t = *L.topo;
  if (t.fluidCount() > 50 * size_t(maxCoarseCells)) {
    // A periodic axis with an odd cell count stops the coarsening: the direct solve then takes
    // the whole level (measured: 45 x 45 x 100 periodic cells, 162 s to factor, 5x per step).
    std::string why;
    for (int a = 0; a < 3; ++a)
      if (t.periodic()[a] && t.cells()[a] % 2 != 0)
        why += fmt::format(" periodic axis {} has {} cells (odd) there;", "xyz"[a], t.cells()[a]);
    logger().warn("pressure multigrid: the coarsest level keeps {} of the {} fluid cells after {} "
                  "coarsening(s), so its direct factorisation is slow;{} cell counts with more "
                  "factors of 2 (e.g. multiples of 8) let it coarsen",
                  t.fluidCount(), fine->fluidCount(), levels_.size() - 1, why);
  }
  coarse_->unknownOfCell.assign(t.cellCount(), -1);
  for (size_t c = 0; c < t.cellCount(); ++c) {
    if (!t.isFluid(int64_t(c))) continue;
    coarse_->unknownOfCell[c] = int64_t(coarse_->cellOfUnknown.size());
    coarse_->cellOfUnknown.push_back(int64_t(c));
  }
  if (singular_ && !coarse_->cellOfUnknown.empty()) {
    // Closed domain: pin the first fluid cell (x = 0 there), which removes the null space.
    coarse_->unknownOfCell[coarse_->cellOfUnknown.front()] = -1;
    coarse_->cellOfUnknown.erase(coarse_->cellOfUnknown.begin());
    for (size_t u = 0; u < coarse_->cellOfUnknown.size(); ++u)
      coarse_->unknownOfCell[coarse_->cellOfUnknown[u]] = int64_t(u);
  }
  const size_t nu = coarse_->cellOfUnknown.size();
  if (nu > 0) {
    std::vector<Eigen::Triplet<double>> trip;
    for (size_t u = 0; u < nu; ++u) {
      const int64_t c = coarse_->cellOfUnknown[u];
      trip.emplace_back(int(u), int(u), double(L.diag[c]));
      const Coord3 p = t.cellCoord(c);
      for (int f = 0; f < 6; ++f) {
        const int64_t nb = t.cellIndex(p[0] + kDir[f][0], p[1] + kDir[f][1], p[2] + kDir[f][2]);
        if (!t.isFluid(nb)) continue;
        const int64_t v = coarse_->unknownOfCell[nb];
        if (v >= 0) trip.emplace_back(int(u), int(v), -1.0);
      }
    }
    Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(nu), static_cast<Eigen::Index>(nu));
    A.setFromTriplets(trip.begin(), trip.end());
    coarse_->chol.compute(A);
    if (coarse_->chol.info() != Eigen::Success)
      throw SimulationError("pressure multigrid: CHOLMOD could not factor the coarsest level (" +
                            std::to_string(nu) + " unknowns)");
  }
  r_.assign(fine->cellCount(), 0.0);
  p_ = q_ = b_ = r_;
}

namespace {

// Calls kernel(c, centre, sumOfSixNeighbours) for every cell, in parallel over leaves.
template <typename T, typename Kernel>
void forEachCellStencil(const BlockTopology& t, const std::vector<T>& x, Kernel&& kernel) {
  forEachLeaf(t.leafCount(), [&](size_t leaf) {
    forEachCellInLeaf7(t, leaf, x.data(),
                       [&](size_t c, T centre, T xm, T xp, T ym, T yp, T zm, T zp) {
                         kernel(c, centre, (xm + xp) + (ym + yp) + (zm + zp));
                       });
  });
}

}  // namespace

void PoissonMultigrid::apply(const std::vector<double>& x, std::vector<double>& y) const {
  applyDot(x, y);
}

double PoissonMultigrid::applyDot(const std::vector<double>& x, std::vector<double>& y) const {
  const Level& L = *levels_[0];
  const BlockTopology& t = *L.topo;
  std::vector<double> partial(t.leafCount(), 0.0);
  forEachLeaf(t.leafCount(), [&](size_t leaf) {
    double dotSum = 0;
    forEachCellInLeaf7(t, leaf, x.data(),
                       [&](size_t c, double centre, double xm, double xp, double ym, double yp,
                           double zm, double zp) {
                         const double v = L.diag[c] > 0 ? double(L.diag[c]) * centre -
                                                              ((xm + xp) + (ym + yp) + (zm + zp))
                                                        : 0.0;
                         y[c] = v;
                         dotSum += centre * v;
                       });
    partial[leaf] = dotSum;
  });
  double total = 0;  // fixed order: deterministic for any thread count
  for (double p : partial) total += p;
  return total;
}

void PoissonMultigrid::smooth(int l, int sweeps, bool zeroGuess) {
  Level& L = *levels_[l];
  int done = 0;
  if (zeroGuess) {
    forEachIndex(L.x.size(), [&](size_t c) {
      L.x[c] = L.diag[c] > 0 ? float(kJacobiWeight) * L.b[c] / L.diag[c] : 0.f;
    });
    done = 1;
  }
  for (; done < sweeps; ++done) {
    forEachCellStencil(*L.topo, L.x, [&](size_t c, float centre, float sum) {
      const float d = L.diag[c];
      L.tmp[c] = d > 0 ? centre + float(kJacobiWeight) * (L.b[c] - (d * centre - sum)) / d : 0.f;
    });
    L.x.swap(L.tmp);
  }
}

void PoissonMultigrid::residual(int l) {
  Level& L = *levels_[l];
  forEachCellStencil(*L.topo, L.x, [&](size_t c, float centre, float sum) {
    const float d = L.diag[c];
    L.r[c] = d > 0 ? L.b[c] - (d * centre - sum) : 0.f;
  });
}

void PoissonMultigrid::restrictResidual(int l) {
  // b_{l+1} = 4 * (1/8) P^T r_l; 1D weights of P^T over fine cells 2I-1..2I+2: 1/4, 3/4, 3/4, 1/4,
  // each fine value scaled by its prolongation normalisation (exact transpose of prolongateAdd).
  const Level& F = *levels_[l];
  Level& C = *levels_[l + 1];
  constexpr float w[4] = {0.25f, 0.75f, 0.75f, 0.25f};
  constexpr int n = kRestrictSide * kRestrictSide * kRestrictSide;
  forEachLeaf(C.topo->leafCount(), [&](size_t leaf) {
    thread_local std::vector<float> pad(n);
    const int32_t* src = C.restrictSrc.data() + leaf * n;
    const auto& scale = F.prolongScale;
    for (int q = 0; q < n; ++q) pad[q] = src[q] >= 0 ? F.r[src[q]] * scale[src[q]] : 0.f;
    for (int X = 0; X < kLeafDim; ++X)
      for (int Y = 0; Y < kLeafDim; ++Y)
        for (int Z = 0; Z < kLeafDim; ++Z) {
          const size_t c = leaf * kLeafCells + leafOffset(X, Y, Z);
          if (C.diag[c] <= 0) {
            C.b[c] = 0;
            continue;
          }
          float sum = 0;
          for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) {
              const float* row = &pad[((2 * X + a) * kRestrictSide + 2 * Y + b) * kRestrictSide +
                                      2 * Z];
              const float wab = w[a] * w[b];
              sum += wab * (w[0] * row[0] + w[1] * row[1] + w[2] * row[2] + w[3] * row[3]);
            }
          C.b[c] = 0.5f * sum;
        }
  });
}

void PoissonMultigrid::prolongateAdd(int l) {
  // x_l += P x_{l+1}: fine cell 2I gets 3/4 of coarse I and 1/4 of I-1; 2I+1: 3/4 I, 1/4 I+1.
  Level& F = *levels_[l];
  const Level& C = *levels_[l + 1];
  constexpr int n = kProlongSide * kProlongSide * kProlongSide;
  forEachLeaf(F.topo->leafCount(), [&](size_t leaf) {
    thread_local std::vector<float> pad(n);
    const int32_t* src = F.prolongSrc.data() + leaf * n;
    for (int q = 0; q < n; ++q) pad[q] = src[q] >= 0 ? C.x[src[q]] : 0.f;
    for (int x = 0; x < kLeafDim; ++x)
      for (int y = 0; y < kLeafDim; ++y)
        for (int z = 0; z < kLeafDim; ++z) {
          const size_t c = leaf * kLeafCells + leafOffset(x, y, z);
          if (F.diag[c] <= 0) continue;
          // Region index of the parent is (x>>1)+1; the neighbour is -1 (even) or +1 (odd).
          const int px = (x >> 1) + 1, py = (y >> 1) + 1, pz = (z >> 1) + 1;
          const int ix[2] = {px, (x & 1) ? px + 1 : px - 1};
          const int iy[2] = {py, (y & 1) ? py + 1 : py - 1};
          const int iz[2] = {pz, (z & 1) ? pz + 1 : pz - 1};
          constexpr float w[2] = {0.75f, 0.25f};
          float sum = 0;
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
              for (int d = 0; d < 2; ++d)
                sum += w[a] * w[b] * w[d] *
                       pad[(ix[a] * kProlongSide + iy[b]) * kProlongSide + iz[d]];
          F.x[c] += sum * F.prolongScale[c];
        }
  });
}

void PoissonMultigrid::vcycle(int l, bool firstSweepDone) {
  Level& L = *levels_[l];
  if (l == int(levels_.size()) - 1) {
    const size_t nu = coarse_->cellOfUnknown.size();
    std::fill(L.x.begin(), L.x.end(), 0.f);
    if (nu == 0) return;
    Eigen::VectorXd rhs(nu);
    for (size_t u = 0; u < nu; ++u) rhs[u] = L.b[coarse_->cellOfUnknown[u]];
    const Eigen::VectorXd sol = coarse_->chol.solve(rhs);
    for (size_t u = 0; u < nu; ++u) L.x[coarse_->cellOfUnknown[u]] = float(sol[u]);
    return;
  }
  if (firstSweepDone) {
    if (kSweeps > 1) smooth(l, kSweeps - 1, false);
  } else {
    smooth(l, kSweeps, true);
  }
  residual(l);
  restrictResidual(l);
  vcycle(l + 1, false);
  prolongateAdd(l);
  smooth(l, kSweeps, false);
}

void PoissonMultigrid::removeMean(std::vector<double>& v) const {
  const Level& L = *levels_[0];
  const double sum = deterministicSum(v.size(), [&](size_t c) { return L.diag[c] > 0 ? v[c] : 0.0; });
  const double mean = sum / double(L.topo->fluidCount());
  forEachIndex(v.size(), [&](size_t c) {
    if (L.diag[c] > 0) v[c] -= mean;
  });
}

double PoissonMultigrid::preconditionDot(const std::vector<double>& r, double rNorm,
                                         double& mean) {
  Level& L = *levels_[0];
  // b = r / |r| in single precision, fused with the first (zero-guess) Jacobi sweep. The
  // V-cycle is linear, so z = |r| M (r / |r|); scaled, a residual far below float's range (a
  // flow that has just started to reach a body: 1e-40 and smaller) neither underflows to
  // denormals nor to zero, which stalled CG at a relative residual of 1e-4 to 1e-5.
  scale_ = rNorm > 0 && std::isfinite(rNorm) ? rNorm : 1.0;
  const double inv = 1.0 / scale_;
  forEachIndex(r.size(), [&](size_t c) {
    const float b = float(r[c] * inv);
    L.b[c] = b;
    L.x[c] = L.diag[c] > 0 ? float(kJacobiWeight) * b / L.diag[c] : 0.f;
  });
  vcycle(0, true);
  // z = M r stays in the level's float x. sum(z), sum(r) and r . z in one pass; for a closed
  // domain the returned r . z is that of the mean-free z - mean (the caller subtracts the mean).
  using Sums = std::array<double, 3>;
  const Sums sums = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<size_t>(0, r.size(), 4096), Sums{0, 0, 0},
      [&](const tbb::blocked_range<size_t>& range, Sums acc) {
        for (size_t c = range.begin(); c != range.end(); ++c) {
          if (L.diag[c] <= 0) continue;
          const double z = scale_ * double(L.x[c]);
          acc[0] += z;
          acc[1] += r[c];
          acc[2] += r[c] * z;
        }
        return acc;
      },
      [](const Sums& x, const Sums& y) { return Sums{x[0] + y[0], x[1] + y[1], x[2] + y[2]}; });
  mean = singular_ ? sums[0] / double(L.topo->fluidCount()) : 0.0;
  return sums[2] - mean * sums[1];
}

void PoissonMultigrid::updateDirection(double mean, double beta) {
  const Level& L = *levels_[0];
  forEachIndex(p_.size(), [&](size_t c) {
    p_[c] = L.diag[c] > 0 ? (scale_ * double(L.x[c]) - mean) + beta * p_[c] : 0.0;
  });
}

PoissonSolveStats PoissonMultigrid::solve(const std::vector<double>& bIn, std::vector<double>& x,
                                          double tolerance, int maxIterations) {
  const Level& L = *levels_[0];
  const size_t n = x.size();
  std::vector<double>& b = b_;
  forEachIndex(n, [&](size_t c) {
    b[c] = L.diag[c] > 0 ? bIn[c] : 0.0;
    if (L.diag[c] <= 0) x[c] = 0;
  });
  if (singular_) removeMean(b);
  PoissonSolveStats stats;
  const double bNorm = std::sqrt(dot(b, b));
  apply(x, q_);
  forEachIndex(n, [&](size_t c) { r_[c] = b[c] - q_[c]; });
  if (singular_) removeMean(r_);
  double rNorm = std::sqrt(dot(r_, r_));
  if (bNorm == 0 || rNorm <= tolerance * bNorm) {
    stats.converged = true;
    stats.relativeResidual = bNorm > 0 ? rNorm / bNorm : 0;
    return stats;
  }
  double mean = 0;
  double rz = preconditionDot(r_, rNorm, mean);
  updateDirection(mean, 0.0);
  for (int it = 1; it <= maxIterations; ++it) {
    const double alpha = rz / applyDot(p_, q_);
    rNorm = std::sqrt(deterministicSum(n, [&](size_t c) {
      x[c] += alpha * p_[c];
      r_[c] -= alpha * q_[c];
      return r_[c] * r_[c];
    }));
    stats.iterations = it;
    stats.relativeResidual = rNorm / bNorm;
    if (!std::isfinite(rNorm)) break;
    if (rNorm <= tolerance * bNorm) {
      stats.converged = true;
      break;
    }
    const double rzNew = preconditionDot(r_, rNorm, mean);
    updateDirection(mean, rzNew / rz);
    rz = rzNew;
  }
  if (singular_) removeMean(x);
  return stats;
}

size_t PoissonMultigrid::memoryBytes() const {
  size_t bytes = (r_.size() + p_.size() + q_.size() + b_.size()) * 8;
  for (const auto& l : levels_) {
    bytes += l->diag.size() * 4 + (l->x.size() + l->b.size() + l->r.size() + l->tmp.size()) * 4;
    bytes += (l->prolongSrc.size() + l->restrictSrc.size()) * 4;
    if (l.get() != levels_.front().get()) bytes += l->topo->memoryBytes();
  }
  return bytes;
}

}  // namespace hfdib

#include "solvers/amr/CompositeMultigrid.h"

#include <Eigen/CholmodSupport>
#include <fmt/format.h>

#include <cmath>

#include "engine/Errors.h"
#include "engine/ParallelOps.h"

namespace hfdib {

struct CompositeMultigrid::Level {
  CompositeGrid::Matrix a;
  std::vector<double> invDiag;
  std::vector<int32_t> parent;  // leaf of the next coarser level (empty on the coarsest)
  std::vector<double> x, b, r;
};

struct CompositeMultigrid::CoarseSolver {
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> chol;
};

CompositeMultigrid::~CompositeMultigrid() = default;

size_t CompositeMultigrid::levelSize(int k) const { return levels_[k]->invDiag.size(); }

namespace {

/// The leaf of `coarse` (finest level k) that holds leaf c of `fine`.
int32_t parentLeaf(const AmrHierarchy& fine, const AmrHierarchy& coarse, size_t c, int k) {
  const AmrLeaf& lf = fine.leaf(c);
  if (lf.level >= k) return int32_t(coarse.lookup(lf.level, lf.cell));
  const int s = k - lf.level;
  return int32_t(coarse.lookup(k, {lf.cell[0] >> s, lf.cell[1] >> s, lf.cell[2] >> s}));
}

}  // namespace

CompositeMultigrid::CompositeMultigrid(const CompositeGrid& grid, CompositeMultigridOptions options)
    : CompositeMultigrid(grid.hierarchyPtr(), grid.laplacian(), !grid.hasOutlet(), options) {}

CompositeMultigrid::CompositeMultigrid(std::shared_ptr<const AmrHierarchy> hier,
                                       CompositeGrid::Matrix a, bool singular,
                                       CompositeMultigridOptions options)
    : options_(options), singular_(singular) {
  if (options_.sweeps < 1)
    throw InputError(fmt::format("composite multigrid: sweeps = {} (at least 1: the first sweep "
                                 "starts each V-cycle from zero)",
                                 options_.sweeps));
  while (true) {
    auto level = std::make_unique<Level>();
    const size_t n = size_t(a.rows());
    level->invDiag.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const double d = a.coeff(Eigen::Index(i), Eigen::Index(i));
      level->invDiag[i] = d > 0 ? 1.0 / d : 0.0;
    }
    level->x.assign(n, 0.0);
    level->b.assign(n, 0.0);
    level->r.assign(n, 0.0);
    const int k = hier->finestLevel() + 1;
    bool coarsen = n > size_t(options_.maxCoarseCells);
    if (coarsen && k == hier->levelCount())
      for (int ax = 0; ax < 3; ++ax) coarsen = coarsen && hier->cells(k - 1)[ax] % 2 == 0;
    if (!coarsen) {
      level->a = std::move(a);
      levels_.push_back(std::move(level));
      break;
    }
    auto next = hier->coarsenedTo(k);
    level->parent.resize(n);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(n);
    for (size_t c = 0; c < n; ++c) {
      level->parent[c] = parentLeaf(*hier, *next, c, k);
      if (level->parent[c] < 0)
        throw SimulationError("composite multigrid: a leaf has no parent on the coarser grid");
      t.emplace_back(Eigen::Index(c), level->parent[c], 1.0);
    }
    Eigen::SparseMatrix<double> p(Eigen::Index(n), Eigen::Index(next->leafCount()));
    p.setFromTriplets(t.begin(), t.end());
    CompositeGrid::Matrix coarseA = Eigen::SparseMatrix<double>(p.transpose() * a * p);
    coarseA.prune(0.0);
    level->a = std::move(a);
    levels_.push_back(std::move(level));
    a = std::move(coarseA);
    hier = next;
  }
  // The coarsest level: CHOLMOD; a closed box pins its first cell (x_0 = 0).
  Eigen::SparseMatrix<double> ac = levels_.back()->a;
  if (singular_) {
    for (Eigen::Index j = 0; j < ac.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(ac, j); it; ++it)
        if (it.row() == 0 || it.col() == 0) it.valueRef() = it.row() == it.col() ? 1.0 : 0.0;
  }
  coarse_ = std::make_unique<CoarseSolver>();
  coarse_->chol.compute(ac);
  if (coarse_->chol.info() != Eigen::Success)
    throw SimulationError("composite multigrid: the coarsest-level factorisation failed");
}

void CompositeMultigrid::setOperator(CompositeGrid::Matrix a) {
  if (a.rows() != levels_[0]->a.rows() || a.cols() != levels_[0]->a.cols())
    throw InputError("composite multigrid: setOperator with a different size");
  op_ = std::move(a);
}

void CompositeMultigrid::removeMean(std::vector<double>& v) const {
  if (!singular_) return;
  const double mean = deterministicSum(v.size(), [&](size_t i) { return v[i]; }) / v.size();
  forEachIndex(v.size(), [&](size_t i) { v[i] -= mean; });
}

void CompositeMultigrid::vcycle(int k) {
  Level& L = *levels_[k];
  const size_t n = L.x.size();
  if (k + 1 == levelCount()) {
    Eigen::Map<const Eigen::VectorXd> b(L.b.data(), Eigen::Index(n));
    Eigen::VectorXd rhs = b;
    if (singular_) rhs[0] = 0;
    Eigen::VectorXd x = coarse_->chol.solve(rhs);
    for (size_t i = 0; i < n; ++i) L.x[i] = x[Eigen::Index(i)];
    return;
  }
  const double w = options_.jacobiWeight;
  auto sweep = [&](bool zeroGuess) {
    if (zeroGuess) {
      forEachIndex(n, [&](size_t i) { L.x[i] = w * L.invDiag[i] * L.b[i]; });
      return;
    }
    multiply(L.a, L.x, L.r);
    forEachIndex(n, [&](size_t i) { L.x[i] += w * L.invDiag[i] * (L.b[i] - L.r[i]); });
  };
  for (int s = 0; s < options_.sweeps; ++s) sweep(s == 0);
  multiply(L.a, L.x, L.r);
  Level& C = *levels_[k + 1];
  std::fill(C.b.begin(), C.b.end(), 0.0);
  for (size_t i = 0; i < n; ++i) C.b[L.parent[i]] += L.b[i] - L.r[i];
  vcycle(k + 1);
  const double cw = options_.correctionWeight;
  forEachIndex(n, [&](size_t i) { L.x[i] += cw * C.x[L.parent[i]]; });
  for (int s = 0; s < options_.sweeps; ++s) sweep(false);
}

PoissonSolveStats CompositeMultigrid::solve(const std::vector<double>& bIn, std::vector<double>& x,
                                            double tolerance, int maxIterations) {
  const CompositeGrid::Matrix& a = op_.rows() ? op_ : levels_[0]->a;
  std::vector<double> b = bIn;
  removeMean(b);
  const PoissonSolveStats stats = conjugateGradients(
      a, b, x, tolerance, maxIterations,
      [&](const std::vector<double>& r, std::vector<double>& z) {
        Level& L0 = *levels_[0];
        L0.b = r;
        vcycle(0);
        z = L0.x;
        removeMean(z);
      });
  removeMean(x);
  return stats;
}

}  // namespace hfdib

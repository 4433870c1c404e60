#pragma once
// MGPCG on a composite grid, the refinement levels being the multigrid hierarchy (issue 8).
//
// Multigrid sequence: C_0 is the composite grid; C_{k+1} merges the finest leaves of C_k into
// their parents (AmrHierarchy::coarsenedTo), so the first coarsenings remove the fine band level
// by level and later ones coarsen the (then uniform) box, until at most `maxCoarseCells` leaves
// remain or the coarsest level has an odd cell count; that grid is factored with CHOLMOD.
// Transfers: P_k maps each leaf of C_{k+1} to its descendants in C_k (piecewise constant), and
// R_k = P_k^T; the coarse operators are Galerkin products A_{k+1} = P_k^T A_k P_k, so every level
// is symmetric and conservative across the coarse-fine faces without a second discretisation.
// The coarse correction is scaled by `correctionWeight` (constant prolongation under-corrects:
// on a uniform grid P^T A P is twice the rediscretised operator). Smoother: damped Jacobi,
// symmetric pre/post sweeps, so the V-cycle is a symmetric positive preconditioner for CG.
// Closed boxes (no outlet): constant null space; b and each preconditioned residual are made
// mean-free (unweighted: A is in flux form) and the coarsest solve pins one cell.
#include <memory>
#include <vector>

#include "solvers/amr/CompositeGrid.h"
#include "solvers/fluid/PoissonMultigrid.h"  // PoissonSolveStats

namespace hfdib {

struct CompositeMultigridOptions {
  int maxCoarseCells = 1000;
  int sweeps = 2;                 ///< Jacobi sweeps before and after the correction (>= 1)
  double jacobiWeight = 0.8;
  double correctionWeight = 1.6;  ///< in (0, 2); convergence measured, docs/ADAPTIVE.md
};

class CompositeMultigrid {
 public:
  /// The pressure operator of `grid` (singular in a closed box).
  explicit CompositeMultigrid(const CompositeGrid& grid, CompositeMultigridOptions options = {});
  /// Any symmetric positive (semi-)definite operator on the leaves of `hierarchy` (e.g. the
  /// implicit viscous operator V / dt + nu A); singular: constant null space.
  CompositeMultigrid(std::shared_ptr<const AmrHierarchy> hierarchy, CompositeGrid::Matrix a,
                     bool singular, CompositeMultigridOptions options = {});
  ~CompositeMultigrid();

  /// Replaces the operator the conjugate gradients iterate on (same sparsity and leaves), keeping
  /// the V-cycle built for the old one as the preconditioner: any fixed symmetric positive
  /// definite V-cycle is a valid one, it only converges slower as the operators drift apart.
  /// (The implicit viscous operator V/dt + nu A/2 changes with every adaptive step.)
  void setOperator(CompositeGrid::Matrix a);
  /// Solves A x = b to ||r|| <= tolerance ||b||; x holds the initial guess.
  PoissonSolveStats solve(const std::vector<double>& b, std::vector<double>& x, double tolerance,
                          int maxIterations);
  int levelCount() const { return int(levels_.size()); }
  /// Leaves of multigrid level k.
  size_t levelSize(int k) const;
  bool singular() const { return singular_; }

 private:
  struct Level;
  struct CoarseSolver;
  void vcycle(int k);
  void removeMean(std::vector<double>& v) const;

  CompositeMultigridOptions options_;
  std::vector<std::unique_ptr<Level>> levels_;
  CompositeGrid::Matrix op_;  // set by setOperator; empty: solve() uses levels_[0]->a
  std::unique_ptr<CoarseSolver> coarse_;
  bool singular_ = false;
};

}  // namespace hfdib

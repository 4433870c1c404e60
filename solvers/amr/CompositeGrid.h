#pragma once
// The composite MAC grid of an AmrHierarchy (issue 8): pressure at the leaf centres, the normal
// velocity on the faces between leaves, and the conservative discrete operators on them.
//
// Faces. Between two leaves of one level: one face of that level. Between a leaf of level l + 1
// and the 4 leaves of level l behind one of its sides (2:1 balance): one face of the coarse
// leaf's size, shared by the 4 fine leaves; each of them takes a quarter of its flux, which is
// its own face's area. Faces on the box are walls (normal velocity given), outlets (p = 0 on the
// box face) or wrap to the opposite side (periodic).
//
// Operators, in flux form (volume-integrated, units m^3 / m^2 / m), with pbar the mean of p over
// the leaves of one side of a face:
//   (D u)_c = sum over the faces of c of +-(A_f / n_side) u_f   (outflow positive): V_c div u
//   (G p)_f = (pbar_hi - pbar_lo) / d_f,  d_f the distance along the axis between the centre of
//             the coarse leaf and the mean centre of the fine ones (h for equal levels, 1.5 h_fine
//             across a coarse-fine face, h/2 to an outlet)
//   A = -D G = sum_f (A_f / d_f) w_f w_f^T,  w_f = (1/n_lo on the low leaves, -1/n_hi on the high)
// A is symmetric positive (semi-)definite with a constant null space in a closed box, and the
// flux through every face is exact for linear p: the mean of the 4 fine centres lies on the
// coarse centre's line, so G is consistent at coarse-fine faces (the symmetric two-point flux
// of Losasso, Gibou & Fedkiw 2004, one per fine leaf, is not: the coarse centre is offset
// sideways; measured against this form in docs/VALIDATION.md). Projection u <- u - G phi with
// A phi = -D u leaves D u = the residual of the solve: mass is conserved on every leaf to the
// solver tolerance.
#include <Eigen/Sparse>

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "engine/AmrHierarchy.h"
#include "solvers/fluid/FluidCase.h"
#include "solvers/fluid/PoissonMultigrid.h"  // PoissonSolveStats

namespace hfdib {

struct CompositeFace {
  std::array<int64_t, 4> lo{-1, -1, -1, -1}, hi{-1, -1, -1, -1};  ///< leaves of each side
  int nLo = 0, nHi = 0;      ///< how many (0: box face; 4: the fine side of a coarse face)
  int axis = 0;
  int level = 0;             ///< the face's size: the coarser neighbour's level
  double area = 0;           ///< m^2
  double distance = 0;       ///< m, centre to centre along the axis (to the face for outlets)
  bool outlet = false;       ///< a box face with p = 0 (lo or hi is -1)
  bool wall = false;         ///< a box face with given normal velocity (lo or hi is -1)
  int box = -1;              ///< the box face (x-, x+, y-, y+, z-, z+) of a boundary face
};

class CompositeGrid {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

  /// boundary: per box face (x-, x+, y-, y+, z-, z+); periodic faces must match the hierarchy.
  CompositeGrid(std::shared_ptr<const AmrHierarchy> hierarchy,
                const std::array<BoundaryType, 6>& boundary);

  const AmrHierarchy& hierarchy() const { return *hierarchy_; }
  std::shared_ptr<const AmrHierarchy> hierarchyPtr() const { return hierarchy_; }
  size_t cellCount() const { return hierarchy_->leafCount(); }
  const std::vector<CompositeFace>& faces() const { return faces_; }
  /// Leaf volumes, m^3.
  const std::vector<double>& volumes() const { return volume_; }
  /// Centre of face f (m).
  std::array<double, 3> faceCentre(size_t f) const;
  /// The face on side (2 axis + high) of leaf c: every leaf has exactly one per side (a
  /// coarse-fine face is one face on both sides), except along a periodic axis one leaf long
  /// at the leaf's level (-1: the leaf is its own neighbour).
  int64_t faceOf(size_t c, int side) const { return faceOf_[6 * c + side]; }
  /// Where leaf c sits in face i: on the low side (true) or the high one, and its position in
  /// that side's list (0 unless it is one of the 4 fine leaves of a coarse-fine face).
  struct Slot {
    bool lo;
    int index;
    int count;  ///< leaves on c's side of the face
  };
  Slot slotOf(size_t c, size_t i) const {
    const CompositeFace& f = faces_[i];
    for (int q = 0; q < f.nLo; ++q)
      if (f.lo[q] == int64_t(c)) return {true, q, f.nLo};
    for (int q = 0; q < f.nHi; ++q)
      if (f.hi[q] == int64_t(c)) return {false, q, f.nHi};
    return {true, -1, 0};
  }
  /// Whether face f is a coarse-fine face (4 fine leaves on one side).
  static bool coarseFine(const CompositeFace& f) { return f.nLo == 4 || f.nHi == 4; }
  /// For coarse-fine face i: the coarse leaf's value of v moved sideways to the line of the
  /// fine leaf q (0..3): along each tangential axis the parabola through the coarse leaf and
  /// its two neighbours (their side means), linear where one is a box face. Third order for
  /// the sub-face value (a linear move misses u'' delta^2 / 2: across a parabolic profile a
  /// first-order flux error; Poiseuille with walls and a slab refined, 3 levels: 2.95 -> 2.55x
  /// the uniform fine error); the cross term of two tangential moves is left out.
  double coarseValueAtFine(size_t i, int q, const std::vector<double>& v) const;
  /// The gradient of v through the quarter of coarse-fine face i behind fine leaf q: the fine
  /// leaf's own value against coarseValueAtFine. Consistent at the fine leaf's own face, where
  /// (G v)_i, the shared-face gradient, is consistent at the coarse face's centre.
  double subFaceGradient(size_t i, int q, const std::vector<double>& v) const;
  /// The leaf next to a box face (its one neighbour).
  static int64_t boundaryLeaf(const CompositeFace& f) { return f.nLo ? f.lo[0] : f.hi[0]; }
  /// Mean of v over the leaves of the low (hi = false) or high side of f.
  static double sideMean(const CompositeFace& f, bool hi, const std::vector<double>& v) {
    const auto& s = hi ? f.hi : f.lo;
    const int n = hi ? f.nHi : f.nLo;
    double m = 0;
    for (int k = 0; k < n; ++k) m += v[s[k]];
    return n ? m / n : 0.0;
  }
  bool hasOutlet() const { return hasOutlet_; }

  /// The pressure operator A = -D G (flux form, symmetric), assembled once.
  const Matrix& laplacian() const { return laplacian_; }
  /// div[c] = (D u)_c: the net volume flux out of leaf c (m^3/s for u in m/s).
  void divergence(const std::vector<double>& u, std::vector<double>& div) const;
  /// g[f] = (G p)_f on interior and outlet faces; 0 on walls.
  void gradient(const std::vector<double>& p, std::vector<double>& g) const;

 private:
  void collectFaces(const std::array<BoundaryType, 6>& boundary);
  /// The face on side `side` (0: -, 1: +) of leaf c along axis a, if c records it (see
  /// collectFaces); false otherwise (f is then unspecified).
  bool faceOnSide(size_t c, int a, int side, const std::array<BoundaryType, 6>& boundary,
                  CompositeFace& f) const;
  void assemble();

  std::shared_ptr<const AmrHierarchy> hierarchy_;
  std::vector<CompositeFace> faces_;
  std::vector<double> volume_;
  std::vector<int64_t> faceOf_;  // 6 per leaf
  Matrix laplacian_;
  bool hasOutlet_ = false;
};

/// y = A x, parallel over rows (TBB).
void multiply(const CompositeGrid::Matrix& a, const std::vector<double>& x,
              std::vector<double>& y);

/// Preconditioned conjugate gradients on a symmetric positive definite A (or semi-definite,
/// with b and every preconditioned residual in its range), to ||r|| <= tolerance ||b||; x holds
/// the initial guess. precondition(r, z) sets z = M^-1 r for a symmetric positive M. Reductions
/// are deterministic (ParallelOps.h).
using Preconditioner = std::function<void(const std::vector<double>& r, std::vector<double>& z)>;
PoissonSolveStats conjugateGradients(const CompositeGrid::Matrix& a, const std::vector<double>& b,
                                     std::vector<double>& x, double tolerance, int maxIterations,
                                     const Preconditioner& precondition);

/// conjugateGradients with the diagonal (Jacobi) preconditioner. For the implicit viscous
/// operator V / dt + nu A / 2, whose diagonal dominates (on a uniform grid its condition number
/// is below about 1 + 6 nu dt / h^2; the coarse-fine stencils change that little), it needs no
/// multigrid.
PoissonSolveStats jacobiConjugateGradients(const CompositeGrid::Matrix& a,
                                           const std::vector<double>& b, std::vector<double>& x,
                                           double tolerance, int maxIterations);

}  // namespace hfdib

#pragma once
// A nested, 2:1-balanced hierarchy of cell levels over the fluid box (issue 8, adaptive grid).
//
// Level l has cubic cells of edge 2^l h (level 0 is the finest); cell c of level l covers the
// finest cells [c 2^l, (c + 1) 2^l) along each axis. The coarsest level (L - 1) tiles the whole
// box. A cell of level l >= 1 is either *refined* (its 8 children of level l - 1 exist) or a
// *leaf*; every point of the box lies in exactly one leaf. The leaves, numbered finest level
// first and in lexicographic (i, j, k) order within a level, are the cells of the composite
// grid.
//
// Construction (AmrHierarchy::build):
// 1. Top down: every cell of the coarsest level exists; an existing cell of level l >= 1 is
//    refined when the criterion asks for it (refine(l, c)).
// 2. Bottom up, the balance rule: the 26 neighbours of a refined cell of level l must exist at
//    level l, i.e. their parents are refined. Then a leaf only ever touches (faces, edges,
//    corners) leaves of its own level or of the levels next to it: 2:1 balance.
// Which cells exist is held per level by an OpenVDB Int32Grid (leaf: its composite index;
// refined: kRefined). The lookups are for set-up only: the operators built on the hierarchy
// keep flat arrays.
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "engine/Topology.h"

namespace hfdib {

struct AmrLeaf {
  int level = 0;
  Coord3 cell{};  ///< in the index space of its level
};

class AmrHierarchy {
 public:
  static constexpr int64_t kAbsent = -1;   ///< the cell does not exist at that level
  static constexpr int64_t kRefined = -2;  ///< the cell exists and has children

  /// refine(l, c): whether existing cell c of level l (1 <= l < levels) must have children.
  /// Called from several threads at once: it must be thread-safe.
  using Criterion = std::function<bool(int level, const Coord3& cell)>;

  /// finestCells: the box in cells of level 0; each must be a multiple of 2^(levels - 1)
  /// (InputError otherwise). periodic axes wrap (balance and neighbours across the wrap).
  static std::shared_ptr<const AmrHierarchy> build(const std::array<int, 3>& finestCells,
                                                   const std::array<bool, 3>& periodic,
                                                   double finestVoxel, int levels,
                                                   const Criterion& refine);
  /// The same leaves with levels 0..k-1 merged into their level-k ancestors (k >= 1): the next
  /// coarser composite grid of the multigrid sequence. coarsenedTo(levelCount()) continues with
  /// a uniform level of twice the coarsest cell (needs even cell counts).
  std::shared_ptr<const AmrHierarchy> coarsenedTo(int k) const;

  ~AmrHierarchy();

  /// Child d (0..7, bits x y z from the high one) of cell c, one level finer.
  static Coord3 child(const Coord3& c, int d) {
    return {2 * c[0] + (d >> 2), 2 * c[1] + ((d >> 1) & 1), 2 * c[2] + (d & 1)};
  }

  int levelCount() const { return int(levelCells_.size()); }
  /// The finest level that holds leaves (0 for a hierarchy from build, k after coarsenedTo(k)).
  int finestLevel() const { return finest_; }
  const std::array<int, 3>& cells(int level) const { return levelCells_[level]; }
  const std::array<bool, 3>& periodic() const { return periodic_; }
  double voxelSize(int level) const { return finestVoxel_ * double(1 << level); }

  size_t leafCount() const { return leaves_.size(); }
  const AmrLeaf& leaf(size_t n) const { return leaves_[n]; }
  /// Number of leaves of each level.
  std::vector<size_t> leavesPerLevel() const;
  /// Composite index of the leaf (l, c), or kRefined / kAbsent. Periodic axes wrap; cells
  /// outside the box along a walled axis are kAbsent.
  int64_t lookup(int level, Coord3 c) const;
  /// The leaf containing the point of finest-cell coordinates (i, j, k) (its index).
  int64_t leafAtFinestCell(const Coord3& fine) const;
  /// Centre of a leaf in metres (box origin at 0).
  std::array<double, 3> centre(size_t n) const;
  /// Whether c lies in the box along walled axes; wraps periodic axes in place.
  bool wrapIntoBox(int level, Coord3& c) const;
  /// The point x moved by whole box lengths along the periodic axes to the image nearest ref
  /// (m; nearestPeriodicImage with this box).
  std::array<double, 3> nearestImage(const std::array<double, 3>& x,
                                     const std::array<double, 3>& ref) const;

 private:
  AmrHierarchy() = default;
  struct LevelGrids;
  void indexLeaves(const std::vector<std::vector<Coord3>>& refinedPerLevel);

  std::vector<std::array<int, 3>> levelCells_;
  std::array<bool, 3> periodic_{};
  double finestVoxel_ = 1;
  int finest_ = 0;
  std::vector<AmrLeaf> leaves_;
  std::unique_ptr<LevelGrids> grids_;
  std::vector<std::vector<Coord3>> refined_;  // per level, the refined cells (sorted)
};

/// x moved by whole multiples of length[a] along the periodic axes to the image nearest ref.
inline std::array<double, 3> nearestPeriodicImage(std::array<double, 3> x,
                                                  const std::array<double, 3>& ref,
                                                  const std::array<double, 3>& length,
                                                  const std::array<bool, 3>& periodic) {
  for (int a = 0; a < 3; ++a)
    if (periodic[a]) x[a] -= length[a] * std::round((x[a] - ref[a]) / length[a]);
  return x;
}

/// Combines the values v (one per leaf of `h`) over cell c of level l of another hierarchy of the
/// same box: the leaf's value when c is a leaf of h, combine(the 8 children's results) when h
/// refines c, the value of the coarser leaf of h holding c otherwise. combine: mean (a
/// conservative transfer), max (a criterion).
template <typename Combine>
double combineOverCell(const AmrHierarchy& h, const std::vector<double>& v, int l,
                       const Coord3& c, Combine&& combine) {
  const int64_t k = h.lookup(l, c);
  if (k >= 0) return v[k];
  if (k == AmrHierarchy::kRefined) {
    std::array<double, 8> children;
    for (int d = 0; d < 8; ++d)
      children[d] = combineOverCell(h, v, l - 1, AmrHierarchy::child(c, d), combine);
    return combine(children);
  }
  return v[h.leafAtFinestCell({c[0] << l, c[1] << l, c[2] << l})];
}

/// The criterion "refine a cell whose region may hold a point within `band` (m) of a surface":
/// with a 1-Lipschitz distance d (e.g. the minimum over bodies of |signed distance|, or any lower
/// bound of it), a cell of edge s centred at x can only hold such a point when
/// d(x) < band + (sqrt(3)/2) s. The finest cells of the band are then all at level 0.
AmrHierarchy::Criterion surfaceBandCriterion(std::function<double(const std::array<double, 3>&)> d,
                                             double finestVoxel, double band);

}  // namespace hfdib

// Adaptive hierarchy: every point in exactly one leaf, 2:1 balance across faces, edges and
// corners (periodic wraps included), and the fine band around a surface, each checked against an
// independent sweep over the finest cells.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/AmrHierarchy.h"
#include "engine/Errors.h"

using namespace hfdib;

namespace {

struct SphereCase {
  std::array<int, 3> n{32, 32, 32};
  std::array<bool, 3> periodic{false, false, false};
  double h = 1.0 / 32;
  std::array<double, 3> centre{0.5, 0.5, 0.5};
  double radius = 0.25, band = 3.0 / 32;

  double distance(const std::array<double, 3>& x) const {
    double r2 = 0;
    for (int a = 0; a < 3; ++a) {
      double d = x[a] - centre[a];
      if (periodic[a]) d -= std::round(d / (n[a] * h)) * (n[a] * h);  // nearest image
      r2 += d * d;
    }
    return std::abs(std::sqrt(r2) - radius);
  }
  std::shared_ptr<const AmrHierarchy> build(int levels) const {
    return AmrHierarchy::build(
        n, periodic, h, levels,
        surfaceBandCriterion([this](const std::array<double, 3>& x) { return distance(x); }, h,
                             band));
  }
};

/// For every finest cell, the leaf holding it; checks that leaf's region contains the cell.
std::vector<int64_t> leafOfFinestCells(const AmrHierarchy& h, const std::array<int, 3>& n) {
  std::vector<int64_t> owner(size_t(n[0]) * n[1] * n[2], -1);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const int64_t c = h.leafAtFinestCell({i, j, k});
        EXPECT_GE(c, 0);
        const AmrLeaf& lf = h.leaf(c);
        EXPECT_EQ(i >> lf.level, lf.cell[0]);
        EXPECT_EQ(j >> lf.level, lf.cell[1]);
        EXPECT_EQ(k >> lf.level, lf.cell[2]);
        owner[(size_t(i) * n[1] + j) * n[2] + k] = c;
      }
  return owner;
}

void checkCoverAndBalance(const AmrHierarchy& h, const std::array<int, 3>& n,
                          const std::array<bool, 3>& periodic) {
  const auto owner = leafOfFinestCells(h, n);
  // Exactly one leaf: the finest cells claimed per leaf add up to each leaf's volume.
  std::vector<int64_t> claimed(h.leafCount(), 0);
  for (int64_t c : owner) ++claimed[c];
  for (size_t c = 0; c < h.leafCount(); ++c) {
    const int64_t s = int64_t(1) << h.leaf(c).level;
    ASSERT_EQ(claimed[c], s * s * s) << "leaf " << c;
  }
  // 2:1 balance: finest cells on each side of every finest-cell face, edge and corner belong to
  // leaves at most one level apart.
  int worst = 0;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const int la = h.leaf(owner[(size_t(i) * n[1] + j) * n[2] + k]).level;
        for (int d = 1; d < 27; ++d) {
          std::array<int, 3> m{i + d / 9 - 1, j + (d / 3) % 3 - 1, k + d % 3 - 1};
          bool inside = true;
          for (int a = 0; a < 3; ++a) {
            if (m[a] >= 0 && m[a] < n[a]) continue;
            if (!periodic[a]) inside = false;
            m[a] = (m[a] + n[a]) % n[a];
          }
          if (!inside) continue;
          const int lb = h.leaf(owner[(size_t(m[0]) * n[1] + m[1]) * n[2] + m[2]]).level;
          worst = std::max(worst, std::abs(la - lb));
        }
      }
  std::printf("largest level jump between touching leaves: %d\n", worst);
  EXPECT_LE(worst, 1);
}

}  // namespace

TEST(AmrHierarchy, SingleLevelIsTheUniformGrid) {
  SphereCase s;
  auto h = s.build(1);
  EXPECT_EQ(h->leafCount(), size_t(32 * 32 * 32));
  EXPECT_EQ(h->lookup(0, {3, 4, 5}), (int64_t(3) * 32 + 4) * 32 + 5);  // lexicographic order
}

TEST(AmrHierarchy, SphereBandCoverBalanceAndFineBand) {
  SphereCase s;  // 64^3 finest cells so that all four levels hold leaves
  s.n = {64, 64, 64};
  s.h = 1.0 / 64;
  s.band = 3.0 / 64;
  auto h = s.build(4);
  const auto per = h->leavesPerLevel();
  std::printf("leaves per level (h, 2h, 4h, 8h): %zu %zu %zu %zu; %zu of %d uniform cells\n",
              per[0], per[1], per[2], per[3], h->leafCount(), 64 * 64 * 64);
  for (size_t p : per) EXPECT_GT(p, 0u);
  checkCoverAndBalance(*h, s.n, s.periodic);
  // Every finest cell whose centre lies within the band of the sphere surface is a level-0 leaf
  // (the criterion's guarantee, checked cell by cell with the exact distance).
  size_t inBand = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k) {
        const std::array<double, 3> x{(i + 0.5) * s.h, (j + 0.5) * s.h, (k + 0.5) * s.h};
        if (s.distance(x) >= s.band) continue;
        ++inBand;
        EXPECT_EQ(h->leaf(h->leafAtFinestCell({i, j, k})).level, 0) << i << " " << j << " " << k;
      }
  EXPECT_GT(inBand, 0u);
  EXPECT_LT(h->leafCount(), size_t(64 * 64 * 64) / 4);  // the point of it: fewer cells
}

TEST(AmrHierarchy, PeriodicWrapKeepsBalance) {
  // The sphere crosses the periodic x and z faces: the balance must hold across the wrap.
  SphereCase s;
  s.periodic = {true, false, true};
  s.centre = {0.02, 0.5, 0.97};
  auto h = s.build(3);
  checkCoverAndBalance(*h, s.n, s.periodic);
  // Fine cells on both sides of the x wrap.
  EXPECT_EQ(h->leaf(h->leafAtFinestCell({0, 16 + 8, 31})).level, 0);
  EXPECT_EQ(h->leaf(h->leafAtFinestCell({31, 16 + 8, 31})).level, 0);
}

TEST(AmrHierarchy, CoarsenedMergesTheFinestLevel) {
  SphereCase s;
  auto h = s.build(3);
  auto c1 = h->coarsenedTo(1);
  const auto a = h->leavesPerLevel(), b = c1->leavesPerLevel();
  EXPECT_EQ(c1->finestLevel(), 1);
  EXPECT_EQ(b[0], 0u);
  EXPECT_EQ(b[1], a[1] + a[0] / 8);  // 8 fine leaves become one
  EXPECT_EQ(b[2], a[2]);
  auto c3 = h->coarsenedTo(2)->coarsenedTo(3);  // then a uniform level of 8 h
  EXPECT_EQ(c3->leafCount(), size_t(4 * 4 * 4));
}

TEST(AmrHierarchy, RefusesBoxNotDivisible) {
  try {
    AmrHierarchy::build({30, 32, 32}, {false, false, false}, 0.1, 3,
                        [](int, const Coord3&) { return false; });
    FAIL() << "no error";
  } catch (const InputError& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("30"), std::string::npos);
  }
}

// Block topology: leaf indexing, periodic wrapping, halo tables, isolated pockets.
#include <gtest/gtest.h>

#include "engine/Topology.h"

using namespace hfdib;

TEST(Topology, IndexingAndPeriodicWrap) {
  auto t = BlockTopology::build({12, 10, 4}, {true, false, true}, 0.1,
                                [](int, int, int) { return true; });
  EXPECT_EQ(t->fluidCount(), 12u * 10 * 4);
  // Every fluid cell maps to a unique index whose coordinates round-trip.
  std::vector<int> seen(t->cellCount(), 0);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 4; ++k) {
        const int64_t c = t->cellIndex(i, j, k);
        ASSERT_GE(c, 0);
        EXPECT_TRUE(t->isFluid(c));
        EXPECT_EQ(t->cellCoord(c), (Coord3{i, j, k}));
        ++seen[c];
      }
  for (int s : seen) EXPECT_LE(s, 1);
  EXPECT_EQ(t->cellIndex(-1, 3, 0), t->cellIndex(11, 3, 0));  // periodic x
  EXPECT_EQ(t->cellIndex(2, 3, 5), t->cellIndex(2, 3, 1));    // periodic z, 4 cells
  EXPECT_EQ(t->cellIndex(2, -1, 0), -1);                      // wall in y
  EXPECT_GE(t->cellIndex(2, 10, 0), 0);  // the high y-face holder of the last cell is allocated
  EXPECT_FALSE(t->isFluid(t->cellIndex(2, 10, 0)));
}

TEST(Topology, HaloGatherMatchesDirectLookup) {
  auto t = BlockTopology::build({20, 9, 6}, {false, true, true}, 1.0,
                                [](int i, int j, int) { return (i + j) % 7 != 0; });
  std::vector<double> f(t->cellCount());
  for (size_t c = 0; c < f.size(); ++c) f[c] = double(c) + 0.5;
  for (int r : {1, 2}) {
    const HaloTable& h = t->halo(r);
    std::vector<double> pad(size_t(h.side) * h.side * h.side);
    for (size_t l = 0; l < t->leafCount(); ++l) {
      gatherPadded(h, l, f.data(), pad.data());
      const Coord3& o = t->leafOrigin(l);
      for (int x = 0; x < h.side; ++x)
        for (int y = 0; y < h.side; ++y)
          for (int z = 0; z < h.side; ++z) {
            const Coord3 g{o[0] + x - r, o[1] + y - r, o[2] + z - r};
            // Only real cells and their neighbours are ever read; phantom cells of a leaf cut
            // by a short periodic wrap read as their periodic image.
            const int64_t c = t->cellIndex(g[0], g[1], g[2]);
            const double expect = c >= 0 ? f[c] : 0.0;
            const bool inLeaf = x >= r && x < r + 8 && y >= r && y < r + 8 && z >= r && z < r + 8;
            if (inLeaf && !t->isReal(g)) continue;
            ASSERT_EQ(pad[(x * h.side + y) * h.side + z], expect)
                << "leaf " << l << " at " << g[0] << "," << g[1] << "," << g[2];
          }
    }
  }
}

TEST(Topology, IsolatedPocketsAreDropped) {
  // A wall plane at i = 8 splits a closed box into two regions of 8 and 3 columns.
  auto closed = BlockTopology::build({12, 8, 8}, {false, false, false}, 1.0,
                                     [](int i, int, int) { return i != 8; });
  EXPECT_EQ(closed->dropIsolatedPockets({}), 3u * 8 * 8);  // keeps the largest region
  EXPECT_EQ(closed->fluidCount(), 8u * 8 * 8);
  auto open = BlockTopology::build({12, 8, 8}, {false, false, false}, 1.0,
                                   [](int i, int, int) { return i != 8; });
  // With an outlet on x+, the region touching it stays and the other one is dropped.
  EXPECT_EQ(open->dropIsolatedPockets({false, true, false, false, false, false}), 8u * 8 * 8);
  EXPECT_EQ(open->fluidCount(), 3u * 8 * 8);
}

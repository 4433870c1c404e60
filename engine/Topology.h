#pragma once
// Sparse block topology of a voxel grid (one level).
//
// OpenVDB owns which cells exist: the fluid cells are the active voxels of an openvdb::MaskGrid.
// The solver's working storage is blocked by VDB leaf (8^3 cells): every allocated leaf gets a
// dense index and a field value of cell (i,j,k) lives at [leaf * 512 + offsetInLeaf], with the
// same offset order as an OpenVDB leaf (x slowest, z fastest). Stencils gather a leaf and a halo
// of R cells around it into a dense (8+2R)^3 scratch block through a precomputed table, so the
// inner loops never traverse the tree (see docs/METHOD.md).
//
// Allocated cells = fluid cells plus the cells one step in +x, +y, +z of a fluid cell: a cell owns
// its low faces (MAC layout), so the high boundary faces of the fluid need an owner.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace hfdib {

inline constexpr int kLeafLog2 = 3;
inline constexpr int kLeafDim = 8;
inline constexpr int kLeafCells = 512;

using Coord3 = std::array<int, 3>;

/// Offset of local cell (x,y,z), 0 <= x,y,z < 8, within a leaf block (OpenVDB order).
inline constexpr int leafOffset(int x, int y, int z) { return (x << 6) | (y << 3) | z; }

/// Per leaf, the global indices of the cells of a halo of radius R around the leaf (-1: none).
struct HaloTable {
  int radius = 0;
  int side = 0;                   ///< 8 + 2R: side of the padded block
  std::vector<int32_t> shellPos;  ///< padded-block position of each shell entry (same per leaf)
  std::vector<int32_t> shellSrc;  ///< per leaf, per shell entry: global cell index or -1
  /// Leaves cut by a periodic wrap that is not a multiple of 8 cells: their whole padded block is
  /// gathered through a table (fullSrc[fullOffset[leaf] + position]); -1 for regular leaves.
  std::vector<int64_t> fullOffset;
  std::vector<int32_t> fullSrc;
  size_t shellSize() const { return shellPos.size(); }
};

class BlockTopology {
 public:
  enum CellFlag : uint8_t { kFluid = 1 };

  /// Builds the topology of a box of `cells` voxels of edge `voxelSize` (m) whose fluid cells are
  /// those where isFluid(i,j,k) is true. Periodic axes wrap.
  static std::shared_ptr<BlockTopology> build(const std::array<int, 3>& cells,
                                              const std::array<bool, 3>& periodic,
                                              double voxelSize,
                                              const std::function<bool(int, int, int)>& isFluid);
  /// The next multigrid level: cells of twice the size; a coarse cell is fluid when any of its 8
  /// children is fluid.
  std::shared_ptr<BlockTopology> coarsened() const;

  const std::array<int, 3>& cells() const { return cells_; }
  const std::array<bool, 3>& periodic() const { return periodic_; }
  double voxelSize() const { return voxelSize_; }
  size_t leafCount() const { return leafOrigin_.size(); }
  size_t cellCount() const { return leafOrigin_.size() * kLeafCells; }
  size_t fluidCount() const { return fluidCount_; }
  const Coord3& leafOrigin(size_t leaf) const { return leafOrigin_[leaf]; }
  const std::vector<uint8_t>& flags() const { return flags_; }
  bool isFluid(int64_t index) const { return index >= 0 && (flags_[index] & kFluid); }

  /// Global array index of cell (i,j,k) after periodic wrapping, or -1 when not allocated.
  int64_t cellIndex(int i, int j, int k) const;
  /// Cell coordinates of a global index.
  Coord3 cellCoord(int64_t index) const;
  /// Whether (i,j,k) (unwrapped) lies inside the box along every non-periodic axis.
  bool insideBox(int i, int j, int k) const;
  /// Whether allocated cell g is a real cell: inside [0, N) along periodic axes (a leaf cut by a
  /// periodic wrap that is not a multiple of 8 holds unused "phantom" cells beyond N).
  bool isReal(const Coord3& g) const {
    for (int a = 0; a < 3; ++a)
      if (periodic_[a] && g[a] >= cells_[a]) return false;
    return true;
  }

  /// Per leaf: the leaves across its 6 faces (x-, x+, y-, y+, z-, z+), -1 if none.
  const std::vector<std::array<int32_t, 6>>& faceNeighbours() const { return faceNeighbours_; }
  /// Whether a cell one step out of this leaf is the same-offset cell of the face neighbour
  /// (false only next to a periodic wrap whose length is not a multiple of 8).
  bool isRegularLeaf(size_t leaf) const { return regular_[leaf] != 0; }

  /// The halo gather table of radius R (1 or 2), built on first use.
  const HaloTable& halo(int radius) const;

  /// Marks fluid cells not connected to an open boundary as non-fluid; returns how many.
  /// `open` lists, per box face (x-,x+,y-,y+,z-,z+), whether it is a pressure (Dirichlet) face;
  /// with no open face, all but the largest connected fluid region are removed.
  size_t dropIsolatedPockets(const std::array<bool, 6>& open);

  /// Bytes held by this object (for the memory report).
  size_t memoryBytes() const;

 private:
  void indexLeaves();
  std::array<int, 3> cells_{};
  std::array<bool, 3> periodic_{};
  double voxelSize_ = 1;
  std::vector<Coord3> leafOrigin_;
  std::vector<uint8_t> flags_;
  size_t fluidCount_ = 0;
  std::array<int, 3> leafGridDim_{};
  std::vector<int32_t> leafLookup_;  // dense over the leaf grid of the box (+1 cell)
  std::vector<std::array<int32_t, 6>> faceNeighbours_;
  std::vector<uint8_t> regular_;
  mutable std::unique_ptr<HaloTable> halo1_, halo2_;
};

/// Copies the leaf and its halo into `padded` ((8+2R)^3 values); missing cells read as 0.
template <typename T>
inline void gatherPadded(const HaloTable& h, size_t leaf, const T* field, T* padded) {
  const int s = h.side, r = h.radius;
  if (h.fullOffset[leaf] >= 0) {
    const int32_t* tab = h.fullSrc.data() + h.fullOffset[leaf];
    for (int k = 0; k < s * s * s; ++k) padded[k] = tab[k] >= 0 ? field[tab[k]] : T(0);
    return;
  }
  const T* src = field + leaf * kLeafCells;
  for (int x = 0; x < kLeafDim; ++x)
    for (int y = 0; y < kLeafDim; ++y) {
      T* dst = padded + ((x + r) * s + (y + r)) * s + r;
      const T* row = src + leafOffset(x, y, 0);
      for (int z = 0; z < kLeafDim; ++z) dst[z] = row[z];
    }
  const size_t n = h.shellPos.size();
  const int32_t* tab = h.shellSrc.data() + leaf * n;
  for (size_t k = 0; k < n; ++k) padded[h.shellPos[k]] = tab[k] >= 0 ? field[tab[k]] : T(0);
}

/// Calls fn(cellIndex, centre, x-, x+, y-, y+, z-, z+) for every allocated cell with its six face
/// neighbours' values (0 where there is no cell). Regular leaves read neighbours directly from
/// the blocked array (no tree traversal, no table); leaves next to a short periodic wrap go
/// through the halo table. Serial over the cells of one leaf: call it from a parallel leaf loop.
template <typename T, typename Fn>
inline void forEachCellInLeaf7(const BlockTopology& t, size_t leaf, const T* x, Fn&& fn) {
  const size_t base = leaf * kLeafCells;
  const T* v = x + base;
  if (!t.isRegularLeaf(leaf)) {
    const HaloTable& h = t.halo(1);
    T pad[1000];
    gatherPadded(h, leaf, x, pad);
    for (int i = 0; i < kLeafDim; ++i)
      for (int j = 0; j < kLeafDim; ++j)
        for (int k = 0; k < kLeafDim; ++k) {
          const int p = ((i + 1) * 10 + (j + 1)) * 10 + k + 1;
          fn(base + leafOffset(i, j, k), pad[p], pad[p - 100], pad[p + 100], pad[p - 10],
             pad[p + 10], pad[p - 1], pad[p + 1]);
        }
    return;
  }
  const auto& nb = t.faceNeighbours()[leaf];
  const T* n[6];
  for (int f = 0; f < 6; ++f) n[f] = nb[f] >= 0 ? x + size_t(nb[f]) * kLeafCells : nullptr;
  static const T zeros[kLeafDim] = {};
  // Row pointers (8 values along z) of the four lateral neighbours, and the centre row padded by
  // its z neighbours: a branch-free inner loop the compiler can vectorise.
  for (int i = 0; i < kLeafDim; ++i)
    for (int j = 0; j < kLeafDim; ++j) {
      const int row = leafOffset(i, j, 0);
      const T* xm = i > 0 ? v + row - 64 : (n[0] ? n[0] + row + 448 : zeros);
      const T* xp = i < 7 ? v + row + 64 : (n[1] ? n[1] + row - 448 : zeros);
      const T* ym = j > 0 ? v + row - 8 : (n[2] ? n[2] + row + 56 : zeros);
      const T* yp = j < 7 ? v + row + 8 : (n[3] ? n[3] + row - 56 : zeros);
      T line[kLeafDim + 2];
      line[0] = n[4] ? n[4][row + 7] : T(0);
      for (int k = 0; k < kLeafDim; ++k) line[k + 1] = v[row + k];
      line[kLeafDim + 1] = n[5] ? n[5][row] : T(0);
      for (int k = 0; k < kLeafDim; ++k)
        fn(base + row + k, line[k + 1], xm[k], xp[k], ym[k], yp[k], line[k], line[k + 2]);
    }
}

}  // namespace hfdib

#include "engine/Topology.h"

#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <deque>

namespace hfdib {
namespace {

int wrapIndex(int i, int n) {
  int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

std::shared_ptr<BlockTopology> BlockTopology::build(
    const std::array<int, 3>& cells, const std::array<bool, 3>& periodic, double voxelSize,
    const std::function<bool(int, int, int)>& isFluid) {
  openvdb::initialize();
  auto topo = std::make_shared<BlockTopology>();
  topo->cells_ = cells;
  topo->periodic_ = periodic;
  topo->voxelSize_ = voxelSize;

  // Fluid cells as an OpenVDB mask; allocated cells = fluid dilated by one cell towards +x,+y,+z.
  openvdb::MaskGrid fluid(false), allocated(false);
  auto fluidAcc = fluid.getAccessor();
  auto allocAcc = allocated.getAccessor();
  for (int i = 0; i < cells[0]; ++i)
    for (int j = 0; j < cells[1]; ++j)
      for (int k = 0; k < cells[2]; ++k) {
        if (!isFluid(i, j, k)) continue;
        fluidAcc.setValueOn(openvdb::Coord(i, j, k));
        allocAcc.setValueOn(openvdb::Coord(i, j, k));
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> c{i, j, k};
          c[a] += 1;
          if (periodic[a]) c[a] = wrapIndex(c[a], cells[a]);
          allocAcc.setValueOn(openvdb::Coord(c[0], c[1], c[2]));
        }
      }
  for (auto it = allocated.tree().cbeginLeaf(); it; ++it) {
    const auto o = it->origin();
    topo->leafOrigin_.push_back({o.x(), o.y(), o.z()});
  }
  std::sort(topo->leafOrigin_.begin(), topo->leafOrigin_.end());
  topo->indexLeaves();

  topo->flags_.assign(topo->cellCount(), 0);
  for (auto it = fluid.tree().cbeginLeaf(); it; ++it) {
    for (auto v = it->cbeginValueOn(); v; ++v) {
      const auto c = v.getCoord();
      const int64_t idx = topo->cellIndex(c.x(), c.y(), c.z());
      topo->flags_[idx] |= kFluid;
    }
  }
  topo->fluidCount_ = fluid.tree().activeVoxelCount();
  return topo;
}

void BlockTopology::indexLeaves() {
  for (int a = 0; a < 3; ++a) leafGridDim_[a] = (cells_[a] + 1 + kLeafDim - 1) / kLeafDim;
  leafLookup_.assign(size_t(leafGridDim_[0]) * leafGridDim_[1] * leafGridDim_[2], -1);
  for (size_t l = 0; l < leafOrigin_.size(); ++l) {
    const auto& o = leafOrigin_[l];
    const size_t key =
        (size_t(o[0] / kLeafDim) * leafGridDim_[1] + o[1] / kLeafDim) * leafGridDim_[2] +
        o[2] / kLeafDim;
    leafLookup_[key] = int32_t(l);
  }
  faceNeighbours_.resize(leafOrigin_.size());
  regular_.assign(leafOrigin_.size(), 1);
  for (size_t l = 0; l < leafOrigin_.size(); ++l) {
    const auto& o = leafOrigin_[l];
    for (int f = 0; f < 6; ++f) {
      Coord3 q = o;
      q[f / 2] += (f % 2) ? kLeafDim : -1;
      const int64_t c = cellIndex(q[0], q[1], q[2]);
      faceNeighbours_[l][f] = c >= 0 ? int32_t(c / kLeafCells) : -1;
    }
    for (int a = 0; a < 3; ++a)
      if (periodic_[a] && cells_[a] % kLeafDim != 0 &&
          (o[a] == 0 || o[a] + kLeafDim >= cells_[a]))
        regular_[l] = 0;
  }
}

bool BlockTopology::insideBox(int i, int j, int k) const {
  const int c[3] = {i, j, k};
  for (int a = 0; a < 3; ++a)
    if (!periodic_[a] && (c[a] < 0 || c[a] >= cells_[a])) return false;
  return true;
}

int64_t BlockTopology::cellIndex(int i, int j, int k) const {
  int c[3] = {i, j, k};
  for (int a = 0; a < 3; ++a) {
    if (periodic_[a]) c[a] = wrapIndex(c[a], cells_[a]);
    else if (c[a] < 0 || c[a] > cells_[a]) return -1;
  }
  const size_t key = (size_t(c[0] >> kLeafLog2) * leafGridDim_[1] + (c[1] >> kLeafLog2)) *
                         leafGridDim_[2] + (c[2] >> kLeafLog2);
  const int32_t leaf = leafLookup_[key];
  if (leaf < 0) return -1;
  return int64_t(leaf) * kLeafCells + leafOffset(c[0] & 7, c[1] & 7, c[2] & 7);
}

Coord3 BlockTopology::cellCoord(int64_t index) const {
  const auto& o = leafOrigin_[index / kLeafCells];
  const int off = int(index % kLeafCells);
  return {o[0] + (off >> 6), o[1] + ((off >> 3) & 7), o[2] + (off & 7)};
}

const HaloTable& BlockTopology::halo(int radius) const {
  auto& slot = radius == 1 ? halo1_ : halo2_;
  if (slot) return *slot;
  auto h = std::make_unique<HaloTable>();
  h->radius = radius;
  h->side = kLeafDim + 2 * radius;
  const int s = h->side;
  std::vector<Coord3> rel;
  for (int x = 0; x < s; ++x)
    for (int y = 0; y < s; ++y)
      for (int z = 0; z < s; ++z) {
        const bool interior = x >= radius && x < radius + kLeafDim && y >= radius &&
                              y < radius + kLeafDim && z >= radius && z < radius + kLeafDim;
        if (interior) continue;
        h->shellPos.push_back((x * s + y) * s + z);
        rel.push_back({x - radius, y - radius, z - radius});
      }
  const size_t n = rel.size();
  h->shellSrc.resize(n * leafCount());
  tbb::parallel_for(size_t(0), leafCount(), [&](size_t l) {
    const auto& o = leafOrigin_[l];
    for (size_t k = 0; k < n; ++k) {
      const int i = o[0] + rel[k][0], j = o[1] + rel[k][1], kk = o[2] + rel[k][2];
      h->shellSrc[l * n + k] = int32_t(cellIndex(i, j, kk));
    }
  });
  h->fullOffset.assign(leafCount(), -1);
  for (size_t l = 0; l < leafCount(); ++l) {
    bool irregular = false;
    for (int a = 0; a < 3; ++a)
      if (periodic_[a] && leafOrigin_[l][a] + kLeafDim > cells_[a]) irregular = true;
    if (!irregular) continue;
    h->fullOffset[l] = int64_t(h->fullSrc.size());
    const auto& o = leafOrigin_[l];
    for (int x = 0; x < s; ++x)
      for (int y = 0; y < s; ++y)
        for (int z = 0; z < s; ++z) {
          const Coord3 g{o[0] + x - radius, o[1] + y - radius, o[2] + z - radius};
          // Phantom cells of this leaf read as their periodic images (they are never updated).
          h->fullSrc.push_back(int32_t(cellIndex(g[0], g[1], g[2])));
        }
  }
  slot = std::move(h);
  return *slot;
}

std::shared_ptr<BlockTopology> BlockTopology::coarsened() const {
  std::array<int, 3> coarseCells;
  for (int a = 0; a < 3; ++a) coarseCells[a] = (cells_[a] + 1) / 2;
  return build(coarseCells, periodic_, 2 * voxelSize_, [this](int i, int j, int k) {
    for (int d = 0; d < 8; ++d) {
      const int fi = 2 * i + (d >> 2), fj = 2 * j + ((d >> 1) & 1), fk = 2 * k + (d & 1);
      if (!insideBox(fi, fj, fk)) continue;
      if (fi >= cells_[0] || fj >= cells_[1] || fk >= cells_[2]) continue;
      if (isFluid(cellIndex(fi, fj, fk))) return true;
    }
    return false;
  });
}

size_t BlockTopology::dropIsolatedPockets(const std::array<bool, 6>& open) {
  std::vector<int32_t> label(cellCount(), -1);
  std::vector<size_t> size;
  std::vector<bool> touchesOpen;
  for (int64_t seed = 0; seed < int64_t(cellCount()); ++seed) {
    if (!isFluid(seed) || label[seed] >= 0) continue;
    const int32_t id = int32_t(size.size());
    size.push_back(0);
    touchesOpen.push_back(false);
    std::deque<int64_t> queue{seed};
    label[seed] = id;
    while (!queue.empty()) {
      const int64_t c = queue.front();
      queue.pop_front();
      ++size[id];
      const Coord3 p = cellCoord(c);
      for (int f = 0; f < 6; ++f) {
        Coord3 q = p;
        q[f / 2] += (f % 2) ? 1 : -1;
        if (!insideBox(q[0], q[1], q[2])) {
          if (open[f]) touchesOpen[id] = true;
          continue;
        }
        const int64_t n = cellIndex(q[0], q[1], q[2]);
        if (isFluid(n) && label[n] < 0) {
          label[n] = id;
          queue.push_back(n);
        }
      }
    }
  }
  const bool anyOpen = std::find(open.begin(), open.end(), true) != open.end();
  int32_t largest = 0;
  for (size_t i = 1; i < size.size(); ++i)
    if (size[i] > size[largest]) largest = int32_t(i);
  size_t dropped = 0;
  for (size_t c = 0; c < cellCount(); ++c) {
    if (label[c] < 0) continue;
    const bool keep = anyOpen ? bool(touchesOpen[label[c]]) : label[c] == largest;
    if (!keep) {
      flags_[c] &= uint8_t(~kFluid);
      ++dropped;
    }
  }
  fluidCount_ -= dropped;
  return dropped;
}

size_t BlockTopology::memoryBytes() const {
  size_t b = flags_.size() + leafLookup_.size() * 4 + leafOrigin_.size() * sizeof(Coord3);
  for (const auto* h : {halo1_.get(), halo2_.get()})
    if (h) b += h->shellSrc.size() * 4 + h->shellPos.size() * 4;
  return b;
}

}  // namespace hfdib

#include "solvers/amr/AdaptiveCheckpoint.h"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <set>
#include <vector>

#include "engine/BinaryIo.h"
#include "engine/Errors.h"
#include "engine/Output.h"

namespace hfdib {

namespace {

constexpr char kMagic[8] = {'H', 'F', 'D', 'I', 'B', 'A', 'M', '2'};

using binary::readPod;
using binary::writePod;

/// The size, then the values.
void putArray(std::ostream& out, const std::vector<double>& v) {
  writePod(out, uint64_t(v.size()));
  binary::writeArray(out, v);
}
void getArray(std::istream& in, std::vector<double>& v, const std::string& source) {
  uint64_t n = 0;
  readPod(in, n);
  if (!in || n != v.size())
    throw InputError(fmt::format("checkpoint '{}': an array of {} values where the grid has {}",
                                 source, n, v.size()));
  binary::readArray(in, v);
}

}  // namespace

void CompositeFluid::saveState(std::ostream& out) const {
  writePod(out, time_);
  writePod(out, dtPrev_);
  writePod(out, int64_t(steps_));
  writePod(out, uint8_t(haveHistory_));
  for (int a = 0; a < 3; ++a) putArray(out, u_[a]);
  for (int a = 0; a < 3; ++a) putArray(out, nPrev_[a]);
  putArray(out, uf_);
  putArray(out, p_);
  std::vector<double> dq;
  for (const auto& q : dq_) dq.insert(dq.end(), q.begin(), q.end());
  putArray(out, dq);
  std::vector<double> guess = phiPrev_;
  guess.resize(u_[0].size(), 0.0);  // none yet: zeros, as the solve would start
  putArray(out, guess);
  writePod(out, uint8_t(phiPrev_.empty() ? 0 : 1));
  writePod(out, uint64_t(carriedLeaves_.size()));
  for (const int64_t c : carriedLeaves_) {
    writePod(out, c);
    for (int a = 0; a < 3; ++a) writePod(out, carry_[a][c]);
  }
}

void CompositeFluid::loadState(std::istream& in, const std::string& source) {
  int64_t steps = 0;
  uint8_t history = 0;
  readPod(in, time_);
  readPod(in, dtPrev_);
  readPod(in, steps);
  readPod(in, history);
  steps_ = int(steps);
  haveHistory_ = history != 0;
  for (int a = 0; a < 3; ++a) getArray(in, u_[a], source);
  for (int a = 0; a < 3; ++a) getArray(in, nPrev_[a], source);
  getArray(in, uf_, source);
  getArray(in, p_, source);
  std::vector<double> dq(4 * dq_.size());
  getArray(in, dq, source);
  for (size_t i = 0; i < dq_.size(); ++i)
    for (int k = 0; k < 4; ++k) dq_[i][k] = dq[4 * i + k];
  phiPrev_.assign(u_[0].size(), 0.0);
  getArray(in, phiPrev_, source);
  uint8_t haveGuess = 0;
  readPod(in, haveGuess);
  if (!haveGuess) phiPrev_.clear();
  uint64_t carried = 0;
  readPod(in, carried);
  for (int a = 0; a < 3; ++a) std::fill(carry_[a].begin(), carry_[a].end(), 0.0);
  carriedLeaves_.clear();
  for (uint64_t n = 0; n < carried && in; ++n) {
    int64_t c = 0;
    readPod(in, c);
    if (c < 0 || size_t(c) >= u_[0].size())
      throw InputError(fmt::format("checkpoint '{}': a carried leaf {} outside the grid", source, c));
    for (int a = 0; a < 3; ++a) readPod(in, carry_[a][c]);
    carriedLeaves_.push_back(c);
  }
  if (!in) throw InputError(fmt::format("checkpoint '{}' is truncated", source));
}

void writeAdaptiveCheckpoint(const std::string& path, const CompositeFluid& fluid, int snapshot,
                             double nextSnapshot) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(fmt::format("cannot write checkpoint '{}'", tmp));
    const AmrHierarchy& h = fluid.grid().hierarchy();
    out.write(kMagic, sizeof(kMagic));
    for (int a = 0; a < 3; ++a) writePod(out, int32_t(h.cells(0)[a]));
    for (int a = 0; a < 3; ++a) writePod(out, uint8_t(h.periodic()[a]));
    writePod(out, h.voxelSize(0));
    writePod(out, int32_t(h.levelCount()));
    writePod(out, uint64_t(h.leafCount()));
    for (size_t n = 0; n < h.leafCount(); ++n) {
      const AmrLeaf& l = h.leaf(n);
      writePod(out, int32_t(l.level));
      for (int a = 0; a < 3; ++a) writePod(out, int32_t(l.cell[a]));
    }
    fluid.saveState(out);
    writePod(out, int32_t(snapshot));
    writePod(out, nextSnapshot);
    if (!out) throw IoError(fmt::format("error while writing checkpoint '{}'", tmp));
  }
  commitFile(tmp, path);
}

std::unique_ptr<CompositeFluid> readAdaptiveCheckpoint(
    const std::string& path, const std::array<int, 3>& finestCells,
    const std::array<bool, 3>& periodic, double finestVoxel, int levels,
    const std::array<BoundaryType, 6>& boundary, const CompositeFluidSettings& settings,
    int& snapshot, double& nextSnapshot) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open checkpoint '{}'", path));
  char magic[8];
  in.read(magic, sizeof(magic));
  if (!in || std::string(magic, 8) != std::string(kMagic, 8))
    throw InputError(fmt::format("'{}' is not a checkpoint of an adaptive-grid run "
                                 "(refinement.levels > 1)",
                                 path));
  int32_t cells[3], lv = 0;
  uint8_t per[3];
  double voxel = 0;
  uint64_t leaves = 0;
  for (auto& c : cells) readPod(in, c);
  for (auto& p : per) readPod(in, p);
  readPod(in, voxel);
  readPod(in, lv);
  readPod(in, leaves);
  if (!in) throw InputError(fmt::format("checkpoint '{}' is truncated", path));
  bool same = lv == levels && std::abs(voxel - finestVoxel) <= 1e-12 * finestVoxel;
  for (int a = 0; a < 3; ++a) same = same && cells[a] == finestCells[a] && (per[a] != 0) == periodic[a];
  if (!same)
    throw InputError(fmt::format(
        "checkpoint '{}' was written for {} x {} x {} finest cells of {} m on {} levels; this "
        "case has {} x {} x {} of {} m on {}",
        path, cells[0], cells[1], cells[2], voxel, lv, finestCells[0], finestCells[1],
        finestCells[2], finestVoxel, levels));
  if (leaves == 0 || leaves > uint64_t(cells[0]) * uint64_t(cells[1]) * uint64_t(cells[2]))
    throw InputError(fmt::format("checkpoint '{}' is corrupt: {} leaves in a box of {} x {} x {} "
                                 "finest cells",
                                 path, leaves, cells[0], cells[1], cells[2]));
  // The hierarchy again: a cell is refined where a finer leaf lies in it.
  std::vector<AmrLeaf> saved(leaves);
  std::vector<std::set<Coord3>> refined(static_cast<size_t>(levels));
  for (AmrLeaf& l : saved) {
    int32_t level = 0, c[3];
    readPod(in, level);
    for (auto& v : c) readPod(in, v);
    if (!in || level < 0 || level >= levels)
      throw InputError(fmt::format("checkpoint '{}' is truncated or corrupt (its leaves)", path));
    l.level = level;
    l.cell = {c[0], c[1], c[2]};
    for (int up = level + 1; up < levels; ++up)
      refined[up].insert({c[0] >> (up - level), c[1] >> (up - level), c[2] >> (up - level)});
  }
  auto hier = AmrHierarchy::build(finestCells, periodic, finestVoxel, levels,
                                  [&refined](int l, const Coord3& c) { return refined[l].count(c) > 0; });
  bool match = hier->leafCount() == saved.size();
  for (size_t n = 0; match && n < saved.size(); ++n)
    match = hier->leaf(n).level == saved[n].level && hier->leaf(n).cell == saved[n].cell;
  if (!match)
    throw InputError(fmt::format("checkpoint '{}': its {} leaves do not form the grid they were "
                                 "written from (corrupt file)",
                                 path, saved.size()));
  auto fluid = std::make_unique<CompositeFluid>(std::make_shared<CompositeGrid>(hier, boundary),
                                                settings);
  fluid->loadState(in, path);
  int32_t snap = 0;
  readPod(in, snap);
  readPod(in, nextSnapshot);
  if (!in) throw InputError(fmt::format("checkpoint '{}' is truncated", path));
  snapshot = snap;
  return fluid;
}

}  // namespace hfdib

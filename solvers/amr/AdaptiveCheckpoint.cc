#include "solvers/amr/AdaptiveCheckpoint.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "engine/Errors.h"

namespace hfdib {

void CompositeFluid::save(CheckpointWriter& out, const std::string& g) const {
  out.put(g + "/time", time_);
  out.put(g + "/previous_dt", dtPrev_);
  out.putInt(g + "/steps", steps_);
  out.putInt(g + "/have_history", haveHistory_ ? 1 : 0);
  for (int a = 0; a < 3; ++a) {
    out.put(g + "/velocity" + std::to_string(a), u_[a]);
    out.put(g + "/advection_previous" + std::to_string(a), nPrev_[a]);
  }
  out.put(g + "/face_velocity", uf_);
  out.put(g + "/pressure", p_);
  std::vector<double> dq;
  for (const auto& q : dq_) dq.insert(dq.end(), q.begin(), q.end());
  out.put(g + "/coarse_fine_deviations", dq);
  out.put(g + "/pressure_increment", phiPrev_);  // empty: no solve yet
  out.put(g + "/carried_leaves", carriedLeaves_);
  std::vector<double> carry;
  for (const int64_t c : carriedLeaves_)
    for (int a = 0; a < 3; ++a) carry.push_back(carry_[a][c]);
  out.put(g + "/carried_source", carry);
}

void CompositeFluid::restore(const CheckpointReader& in, const std::string& g) {
  time_ = in.real(g + "/time");
  dtPrev_ = in.real(g + "/previous_dt");
  steps_ = int(in.integer(g + "/steps"));
  haveHistory_ = in.integer(g + "/have_history") != 0;
  for (int a = 0; a < 3; ++a) {
    u_[a] = in.reals(g + "/velocity" + std::to_string(a), u_[a].size());
    nPrev_[a] = in.reals(g + "/advection_previous" + std::to_string(a), nPrev_[a].size());
  }
  uf_ = in.reals(g + "/face_velocity", uf_.size());
  p_ = in.reals(g + "/pressure", p_.size());
  const std::vector<double> dq = in.reals(g + "/coarse_fine_deviations", 4 * dq_.size());
  for (size_t i = 0; i < dq_.size(); ++i)
    for (int k = 0; k < 4; ++k) dq_[i][k] = dq[4 * i + k];
  phiPrev_ = in.reals(g + "/pressure_increment");
  if (!phiPrev_.empty() && phiPrev_.size() != u_[0].size())
    throw InputError(fmt::format("checkpoint '{}': '{}/pressure_increment' does not fit the grid",
                                 in.path(), g));
  const std::vector<int64_t> carried = in.ints(g + "/carried_leaves");
  const std::vector<double> carry = in.reals(g + "/carried_source", 3 * carried.size());
  for (int a = 0; a < 3; ++a) std::fill(carry_[a].begin(), carry_[a].end(), 0.0);
  carriedLeaves_.clear();
  for (size_t n = 0; n < carried.size(); ++n) {
    const int64_t c = carried[n];
    if (c < 0 || size_t(c) >= u_[0].size())
      throw InputError(fmt::format("checkpoint '{}': a carried leaf {} outside the grid",
                                   in.path(), c));
    for (int a = 0; a < 3; ++a) carry_[a][c] = carry[3 * n + a];
    carriedLeaves_.push_back(c);
  }
}

void saveAdaptiveFluid(CheckpointWriter& out, const std::string& g, const CompositeFluid& fluid) {
  const AmrHierarchy& h = fluid.grid().hierarchy();
  out.put(g + "/finest_cells", std::vector<int64_t>{h.cells(0)[0], h.cells(0)[1], h.cells(0)[2]});
  out.put(g + "/periodic", std::vector<int64_t>{h.periodic()[0], h.periodic()[1], h.periodic()[2]});
  out.put(g + "/finest_voxel", h.voxelSize(0));
  out.putInt(g + "/levels", h.levelCount());
  std::vector<int64_t> leaves;  // level, i, j, k per leaf
  for (size_t n = 0; n < h.leafCount(); ++n) {
    const AmrLeaf& l = h.leaf(n);
    leaves.insert(leaves.end(), {l.level, l.cell[0], l.cell[1], l.cell[2]});
  }
  out.put(g + "/leaves", leaves);
  fluid.save(out, g);
}

std::unique_ptr<CompositeFluid> restoreAdaptiveFluid(
    const CheckpointReader& in, const std::string& g, const std::array<int, 3>& finestCells,
    const std::array<bool, 3>& periodic, double finestVoxel, int levels,
    const std::array<BoundaryType, 6>& boundary, const CompositeFluidSettings& settings) {
  const std::string& path = in.path();
  const std::vector<int64_t> cells = in.ints(g + "/finest_cells"), per = in.ints(g + "/periodic");
  const double voxel = in.real(g + "/finest_voxel");
  const int64_t lv = in.integer(g + "/levels");
  bool same = cells.size() == 3 && per.size() == 3 && lv == levels &&
              std::abs(voxel - finestVoxel) <= 1e-12 * finestVoxel;
  for (int a = 0; same && a < 3; ++a)
    same = cells[a] == finestCells[a] && (per[a] != 0) == periodic[a];
  if (!same)
    throw InputError(fmt::format(
        "checkpoint '{}' was written for {} finest cells of {} m on {} levels; this case has {} "
        "x {} x {} of {} m on {}",
        path, fmt::join(cells, " x "), voxel, lv, finestCells[0], finestCells[1],
        finestCells[2], finestVoxel, levels));
  const std::vector<int64_t> flat = in.ints(g + "/leaves");
  const size_t leaves = flat.size() / 4;
  if (leaves == 0 || flat.size() % 4 ||
      leaves > size_t(cells[0]) * size_t(cells[1]) * size_t(cells[2]))
    throw InputError(fmt::format("checkpoint '{}' is corrupt: {} leaves in a box of {} x {} x {} "
                                 "finest cells",
                                 path, leaves, cells[0], cells[1], cells[2]));
  // The hierarchy again: a cell is refined where a finer leaf lies in it.
  std::vector<AmrLeaf> saved(leaves);
  std::vector<std::set<Coord3>> refined(static_cast<size_t>(levels));
  for (size_t n = 0; n < leaves; ++n) {
    const int level = int(flat[4 * n]);
    const Coord3 c{int(flat[4 * n + 1]), int(flat[4 * n + 2]), int(flat[4 * n + 3])};
    if (level < 0 || level >= levels)
      throw InputError(fmt::format("checkpoint '{}' is corrupt (a leaf on level {})", path, level));
    saved[n].level = level;
    saved[n].cell = c;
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
  fluid->restore(in, g);
  return fluid;
}

}  // namespace hfdib

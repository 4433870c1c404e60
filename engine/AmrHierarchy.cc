#include "engine/AmrHierarchy.h"

#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/Errors.h"

namespace hfdib {

struct AmrHierarchy::LevelGrids {
  std::vector<openvdb::Int32Grid::Ptr> index;  // per level: leaf index, kRefined, or background
};

namespace {

openvdb::Coord vdb(const Coord3& c) { return openvdb::Coord(c[0], c[1], c[2]); }

Coord3 parentOf(const Coord3& c) { return {c[0] >> 1, c[1] >> 1, c[2] >> 1}; }

/// The cells of a sorted, duplicate-free list.
void sortUnique(std::vector<Coord3>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

AmrHierarchy::~AmrHierarchy() = default;

bool AmrHierarchy::wrapIntoBox(int level, Coord3& c) const {
  const auto& n = levelCells_[level];
  for (int a = 0; a < 3; ++a) {
    if (c[a] >= 0 && c[a] < n[a]) continue;
    if (!periodic_[a]) return false;
    c[a] = ((c[a] % n[a]) + n[a]) % n[a];
  }
  return true;
}

std::shared_ptr<const AmrHierarchy> AmrHierarchy::build(const std::array<int, 3>& finestCells,
                                                        const std::array<bool, 3>& periodic,
                                                        double finestVoxel, int levels,
                                                        const Criterion& refine) {
  if (levels < 1 || levels > 10)
    throw InputError(fmt::format("refinement: levels = {} is outside [1, 10]", levels));
  const int unit = 1 << (levels - 1);
  for (int a = 0; a < 3; ++a)
    if (finestCells[a] % unit != 0 || finestCells[a] < unit)
      throw InputError(fmt::format(
          "refinement: the box has {} finest cells along axis {}, not a multiple of "
          "2^(levels - 1) = {} (levels = {})",
          finestCells[a], "xyz"[a], unit, levels));
  openvdb::initialize();
  std::shared_ptr<AmrHierarchy> h(new AmrHierarchy());
  h->periodic_ = periodic;
  h->finestVoxel_ = finestVoxel;
  for (int l = 0; l < levels; ++l)
    h->levelCells_.push_back({finestCells[0] >> l, finestCells[1] >> l, finestCells[2] >> l});

  // 1. Top down: the existing cells of each level, and which of them the criterion refines.
  std::vector<std::vector<Coord3>> refined(levels);
  std::vector<Coord3> existing;
  const auto& top = h->levelCells_[levels - 1];
  for (int i = 0; i < top[0]; ++i)
    for (int j = 0; j < top[1]; ++j)
      for (int k = 0; k < top[2]; ++k) existing.push_back({i, j, k});
  for (int l = levels - 1; l >= 1; --l) {
    std::vector<uint8_t> flag(existing.size(), 0);
    tbb::parallel_for(size_t(0), existing.size(),
                      [&](size_t n) { flag[n] = refine(l, existing[n]) ? 1 : 0; });
    std::vector<Coord3> children;
    for (size_t n = 0; n < existing.size(); ++n) {
      if (!flag[n]) continue;
      refined[l].push_back(existing[n]);
      for (int d = 0; d < 8; ++d) children.push_back(child(existing[n], d));
    }
    existing.swap(children);
  }

  // 2. Bottom up: the 27-neighbourhood of a refined cell of level l exists at level l, so the
  //    parents of those cells are refined at level l + 1 (itself included: nesting).
  for (int l = 1; l + 1 < levels; ++l) {
    std::vector<Coord3> need;
    for (const Coord3& c : refined[l])
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj)
          for (int dk = -1; dk <= 1; ++dk) {
            Coord3 n{c[0] + di, c[1] + dj, c[2] + dk};
            if (!h->wrapIntoBox(l, n)) continue;
            need.push_back(parentOf(n));
          }
    auto& up = refined[l + 1];
    up.insert(up.end(), need.begin(), need.end());
    sortUnique(up);
  }
  for (auto& r : refined) sortUnique(r);
  h->indexLeaves(refined);
  return h;
}

void AmrHierarchy::indexLeaves(const std::vector<std::vector<Coord3>>& refinedPerLevel) {
  refined_ = refinedPerLevel;
  const int levels = levelCount();
  grids_ = std::make_unique<LevelGrids>();
  grids_->index.resize(levels);
  leaves_.clear();
  std::vector<std::vector<Coord3>> existing(levels);
  const auto& top = levelCells_[levels - 1];
  for (int i = 0; i < top[0]; ++i)
    for (int j = 0; j < top[1]; ++j)
      for (int k = 0; k < top[2]; ++k) existing[levels - 1].push_back({i, j, k});
  for (int l = levels - 1; l >= 1; --l)
    for (const Coord3& c : refined_[l])
      for (int d = 0; d < 8; ++d) existing[l - 1].push_back(child(c, d));
  finest_ = levels - 1;
  for (int l = 0; l < levels; ++l) {
    sortUnique(existing[l]);
    auto grid = openvdb::Int32Grid::create(int32_t(kAbsent));
    auto acc = grid->getAccessor();
    for (const Coord3& c : refined_[l]) acc.setValue(vdb(c), int32_t(kRefined));
    for (const Coord3& c : existing[l]) {
      if (acc.getValue(vdb(c)) == kRefined) continue;
      acc.setValue(vdb(c), int32_t(leaves_.size()));
      leaves_.push_back({l, c});
      finest_ = std::min(finest_, l);
    }
    grids_->index[l] = grid;
  }
}

std::shared_ptr<const AmrHierarchy> AmrHierarchy::coarsenedTo(int k) const {
  if (k < 1 || k > levelCount())
    throw InputError(fmt::format("AmrHierarchy::coarsenedTo({}): k is outside [1, {}]", k,
                                 levelCount()));
  std::shared_ptr<AmrHierarchy> h(new AmrHierarchy());
  h->periodic_ = periodic_;
  h->finestVoxel_ = finestVoxel_;
  h->levelCells_ = levelCells_;
  std::vector<std::vector<Coord3>> refined = refined_;
  if (k == levelCount()) {
    const auto& top = levelCells_.back();
    for (int a = 0; a < 3; ++a)
      if (top[a] % 2 != 0)
        throw InputError("AmrHierarchy::coarsenedTo: the coarsest level has an odd cell count");
    h->levelCells_.push_back({top[0] / 2, top[1] / 2, top[2] / 2});
    refined.emplace_back();
  }
  for (int l = 0; l <= k; ++l) refined[l].clear();
  h->indexLeaves(refined);
  return h;
}

std::vector<size_t> AmrHierarchy::leavesPerLevel() const {
  std::vector<size_t> n(levelCount(), 0);
  for (const auto& lf : leaves_) ++n[lf.level];
  return n;
}

int64_t AmrHierarchy::lookup(int level, Coord3 c) const {
  if (level < 0 || level >= levelCount() || !wrapIntoBox(level, c)) return kAbsent;
  return grids_->index[level]->tree().getValue(vdb(c));
}

int64_t AmrHierarchy::leafAtFinestCell(const Coord3& fine) const {
  Coord3 f = fine;
  if (!wrapIntoBox(0, f)) return kAbsent;
  for (int l = finest_; l < levelCount(); ++l) {
    const int64_t v = lookup(l, {f[0] >> l, f[1] >> l, f[2] >> l});
    if (v >= 0) return v;
  }
  return kAbsent;
}

std::array<double, 3> AmrHierarchy::centre(size_t n) const {
  const auto& lf = leaves_[n];
  const double s = voxelSize(lf.level);
  return {(lf.cell[0] + 0.5) * s, (lf.cell[1] + 0.5) * s, (lf.cell[2] + 0.5) * s};
}

std::array<double, 3> AmrHierarchy::nearestImage(const std::array<double, 3>& x,
                                                 const std::array<double, 3>& ref) const {
  const auto& n = levelCells_[0];
  const std::array<double, 3> length{n[0] * finestVoxel_, n[1] * finestVoxel_, n[2] * finestVoxel_};
  return nearestPeriodicImage(x, ref, length, periodic_);
}

AmrHierarchy::Criterion surfaceBandCriterion(
    std::function<double(const std::array<double, 3>&)> d, double finestVoxel, double band) {
  return [d = std::move(d), finestVoxel, band](int level, const Coord3& c) {
    const double s = finestVoxel * double(1 << level);
    const std::array<double, 3> x{(c[0] + 0.5) * s, (c[1] + 0.5) * s, (c[2] + 0.5) * s};
    return d(x) < band + 0.5 * std::sqrt(3.0) * s;
  };
}

}  // namespace hfdib

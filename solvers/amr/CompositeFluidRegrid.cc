// CompositeFluid: regridding (the state of one hierarchy moved onto another of the same box,
// conservatively, then projected).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "engine/Errors.h"
#include "solvers/amr/CompositeFluid.h"
#include "engine/ParallelOps.h"

namespace hfdib {

namespace {

/// Volume average of the old field over the region of cell c of level l.
double averageOver(const AmrHierarchy& old, const std::vector<double>& v, int l, const Coord3& c) {
  return combineOverCell(old, v, l, c, [](const std::array<double, 8>& x) {
    double s = 0;
    for (double y : x) s += y;
    return s / 8;
  });
}

}  // namespace

void CompositeFluid::regridFrom(const CompositeFluid& old) {
  const AmrHierarchy& from = old.grid().hierarchy();
  const AmrHierarchy& to = grid_->hierarchy();
  if (from.cells(0) != to.cells(0) || from.levelCount() != to.levelCount() ||
      from.periodic() != to.periodic())
    throw InputError("composite fluid: regridding needs the same box, level count and periodic "
                     "axes");
  const size_t n = to.leafCount();
  forEachIndex(n, [&](size_t c) {
    const AmrLeaf& lf = to.leaf(c);
    for (int a = 0; a < 3; ++a) {
      u_[a][c] = averageOver(from, old.u_[a], lf.level, lf.cell);
      nPrev_[a][c] = averageOver(from, old.nPrev_[a], lf.level, lf.cell);
    }
    p_[c] = averageOver(from, old.p_, lf.level, lf.cell);
  });
  // The carried forcing moves with the leaves that exist in both grids (the fine band around a
  // body is level 0 in both); elsewhere it restarts.
  for (const int64_t c : carriedLeaves_)
    for (int a = 0; a < 3; ++a) carry_[a][c] = 0;
  carriedLeaves_.clear();
  for (const int64_t c : old.carriedLeaves_) {
    const AmrLeaf& lf = from.leaf(size_t(c));
    const int64_t k = to.lookup(lf.level, lf.cell);
    if (k < 0) continue;
    for (int a = 0; a < 3; ++a) carry_[a][k] = old.carry_[a][c];
    carriedLeaves_.push_back(k);
  }
  // The Adams-Bashforth history moves the same way (a restart with forward Euler at every regrid
  // changed a settling sphere's speed by 0.4 % on a grid regridded onto itself).
  time_ = old.time_;
  steps_ = old.steps_;
  dtPrev_ = old.dtPrev_;
  haveHistory_ = old.haveHistory_;
  transferFaces(old);
  std::vector<double> phi;
  project(uf_, dq_, 1.0, phi);
  // The next step's initial guess: the old grid's last increment, moved like the pressure (the
  // regrid's own correction is not a pressure increment).
  phiPrev_.assign(n, 0.0);
  if (old.phiPrev_.size() == from.leafCount())
    forEachIndex(n, [&](size_t c) {
      const AmrLeaf& lf = to.leaf(c);
      phiPrev_[c] = averageOver(from, old.phiPrev_, lf.level, lf.cell);
    });
}

namespace {

/// A key for a composite face: its axis, its size (level), how many leaves each side has, and
/// the cell of its first side at the face's level (the lo side's, or the hi side's for a box
/// face with no lo side). Two grids share a face exactly when the keys match.
uint64_t faceKey(const AmrHierarchy& h, const CompositeFace& f) {
  const bool useHi = f.nLo == 0;
  const auto& side = useHi ? f.hi : f.lo;
  const int count = useHi ? f.nHi : f.nLo;
  const AmrLeaf& leaf = h.leaf(size_t(side[0]));
  const int shift = count == 4 ? 1 : 0;  // the fine leaves of a coarse face: their parent
  auto code = [](int c) { return uint64_t(c == 4 ? 2 : c); };
  uint64_t key = uint64_t(f.axis) * 16 + uint64_t(f.level);
  key = (key << 4) | (code(f.nLo) << 2) | code(f.nHi);
  for (int a = 0; a < 3; ++a) key = (key << 17) | uint64_t(leaf.cell[a] >> shift);
  return key;
}

}  // namespace

void CompositeFluid::transferFaces(const CompositeFluid& old) {
  // Faces that exist in both grids (same size, place and sides) keep their projected velocity, so
  // that a regrid leaves the flow where the grid did not change (the fine band around a body)
  // as it was; the others are interpolated from the transferred centred velocities and the
  // projection then only corrects what they change. Interpolating every face and projecting
  // the whole field made each regrid a slip at a body's surface (the centred field of the
  // approximate projection is not discretely divergence-free there).
  const AmrHierarchy& from = old.grid().hierarchy();
  const AmrHierarchy& to = grid_->hierarchy();
  std::unordered_map<uint64_t, size_t> oldFaces;
  const auto& of = old.grid().faces();
  for (size_t i = 0; i < of.size(); ++i) oldFaces.emplace(faceKey(from, of[i]), i);
  const auto& nf = grid_->faces();
  uf_.resize(nf.size());
  forEachIndex(nf.size(), [&](size_t i) {
    const auto it = oldFaces.find(faceKey(to, nf[i]));
    uf_[i] = it != oldFaces.end() ? old.uf_[it->second] : faceValue(to, nf[i], u_);
    if (cfSlot_[i] < 0) return;
    // The key of a coarse-fine face names its coarse cell and its parent of the fine ones, so
    // a matched face has the same 4 fine leaves, in the same order.
    const int64_t o = it != oldFaces.end() ? old.cfSlot_[it->second] : -1;
    dq_[cfSlot_[i]] = o >= 0 ? old.dq_[o]
                      : s_.quarterVelocities ? quarterDeviation(i, u_[nf[i].axis])
                                             : std::array<double, 4>{0, 0, 0, 0};
  });
}

}  // namespace hfdib

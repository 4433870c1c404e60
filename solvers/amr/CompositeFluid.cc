#include "solvers/amr/CompositeFluid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/Errors.h"
#include "engine/ParallelOps.h"

namespace hfdib {

namespace {

double halfSize(const AmrHierarchy& h, int64_t leaf) {
  return 0.5 * h.voxelSize(h.leaf(leaf).level);
}

/// Linear interpolation along the axis to an interior face from the means of its two sides
/// (centres at half a leaf from the face on either side).
double interpolate(const AmrHierarchy& h, const CompositeFace& f, const std::vector<double>& v) {
  const double dl = halfSize(h, f.lo[0]), dh = halfSize(h, f.hi[0]);
  return (dh * CompositeGrid::sideMean(f, false, v) + dl * CompositeGrid::sideMean(f, true, v)) /
         (dl + dh);
}

/// The linear interpolation along the axis to a quarter of a coarse-fine face, between the
/// coarse value moved to the fine leaf's line (its centre dc from the face) and the fine leaf's
/// (dc / 2 from it).
double quarterInterpolation(double dc, double coarse, double fine) {
  const double df = 0.5 * dc;
  return (df * coarse + dc * fine) / (dc + df);
}

}  // namespace

CompositeFluid::~CompositeFluid() = default;

CompositeFluid::CompositeFluid(std::shared_ptr<const CompositeGrid> grid,
                               CompositeFluidSettings settings)
    : grid_(std::move(grid)), s_(settings), pressureSolver_(*grid_) {
  if (s_.advection != "central" && s_.advection != "upwind" && s_.advection != "van_leer")
    throw InputError(fmt::format(
        "composite fluid: advection = \"{}\" (allowed: central, upwind, van_leer)", s_.advection));
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const BoundaryType t = s_.faces[2 * a + side].type;
      if ((t == BoundaryType::Periodic) != grid_->hierarchy().periodic()[a])
        throw InputError(fmt::format("composite fluid: boundary {} differs from the grid's",
                                     kFaceNames[2 * a + side]));
    }
  for (const CompositeFace& f : grid_->faces())
    if (f.box >= 0 && (s_.faces[f.box].type == BoundaryType::Outlet) != f.outlet)
      throw InputError(fmt::format("composite fluid: boundary {} differs from the grid's",
                                   kFaceNames[f.box]));
  // A closed box (no outlet) whose inlets bring a net inflow has no divergence-free solution.
  if (!grid_->hasOutlet()) {
    double inflow = 0;
    for (const CompositeFace& f : grid_->faces())
      if (f.wall) inflow += (f.nLo ? -1.0 : 1.0) * f.area * faceBoundaryVelocity(f, f.axis);
    double area = 0;
    for (const CompositeFace& f : grid_->faces())
      if (f.box >= 0) area += f.area;
    if (std::abs(inflow) > 1e-12 * area * (1 + std::abs(inflow)))
      throw InputError(fmt::format(
          "composite fluid: the inlets bring a net volume flux of {:.6g} m^3/s into a box "
          "without an outlet",
          inflow));
  }
  const size_t n = grid_->cellCount();
  for (int a = 0; a < 3; ++a) {
    u_[a].assign(n, 0.0);
    nPrev_[a].assign(n, 0.0);
    wallRhs_[a].assign(n, 0.0);
    carry_[a].assign(n, 0.0);
  }
  p_.assign(n, 0.0);
  uf_.assign(grid_->faces().size(), 0.0);
  cfSlot_.assign(grid_->faces().size(), -1);
  for (size_t i = 0; i < grid_->faces().size(); ++i)
    if (CompositeGrid::coarseFine(grid_->faces()[i])) {
      cfSlot_[i] = int64_t(cfFaces_.size());
      cfFaces_.push_back(i);
    }
  dq_.assign(cfFaces_.size(), {0, 0, 0, 0});
  // A_v: the pressure operator with walls and inlets as Dirichlet faces (the wall half a cell
  // from the leaf centre) and outlets as Neumann faces for the velocity.
  std::vector<Eigen::Triplet<double>> t;
  for (const CompositeFace& f : grid_->faces()) {
    if (f.box < 0) continue;
    const double k = f.area / f.distance;
    const int64_t c = CompositeGrid::boundaryLeaf(f);
    t.emplace_back(c, c, f.outlet ? -k : k);
    if (f.wall)
      for (int a = 0; a < 3; ++a) wallRhs_[a][c] += k * faceBoundaryVelocity(f, a);
  }
  CompositeGrid::Matrix boundary{Eigen::Index(n), Eigen::Index(n)};
  boundary.setFromTriplets(t.begin(), t.end());
  viscous_ = grid_->laplacian() + boundary;
  viscous_.prune(0.0);
}

double CompositeFluid::faceBoundaryVelocity(const CompositeFace& f, int component) const {
  const BoundaryFace& b = s_.faces[f.box];
  if (b.type == BoundaryType::Wall && component == f.axis) return 0.0;  // walls do not move out
  return b.velocity[component];
}

void CompositeFluid::interpolateToFaces(const std::array<std::vector<double>, 3>& u,
                                        std::vector<double>& uf,
                                        std::vector<std::array<double, 4>>& dq) const {
  const auto& faces = grid_->faces();
  const AmrHierarchy& h = grid_->hierarchy();
  uf.resize(faces.size());
  forEachIndex(faces.size(), [&](size_t i) { uf[i] = faceValue(h, faces[i], u); });
  dq.assign(cfFaces_.size(), {0, 0, 0, 0});
  if (!s_.quarterVelocities) return;
  forEachIndex(cfFaces_.size(), [&](size_t k) {
    dq[k] = quarterDeviation(cfFaces_[k], u[faces[cfFaces_[k]].axis]);
  });
}

std::array<double, 4> CompositeFluid::quarterDeviation(size_t i,
                                                       const std::vector<double>& ua) const {
  // Each quarter: the linear interpolation along the axis between its fine leaf (half a fine
  // cell from the face) and the coarse leaf's value moved sideways to that leaf's line (a fine
  // cell from it). The sideways offsets cancel over the 4, so their mean is the shared face's
  // interpolation; the mean is taken off again so that the deviations sum to zero (to
  // rounding).
  const CompositeFace& f = grid_->faces()[i];
  const bool fineHi = f.nHi == 4;
  const double dc = halfSize(grid_->hierarchy(), fineHi ? f.lo[0] : f.hi[0]);
  std::array<double, 4> v;
  double mean = 0;
  for (int q = 0; q < 4; ++q) {
    const int64_t fine = fineHi ? f.hi[q] : f.lo[q];
    v[q] = quarterInterpolation(dc, grid_->coarseValueAtFine(i, q, ua), ua[fine]);
    mean += 0.25 * v[q];
  }
  for (double& x : v) x -= mean;
  return v;
}

void CompositeFluid::divergence(const std::vector<double>& uf,
                                const std::vector<std::array<double, 4>>& dq,
                                std::vector<double>& div) const {
  grid_->divergence(uf, div);
  // The fine leaves' own quarters (the coarse leaf sees their mean: the deviations sum to 0).
  // Serial: a fine leaf at an edge of the band is behind up to 3 coarse faces.
  const auto& faces = grid_->faces();
  for (size_t k = 0; k < cfFaces_.size(); ++k) {
    const CompositeFace& f = faces[cfFaces_[k]];
    const bool fineHi = f.nHi == 4;
    const double a = (fineHi ? -0.25 : 0.25) * f.area;  // outflow through the fine leaf's face
    for (int q = 0; q < 4; ++q) div[size_t(fineHi ? f.hi[q] : f.lo[q])] += a * dq[k][q];
  }
}

double CompositeFluid::faceValue(const AmrHierarchy& h, const CompositeFace& f,
                                 const std::array<std::vector<double>, 3>& u) const {
  const auto& ua = u[f.axis];
  if (f.wall) return faceBoundaryVelocity(f, f.axis);
  if (f.outlet) return ua[CompositeGrid::boundaryLeaf(f)];
  return interpolate(h, f, ua);
}

void CompositeFluid::centredGradient(const std::vector<double>& p, const std::vector<double>& gf,
                                     std::array<std::vector<double>, 3>& g) const {
  for (int a = 0; a < 3; ++a) g[a].assign(grid_->cellCount(), 0.0);
  // The mean of the two sides' gradients (walls: 0). A coarse leaf's side has its own area in
  // the face; each fine leaf behind a coarse face takes the gradient through its own quarter
  // (subFaceGradient: the shared face's gradient is consistent at the coarse centre's line, not
  // at the fine leaf's, and using it there was a first-order error every step).
  forEachIndex(grid_->cellCount(), [&](size_t c) {
    for (int side = 0; side < 6; ++side) {
      const int64_t i = grid_->faceOf(c, side);
      if (i < 0) continue;
      const CompositeGrid::Slot sl = grid_->slotOf(c, size_t(i));
      const double gi = sl.count == 4 ? grid_->subFaceGradient(size_t(i), sl.index, p) : gf[i];
      g[side / 2][c] += 0.5 * gi;
    }
  });
}

namespace {

/// MUSCL with the van Leer limiter psi(r) = (r + |r|) / (1 + |r|), r = (up - far) / (down - up).
double vanLeer(double up, double down, double far) {
  const double d = down - up;
  if (d == 0) return up;
  const double r = (up - far) / d;
  return up + 0.5 * (r + std::abs(r)) / (1 + std::abs(r)) * d;
}

}  // namespace

double CompositeFluid::farUpwind(size_t leaf, int axis, bool upIsLo, const std::vector<double>& v,
                                 double fallback) const {
  // Across the upwind leaf's face opposite to the advecting face: its - face when the flow comes
  // from the low side. Box faces and one-leaf periodic axes give the fallback.
  const int64_t g = grid_->faceOf(leaf, 2 * axis + (upIsLo ? 0 : 1));
  if (g < 0 || grid_->faces()[g].box >= 0) return fallback;
  return CompositeGrid::sideMean(grid_->faces()[g], !upIsLo, v);
}

double CompositeFluid::advectedValue(const CompositeFace& f, bool fromLo,
                                     const std::vector<double>& v, Advection mode) const {
  // A face between two leaves of one level (coarse-fine faces: coarseFineValues).
  const double up = CompositeGrid::sideMean(f, !fromLo, v);
  if (mode == Advection::Upwind) return up;
  const double down = CompositeGrid::sideMean(f, fromLo, v);
  const int64_t c = fromLo ? f.lo[0] : f.hi[0];
  return vanLeer(up, down, farUpwind(size_t(c), f.axis, fromLo, v, up));
}

void CompositeFluid::coarseFineValues(size_t i, const std::array<double, 4>& flux,
                                      Advection mode, int a, std::array<double, 4>& v) const {
  // The advected value through the quarter of the coarse face behind each fine leaf: its own
  // value and the coarse leaf's moved sideways to its line (CompositeGrid::coarseValueAtFine).
  // Each fine leaf takes a quarter of the flux and the coarse leaf the sum, so momentum is
  // conserved; the sideways offsets cancel in that sum for the central value. van Leer takes
  // the far-upwind value behind the upwind leaf: the coarse leaf's for the coarse side, each
  // fine leaf's own for the fine side.
  const CompositeFace& f = grid_->faces()[i];
  const bool fineHi = f.nHi == 4;
  const int64_t coarse = fineHi ? f.lo[0] : f.hi[0];
  const double dc = halfSize(grid_->hierarchy(), coarse);
  for (int k = 0; k < 4; ++k) {
    const bool upIsLo = flux[k] > 0;
    const bool fromCoarse = upIsLo == fineHi;  // the flux leaves the coarse leaf
    const int64_t fine = fineHi ? f.hi[k] : f.lo[k];
    const double uc = grid_->coarseValueAtFine(i, k, u_[a]), uf = u_[a][fine];
    if (mode == Advection::Central) {
      v[k] = quarterInterpolation(dc, uc, uf);
      continue;
    }
    const double up = fromCoarse ? uc : uf, down = fromCoarse ? uf : uc;
    v[k] = mode == Advection::Upwind
               ? up
               : vanLeer(up, down,
                         farUpwind(size_t(fromCoarse ? coarse : fine), f.axis, upIsLo, u_[a], up));
  }
}

void CompositeFluid::advection(std::array<std::vector<double>, 3>& n) const {
  const Advection mode = s_.advection == "central" ? Advection::Central
                         : s_.advection == "upwind" ? Advection::Upwind
                                                    : Advection::VanLeer;
  const auto& faces = grid_->faces();
  const AmrHierarchy& h = grid_->hierarchy();
  const auto& vol = grid_->volumes();
  // 1. The momentum flux through every face (lo -> hi), per component; a coarse-fine face has
  //    one per fine leaf (its quarter). Parallel over faces.
  std::array<std::vector<std::array<double, 4>>, 3> flux;
  for (int a = 0; a < 3; ++a) flux[a].assign(faces.size(), {0, 0, 0, 0});
  forEachIndex(faces.size(), [&](size_t i) {
    const CompositeFace& f = faces[i];
    const double q = f.area * uf_[i];  // volume flux from lo to hi
    if (cfSlot_[i] >= 0) {
      std::array<double, 4> qk;  // through each fine leaf's quarter
      for (int k = 0; k < 4; ++k) qk[k] = 0.25 * f.area * (uf_[i] + dq_[cfSlot_[i]][k]);
      for (int a = 0; a < 3; ++a) {
        std::array<double, 4> v;
        coarseFineValues(i, qk, mode, a, v);
        for (int k = 0; k < 4; ++k) flux[a][i][k] = qk[k] * v[k];
      }
      return;
    }
    if (q == 0) return;
    for (int a = 0; a < 3; ++a) {
      double v;
      if (f.wall) {
        v = faceBoundaryVelocity(f, a);
      } else if (f.outlet) {
        v = u_[a][CompositeGrid::boundaryLeaf(f)];
      } else if (mode == Advection::Central) {
        v = interpolate(h, f, u_[a]);
      } else {
        v = advectedValue(f, q > 0, u_[a], mode);
      }
      flux[a][i][0] = q * v;
    }
  });
  // 2. Gather per leaf over its 6 faces: out of the leaf through its + face, in through its -.
  for (int a = 0; a < 3; ++a) n[a].assign(grid_->cellCount(), 0.0);
  forEachIndex(grid_->cellCount(), [&](size_t c) {
    double s[3] = {0, 0, 0};
    for (int side = 0; side < 6; ++side) {
      const int64_t i = grid_->faceOf(c, side);
      if (i < 0) continue;
      const CompositeFace& f = faces[i];
      const double sign = side & 1 ? 1.0 : -1.0;
      const bool cf = CompositeGrid::coarseFine(f);
      const int mine = side & 1 ? f.nLo : f.nHi;  // leaves on c's side
      const int k = cf && mine == 4 ? grid_->slotOf(c, size_t(i)).index : -1;
      for (int a = 0; a < 3; ++a) {
        const auto& fl = flux[a][i];
        s[a] += sign * (k >= 0 ? fl[k] : cf ? fl[0] + fl[1] + fl[2] + fl[3] : fl[0]);
      }
    }
    for (int a = 0; a < 3; ++a) n[a][c] = s[a] / vol[c];
  });
}

void CompositeFluid::viscousCorrectionOf(const std::vector<double>& v,
                                         std::vector<double>& corr) const {
  corr.assign(grid_->cellCount(), 0.0);
  if (!s_.viscousCorrection) return;
  const auto& faces = grid_->faces();
  const AmrHierarchy& h = grid_->hierarchy();
  // s along the axis from the coarse leaf into the fine ones, 0 at the face: the coarse centre
  // at -hf (hf the fine leaves' edge), the fine leaf at hf / 2, the value behind it (its
  // sibling, or the mean of 4 finer leaves) one face distance further. Serial: a fine leaf at
  // an edge of the band is behind up to 3 coarse faces.
  for (const size_t i : cfFaces_) {
    const CompositeFace& f = faces[i];
    const bool fineHi = f.nHi == 4;
    const int64_t coarse = fineHi ? f.lo[0] : f.hi[0];
    const double hf = halfSize(h, coarse);  // the coarse half-edge is the fine edge
    const double s0 = -hf, s1 = 0.5 * hf;
    const double fineMean = CompositeGrid::sideMean(f, fineHi, v);
    const double shared = (fineMean - v[coarse]) / f.distance;  // A_v's, along s
    const double area = 0.25 * f.area;
    for (int q = 0; q < 4; ++q) {
      const int64_t fine = fineHi ? f.hi[q] : f.lo[q];
      const int64_t g = grid_->faceOf(size_t(fine), 2 * f.axis + (fineHi ? 1 : 0));
      if (g < 0 || faces[g].box >= 0) continue;  // nothing behind: the two-point flux stays
      const double s2 = s1 + faces[g].distance;
      const double u0 = grid_->coarseValueAtFine(i, q, v), u1 = v[fine],
                   u2 = CompositeGrid::sideMean(faces[g], fineHi, v);
      // The quadratic's derivative at s = 0 (Lagrange form).
      const double d0 = -(s1 + s2) / ((s0 - s1) * (s0 - s2)),
                   d1 = -(s0 + s2) / ((s1 - s0) * (s1 - s2)),
                   d2 = -(s0 + s1) / ((s2 - s0) * (s2 - s1));
      const double delta = area * (d0 * u0 + d1 * u1 + d2 * u2 - shared);
      // V lap u is the outward gradient flux: +s leaves the coarse leaf, -s the fine one.
      corr[size_t(coarse)] += s_.viscosity * delta;
      corr[size_t(fine)] -= s_.viscosity * delta;
    }
  }
}

void CompositeFluid::buildViscous(double dt) {
  if ((momentumSolver_ || momentum_.rows() > 0) && dt == operatorDt_) return;
  const auto& vol = grid_->volumes();
  CompositeGrid::Matrix m = viscous_ * (0.5 * s_.viscosity);
  for (size_t c = 0; c < vol.size(); ++c) m.coeffRef(Eigen::Index(c), Eigen::Index(c)) += vol[c] / dt;
  m.makeCompressed();
  operatorDt_ = dt;
  if (!s_.momentumMultigrid) {
    momentum_ = std::move(m);
    return;
  }
  // The multigrid (Galerkin products, CHOLMOD) is rebuilt only when dt has moved by more than
  // 20 % since it was built; in between it preconditions the current operator (setOperator).
  if (momentumSolver_ && std::abs(dt / momentumDt_ - 1) < 0.2) {
    momentumSolver_->setOperator(std::move(m));
    return;
  }
  momentumSolver_ = std::make_unique<CompositeMultigrid>(grid_->hierarchyPtr(), std::move(m), false);
  momentumDt_ = dt;
}

void CompositeFluid::project(std::vector<double>& ufStar,
                             const std::vector<std::array<double, 4>>& dq, double dt,
                             std::vector<double>& phi) {
  std::vector<double> div, gphi;
  divergence(ufStar, dq, div);
  for (double& d : div) d = -d / dt;
  // The initial guess: the last step's increment (the pressure changes smoothly in time, so
  // the solve starts closer; the uniform solver does the same).
  if (phiPrev_.size() == grid_->cellCount())
    phi = phiPrev_;
  else
    phi.assign(grid_->cellCount(), 0.0);
  const auto stats = pressureSolver_.solve(div, phi, s_.pressureTolerance, s_.maxIterations);
  phiPrev_ = phi;
  if (!stats.converged)
    throw SimulationError(fmt::format(
        "composite fluid: the pressure solve did not converge in {} iterations (residual {:.3e})",
        stats.iterations, stats.relativeResidual));
  pressureIterations_ = stats.iterations;
  grid_->gradient(phi, gphi);
  forEachIndex(ufStar.size(), [&](size_t i) { ufStar[i] -= dt * gphi[i]; });
  std::array<std::vector<double>, 3> gc;
  centredGradient(phi, gphi, gc);
  for (int a = 0; a < 3; ++a)
    forEachIndex(u_[a].size(), [&](size_t c) { u_[a][c] -= dt * gc[a][c]; });
}

void CompositeFluid::projectInitial() {
  interpolateToFaces(u_, uf_, dq_);
  std::vector<double> phi;
  project(uf_, dq_, 1.0, phi);
  phiPrev_.clear();  // a potential of the whole field, not a step's increment
}

void CompositeFluid::step(double dt) {
  const size_t n = grid_->cellCount();
  const auto& vol = grid_->volumes();
  // 1. Advection (Adams-Bashforth 2 with a variable step; forward Euler first).
  std::array<std::vector<double>, 3> adv;
  advection(adv);
  const double r = haveHistory_ ? dt / dtPrev_ : 0.0;
  const double alpha = 1 + 0.5 * r, beta = 0.5 * r;
  // 2. Crank-Nicolson viscous predictor with the old pressure gradient.
  std::vector<double> gf;
  grid_->gradient(p_, gf);
  std::array<std::vector<double>, 3> gc;
  centredGradient(p_, gf, gc);
  buildViscous(dt);
  std::array<std::vector<double>, 3> uStar;
  momentumIterations_ = 0;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> au, rhs(n), corr;
    multiply(viscous_, u_[a], au);
    viscousCorrectionOf(u_[a], corr);
    const double nu = s_.viscosity, g = s_.bodyForce[a];
    forEachIndex(n, [&](size_t c) {
      const double nab = alpha * adv[a][c] - beta * nPrev_[a][c];
      rhs[c] = vol[c] / dt * u_[a][c] - 0.5 * nu * au[c] + nu * wallRhs_[a][c] + corr[c] +
               vol[c] * (g - gc[a][c] - nab + carry_[a][c]);
    });
    uStar[a] = u_[a];
    const auto st = momentum_.rows() > 0
                        ? jacobiConjugateGradients(momentum_, rhs, uStar[a], s_.momentumTolerance,
                                                   s_.maxIterations)
                        : momentumSolver_->solve(rhs, uStar[a], s_.momentumTolerance, s_.maxIterations);
    if (!st.converged)
      throw SimulationError(fmt::format(
          "composite fluid: the viscous solve of component {} did not converge in {} iterations "
          "(relative residual {:.3e}) at step {}",
          "xyz"[a], st.iterations, st.relativeResidual, steps_ + 1));
    momentumIterations_ += st.iterations;
  }
  nPrev_ = std::move(adv);
  applyForcing(uStar, dt);
  // 3. Face velocities of u* with the centred old pressure gradient exchanged for the face one,
  //    then the exact projection of the faces and the approximate one of the centres.
  std::array<std::vector<double>, 3> back;
  for (int a = 0; a < 3; ++a) {
    back[a].resize(n);
    forEachIndex(n, [&](size_t c) { back[a][c] = uStar[a][c] + dt * gc[a][c]; });
  }
  std::vector<double> ufStar;
  std::vector<std::array<double, 4>> dqStar;
  interpolateToFaces(back, ufStar, dqStar);
  const auto& faces = grid_->faces();
  forEachIndex(ufStar.size(), [&](size_t i) {
    if (!faces[i].wall) ufStar[i] -= dt * gf[i];
  });
  u_ = std::move(uStar);
  std::vector<double> phi;
  project(ufStar, dqStar, dt, phi);
  uf_ = std::move(ufStar);
  dq_ = std::move(dqStar);
  forEachIndex(n, [&](size_t c) { p_[c] += phi[c]; });
  for (int a = 0; a < 3; ++a) {
    const double bad = deterministicSum(n, [&](size_t c) { return std::isfinite(u_[a][c]) ? 0.0 : 1.0; });
    if (bad > 0)
      throw SimulationError(fmt::format("composite fluid: velocity {} not finite in {:.0f} leaves "
                                        "at step {}",
                                        "xyz"[a], bad, steps_ + 1));
  }
  time_ += dt;
  dtPrev_ = dt;
  haveHistory_ = true;
  ++steps_;
}

std::vector<double> CompositeFluid::vorticityMagnitude() const {
  std::array<std::array<std::vector<double>, 3>, 3> g;  // g[component][axis]
  std::vector<double> gf;
  for (int a = 0; a < 3; ++a) {
    grid_->gradient(u_[a], gf);
    centredGradient(u_[a], gf, g[a]);
  }
  std::vector<double> w(grid_->cellCount());
  forEachIndex(w.size(), [&](size_t c) {
    const double wx = g[2][1][c] - g[1][2][c], wy = g[0][2][c] - g[2][0][c],
                 wz = g[1][0][c] - g[0][1][c];
    w[c] = std::sqrt(wx * wx + wy * wy + wz * wz);
  });
  return w;
}

double CompositeFluid::maxDivergence() const {
  std::vector<double> div;
  divergence(uf_, dq_, div);
  const auto& vol = grid_->volumes();
  return parallelMax(div.size(), [&](size_t c) { return std::abs(div[c]) / vol[c]; });
}

}  // namespace hfdib

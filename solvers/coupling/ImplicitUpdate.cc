// The implicit body update of ImmersedBoundary (docs/METHOD.md, "Implicit body update"): each
// body's equation for its velocity change over the step, their solution (alone, or together
// where sub-grid lubrication links join bodies), and the shift of the targets.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

#include <Eigen/Dense>
#include <Eigen/SparseLU>

#include <fmt/format.h>

#include "engine/Errors.h"
#include "solvers/coupling/ImmersedBoundary.h"

namespace hfdib::coupling {
namespace {

/// Per-task sums of the implicit update: the load at the start-of-step targets (force, torque,
/// per unit rho h^3) and its derivative with respect to (dU, dOmega).
struct ImplicitSums {
  Eigen::Matrix<double, 6, 1> load = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> slope = Eigen::Matrix<double, 6, 6>::Zero();
  ImplicitSums& operator+=(const ImplicitSums& o) {
    load += o.load;
    slope += o.slope;
    return *this;
  }
};

}  // namespace

ImmersedBoundary::BodyEquation ImmersedBoundary::bodyEquation(
    const FaceField& u, double dt, size_t b, const ImmersedBody& body,
    const std::array<std::vector<Target>, 3>& target, bool haveSource) const {
  // The load of forceBody as a function of the targets (per unit rho h^3, times dt):
  //   dt F = -sum du e + [sum lambda (u* + du) e - J_prev]    (e = (e_a, r x e_a)),
  // du = w (t - u*). The bracket, the inside-fluid term, is there once a previous step is.
  // A target shift gain (dU + dOmega x arm)_a changes dt F by -(1 - lambda) w gain e g^T dV
  // (g = (e_a, arm x e_a)): faces wholly inside (lambda = 1) cancel, their forcing only moves
  // momentum between the body and the fluid it holds.
  const double h = mac_.voxelSize(), h3 = h * h * h;
  const double inside = hasPrevious(b) ? 1.0 : 0.0;
  ImplicitSums total;
  for (int a = 0; a < 3; ++a) {
    const std::vector<CoveredFace>& faces = covers_[b].faces[a];
    const std::vector<Target>& ta = target[a];
    const std::vector<double>& ua = u[a];
    total += tbb::parallel_deterministic_reduce(
        tbb::blocked_range<size_t>(0, faces.size(), 1024), ImplicitSums{},
        [&](const tbb::blocked_range<size_t>& range, ImplicitSums acc) {
          const Vec3 ea = Vec3::Unit(a);
          for (size_t f = range.begin(); f != range.end(); ++f) {
            const CoveredFace& cf = faces[f];
            const Vec3 r(cf.r[0], cf.r[1], cf.r[2]), arm(ta[f].arm[0], ta[f].arm[1], ta[f].arm[2]);
            Eigen::Matrix<double, 6, 1> e, g;
            e << ea, r.cross(ea);
            g << ea, arm.cross(ea);
            const ForcingStep bf = softenedForcing(
                cf.weight, carriedSource(a, cf.face, b, haveSource), dt, bandRelaxation_);
            const double du = bf.weight * (ta[f].value + bf.shift - ua[cf.face]);
            acc.load += (-du + inside * cf.lambda * (ua[cf.face] + du)) * e;
            acc.slope -= (1 - inside * cf.lambda) * bf.weight * ta[f].gain * (e * g.transpose());
          }
          return acc;
        },
        [](ImplicitSums x, const ImplicitSums& y) { return x += y; });
  }
  // dt F(dV) = rho h^3 (load + slope dV) + dt F_source - inside J_prev; the body's equation
  // M dV = dt (F(dV) + F_ext) is solved for dV.
  BodyEquation eq;
  eq.rhs = density_ * h3 * total.load;
  for (int k = 0; k < 3; ++k) {
    eq.rhs[k] += dt * body.dynamics.force[k];
    eq.rhs[3 + k] += dt * body.dynamics.torque[k];
    if (hasPrevious(b)) {
      eq.rhs[k] -= insideMomentum_[b][k];
      eq.rhs[3 + k] -= insideMomentum_[b][3 + k];
    }
    if (haveSource) {
      eq.rhs[k] += dt * sourceLoads_[b].force[k];
      eq.rhs[3 + k] += dt * sourceLoads_[b].torque[k];
    }
  }
  eq.system = -density_ * h3 * total.slope;
  eq.system.topLeftCorner<3, 3>() += body.dynamics.mass * Eigen::Matrix3d::Identity();
  eq.system.bottomRightCorner<3, 3>() += body.dynamics.inertia;
  return eq;
}

std::vector<ImmersedBoundary::Vec6> ImmersedBoundary::solveBodies(
    const std::vector<BodyEquation>& equations, const std::vector<ImmersedBody>& bodies,
    double dt) const {
  const size_t n = bodies.size();
  auto dynamic = [&](int b) { return b >= 0 && bodies[b].dynamics.mass > 0; };
  // Bodies joined by a link are solved together below; the others alone (6 x 6).
  std::vector<int> index(n, -1);
  int joined = 0;
  for (const Link& l : links_)
    for (const int b : {l.a, l.b})
      if (dynamic(b) && index[b] < 0) index[b] = 6 * joined++;
  std::vector<Vec6> dv(n, Vec6::Zero());
  tbb::parallel_for(size_t(0), n, [&](size_t b) {
    if (dynamic(static_cast<int>(b)) && index[b] < 0)
      dv[b] = equations[b].system.partialPivLu().solve(equations[b].rhs);
  });
  if (joined == 0) return dv;
  // Link (a, b) adds dt (F, T) = -dt R (V_a + dV_a, V_b + dV_b) to the two equations: dt R's
  // blocks on the system's diagonal and off it, -dt R V at the start-of-step velocities on the
  // right. A body without dynamics (or a wall) keeps its velocity: only its partner's
  // equation changes.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs(6 * joined);
  for (size_t b = 0; b < n; ++b) {
    if (index[b] < 0) continue;
    rhs.segment<6>(index[b]) = equations[b].rhs;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        entries.emplace_back(index[b] + i, index[b] + j, equations[b].system(i, j));
  }
  for (const Link& l : links_) {
    const Eigen::Matrix<double, 12, 12> r = dt * l.resistance;
    const Vec12 load = -r * linkVelocities(l, bodies, nullptr);
    const int ia = dynamic(l.a) ? index[l.a] : -1, ib = dynamic(l.b) ? index[l.b] : -1;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        if (ia >= 0) entries.emplace_back(ia + i, ia + j, r(i, j));
        if (ib >= 0) entries.emplace_back(ib + i, ib + j, r(6 + i, 6 + j));
        if (ia >= 0 && ib >= 0) {
          entries.emplace_back(ia + i, ib + j, r(i, 6 + j));
          entries.emplace_back(ib + i, ia + j, r(6 + i, j));
        }
      }
    if (ia >= 0) rhs.segment<6>(ia) += load.head<6>();
    if (ib >= 0) rhs.segment<6>(ib) += load.tail<6>();
  }
  Eigen::SparseMatrix<double> system(6 * joined, 6 * joined);
  system.setFromTriplets(entries.begin(), entries.end());  // sums duplicates, in order
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(system);
  if (lu.info() != Eigen::Success)
    throw SimulationError(fmt::format(
        "implicit body update: the {} bodies joined by {} lubrication links give a singular "
        "system ({})", joined, links_.size(), lu.lastErrorMessage()));
  const Eigen::VectorXd x = lu.solve(rhs);
  for (size_t b = 0; b < n; ++b)
    if (index[b] >= 0) dv[b] = x.segment<6>(index[b]);
  return dv;
}

void ImmersedBoundary::shiftTargets(std::array<std::vector<Target>, 3>& target, const Vec6& dv) {
  if (dv.isZero(0)) return;
  const Vec3 dU = dv.head<3>(), dOmega = dv.tail<3>();
  for (int a = 0; a < 3; ++a)
    tbb::parallel_for(tbb::blocked_range<size_t>(0, target[a].size(), 4096),
                      [&](const tbb::blocked_range<size_t>& range) {
                        for (size_t f = range.begin(); f != range.end(); ++f) {
                          Target& t = target[a][f];
                          const Vec3 arm(t.arm[0], t.arm[1], t.arm[2]);
                          t.value += t.gain * (dU + dOmega.cross(arm))[a];
                        }
                      });
}

ImmersedBoundary::Vec12 ImmersedBoundary::linkVelocities(const Link& l,
                                                         const std::vector<ImmersedBody>& bodies,
                                                         const std::vector<Vec6>* change) {
  auto of = [&](int b) {
    Vec6 v;
    if (b < 0) {
      v << l.wallVelocity, Vec3::Zero();
      return v;
    }
    v << bodies[b].velocity, bodies[b].angularVelocity;
    if (change) v += (*change)[b];
    return v;
  };
  Vec12 v;
  v << of(l.a), of(l.b);
  return v;
}

void ImmersedBoundary::addLinkLoads(const std::vector<ImmersedBody>& bodies) {
  std::fill(linkWallForces_.begin(), linkWallForces_.end(), Vec3::Zero());
  for (const Link& l : links_) {
    const Vec12 load = -l.resistance * linkVelocities(l, bodies, &velocityChange_);
    const Vec3 fa = load.segment<3>(0), fb = load.segment<3>(6);
    loads_[l.a].force += fa;
    loads_[l.a].torque += load.segment<3>(3);
    loads_[l.a].moment += l.armA * fa.transpose();
    if (l.b >= 0) {
      loads_[l.b].force += fb;
      loads_[l.b].torque += load.segment<3>(9);
      loads_[l.b].moment += l.armB * fb.transpose();
    } else if (l.wall >= 0) {
      if (linkWallForces_.size() <= static_cast<size_t>(l.wall))
        linkWallForces_.resize(l.wall + 1, Vec3::Zero());
      linkWallForces_[l.wall] -= fa;  // the gap pushes the wall back
    }
  }
}

}  // namespace hfdib::coupling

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
  const double inside = havePrevious_ ? 1.0 : 0.0;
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
            const double du = cf.weight * (ta[f].value - ua[cf.face]);
            acc.load += (-du + inside * cf.lambda * (ua[cf.face] + du)) * e;
            acc.slope -= (1 - inside * cf.lambda) * cf.weight * ta[f].gain * (e * g.transpose());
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
    if (havePrevious_) {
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
  // Link (a, b) adds dt F to both equations with F_b = -c P (U_b + dU_b - U_a - dU_a) = -F_a,
  // P = n n^T: dt c P on the diagonal blocks of the translations, -dt c P off them, and
  // dt c P (U_other - U_self) on the right. A body without dynamics (or a wall, velocity 0)
  // keeps its velocity: only its partner's equation changes.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs(6 * joined);
  for (size_t b = 0; b < n; ++b) {
    if (index[b] < 0) continue;
    rhs.segment<6>(index[b]) = equations[b].rhs;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        entries.emplace_back(index[b] + i, index[b] + j, equations[b].system(i, j));
  }
  auto velocity = [&](int b) { return b >= 0 ? bodies[b].velocity : Vec3::Zero(); };
  for (const Link& l : links_) {
    const Eigen::Matrix3d p = dt * l.damping * l.normal * l.normal.transpose();
    const Vec3 relative = p * (velocity(l.b) - velocity(l.a));  // dt c P (U_b - U_a)
    const int ia = l.a >= 0 ? index[l.a] : -1, ib = l.b >= 0 ? index[l.b] : -1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        if (ia >= 0) entries.emplace_back(ia + i, ia + j, p(i, j));
        if (ib >= 0) entries.emplace_back(ib + i, ib + j, p(i, j));
        if (ia >= 0 && ib >= 0) {
          entries.emplace_back(ia + i, ib + j, -p(i, j));
          entries.emplace_back(ib + i, ia + j, -p(i, j));
        }
      }
    if (ia >= 0) rhs.segment<3>(ia) += relative;
    if (ib >= 0) rhs.segment<3>(ib) -= relative;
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

void ImmersedBoundary::addLinkLoads(const std::vector<ImmersedBody>& bodies) {
  auto velocity = [&](int b) {
    return b >= 0 ? Vec3(bodies[b].velocity + velocityChange_[b].head<3>()) : Vec3::Zero();
  };
  for (const Link& l : links_) {
    const Vec3 onB = -l.damping * l.normal * l.normal.dot(velocity(l.b) - velocity(l.a));
    if (l.a >= 0) {
      loads_[l.a].force -= onB;
      loads_[l.a].moment -= l.armA * onB.transpose();
    }
    if (l.b >= 0) {
      loads_[l.b].force += onB;
      loads_[l.b].moment += l.armB * onB.transpose();
    }
  }
}

}  // namespace hfdib::coupling

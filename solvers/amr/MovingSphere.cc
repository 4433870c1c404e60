#include "solvers/amr/MovingSphere.h"

#include <fmt/format.h>

#include <Eigen/Core>
#include <cmath>
#include <unordered_set>

#include "engine/Errors.h"
#include "solvers/amr/CompositeFluid.h"
#include "solvers/coupling/VolumeFraction.h"

namespace hfdib {

namespace {

Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// sum_c lambda_c V_c u_c and sum_c lambda_c V_c r_c x u_c over the forced leaves.
void insideMomentum(const CompositeFluid& fluid, const SphereForcing& f, const Vec3d& centre,
                    Vec3d& p, Vec3d& l) {
  const auto& h = fluid.grid().hierarchy();
  const auto& vol = fluid.grid().volumes();
  const auto& u = fluid.velocity();
  p = l = {0, 0, 0};
  for (size_t k = 0; k < f.forced.size(); ++k) {
    const int64_t c = f.forced[k].leaf;
    const auto x = h.centre(size_t(c));
    const Vec3d r{x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
    const Vec3d uc{u[0][c], u[1][c], u[2][c]};
    const Vec3d rxu = cross(r, uc);
    for (int a = 0; a < 3; ++a) {
      p[a] += f.lambda[k] * vol[c] * uc[a];
      l[a] += f.lambda[k] * vol[c] * rxu[a];
    }
  }
}

}  // namespace

void insideMomentumAcrossRegrid(const AmrHierarchy& from, const CompositeFluid& fluid,
                                const std::vector<ForcedLeaf>& forced,
                                const std::vector<double>& lambda, const Vec3d& centre, Vec3d& p,
                                Vec3d& l) {
  const AmrHierarchy& to = fluid.grid().hierarchy();
  const auto& u = fluid.velocity();
  auto mean = [](const std::array<double, 8>& x) {
    double s = 0;
    for (double y : x) s += y;
    return s / 8;
  };
  p = l = {0, 0, 0};
  for (size_t k = 0; k < forced.size(); ++k) {
    const AmrLeaf& lf = from.leaf(size_t(forced[k].leaf));
    const double s = from.voxelSize(lf.level), vol = s * s * s;
    const auto x = from.nearestImage(from.centre(size_t(forced[k].leaf)), centre);
    const Vec3d r{x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
    Vec3d uc;
    for (int a = 0; a < 3; ++a) uc[a] = combineOverCell(to, u[a], lf.level, lf.cell, mean);
    const Vec3d rxu = cross(r, uc);
    for (int a = 0; a < 3; ++a) {
      p[a] += lambda[k] * vol * uc[a];
      l[a] += lambda[k] * vol * rxu[a];
    }
  }
}

AmrHierarchy::Criterion sphereBandCriterion(const Vec3d& centre, double radius,
                                            double finestVoxel, double band) {
  return surfaceBandCriterion(
      [centre, radius](const std::array<double, 3>& p) {
        const double dx = p[0] - centre[0], dy = p[1] - centre[1], dz = p[2] - centre[2];
        return std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - radius);
      },
      finestVoxel, band);
}

SphereForcing sphereForcing(const AmrHierarchy& h, const Vec3d& centre, double radius,
                            const Vec3d& velocity, const Vec3d& spin, SphereForcingMode mode) {
  const double h0 = h.voxelSize(0);
  // The finest cells whose centres can lie within half a diagonal of a finest cell of the
  // surface; coarser leaves reach further, so their own distance test follows below.
  std::array<int, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, int(std::floor((centre[a] - radius) / h0)) - 2);
    hi[a] = std::min(h.cells(0)[a] - 1, int(std::floor((centre[a] + radius) / h0)) + 2);
  }
  SphereForcing f;
  std::unordered_set<int64_t> seen;
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const int64_t c = h.leafAtFinestCell({i, j, k});
        if (!seen.insert(c).second) continue;
        const AmrLeaf& leaf = h.leaf(size_t(c));
        const double s = h.voxelSize(leaf.level);
        const auto x = h.centre(size_t(c));
        const Vec3d r{x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
        const Eigen::Vector3d re(r[0], r[1], r[2]);
        const double d = re.norm();
        // A coarse leaf the surface may pass through (the unshifted distance within half its
        // diagonal of the surface): the body has left its fine band.
        if (leaf.level > 0 && std::abs(d - radius) < 0.5 * std::sqrt(3.0) * s)
          throw SimulationError(fmt::format(
              "moving sphere: a leaf of level {} (cell {} {} {}) is cut by the surface of the "
              "sphere at ({:.6g}, {:.6g}, {:.6g}) m: the body has left its fine band (regrid "
              "more often or widen the buffer)",
              leaf.level, leaf.cell[0], leaf.cell[1], leaf.cell[2], centre[0], centre[1],
              centre[2]));
        const double lambda = coupling::sphereCellFraction(re, d, radius, s);
        const double phi = d - radius, reach = 0.5 * std::sqrt(3.0) * s;
        ForcedLeaf fl;
        fl.leaf = c;
        Vec3d arm = r;
        if (mode == SphereForcingMode::Volume || phi <= 0) {
          if (lambda == 0) continue;
          fl.weight = mode == SphereForcingMode::Volume ? lambda : 1.0;
          const Vec3d wr = cross(spin, r);
          fl.target = {velocity[0] + wr[0], velocity[1] + wr[1], velocity[2] + wr[2]};
        } else {
          if (phi >= reach) continue;
          fl.weight = 1;
          fl.probe = true;
          fl.phi = phi;
          for (int a = 0; a < 3; ++a) {
            fl.normal[a] = r[a] / d;
            arm[a] = r[a] - phi * fl.normal[a];  // the surface point
          }
          const Vec3d wr = cross(spin, arm);
          fl.surface = {velocity[0] + wr[0], velocity[1] + wr[1], velocity[2] + wr[2]};
        }
        f.lambda.push_back(lambda);
        f.forced.push_back(fl);
        f.arm.push_back(arm);
      }
  return f;
}

MovingSphere::MovingSphere(Vec3d centre, double radius, double particleDensity,
                           double fluidDensity, Vec3d gravity)
    : x_(centre), r_(radius), rhoP_(particleDensity), rhoF_(fluidDensity), g_(gravity) {
  if (!(radius > 0) || !(fluidDensity > 0) || !(particleDensity > fluidDensity))
    throw InputError(fmt::format(
        "moving sphere: radius {} m, rho_p {} and rho_f {} kg/m^3: the explicit coupling needs "
        "radius > 0 and rho_p / rho_f > 1",
        radius, particleDensity, fluidDensity));
}

size_t MovingSphere::applyForcing(CompositeFluid& fluid) {
  forcing_ = sphereForcing(fluid.grid().hierarchy(), x_, r_, u_, w_, mode_);
  forcingCentre_ = x_;
  if (!started_) insideMomentum(fluid, forcing_, x_, inside_, insideL_);
  started_ = true;
  fluid.setForcing(forcing_.forced);
  return forcing_.forced.size();
}

void MovingSphere::regridded(const CompositeFluid& old, const CompositeFluid& fluid) {
  if (!started_) return;
  // The last step's leaves and lambda, on the new grid: I and L of the same body region, so that
  // the next difference sees neither the projection's change nor a lambda that moved with the
  // body (leaves entering and leaving the region do not carry the same velocity).
  Vec3d p, l;
  insideMomentumAcrossRegrid(old.grid().hierarchy(), fluid, forcing_.forced, forcing_.lambda,
                             forcingCentre_, p, l);
  keepInside(p, l);
}

void MovingSphere::keepInside(const Vec3d& p, const Vec3d& l) {
  // L about the current centre: L(x') = L(x) - (x' - x) x I, so that the next difference
  // measures the change of the inside fluid's angular momentum, not the move of the reference
  // point.
  const Vec3d moved{x_[0] - forcingCentre_[0], x_[1] - forcingCentre_[1],
                    x_[2] - forcingCentre_[2]};
  const Vec3d shift = cross(moved, p);
  inside_ = p;
  for (int a = 0; a < 3; ++a) insideL_[a] = l[a] - shift[a];
}

void MovingSphere::advance(const CompositeFluid& fluid, double dt) {
  constexpr double kPi = 3.14159265358979323846;
  const auto& f = fluid.forcingPerLeaf();
  if (f.size() != forcing_.forced.size())
    throw SimulationError(fmt::format(
        "moving sphere: the fluid forced {} leaves, the sphere set {} (advance() must follow "
        "the fluid step of applyForcing())",
        f.size(), forcing_.forced.size()));
  // The force from the total (the carried source of leaves just left included), the torque
  // from the forced leaves with their arms (the surface point for a probed leaf).
  const Vec3d sumF = fluid.forcingRate();
  Vec3d sumT{0, 0, 0};
  for (size_t k = 0; k < f.size(); ++k) {
    const Vec3d rxf = cross(forcing_.arm[k], f[k]);
    for (int a = 0; a < 3; ++a) sumT[a] += rxf[a];
  }
  Vec3d p, l;
  insideMomentum(fluid, forcing_, forcingCentre_, p, l);
  const double vol = 4.0 / 3.0 * kPi * r_ * r_ * r_, m = rhoP_ * vol;
  const double inertia = 0.4 * m * r_ * r_;
  for (int a = 0; a < 3; ++a) {
    force_[a] = rhoF_ * (-sumF[a] + (p[a] - inside_[a]) / dt);
    torque_[a] = rhoF_ * (-sumT[a] + (l[a] - insideL_[a]) / dt);
    const double uOld = u_[a];
    if (!prescribed_) {
      u_[a] += dt * (force_[a] + (m - rhoF_ * vol) * g_[a]) / m;
      w_[a] += dt * torque_[a] / inertia;
    }
    x_[a] += 0.5 * dt * (uOld + u_[a]);
  }
  keepInside(p, l);
}

}  // namespace hfdib

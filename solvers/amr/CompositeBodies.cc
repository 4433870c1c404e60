#include "solvers/amr/CompositeBodies.h"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "engine/Errors.h"
#include "solvers/coupling/BodyDistance.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/amr/MovingSphere.h"
#include "solvers/coupling/VolumeFraction.h"

namespace hfdib {

namespace {

Vec3 toEigen(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
Vec3d fromEigen(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// x moved by whole box lengths along the periodic axes of h to the image nearest X.
Vec3 nearestImage(const Vec3& x, const Vec3& X, const AmrHierarchy& h) {
  return toEigen(h.nearestImage({x[0], x[1], x[2]}, {X[0], X[1], X[2]}));
}

/// What the distance bound of a body needs (see the header): its pose, shape and level set.
struct BodyBound {
  coupling::ImmersedBody body;
  double boundingRadius = 0;
  double delta = 0;      ///< one level-set voxel, m
  double halfWidth = 0;  ///< the level set's, m

  BodyBound(const coupling::ImmersedBody& b, double radius)
      : body(b), boundingRadius(radius), delta(b.levelSet.voxelSize()),
        halfWidth(b.levelSet.halfWidth()) {}

  /// |x - X| - R - delta: a lower bound of the distance from outside the bounding sphere.
  double far(const Vec3& world) const {
    return (world - body.pose.position_m).norm() - boundingRadius - delta;
  }
  /// The 1-Lipschitz lower bound of the distance to the surface, from phi at the point.
  double lower(const Vec3& world, double phi) const {
    if (body.sphereRadius > 0) return std::abs(phi);
    return std::max(std::min(std::abs(phi), halfWidth) - delta, far(world));
  }
};

}  // namespace

BodyLeaves bodyLeaves(const AmrHierarchy& h, const coupling::ImmersedBody& body,
                      double boundingRadius, size_t b) {
  const BodyBound bound(body, boundingRadius);
  const double h0 = h.voxelSize(0), reach0 = coupling::cellReach(h0);
  const Vec3& X = body.pose.position_m;
  const double extent = boundingRadius + bound.delta + reach0 + h0;
  std::array<int, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = int(std::floor((X[a] - extent) / h0));
    hi[a] = int(std::floor((X[a] + extent) / h0));
    if (h.periodic()[a]) {
      // The images must not meet: the box longer than the body's reach on both sides.
      if (hi[a] - lo[a] + 1 > h.cells(0)[a])
        throw SimulationError(fmt::format(
            "body {}: its bounding sphere and the cells it forces ({:.4g} m across) do not fit "
            "in the periodic box ({:.4g} m along {})",
            b, 2 * extent, h.cells(0)[a] * h0, "xyz"[a]));
      continue;
    }
    lo[a] = std::max(0, lo[a]);
    hi[a] = std::min(h.cells(0)[a] - 1, hi[a]);
  }
  auto wrap = [&h](int i, int a) {
    const int n = h.cells(0)[a];
    return h.periodic()[a] ? ((i % n) + n) % n : i;
  };
  LevelSetSampler sampler(body.levelSet);
  const coupling::BodyDistance field{&sampler, body.dense, body.sphereRadius};
  BodyLeaves out;
  std::unordered_set<int64_t> seen;
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const int64_t c = h.leafAtFinestCell({wrap(i, 0), wrap(j, 1), wrap(k, 2)});
        if (!seen.insert(c).second) continue;
        const AmrLeaf& leaf = h.leaf(size_t(c));
        const double s = h.voxelSize(leaf.level), reach = coupling::cellReach(s);
        const Vec3 x = nearestImage(toEigen(h.centre(size_t(c))), X, h);  // the body's image
        if (bound.far(x) >= reach) continue;  // wholly outside the bounding sphere
        const Vec3 xb = body.pose.toBody(x);
        double lambda = 1, phi = 0;
        if (leaf.level > 0) {
          phi = field.distance(xb);
          if (bound.lower(x, phi) < reach)
            throw SimulationError(fmt::format(
                "body {}: a leaf of level {} (cell {} {} {}) may be cut by its surface (centre "
                "[{:.6g}, {:.6g}, {:.6g}] m): the body has left its fine band (regrid more often: "
                "a smaller refinement.buffer_cells travel, or a wider refinement.band_cells)",
                b, leaf.level, leaf.cell[0], leaf.cell[1], leaf.cell[2], X[0], X[1], X[2]));
          if (phi > 0) continue;  // wholly outside
        } else {
          Vec3 g;
          phi = field.distanceAndGradient(xb, &g);
          if (phi >= reach) continue;
          if (phi > -reach) {
            const Vec3 n = g.norm() > 0 ? Vec3(body.pose.rotation * g.normalized()) : Vec3::UnitX();
            const double kappa = field.curvatureSum(xb, bound.delta);
            lambda = coupling::planeCutFraction(n, phi + kappa * s * s / 24, s);
          }
          if (lambda <= 0) continue;
        }
        ForcedLeaf f;
        f.leaf = c;
        f.weight = lambda;
        f.target = fromEigen(body.at(x));
        out.forced.push_back(f);
        out.lambda.push_back(lambda);
        out.phi.push_back(phi);
      }
  return out;
}

CompositeBodies::CompositeBodies(dem::DemSystem& dem, double fluidDensity, double virtualMass)
    : dem_(dem), rhoF_(fluidDensity), vm_(virtualMass) {
  for (size_t i = 0; i < dem.bodies().size(); ++i) {
    const dem::RigidBody& b = dem.bodies()[i];
    if (!b.movesFreely()) continue;
    const double ratio = b.mass / (fluidDensity * dem.shapes()[b.shape].volume);
    const bool ok = virtualMass > 0 ? ratio >= minDensityRatio() : ratio > minDensityRatio();
    if (!ok)
      throw InputError(fmt::format(
          "body {}: density ratio rho_p / rho_f = {:.4g}: on the adaptive grid (refinement.levels "
          "> 1) the explicit coupling is measured stable for rho_p / rho_f {} {} (coupling."
          "virtual_mass = {}; docs/ADAPTIVE.md)",
          i, ratio, virtualMass > 0 ? ">=" : ">", minDensityRatio(), virtualMass));
  }
  markRegrid();
}

CompositeBodies::Inside CompositeBodies::insideMomentum(const CompositeFluid& fluid, size_t b,
                                                        const Vec3d& centre) const {
  const auto& h = fluid.grid().hierarchy();
  const auto& vol = fluid.grid().volumes();
  const auto& u = fluid.velocity();
  const Vec3 X = toEigen(centre);
  Vec3 p = Vec3::Zero(), l = Vec3::Zero();
  const BodyLeaves& bl = leaves_[b];
  for (size_t k = 0; k < bl.forced.size(); ++k) {
    const int64_t c = bl.forced[k].leaf;
    const Vec3 r = nearestImage(toEigen(h.centre(size_t(c))), X, h) - X;
    const Vec3 uc(u[0][c], u[1][c], u[2][c]);
    p += bl.lambda[k] * vol[c] * uc;
    l += bl.lambda[k] * vol[c] * r.cross(uc);
  }
  return {fromEigen(p), fromEigen(l)};
}

size_t CompositeBodies::applyForcing(CompositeFluid& fluid) {
  const AmrHierarchy& h = fluid.grid().hierarchy();
  const size_t n = dem_.bodies().size();
  leaves_.assign(n, {});
  forcingCentre_.resize(n);
  tbb::parallel_for(size_t(0), n, [&](size_t b) {
    const dem::RigidBody& body = dem_.bodies()[b];
    leaves_[b] = bodyLeaves(h, coupling::immersedBody(dem_, b),
                            dem_.shapes()[body.shape].boundingRadius, b);
    forcingCentre_[b] = fromEigen(body.state.position);
  });
  if (n > 1) {  // a leaf of several bodies goes to the one it lies deepest in
    std::unordered_map<int64_t, std::pair<double, size_t>> owner;
    for (size_t b = 0; b < n; ++b)
      for (size_t k = 0; k < leaves_[b].forced.size(); ++k) {
        auto [it, inserted] = owner.try_emplace(leaves_[b].forced[k].leaf, leaves_[b].phi[k], b);
        if (!inserted && leaves_[b].phi[k] < it->second.first) it->second = {leaves_[b].phi[k], b};
      }
    for (size_t b = 0; b < n; ++b) {
      BodyLeaves kept;
      const BodyLeaves& all = leaves_[b];
      for (size_t k = 0; k < all.forced.size(); ++k) {
        if (owner.at(all.forced[k].leaf).second != b) continue;
        kept.forced.push_back(all.forced[k]);
        kept.lambda.push_back(all.lambda[k]);
        kept.phi.push_back(all.phi[k]);
      }
      leaves_[b] = std::move(kept);
    }
  }
  std::vector<ForcedLeaf> forced;
  offset_.assign(n + 1, 0);
  for (size_t b = 0; b < n; ++b) {
    offset_[b] = forced.size();
    forced.insert(forced.end(), leaves_[b].forced.begin(), leaves_[b].forced.end());
  }
  offset_[n] = forced.size();
  if (!started_) {
    inside_.resize(n);
    for (size_t b = 0; b < n; ++b) inside_[b] = insideMomentum(fluid, b, forcingCentre_[b]);
    started_ = true;
  }
  fluid.setForcing(std::move(forced));
  return offset_[n];
}

int CompositeBodies::advance(const CompositeFluid& fluid, double dt) {
  const auto& f = fluid.forcingPerLeaf();
  const size_t n = dem_.bodies().size();
  if (f.size() != offset_[n])
    throw SimulationError(fmt::format(
        "adaptive coupling: the fluid forced {} leaves, the bodies set {} (advance() must follow "
        "the fluid step of applyForcing())",
        f.size(), offset_[n]));
  const AmrHierarchy& h = fluid.grid().hierarchy();
  std::vector<Vec3> sumF(n, Vec3::Zero()), sumT(n, Vec3::Zero());
  auto add = [&](size_t b, int64_t leaf, const Vec3d& rate) {
    const Vec3 X = toEigen(forcingCentre_[b]);
    const Vec3 r = nearestImage(toEigen(h.centre(size_t(leaf))), X, h) - X;
    sumF[b] += toEigen(rate);
    sumT[b] += r.cross(toEigen(rate));
  };
  for (size_t b = 0; b < n; ++b)
    for (size_t k = offset_[b]; k < offset_[b + 1]; ++k) add(b, leaves_[b].forced[k - offset_[b]].leaf, f[k]);
  // The carried source of the leaves each body has just left.
  for (const CompositeFluid::ReleasedLeaf& r : fluid.releasedPerLeaf()) {
    const auto it = lastOwner_.find(r.leaf);
    if (it != lastOwner_.end()) add(size_t(it->second), r.leaf, r.rate);
  }
  std::vector<Inside> now(n);
  loads_.assign(n, {});
  for (size_t b = 0; b < n; ++b) {
    now[b] = insideMomentum(fluid, b, forcingCentre_[b]);
    const Vec3 dp = toEigen(now[b].p) - toEigen(inside_[b].p);
    const Vec3 dl = toEigen(now[b].l) - toEigen(inside_[b].l);
    loads_[b].force = rhoF_ * (-sumF[b] + dp / dt);
    loads_[b].torque = rhoF_ * (-sumT[b] + dl / dt);
  }
  // Less the buoyancy (the DEM adds m g), with the virtual-mass terms.
  std::vector<Vec3> force, torque;
  vm_.demLoads(dem_, loads_, rhoF_, force, torque);
  const int sub = dem_.advance(dt, &force, &torque);
  lastOwner_.clear();
  for (size_t b = 0; b < n; ++b) {
    // L about the new centre, L(X') = L(X) - (X' - X) x I: the next difference measures the
    // change of the inside fluid's angular momentum, not the move of the reference point.
    const Vec3 moved = dem_.bodies()[b].state.position - toEigen(forcingCentre_[b]);
    inside_[b] = {now[b].p, fromEigen(toEigen(now[b].l) - moved.cross(toEigen(now[b].p)))};
    for (const ForcedLeaf& fl : leaves_[b].forced) lastOwner_[fl.leaf] = int(b);
  }
  return sub;
}

void CompositeBodies::regridded(const CompositeFluid& old, const CompositeFluid& fluid) {
  if (!started_) return;
  const AmrHierarchy& from = old.grid().hierarchy();
  const AmrHierarchy& to = fluid.grid().hierarchy();
  lastOwner_.clear();
  for (size_t b = 0; b < leaves_.size(); ++b) {
    Vec3d p, l;
    insideMomentumAcrossRegrid(from, fluid, leaves_[b].forced, leaves_[b].lambda,
                               forcingCentre_[b], p, l);
    const Vec3 moved = dem_.bodies()[b].state.position - toEigen(forcingCentre_[b]);
    inside_[b] = {p, fromEigen(toEigen(l) - moved.cross(toEigen(p)))};
    // The leaves found again own their carried source (regridFrom moves it with them; the
    // others' is dropped); a core leaf that the new grid refines or merges is left out (-1).
    for (ForcedLeaf& fl : leaves_[b].forced) {
      const AmrLeaf& lf = from.leaf(size_t(fl.leaf));
      fl.leaf = to.lookup(lf.level, lf.cell);
      if (fl.leaf >= 0) lastOwner_[fl.leaf] = int(b);
      else fl.leaf = -1;
    }
  }
}

AmrHierarchy::Criterion CompositeBodies::bandCriterion(double finestVoxel, double band) const {
  struct State {
    std::vector<BodyBound> bodies;
    std::array<double, 3> length{};
    std::array<bool, 3> periodic{};
    tbb::enumerable_thread_specific<std::vector<std::unique_ptr<LevelSetSampler>>> samplers;
  };
  auto state = std::make_shared<State>();
  state->length = length_;
  state->periodic = periodic_;
  for (size_t b = 0; b < dem_.bodies().size(); ++b)
    state->bodies.emplace_back(coupling::immersedBody(dem_, b),
                               dem_.shapes()[dem_.bodies()[b].shape].boundingRadius);
  auto distance = [state](const std::array<double, 3>& p) {
    auto& samplers = state->samplers.local();
    if (samplers.empty()) samplers.resize(state->bodies.size());
    double d = 1e300;
    for (size_t b = 0; b < state->bodies.size(); ++b) {
      const BodyBound& bb = state->bodies[b];
      const Vec3& X = bb.body.pose.position_m;  // the image of p nearest the body
      const Vec3 x = toEigen(
          nearestPeriodicImage(p, {X[0], X[1], X[2]}, state->length, state->periodic));
      const double far = bb.far(x);
      if (far >= d) continue;  // this body cannot come closer
      if (!samplers[b]) samplers[b] = std::make_unique<LevelSetSampler>(bb.body.levelSet);
      const coupling::BodyDistance field{samplers[b].get(), bb.body.dense, bb.body.sphereRadius};
      d = std::min(d, bb.lower(x, field.distance(bb.body.pose.toBody(x))));
    }
    return d;
  };
  return surfaceBandCriterion(distance, finestVoxel, band);
}

void CompositeBodies::markRegrid() {
  regridPosition_.clear();
  regridOrientation_.clear();
  for (const dem::RigidBody& b : dem_.bodies()) {
    regridPosition_.push_back(b.state.position);
    regridOrientation_.push_back(b.state.orientation);
  }
}

double CompositeBodies::surfaceTravel() const {
  double travel = 0;
  for (size_t b = 0; b < dem_.bodies().size(); ++b) {
    const dem::RigidBody& body = dem_.bodies()[b];
    const double radius = dem_.shapes()[body.shape].boundingRadius;
    const double angle = body.state.orientation.angularDistance(regridOrientation_[b]);
    travel = std::max(travel, (body.state.position - regridPosition_[b]).norm() + radius * angle);
  }
  return travel;
}

std::vector<double> CompositeBodies::solidFraction(size_t leafCount) const {
  std::vector<double> s(leafCount, 0.0);
  for (const BodyLeaves& bl : leaves_)
    for (size_t k = 0; k < bl.forced.size(); ++k)
      if (bl.forced[k].leaf >= 0 && size_t(bl.forced[k].leaf) < leafCount)
        s[bl.forced[k].leaf] = bl.lambda[k];
  return s;
}

double CompositeBodies::minRelaxationTime(double viscosity) const {
  double tau = 1e300;
  for (size_t b = 0; b < dem_.bodies().size(); ++b)
    if (dem_.bodies()[b].movesFreely())
      tau = std::min(tau, coupling::rotationalRelaxationTime(dem_, b, rhoF_, viscosity));
  return tau;
}

}  // namespace hfdib

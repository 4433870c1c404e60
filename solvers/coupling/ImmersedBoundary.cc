#include "solvers/coupling/ImmersedBoundary.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>
#include <memory>

#include "engine/Errors.h"
#include "solvers/coupling/BodyDistance.h"
#include "solvers/coupling/VolumeFraction.h"
#include "solvers/coupling/ForcingLaw.h"

namespace hfdib::coupling {
namespace {

/// Per-task sums of the forcing: momentum given to the fluid and the fluid momentum inside the
/// body afterwards, linear and angular (about the body centre), per unit density and h^3.
/// v[12..14]: the first moment r_k du of component a's correction.
struct ForcingSums {
  std::array<double, 15> v{};
  ForcingSums& operator+=(const ForcingSums& o) {
    for (int k = 0; k < 15; ++k) v[k] += o.v[k];
    return *this;
  }
};


constexpr double kNotDeep = 1e300;

/// kappa_1 + kappa_2 of one fluid cell, taken once at its centre when a face first needs it:
/// the curvature changes by O(h / R) over the cell and enters lambda only through the plane
/// shift kappa h^2 / 24, so one stencil serves the cell's three faces (a third of the lookups).
struct CellCurvature {
  const BodyDistance& field;
  Vec3 centreBody;
  double delta;
  double value = std::numeric_limits<double>::quiet_NaN();
  double get() {
    if (std::isnan(value)) value = field.curvatureSum(centreBody, delta);
    return value;
  }
};

/// lambda, weight, phi, normal and arm of the face at x (false: not covered). deepPhi: the
/// cell-centre distance when the whole cell is inside the body (lambda = 1, no lookup), else
/// kNotDeep. curvature: the face's cell (see CellCurvature).
bool classifyFace(const BodyDistance& field, const ImmersedBody& body, const Vec3& x,
                  double deepPhi, double h, CellCurvature& curvature, ForcingMode mode,
                  CoveredFace* f) {
  const double reach = cellReach(h);
  double phi = deepPhi, lambda = 1;
  Vec3 n = Vec3::UnitX();  // used for faces outside the surface only
  if (deepPhi == kNotDeep) {
    Vec3 g;
    phi = field.distanceAndGradient(body.pose.toBody(x), &g);
    if (phi >= reach) return false;
    const double norm = g.norm();
    if (norm > 0) n = body.pose.rotation * g / norm;
    if (phi > -reach) {
      lambda = planeCutFraction(n, phi + curvature.get() * h * h / 24, h);
    }
  }
  const double weight = mode == ForcingMode::Volume ? lambda
                        : phi <= 0                    ? 1.0
                                                      : 1 - phi / reach;
  if (weight <= 0) return false;
  const Vec3 r = x - body.pose.position_m;
  f->lambda = static_cast<float>(lambda);
  f->phi = static_cast<float>(phi);
  f->weight = static_cast<float>(weight);
  for (int k = 0; k < 3; ++k) {
    f->r[k] = static_cast<float>(r[k]);
    f->normal[k] = static_cast<float>(n[k]);
  }
  return true;
}

}  // namespace

std::function<bool(int, int, int)> staticSolidCells(const std::vector<ImmersedBody>& bodies,
                                                    double h) {
  struct Static {
    ImmersedBody body;
    std::array<int, 3> lo{}, hi{};
    std::shared_ptr<LevelSetSampler> sampler;
  };
  auto all = std::make_shared<std::vector<Static>>();
  for (const ImmersedBody& b : bodies) {
    Static s{b, {}, {}, std::make_shared<LevelSetSampler>(b.levelSet)};
    const Aabb box = mappedBounds(b.levelSet.bounds(), [&](const Vec3& p) { return b.pose.toWorld(p); });
    for (int a = 0; a < 3; ++a) {
      s.lo[a] = static_cast<int>(std::floor(box.min[a] / h));
      s.hi[a] = static_cast<int>(std::ceil(box.max[a] / h));
    }
    all->push_back(std::move(s));
  }
  return [all, h](int i, int j, int k) {
    for (const Static& s : *all) {
      if (i < s.lo[0] || i > s.hi[0] || j < s.lo[1] || j > s.hi[1] || k < s.lo[2] || k > s.hi[2])
        continue;
      const BodyDistance field{s.sampler.get(), s.body.dense, s.body.sphereRadius};
      const Vec3 centre((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h);
      if (field.distance(s.body.pose.toBody(centre)) < -1.5 * h) return true;
    }
    return false;
  };
}

ImmersedBoundary::ImmersedBoundary(const MacGrid& mac, double fluidDensity,
                                   double kinematicViscosity, ForcingMode mode)
    : mac_(mac), density_(fluidDensity), mode_(mode) {
  if (kinematicViscosity > 0)
    bandRelaxation_ = defaultBandRelaxation(mac.voxelSize(), kinematicViscosity);
}

BodyCover ImmersedBoundary::coverBody(const ImmersedBody& body) const {
  const BlockTopology& topo = mac_.topology();
  const double h = topo.voxelSize();
  const double reach = cellReach(h);
  if (body.levelSet.halfWidth() < reach)
    throw InputError(fmt::format(
        "immersed body: the level-set narrow band ({:.3g} m) is narrower than the fluid cell "
        "half-diagonal ({:.3g} m); build the body's level set with a wider band",
        body.levelSet.halfWidth(), reach));
  const Aabb box = mappedBounds(body.levelSet.bounds(),
                                [&](const Vec3& p) { return body.pose.toWorld(p); });
  std::array<int, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor(box.min[a] / h)) - 1;
    hi[a] = static_cast<int>(std::ceil(box.max[a] / h)) + 1;
  }
  const int nx = hi[0] - lo[0] + 1;
  const double delta = body.levelSet.voxelSize();
  // Slabs along x in parallel, each with its own sampler; concatenated in slab order
  // (deterministic for any number of threads).
  std::vector<BodyCover> slabs(nx);
  tbb::enumerable_thread_specific<std::unique_ptr<LevelSetSampler>> samplers;
  tbb::parallel_for(0, nx, [&](int s) {
    auto& sampler = samplers.local();
    if (!sampler) sampler = std::make_unique<LevelSetSampler>(body.levelSet);
    const int i = lo[0] + s;
    const BodyDistance field{sampler.get(), body.dense, body.sphereRadius};
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        if (!topo.insideBox(i, j, k)) continue;
        const int64_t c = topo.cellIndex(i, j, k);
        if (c < 0) continue;
        // The cell's three faces lie within h/2 of its centre and phi is 1-Lipschitz: one lookup
        // decides cells wholly outside the band, or wholly inside the body (lambda = 1).
        const Vec3 centre((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h);
        const Vec3 centreBody = body.pose.toBody(centre);
        const double phiCentre = field.distance(centreBody);
        if (phiCentre >= reach + 0.5 * h) continue;
        const bool deep = phiCentre <= -reach - 0.5 * h;
        CellCurvature curvature{field, centreBody, delta};
        for (int a = 0; a < 3; ++a) {
          if (mac_.kind(a)[c] != kUnknown) continue;
          Vec3 x = centre;
          x[a] -= 0.5 * h;
          CoveredFace f;
          if (classifyFace(field, body, x, deep ? phiCentre : kNotDeep, h, curvature, mode_, &f)) {
            f.face = c;
            if (!wallPlanes_.empty())
              f.weight = static_cast<float>(f.weight * gapFactor(boxWallDistance(x)));
            slabs[s].faces[a].push_back(f);
          }
        }
      }
  });
  BodyCover out;
  for (int a = 0; a < 3; ++a) {
    size_t n = 0;
    for (const BodyCover& s : slabs) n += s.faces[a].size();
    out.faces[a].reserve(n);
    for (const BodyCover& s : slabs)
      out.faces[a].insert(out.faces[a].end(), s.faces[a].begin(), s.faces[a].end());
  }
  return out;
}

void ImmersedBoundary::project(const std::vector<ImmersedBody>& bodies) {
  if (bodies.size() != covers_.size()) {
    havePrevious_ = false;
    sources_.clear();
  }
  covers_.resize(bodies.size());
  // Bodies in parallel (each cover is itself built in parallel slabs, in a fixed order).
  tbb::parallel_for(size_t(0), bodies.size(), [&](size_t b) { covers_[b] = coverBody(bodies[b]); });
  if (bodies.size() > 1) assignSharedFaces(bodies);
}

double ImmersedBoundary::sample(const FaceField& u, int a, const Vec3& x) const {
  const BlockTopology& topo = mac_.topology();
  const double h = topo.voxelSize();
  int i0[3];
  double w[3];
  for (int b = 0; b < 3; ++b) {
    const double s = x[b] / h - (b == a ? 0.0 : 0.5);  // a-faces sit at (i h, (j+1/2) h, ...)
    i0[b] = static_cast<int>(std::floor(s));
    w[b] = s - i0[b];
  }
  double sum = 0, weight = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const int64_t c = topo.cellIndex(i0[0] + di, i0[1] + dj, i0[2] + dk);
    if (c < 0 || mac_.kind(a)[c] == kInactive) continue;
    const double wc = (di ? w[0] : 1 - w[0]) * (dj ? w[1] : 1 - w[1]) * (dk ? w[2] : 1 - w[2]);
    sum += wc * u[a][c];
    weight += wc;
  }
  return weight > 0 ? sum / weight : 0.0;
}

std::vector<ImmersedBoundary::Target> ImmersedBoundary::targets(
    const FaceField& u, int a, const ImmersedBody& body,
    const std::vector<CoveredFace>& faces) const {
  // Fluid probes at s1 = 1.5 h and s2 = 2.5 h from the surface along the normal; the target is the
  // quadratic through U (s = 0), u(s1) and u(s2). Measured (docs/VALIDATION.md), ten Cate E4 at
  // 6 / 8 cells per diameter: -10.7 / -8.1 % linear (probe at 1.5 h), -8.3 / -6.5 % quadratic;
  // fixed sphere at Re 20: C_D 2.7 points closer to the correlations; Stokes array K -1.5 %.
  const double h = mac_.voxelSize(), s1 = 1.5 * h, s2 = 2.5 * h;
  std::vector<Target> t(faces.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, faces.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& range) {
    for (size_t f = range.begin(); f != range.end(); ++f) {
      const CoveredFace& cf = faces[f];
      const Vec3 r(cf.r[0], cf.r[1], cf.r[2]);
      const Vec3 x = body.pose.position_m + r;
      Target& out = t[f];
      if (mode_ == ForcingMode::Volume || cf.phi <= 0) {
        out.value = body.at(x)[a];
        for (int k = 0; k < 3; ++k) out.arm[k] = cf.r[k];
        continue;
      }
      const Vec3 n(cf.normal[0], cf.normal[1], cf.normal[2]);
      const Vec3 xs = x - double(cf.phi) * n;
      const double us = body.at(xs)[a];
      const double p = cf.phi;
      const double l1 = p * (p - s2) / (s1 * (s1 - s2)), l2 = p * (p - s1) / (s2 * (s2 - s1));
      out.value = us + (sample(u, a, xs + s1 * n) - us) * l1 + (sample(u, a, xs + s2 * n) - us) * l2;
      out.gain = static_cast<float>(1 - l1 - l2);  // the weight of the surface value us
      const Vec3 arm = xs - body.pose.position_m;
      for (int k = 0; k < 3; ++k) out.arm[k] = static_cast<float>(arm[k]);
    }
  });
  return t;
}

void ImmersedBoundary::addSource(FaceField& rhs, double dt) {
  const double h = mac_.voxelSize(), h3 = h * h * h;
  sourceLoads_.assign(sources_.size(), {});
  for (int a = 0; a < 3; ++a)
    if (sourceField_[a].size() != rhs[a].size()) sourceField_[a].assign(rhs[a].size(), 0.0);
  for (size_t b = 0; b < sources_.size(); ++b) {
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    for (int a = 0; a < 3; ++a) {
      const Vec3 ea = Vec3::Unit(a);
      for (const SourceFace& s : sources_[b][a]) {
        rhs[a][s.face] += dt * s.value;
        const Vec3 r(s.r[0], s.r[1], s.r[2]);
        force += s.value * ea;
        torque += s.value * r.cross(ea);
        moment.col(a) += s.value * r;
      }
    }
    sourceLoads_[b].force = -density_ * h3 * force;
    sourceLoads_[b].torque = -density_ * h3 * torque;
    sourceLoads_[b].moment = -density_ * h3 * moment;
  }
}

void ImmersedBoundary::scatterSources(bool set) {
  // The faces of the carried sources are unique across bodies (each face has one owner,
  // assignSharedFaces), so the bodies scatter in parallel without collisions.
  for (int a = 0; a < 3; ++a)
    if (sourceOwner_[a].size() != sourceField_[a].size())
      sourceOwner_[a].assign(sourceField_[a].size(), -1);
  tbb::parallel_for(size_t(0), sources_.size(), [&](size_t b) {
    for (int a = 0; a < 3; ++a)
      for (const SourceFace& f : sources_[b][a]) {
        sourceField_[a][f.face] = set ? f.value : 0.0;
        sourceOwner_[a][f.face] = set ? static_cast<int>(b) : -1;
      }
  });
}

double ImmersedBoundary::carriedSource(int a, int64_t face, size_t b, bool haveSource) const {
  return haveSource && sourceOwner_[a][face] == static_cast<int>(b) ? sourceField_[a][face] : 0.0;
}

HydroLoad ImmersedBoundary::forceBody(FaceField& u, double dt, size_t b,
                                      const std::array<std::vector<Target>, 3>& target,
                                      bool haveSource,
                                      std::array<std::vector<SourceFace>, 3>& next,
                                      std::array<double, 6>& inside) const {
  const double h = mac_.voxelSize(), h3 = h * h * h;
  ForcingSums total;
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  for (int a = 0; a < 3; ++a) {
    const std::vector<CoveredFace>& faces = covers_[b].faces[a];
    std::vector<double>& ua = u[a];
    std::vector<SourceFace>& out = next[a];
    out.resize(faces.size());
    const ForcingSums sums = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<size_t>(0, faces.size(), 1024), ForcingSums{},
        [&](const tbb::blocked_range<size_t>& range, ForcingSums acc) {
          for (size_t f = range.begin(); f != range.end(); ++f) {
            const CoveredFace& cf = faces[f];
            const Vec3 r(cf.r[0], cf.r[1], cf.r[2]);
            // This body's own carried-over source at the face (a face that changed owner
            // carries nothing over: a source fed into two bodies would grow).
            const double carried = carriedSource(a, cf.face, b, haveSource);
            const ForcingStep bf = softenedForcing(cf.weight, carried, dt, bandRelaxation_);
            const double du = bf.weight * (target[a][f].value + bf.shift - ua[cf.face]);
            ua[cf.face] += du;
            const double m = cf.lambda * ua[cf.face];
            // This face's total forcing density (carried-over source + correction), carried
            // whole to the next step: at a steady state the correction vanishes.
            out[f] = SourceFace{cf.face, carried + du / dt, {cf.r[0], cf.r[1], cf.r[2]}};
            // e_a components and the arms r x e_a.
            const Vec3 ea = Vec3::Unit(a), arm = r.cross(ea);
            for (int k = 0; k < 3; ++k) {
              acc.v[k] += du * ea[k];
              acc.v[3 + k] += du * arm[k];
              acc.v[6 + k] += m * ea[k];
              acc.v[9 + k] += m * arm[k];
              acc.v[12 + k] += du * r[k];
            }
          }
          return acc;
        },
        [](ForcingSums x, const ForcingSums& y) { return x += y; });
    total += sums;
    for (int k = 0; k < 3; ++k) moment(k, a) = sums.v[12 + k];
  }
  HydroLoad load;
  load.moment = -density_ * h3 / dt * moment;
  for (int k = 0; k < 3; ++k) {
    load.force[k] = -density_ * h3 * total.v[k] / dt;
    load.torque[k] = -density_ * h3 * total.v[3 + k] / dt;
    inside[k] = density_ * h3 * total.v[6 + k];
    inside[3 + k] = density_ * h3 * total.v[9 + k];
  }
  if (haveSource) {
    load.force += sourceLoads_[b].force;
    load.torque += sourceLoads_[b].torque;
    load.moment += sourceLoads_[b].moment;
  }
  if (hasPrevious(b))
    for (int k = 0; k < 3; ++k) {
      load.force[k] += (inside[k] - insideMomentum_[b][k]) / dt;
      load.torque[k] += (inside[3 + k] - insideMomentum_[b][3 + k]) / dt;
    }
  return load;
}

void ImmersedBoundary::applyForcing(FaceField& u, double dt, const std::vector<ImmersedBody>& bodies) {
  const bool haveSource = sourceLoads_.size() == bodies.size() && sources_.size() == bodies.size();
  loads_.assign(bodies.size(), {});
  std::vector<std::array<double, 6>> inside(bodies.size());
  std::vector<std::array<std::vector<SourceFace>, 3>> next(bodies.size());
  // 1. The targets of every body from the field before any forcing of this step: no body sees
  //    another's forcing, so the result does not depend on the order of the bodies, and the
  //    bodies can then be forced in parallel (each owns its faces, assignSharedFaces).
  std::vector<std::array<std::vector<Target>, 3>> target(bodies.size());
  tbb::parallel_for(size_t(0), bodies.size(), [&](size_t b) {
    for (int a = 0; a < 3; ++a) target[b][a] = targets(u, a, bodies[b], covers_[b].faces[a]);
  });
  // 2. The carried-over sources by face, with their owners; 3. the forcing, bodies in parallel.
  if (haveSource) scatterSources(true);
  // Bodies with dynamics are forced towards the velocities they will have after the step
  // (ImplicitUpdate.cc): each body's equation reads only its own faces; they are solved alone,
  // or together where lubrication links join them.
  const bool anyDynamics = std::any_of(bodies.begin(), bodies.end(),
                                       [](const ImmersedBody& b) { return b.dynamics.mass > 0; });
  if (anyDynamics) {
    std::vector<BodyEquation> equations(bodies.size());
    tbb::parallel_for(size_t(0), bodies.size(), [&](size_t b) {
      if (bodies[b].dynamics.mass > 0)
        equations[b] = bodyEquation(u, dt, b, bodies[b], target[b], haveSource);
    });
    velocityChange_ = solveBodies(equations, bodies, dt);
    tbb::parallel_for(size_t(0), bodies.size(), [&](size_t b) {
      shiftTargets(target[b], velocityChange_[b]);
    });
  } else {
    velocityChange_.assign(bodies.size(), Vec6::Zero());
  }
  tbb::parallel_for(size_t(0), bodies.size(), [&](size_t b) {
    loads_[b] = forceBody(u, dt, b, target[b], haveSource, next[b], inside[b]);
  });
  if (anyDynamics) addLinkLoads(bodies);
  if (haveSource) scatterSources(false);
  sources_ = std::move(next);
  sourceLoads_.clear();
  insideMomentum_ = std::move(inside);
  havePrevious_ = true;
}

void ImmersedBoundary::renumber(const std::vector<int>& previousOf) {
  const size_t n = previousOf.size();
  auto moved = [&](auto& v, auto fresh) {
    std::decay_t<decltype(v)> out(n, fresh);
    for (size_t i = 0; i < n; ++i)
      if (previousOf[i] >= 0 && size_t(previousOf[i]) < v.size()) out[i] = std::move(v[previousOf[i]]);
    v = std::move(out);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  moved(covers_, BodyCover{});
  if (!sources_.empty()) moved(sources_, std::array<std::vector<SourceFace>, 3>{});
  if (!insideMomentum_.empty()) moved(insideMomentum_, std::array<double, 6>{nan, nan, nan, nan, nan, nan});
  moved(loads_, HydroLoad{});
  if (!velocityChange_.empty()) moved(velocityChange_, Vec6(Vec6::Zero()));
  sourceLoads_.clear();
  links_.clear();
}

double ImmersedBoundary::solidVolume(int body, int a) const {
  const double h = mac_.voxelSize();
  double sum = 0;
  for (const CoveredFace& f : covers_[body].faces[a]) sum += f.lambda;
  return sum * h * h * h;
}

}  // namespace hfdib::coupling

// DemSystem::computeForces: broad phase, parallel narrow phase and laws, serial summation.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "solvers/dem/ContactLens.h"
#include "solvers/dem/DemSystemImpl.h"
#include "solvers/dem/GapResistance.h"
#include "solvers/dem/NarrowPhase.h"

namespace hfdib::dem {
namespace {

double storedEnergy(const PairLaw& law, double overlap, double effectiveRadius) {
  if (overlap <= 0) return 0;
  if (law.law == NormalLaw::LinearSpringDashpot)
    return 0.5 * law.linearStiffness * overlap * overlap;
  const double kn = 4.0 / 3.0 * law.effectiveModulus * std::sqrt(effectiveRadius);
  return 0.4 * kn * overlap * overlap * std::sqrt(overlap);
}

/// Springs of the old region nearest to `point` (within `reach`), or zero.
HistoryEntry previousSprings(const std::vector<HistoryEntry>* old, const Vec3& point,
                             double reach) {
  if (!old) return {};
  const HistoryEntry* best = nullptr;
  double bestDistance = reach;
  for (const HistoryEntry& h : *old)
    if (const double d = (h.point - point).norm(); d < bestDistance) bestDistance = d, best = &h;
  return best ? *best : HistoryEntry{};
}

/// Steps a lens radius is kept, and the turn of the normal (rad) and the change of the overlap
/// (factor) that recompute it sooner. R_e follows the relative orientation of the surfaces, which
/// changes far more slowly than a DEM step (a contact lasts ~50 steps; rods turn by ~1e-4 rad
/// per step in a dense pour); a lens computed at a shallow first touch is coarse, and one kept
/// from the loading into the unloading of an impact gains energy (e = 1.007 for an elastic
/// sphere pair when kept 16 steps regardless of the overlap).
constexpr int kLensRefreshSteps = 16;
constexpr double kLensRefreshAngle = 1e-2, kLensRefreshOverlap = 1.05;

/// Johnson's equivalent radius of a Hertzian region from its overlap volume (ContactLens.h),
/// kept in the contact's history and recomputed every kLensRefreshSteps steps, when the normal
/// has turned by kLensRefreshAngle or when the overlap has changed by the factor
/// kLensRefreshOverlap.
void lensRadius(const DistanceField& fa, const DistanceField& fb, int lines, HistoryEntry& h,
                ContactRegion& r) {
  if (!(r.overlap > 0) || r.flatness > 0) {
    h.lensRadius = 0;
    return;
  }
  const bool fresh = h.lensRadius > 0 && h.lensAge < kLensRefreshSteps &&
                     h.lensNormal.dot(r.normal) > std::cos(kLensRefreshAngle) &&
                     r.overlap < kLensRefreshOverlap * h.lensOverlap &&
                     h.lensOverlap < kLensRefreshOverlap * r.overlap;
  if (fresh) {
    ++h.lensAge;
  } else {
    const ContactLens lens =
        integrateLens(fa, fb, r.point, r.normal, r.overlap, r.effectiveRadius, lines);
    h.lensRadius = lens.valid() ? std::min(lens.radiusAtDepth(r.overlap), r.radiusCap) : 0;
    h.lensNormal = r.normal;
    h.lensOverlap = r.overlap;
    h.lensAge = 0;
  }
  if (h.lensRadius > 0) r.effectiveRadius = h.lensRadius;
}

}  // namespace

std::vector<Motion> DemSystem::predictMotion(double dt) const {
  const int n = static_cast<int>(bodies_.size());
  std::vector<Motion> motion(n);
  tbb::parallel_for(0, n, [&](int i) {
    RigidBody b = bodies_[i];  // copy: predict without touching the state
    if (b.movesFreely() && dt > 0) {
      Vec3 f = force_[i] + b.mass * options_.gravity, t = torque_[i];
      if (!extForce_.empty()) f += extForce_[i];
      if (!extTorque_.empty()) t += extTorque_[i];
      kick(b, f, t, 0.5 * dt);
    }
    motion[i] = {b.state.velocity, b.angularVelocity(), b.state.position};
  });
  return motion;
}

std::vector<WorkItem> DemSystem::gatherWork(double margin, PairCache& cache) const {
  const int n = static_cast<int>(bodies_.size());
  std::vector<Vec3> centres(n);
  std::vector<double> radii(n);
  for (int i = 0; i < n; ++i) {
    centres[i] = bodies_[i].state.position;
    radii[i] = shapes_[bodies_[i].shape].boundingRadius;
  }
  std::vector<WorkItem> items;
  for (const CandidatePair& p : cache.pairs(centres, radii, margin, options_.box)) {
    if (!bodies_[p.i].movesFreely() && !bodies_[p.j].movesFreely()) continue;
    items.push_back({p.i, p.j, -1, p.shift, historyKey(p.i, p.j, p.shiftCode)});
  }
  for (int i = 0; i < n; ++i) {
    if (!bodies_[i].movesFreely()) continue;
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w) {
      const Wall& wall = walls_[w];
      if (wall.kind == Wall::Kind::Plane &&
          wall.normal.normalized().dot(centres[i] - wall.point) > radii[i] + margin)
        continue;
      items.push_back({i, -1, w, Vec3::Zero(), historyKey(i, n + w, 13)});
    }
  }
  return items;
}

namespace {
/// Whether the smaller of two bodies, much smaller than the other (a particle and a filter wall),
/// lies farther than `margin` from the larger one: its centre's distance in the larger one's
/// level set, less its bounding radius and a voxel, exceeds the margin (a signed distance is
/// 1-Lipschitz; beyond the band the level set reads its band, which is less than the distance).
/// One lookup instead of testing every cluster of the large body's surface points.
bool farApart(const PlacedBody& a, const PlacedBody& b, double margin) {
  const bool aSmall = a.shape->boundingRadius < b.shape->boundingRadius;
  const PlacedBody& small = aSmall ? a : b;
  const PlacedBody& large = aSmall ? b : a;
  if (large.shape->boundingRadius < 4 * small.shape->boundingRadius) return false;
  const double d = large.field().distance(small.pose.position_m);
  return d - small.shape->boundingRadius - large.shape->levelSet.voxelSize() > margin;
}
}  // namespace

ItemRegions DemSystem::itemRegions(const WorkItem& item, const NarrowPhaseOptions& npo) const {
  const RigidBody& a = bodies_[item.a];
  const ContactShape& sa = shapes_[a.shape];
  const PlacedBody pa{&sa, RigidPose{a.rotation(), a.state.position}, &impl_->sampler(a.shape)};
  // Exact spheres: closed-form regions.
  const double ra = options_.closedFormSpheres ? sa.sphereRadius : 0.0;
  ItemRegions out;
  if (item.wall >= 0) {
    const Wall& wall = walls_[item.wall];
    const int s = impl_->wallSampler[item.wall];
    out.other = s < 0 ? DistanceField(wall.normal, wall.point)
                      : DistanceField(impl_->sampler(s), wall.pose, wall.levelSet.voxelSize());
    out.closedForm = ra > 0 && wall.kind == Wall::Kind::Plane;
    out.regions = out.closedForm
                      ? contactSpherePlane(pa.pose.position_m, ra, wall.normal, wall.point, npo)
                      : contactBodyWall(pa, out.other, npo);
    return out;
  }
  const RigidBody& b = bodies_[item.b];
  const ContactShape& sb = shapes_[b.shape];
  const PlacedBody pb{&sb, RigidPose{b.rotation(), b.state.position + item.shift},
                      &impl_->sampler(b.shape)};
  const double rb = options_.closedFormSpheres ? sb.sphereRadius : 0.0;
  out.other = pb.field();
  out.closedForm = ra > 0 && rb > 0;
  if (!out.closedForm && farApart(pa, pb, npo.margin)) return out;
  out.regions = out.closedForm
                    ? contactSphereSphere(pa.pose.position_m, ra, pb.pose.position_m, rb, npo)
                    : contactBodyBody(pa, pb, npo);
  return out;
}

std::vector<RegionResult> DemSystem::evaluateWork(const WorkItem& item,
                                                  const std::vector<Motion>& motion,
                                                  const NarrowPhaseOptions& npo, double dt) {
  const RigidBody& a = bodies_[item.a];
  ItemRegions found = itemRegions(item, npo);
  std::vector<ContactRegion>& regions = found.regions;
  Motion mb;  // walls stay in place; a plane may slide in its own plane
  double rB = 0, massB = 0;  // massB 0: infinite (wall, fixed or prescribed body)
  int materialB = 0;
  if (item.wall >= 0) {
    materialB = walls_[item.wall].material;
    mb.velocity = walls_[item.wall].velocity;
  } else {
    const RigidBody& b = bodies_[item.b];
    mb = motion[item.b];
    mb.centre += item.shift;
    rB = shapes_[b.shape].boundingRadius;
    materialB = b.material;
    massB = b.movesFreely() ? b.mass : 0;
  }
  const double massA = a.movesFreely() ? a.mass : 0;
  const double mStar =
      (massA > 0 && massB > 0) ? massA * massB / (massA + massB) : std::max(massA, massB);
  const PairLaw& law = pairLaw(a.material, materialB);
  const auto it = impl_->history.find(item.key);
  const std::vector<HistoryEntry>* old = it == impl_->history.end() ? nullptr : &it->second;
  const double rA = shapes_[a.shape].boundingRadius;
  const double rSmall = rB > 0 ? std::min(rA, rB) : rA;
  std::vector<RegionResult> out;
  for (ContactRegion& r : regions) {
    HistoryEntry springs = previousSprings(old, r.point, 2 * shapes_[a.shape].spacing);
    if (options_.lensLines > 0 && !found.closedForm) {
      const PlacedBody pa{&shapes_[a.shape], RigidPose{a.rotation(), a.state.position},
                          &impl_->sampler(a.shape)};
      lensRadius(pa.field(), found.other, options_.lensLines, springs, r);
    }
    const Vec3 vRel = mb.at(r.point) - motion[item.a].at(r.point);
    ContactKinematics kin;
    kin.overlap = r.overlap;
    kin.overlapRate = -vRel.dot(r.normal);
    kin.normal = r.normal;
    kin.tangentialVelocity = vRel - vRel.dot(r.normal) * r.normal;
    kin.effectiveRadius = r.effectiveRadius;
    kin.effectiveMass = mStar;
    kin.relativeAngularVelocity = mb.omega - motion[item.a].omega;
    const ContactForce f = evaluate(law, kin, springs.xi, springs.rolling, dt);
    double lub = lubricationForce(lubrication_, -r.overlap, r.effectiveRadius, kin.overlapRate);
    // Guard of the explicit force (the step keeps c dt / m* <= 1/2, stableTimeStep): it never
    // reverses the normal relative velocity within one step.
    if (lub != 0 && dt > 0) lub = std::clamp(lub, -mStar * std::abs(kin.overlapRate) / dt,
                                             mStar * std::abs(kin.overlapRate) / dt);
    if (f.normal == 0 && r.overlap <= 0 && lub == 0) continue;
    RegionResult res;
    res.point = r.point;
    res.lubricationOnB = lub * r.normal;
    res.forceOnB = f.normal * r.normal + f.tangential;
    res.torqueOnB = f.torque;
    res.overlap = r.overlap;
    res.overlapRatio = r.overlap / rSmall;
    res.elastic = storedEnergy(law, r.overlap, r.effectiveRadius);
    res.history = springs;
    res.history.point = r.point;
    out.push_back(res);
  }
  return out;
}

void DemSystem::sumResults(const std::vector<WorkItem>& items,
                           const std::vector<std::vector<RegionResult>>& results) {
  std::fill(force_.begin(), force_.end(), Vec3::Zero());
  std::fill(torque_.begin(), torque_.end(), Vec3::Zero());
  std::fill(contactMoment_.begin(), contactMoment_.end(), Mat3::Zero());
  wallForce_.assign(walls_.size(), Vec3::Zero());
  impl_->history.clear();
  elastic_ = 0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const WorkItem& item = items[k];
    const Vec3 xa = bodies_[item.a].state.position;
    for (const RegionResult& r : results[k]) {
      // Lubrication acts along the normal with no torque, as between spheres (the line of
      // centres); its lever arm would only carry the lateral error of the region point, which
      // spun a sphere squeezed onto a plane up to 5 rad/s. It enters the stresslet in full.
      const Vec3 all = r.forceOnB + r.lubricationOnB;
      force_[item.a] -= all;
      torque_[item.a] -= (r.point - xa).cross(r.forceOnB) + r.torqueOnB;
      contactMoment_[item.a] -= (r.point - xa) * all.transpose();
      if (item.b >= 0) {
        const Vec3 xb = bodies_[item.b].state.position + item.shift;
        force_[item.b] += all;
        torque_[item.b] += (r.point - xb).cross(r.forceOnB) + r.torqueOnB;
        contactMoment_[item.b] += (r.point - xb) * all.transpose();
      } else if (item.wall >= 0) {
        wallForce_[item.wall] += all;
      }
      if (r.lubricationOnB != Vec3::Zero()) ++stats_.lubricated;
      if (r.overlap > 0) {
        ++stats_.contacts;
        stats_.maxOverlapRatio = std::max(stats_.maxOverlapRatio, r.overlapRatio);
        elastic_ += r.elastic;
        impl_->history[item.key].push_back(r.history);
      }
    }
  }
}

NarrowPhaseOptions DemSystem::narrowPhaseOptions(double extraRange) const {
  double range = extraRange, maxSpacing = 0;
  for (const ContactShape& s : shapes_) maxSpacing = std::max(maxSpacing, s.spacing);
  for (const PairLaw& l : laws_) range = std::max(range, l.adhesionRange);
  if (lubrication_.enabled()) range = std::max(range, lubrication_.cutoff);
  // Regions are reported from 0.05 spacings before contact (the linear law's impulse average
  // needs them half a step of approach early: v dt/2 ~ 1e-6 m, far less). Between points the
  // surface dips below the nearest point by ~spacing^2 / (8 R*) (< 0.1 spacing for R* > 1.25
  // spacings), so candidate points are taken 0.3 spacings out and regions whose nearest point
  // is more than 0.25 spacings beyond refineBelow are not refined (NarrowPhase.cc).
  NarrowPhaseOptions npo;
  npo.refineBelow = range + 0.05 * maxSpacing;
  npo.margin = npo.refineBelow + 0.25 * maxSpacing;
  return npo;
}

void DemSystem::computeForces(double dt) {
  const std::vector<Motion> motion = predictMotion(dt);
  const NarrowPhaseOptions npo = narrowPhaseOptions();
  const std::vector<WorkItem> items = gatherWork(npo.margin, impl_->contactPairs);
  stats_ = {};
  stats_.candidatePairs = items.size();
  std::vector<std::vector<RegionResult>> results(items.size());
  tbb::parallel_for(std::size_t(0), items.size(), [&](std::size_t k) {
    results[k] = evaluateWork(items[k], motion, npo, dt);
  });
  // Serial summation in item order: bitwise independent of the thread count.
  sumResults(items, results);
  if (colloids_) addColloidForces();  // DemColloid.cc
}

std::vector<LubricationLink> DemSystem::lubricationLinks(const LubricationOptions& options) {
  if (!options.enabled()) return {};
  if (!finalized_) finalize();  // the level-set samplers of shapes and walls
  const NarrowPhaseOptions npo = narrowPhaseOptions(options.range());
  // Its own Verlet list: a wider margin than the contacts' would rebuild theirs every call.
  const std::vector<WorkItem> items = gatherWork(npo.margin, impl_->lubricationPairs);
  std::vector<std::vector<LubricationLink>> found(items.size());
  tbb::parallel_for(std::size_t(0), items.size(), [&](std::size_t k) {
    const WorkItem& item = items[k];
    for (const ContactRegion& r : itemRegions(item, npo).regions) {
      const double c = lubricationDampingAt(options, -r.overlap, r.effectiveRadius);
      // A link also where only the tangential terms act (their cut-off may exceed the squeeze's).
      const bool tangential =
          options.tangential &&
          tangentialLogFactor(options, -r.overlap, r.effectiveRadius, item.b < 0) > 0;
      if (c > 0 || tangential)
        found[k].push_back({item.a, item.b, item.wall, item.shift, r.normal, r.point, c,
                            -r.overlap, r.effectiveRadius});
    }
  });
  std::vector<LubricationLink> links;  // in item order: independent of the thread count
  for (const auto& f : found) links.insert(links.end(), f.begin(), f.end());
  return links;
}

}  // namespace hfdib::dem

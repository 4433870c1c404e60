#include "solvers/dem/DemSystem.h"

#include "solvers/dem/NarrowPhase.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "engine/Errors.h"
#include "solvers/dem/DemSystemImpl.h"

namespace hfdib::dem {

DemSystem::DemSystem(DemOptions options) : options_(options), impl_(std::make_unique<Impl>()) {
  impl_->contactPairs = PairCache(options_.broadPhaseSkin);
  impl_->colloidPairs = PairCache(options_.broadPhaseSkin);
}

void DemSystem::setLubrication(const LubricationOptions& options) {
  lubrication_ = options;
  finalized_ = false;
}

long DemSystem::broadPhaseRebuilds() const { return impl_->contactPairs.rebuilds(); }
DemSystem::~DemSystem() = default;

int DemSystem::addShape(ContactShape shape) {
  shapes_.push_back(std::move(shape));
  finalized_ = false;
  return static_cast<int>(shapes_.size()) - 1;
}

int DemSystem::addMaterial(const Material& material) {
  if (!(material.density > 0))
    throw InputError("material '" + material.name + "': density must be > 0 (got " +
                     std::to_string(material.density) + ")");
  if (!(material.restitution > 0 && material.restitution <= 1))
    throw InputError("material '" + material.name + "': restitution must be in (0, 1]");
  materials_.push_back(material);
  finalized_ = false;
  return static_cast<int>(materials_.size()) - 1;
}

void DemSystem::setPairLaw(int a, int b, const PairLaw& law) {
  overrides_[{std::min(a, b), std::max(a, b)}] = law;
  finalized_ = false;
}

int DemSystem::addBody(int shape, int material, const Vec3& position, const Quat& orientation,
                       BodyKind kind) {
  if (shape < 0 || shape >= static_cast<int>(shapes_.size()))
    throw InputError("body: no shape with index " + std::to_string(shape));
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw InputError("body: no material with index " + std::to_string(material));
  RigidBody b;
  b.kind = kind;
  b.shape = shape;
  b.material = material;
  const double rho = materials_[material].density;
  b.mass = rho * shapes_[shape].volume;
  b.principalInertia = rho * shapes_[shape].principalMoments;
  if (!(b.mass > 0)) throw InputError("body of shape '" + shapes_[shape].name + "': mass <= 0");
  b.state.position = position;
  b.state.orientation = orientation.normalized();
  // Body-wall springs are keyed by body count + wall (historyKey): move them past the new body.
  const int n = static_cast<int>(bodies_.size());
  if (!impl_->history.empty()) {
    std::unordered_map<std::uint64_t, std::vector<HistoryEntry>> history;
    for (auto& [key, entries] : impl_->history) {
      const int a = static_cast<int>(key >> 36), other = static_cast<int>((key >> 5) & 0x7FFFFFFF);
      const int shift = static_cast<int>(key & 31);
      history.emplace(other >= n ? historyKey(a, other + 1, shift) : key, std::move(entries));
    }
    impl_->history = std::move(history);
  }
  bodies_.push_back(b);
  if (!extForce_.empty()) extForce_.emplace_back(Vec3::Zero());
  if (!extTorque_.empty()) extTorque_.emplace_back(Vec3::Zero());
  force_.emplace_back(Vec3::Zero());
  torque_.emplace_back(Vec3::Zero());
  contactMoment_.emplace_back(Mat3::Zero());
  finalized_ = false;
  return static_cast<int>(bodies_.size()) - 1;
}

std::vector<int> DemSystem::removeBodies(const std::vector<char>& remove) {
  if (remove.size() != bodies_.size())
    throw InputError("DemSystem::removeBodies: one flag per body is needed");
  std::vector<int> index(bodies_.size(), -1);
  int kept = 0;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    if (remove[i]) continue;
    index[i] = kept;
    bodies_[kept] = bodies_[i];
    force_[kept] = force_[i];
    torque_[kept] = torque_[i];
    contactMoment_[kept] = contactMoment_[i];
    if (i < extForce_.size()) extForce_[kept] = extForce_[i];
    if (i < extTorque_.size()) extTorque_[kept] = extTorque_[i];
    ++kept;
  }
  if (kept == static_cast<int>(bodies_.size())) return index;
  bodies_.resize(kept);
  force_.resize(kept);
  torque_.resize(kept);
  contactMoment_.resize(kept);
  if (!extForce_.empty()) extForce_.resize(kept);
  if (!extTorque_.empty()) extTorque_.resize(kept);
  // The springs are keyed by body indices (historyKey): renumber those of kept pairs.
  std::unordered_map<std::uint64_t, std::vector<HistoryEntry>> history;
  for (auto& [key, entries] : impl_->history) {
    const int a = static_cast<int>(key >> 36), b = static_cast<int>((key >> 5) & 0x7FFFFFFF);
    const int shift = static_cast<int>(key & 31);
    const bool wall = b >= static_cast<int>(index.size());  // body-wall keys carry n + wall
    if (a >= static_cast<int>(index.size()) || index[a] < 0) continue;
    if (!wall && index[b] < 0) continue;
    const int nb = wall ? b - static_cast<int>(index.size()) + kept : index[b];
    history.emplace(historyKey(index[a], nb, shift), std::move(entries));
  }
  impl_->history = std::move(history);
  impl_->contactPairs.clear();
  impl_->lubricationPairs.clear();
  impl_->colloidPairs.clear();
  return index;
}

void DemSystem::addWall(const Wall& wall) {
  if (wall.material < 0 || wall.material >= static_cast<int>(materials_.size()))
    throw InputError("wall: no material with index " + std::to_string(wall.material));
  walls_.push_back(wall);
  finalized_ = false;
}

const PairLaw& DemSystem::pairLaw(int a, int b) const {
  return laws_[a * materials_.size() + b];
}

void DemSystem::finalize() {
  const std::size_t m = materials_.size();
  laws_.assign(m * m, PairLaw{});
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) {
      const auto it = overrides_.find({std::min(a, b), std::max(a, b)});
      laws_[a * m + b] = it != overrides_.end() ? it->second
                                                : combine(materials_[a], materials_[b], options_.law);
    }
  impl_->sampled.clear();
  impl_->wallSampler.clear();
  for (const ContactShape& s : shapes_) impl_->sampled.push_back(s.levelSet);
  for (const Wall& w : walls_) {
    impl_->wallSampler.push_back(w.kind == Wall::Kind::LevelSet
                                     ? static_cast<int>(impl_->sampled.size()) : -1);
    if (w.kind == Wall::Kind::LevelSet) impl_->sampled.push_back(w.levelSet);
  }
  impl_->samplers.clear();
  if (colloids_) colloids_->prepare(static_cast<int>(m), shapes_);
  finalized_ = true;
  wrapPeriodic();
  computeForces(0);
}

double DemSystem::stableTimeStep() {
  if (!finalized_) finalize();
  // Kinds of free bodies present (shape, material) with their lightest mass; every pair of kinds
  // (a kind with itself included) and every kind with every wall: the shortest duration wins.
  struct Kind {
    int shape, material;
    double mass;
  };
  std::vector<Kind> kinds;
  for (const RigidBody& b : bodies_) {
    if (!b.movesFreely()) continue;
    auto it = std::find_if(kinds.begin(), kinds.end(), [&](const Kind& k) {
      return k.shape == b.shape && k.material == b.material;
    });
    if (it == kinds.end()) kinds.push_back({b.shape, b.material, b.mass});
    else it->mass = std::min(it->mass, b.mass);
  }
  const double v = options_.referenceSpeed;
  double tc = 1e300;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const double ri = shapes_[kinds[i].shape].boundingRadius, mi = kinds[i].mass;
    for (const Wall& w : walls_)
      tc = std::min(tc, contactDuration(pairLaw(kinds[i].material, w.material), mi, ri, v));
    for (std::size_t j = i; j < kinds.size(); ++j) {
      const double rj = shapes_[kinds[j].shape].boundingRadius, mj = kinds[j].mass;
      tc = std::min(tc, contactDuration(pairLaw(kinds[i].material, kinds[j].material),
                                        mi * mj / (mi + mj), ri * rj / (ri + rj), v));
      if (colloids_)
        tc = std::min(tc, colloids_->oscillationTime(kinds[i].material, kinds[j].material,
                                                     shapes_[kinds[i].shape],
                                                     shapes_[kinds[j].shape], mi * mj / (mi + mj)));
    }
  }
  double dt = tc / options_.stepsPerContact;
  // Lubrication is explicit: its damping c at h_min needs c dt / m* <= 1/2 (stable below 2,
  // accurate to a few % below 1/2) for the lightest body of each kind against a wall (m* = m,
  // R* = its bounding radius: the stiffest case; two such bodies have m/2 and c/4).
  for (const Kind& k : kinds) {
    const double c = lubricationDamping(lubrication_, shapes_[k.shape].boundingRadius);
    if (c > 0) dt = std::min(dt, 0.5 * k.mass / c);
  }
  return dt;
}

void DemSystem::wrapPeriodic() {
  const PeriodicBox& box = options_.box;
  if (!box.any()) return;
  for (RigidBody& b : bodies_)
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) {
        const double l = box.length()[a];
        double& x = b.state.position[a];
        x = box.lo[a] + std::fmod(std::fmod(x - box.lo[a], l) + l, l);
      }
}

void DemSystem::step(double dt) {
  if (!finalized_) finalize();
  const int n = static_cast<int>(bodies_.size());
  auto total = [&](int i) {
    Vec3 f = force_[i] + bodies_[i].mass * options_.gravity;
    if (!extForce_.empty()) f += extForce_[i];
    return f;
  };
  auto totalTorque = [&](int i) { return extTorque_.empty() ? torque_[i] : Vec3(torque_[i] + extTorque_[i]); };
  tbb::parallel_for(0, n, [&](int i) {
    kick(bodies_[i], total(i), totalTorque(i), 0.5 * dt);
    drift(bodies_[i], dt);
  });
  wrapPeriodic();
  computeForces(dt);
  tbb::parallel_for(0, n, [&](int i) { kick(bodies_[i], total(i), totalTorque(i), 0.5 * dt); });
  time_ += dt;
}

int DemSystem::advance(double dtOuter, const std::vector<Vec3>* f, const std::vector<Vec3>* t) {
  if (!finalized_) finalize();
  extForce_ = f ? *f : std::vector<Vec3>{};
  extTorque_ = t ? *t : std::vector<Vec3>{};
  int steps = std::max(1, static_cast<int>(std::ceil(dtOuter / stableTimeStep() - 1e-9)));
  // Nothing for the contact time scale to resolve: one step (exact for the held forces).
  if (steps > 1 && contactFree(dtOuter)) steps = 1;
  meanWallForce_.assign(walls_.size(), Vec3::Zero());
  for (int s = 0; s < steps; ++s) {
    step(dtOuter / steps);
    for (size_t w = 0; w < wallForce_.size() && w < walls_.size(); ++w)
      meanWallForce_[w] += wallForce_[w] / steps;
  }
  return steps;
}

bool DemSystem::contactFree(double dt) const {
  if (colloids_) return false;  // long-range forces: keep resolving them
  const int n = static_cast<int>(bodies_.size());
  const double margin = narrowPhaseOptions().margin;  // computeForces' candidate margin
  // Reach of each body over dt: |v| dt + |a| dt^2 / 2 with the held force and gravity (exact for
  // the translation; the bounding sphere is about the centre, so rotation does not widen it).
  std::vector<Vec3> centres(n);
  std::vector<double> radii(n);
  for (int i = 0; i < n; ++i) {
    const RigidBody& b = bodies_[i];
    double reach = 0;
    if (b.kind == BodyKind::Free) {
      Vec3 a = options_.gravity + force_[i] / b.mass;
      if (!extForce_.empty()) a += extForce_[i] / b.mass;
      reach = b.state.velocity.norm() * dt + 0.5 * a.norm() * dt * dt;
    } else if (b.kind == BodyKind::Prescribed) {
      reach = b.state.velocity.norm() * dt;
    }
    centres[i] = b.state.position;
    radii[i] = shapes_[b.shape].boundingRadius + 1.01 * reach;
  }
  for (const CandidatePair& p : findPairs(centres, radii, margin, options_.box))
    if (bodies_[p.i].movesFreely() || bodies_[p.j].movesFreely()) return false;
  for (int i = 0; i < n; ++i) {
    if (!bodies_[i].movesFreely()) continue;
    for (const Wall& wall : walls_) {
      if (wall.kind != Wall::Kind::Plane) return false;  // level-set walls: not checked here
      if (wall.normal.normalized().dot(centres[i] - wall.point) <= radii[i] + margin) return false;
    }
  }
  return true;
}

double DemSystem::kineticEnergy() const {
  double e = 0;
  for (const RigidBody& b : bodies_)
    if (b.movesFreely()) e += b.kineticEnergy();
  return e;
}

double DemSystem::potentialEnergy() const {
  double e = 0;
  for (const RigidBody& b : bodies_)
    if (b.movesFreely()) e -= b.mass * options_.gravity.dot(b.state.position);
  return e;
}

}  // namespace hfdib::dem

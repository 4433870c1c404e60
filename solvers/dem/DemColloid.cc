// DemSystem: the colloidal forces hook (ColloidModel.h). Called from computeForces after the
// contact forces are summed (only when enableColloids was called); adds the colloidal force and
// torque of every body pair within the cut-off, in pair order.
#include <algorithm>

#include "solvers/dem/DemSystemImpl.h"

namespace hfdib::dem {

ColloidModel& DemSystem::enableColloids(const ColloidOptions& options) {
  colloids_ = std::make_unique<ColloidModel>(options);
  finalized_ = false;
  return *colloids_;
}

void DemSystem::addColloidForces() {
  // Own broad phase with the cut-off as margin (the contact broad phase keeps its margin, so
  // pairs inside the cut-off but not near contact cost no narrow phase): exact radii for spheres,
  // bounding radii otherwise.
  colloidStats_ = {};
  if (!(colloids_->cutoff() > 0)) return;  // no material pair with colloidal parameters
  const int n = static_cast<int>(bodies_.size());
  std::vector<Vec3> centres(n);
  std::vector<double> radii(n);
  for (int i = 0; i < n; ++i) {
    const ContactShape& s = shapes_[bodies_[i].shape];
    centres[i] = bodies_[i].state.position;
    radii[i] = s.sphereRadius > 0 ? std::max(s.sphereRadius, s.boundingRadius) : s.boundingRadius;
  }
  std::vector<ColloidBodyPair> pairs;
  for (const CandidatePair& c :
       impl_->colloidPairs.pairs(centres, radii, colloids_->cutoff(), options_.box)) {
    const RigidBody& a = bodies_[c.i];
    const RigidBody& b = bodies_[c.j];
    if (!a.movesFreely() && !b.movesFreely()) continue;
    if (!colloids_->law(a.material, b.material).active()) continue;
    pairs.push_back({c.i, c.j, a.shape, b.shape, a.material, b.material,
                     RigidPose{a.rotation(), a.state.position},
                     RigidPose{b.rotation(), b.state.position + c.shift}, !a.movesFreely(),
                     !b.movesFreely()});
  }
  const std::vector<ColloidPairForce> forces = colloids_->evaluate(pairs, shapes_);
  // Serial summation in pair order: bitwise independent of the thread count.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const ColloidPairForce& f = forces[k];
    if (!f.interacting) continue;
    const ColloidBodyPair& p = pairs[k];
    force_[p.a] -= f.forceOnB;
    force_[p.b] += f.forceOnB;
    torque_[p.a] += f.torqueOnA;
    torque_[p.b] += f.torqueOnB;
    ++colloidStats_.pairs;
    colloidStats_.samples += f.samples;
    colloidStats_.energy += f.energy;
    if (f.minimumGap < 2 * colloids_->law(p.materialA, p.materialB).minimumGap)
      ++colloidStats_.bonded;
  }
}

}  // namespace hfdib::dem

#include "solvers/coupling/VirtualMass.h"

namespace hfdib::coupling {

void VirtualMass::demLoads(const dem::DemSystem& dem, const std::vector<HydroLoad>& loads,
                           double fluidDensity, std::vector<Vec3>& force,
                           std::vector<Vec3>& torque) {
  const auto& bodies = dem.bodies();
  const Vec3 g = dem.gravity();
  force.resize(loads.size());
  torque.resize(loads.size());
  if (acceleration_.size() != bodies.size()) {
    acceleration_.assign(bodies.size(), Vec3::Zero());
    angularAcceleration_.assign(bodies.size(), Vec3::Zero());
  }
  for (size_t i = 0; i < loads.size(); ++i) {
    const dem::RigidBody& b = bodies[i];
    const double volume = dem.shapes()[b.shape].volume;
    force[i] = loads[i].force - fluidDensity * volume * g;
    torque[i] = loads[i].torque;
    if (!(c_ > 0) || !b.movesFreely()) continue;
    // (m + C rho_f V) dU/dt = F + m g + C rho_f V a*: the DEM adds m g and divides by m.
    const double mv = c_ * fluidDensity * volume, m = b.mass;
    force[i] = m / (m + mv) * (force[i] + mv * (acceleration_[i] - g));
    // Rotation: the fluid inertia of the shape is k I, k = C rho_f / rho_p.
    const double k = mv / m;
    const dem::Mat3 R = b.rotation();
    const Vec3 inertiaAlpha =
        R * b.principalInertia.cwiseProduct(R.transpose() * angularAcceleration_[i]);
    torque[i] = (torque[i] + k * inertiaAlpha) / (1 + k);
    // a* of the next step: the acceleration this load gives, without the contacts. Taken from
    // the velocity change instead, a collision's impulse came back as a force on the next steps
    // (8/9 of it at C = 8) and pumped dense suspensions (phi = 0.3) to blow-up.
    acceleration_[i] = force[i] / m + g;
    angularAcceleration_[i] = R * (R.transpose() * torque[i]).cwiseQuotient(b.principalInertia);
  }
}

void VirtualMass::renumber(const std::vector<int>& previousOf) {
  if (acceleration_.empty()) return;
  std::vector<Vec3> a(previousOf.size(), Vec3::Zero()), alpha(previousOf.size(), Vec3::Zero());
  for (size_t i = 0; i < previousOf.size(); ++i) {
    const int j = previousOf[i];
    if (j < 0 || size_t(j) >= acceleration_.size()) continue;
    a[i] = acceleration_[j];
    alpha[i] = angularAcceleration_[j];
  }
  acceleration_ = std::move(a);
  angularAcceleration_ = std::move(alpha);
}

}  // namespace hfdib::coupling

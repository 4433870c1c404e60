#pragma once
// The loads an explicit body update hands to the DEM, with the virtual mass of Schwarz, Kempe &
// Froehlich (2015, J. Comput. Phys. 281:591): with C the coefficient, C rho_f V (a* - dU/dt) is
// added to each free body's equation, a* the acceleration the previous step's load gave
// (contacts left out), so that
//   (m + C rho_f V) dU/dt = F + m g + C rho_f V a*,
// and likewise for the rotation with the fluid inertia (rho_f / rho_p) I of the body's shape.
// The added terms cancel to O(dt) at a steady or slowly changing motion; contacts act on the
// body's own mass. Shared by the uniform coupling (CoupledSystem) and the adaptive one
// (CompositeBodies).
#include <string>
#include <vector>

#include "engine/Checkpoint.h"

#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/dem/DemSystem.h"

namespace hfdib::coupling {

class VirtualMass {
 public:
  /// coefficient: C (0: the plain explicit update).
  explicit VirtualMass(double coefficient) : c_(coefficient) {}
  double coefficient() const { return c_; }
  /// force[i], torque[i]: body i's hydrodynamic load less the buoyancy, rho_f V g (the DEM adds
  /// m g), with the virtual-mass terms for free bodies when C > 0. Keeps a* for the next step.
  void demLoads(const dem::DemSystem& dem, const std::vector<HydroLoad>& loads,
                double fluidDensity, std::vector<Vec3>& force, std::vector<Vec3>& torque);
  /// The bodies changed: new body i was body previousOf[i] (-1: new, a* = 0).
  void renumber(const std::vector<int>& previousOf);
  /// a* and alpha* in group g of a checkpoint (CouplingCheckpoint.cc).
  void save(CheckpointWriter& out, const std::string& g) const;
  void restore(const CheckpointReader& in, const std::string& g);

 private:
  double c_;
  /// a* and alpha* of each body: the accelerations its last load gave (world frame).
  std::vector<Vec3> acceleration_, angularAcceleration_;
};

}  // namespace hfdib::coupling

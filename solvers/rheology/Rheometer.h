#pragma once
// The virtual Couette rheometer (case.solver = "rheology"): a suspension of free bodies of one
// shape between two parallel plates z = 0 and z = H that move along x at -U/2 and +U/2
// (shear rate gamma = U / H), periodic along x and y, run through the coupled fluid + DEM solver
// (solvers/CoupledRun). The rheometer writes the case's boundary, wall, pour and time keys itself
// from the rheometer.* keys (a case that sets them is refused), starts from the linear velocity
// profile with every body moving and spinning with it, and measures the relative viscosity
// eta_r = eta / (rho_f nu) in two independent ways:
//   wall:      the mean tangential traction of the fluid on the two plates (Newton's law
//              tau = eta gamma), averaged over both plates: eta_r = (tau_bottom - tau_top) /
//              (2 rho_f nu gamma);
//   stresslet: the bulk stress of the suspension, Sigma_xz = eta_f gamma + sum_p S_p,xz / V
//              (Batchelor 1970), with each body's stresslet S_p the symmetric part of the first
//              moment of its immersed-boundary force (coupling::HydroLoad::moment):
//              eta_r = 1 + sum_p S_p,xz / (V rho_f nu gamma); the contact forces' first moments
//              (dem::DemSystem::contactMoments, last DEM sub-step) are added to S_p.
// Both series are averaged over their steady window (MSER truncation, batch-means confidence
// interval; engine/SteadyStatistics.h). Outputs besides the coupled run's: rheology.csv (per
// step) and rheology.json (the result, written atomically).
#include <string>
#include <vector>

#include "engine/Parameters.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/dem/RigidBody.h"
#include "solvers/rheology/Seeding.h"

namespace hfdib::dem {
class DemCase;
}

namespace hfdib::rheology {

/// Declares the rheometer.* keys.
void declareRheometerParameters(ParameterSet& params);

/// The rheometer's geometry and flow, from the rheometer.*, domain.* and fluid.* keys.
struct RheometerSetup {
  double gap = 0;          ///< H, m (domain.size z)
  double lengthX = 0, lengthY = 0;
  double shearRate = 0;    ///< gamma = U / H, 1/s
  double plateSpeed = 0;   ///< U / 2, m/s
  double density = 0;      ///< rho_f, kg/m^3
  double viscosity = 0;    ///< nu, m^2/s
  double strain = 0;       ///< total strain gamma t to run
  /// rheometer.seeding resolved: the bodies are placed by seedByCompression (Seeding.h) into the
  /// built DemCase, not by the [pour.rheometer] table.
  bool compress = false;
  double volume() const { return gap * lengthX * lengthY; }
};

/// Checks the rheometer keys and writes the keys it owns into params: boundary.* (x, y periodic;
/// plates at z_min / z_max moving at -/+ U/2 along x), dem.periodic_x/y and the box, plane DEM
/// walls at the plates, dem.gravity = 0, the pour [pour.rheometer] of rheometer.shape at
/// rheometer.volume_fraction (not with rheometer.seeding = "compress", or "auto" from phi =
/// 0.25: RheometerSetup::compress), and time.end = strain / gamma. Throws InputError naming the key
/// for a key the rheometer owns that the case sets, a missing shape or material, or a case that
/// is not case.solver = "rheology".
RheometerSetup configureRheometer(ParameterSet& params);

/// Relative viscosity from the plates' tractions (x components, Pa).
double wallViscosity(const RheometerSetup& s, double tauBottom, double tauTop);
/// Relative viscosity from the bodies' stresslets (their loads' first moments).
/// Relative viscosity from the bodies' stresslets: the symmetric part of their loads' first
/// moments plus that of their contact forces (the DEM's last evaluation).
double stressletViscosity(const RheometerSetup& s, const std::vector<coupling::HydroLoad>& loads,
                          const std::vector<dem::Mat3>& contactMoments);

/// The bodies of a RheometerSetup::compress case: round(phi Lx Ly H / V) of rheometer.shape and
/// rheometer.material, placed by seedByCompression (rheometer.seed, rheometer.max_tries) and
/// added to the DemCase as rheometer[i]. Throws InputError naming rheometer.volume_fraction.
SeedingResult placeByCompression(dem::DemCase& demCase, const ParameterSet& params,
                                 const RheometerSetup& setup);

}  // namespace hfdib::rheology

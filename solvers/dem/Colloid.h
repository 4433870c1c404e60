#pragma once
// Colloidal (DLVO) force laws between particle surfaces, in SI units (docs/COLLOIDS.md). Kernels
// only: pure functions of the gap h (surface to surface, m); positive forces and pressures are
// repulsive. The evaluation between two bodies is in ColloidPairs.h, the DEM hook in
// ColloidModel.h.
//
// van der Waals (Hamaker constant A, J):
//   plates (Hamaker 1937; Israelachvili, "Intermolecular and Surface Forces", 3rd ed., ch. 13):
//     W(h) = -A / (12 pi h^2)                     energy per unit area, J/m^2
//   spheres, Derjaguin: F = -A a* / (6 h^2), V = -A a* / (6 h), a* = a1 a2 / (a1 + a2)
//   spheres, exact (Hamaker 1937), centre distance r, s = (a1+a2)^2, d = (a1-a2)^2:
//     V = -(A/6) [2 a1 a2/(r^2 - s) + 2 a1 a2/(r^2 - d) + ln((r^2 - s)/(r^2 - d))]
//     F = -dV/dr = -32 A a1^3 a2^3 r / (3 (r^2 - s)^2 (r^2 - d)^2)
//     with r^2 - s = h (h + 2 a1 + 2 a2), r^2 - d = (h + 2 a1)(h + 2 a2) (no cancellation at
//     small h).
//   retarded (Gregory 1981, J. Colloid Interface Sci. 83:138, b = 5.32, lambda ~ 100 nm):
//     spheres V = -(A a*/(6 h)) [1 - (b h/lambda) ln(1 + lambda/(b h))],
//             F = -(A a*/(6 h^2)) lambda / (lambda + b h);
//     plates  W = -A/(12 pi h^2) lambda / (lambda + b h) (the plate law whose Derjaguin
//             integral is Gregory's sphere form).
// Electrical double layer, Debye length 1/kappa, kappa^2 = 2 e^2 N_A 1000 I / (eps_r eps0 kT)
//   (I: ionic strength, mol/L; Russel, Saville & Schowalter, "Colloidal Dispersions", 1989):
//   linear superposition (Bell, Levine & McCartney 1970; Gregory 1975):
//     plates W = 64 n kT g1 g2 / kappa e^(-kappa h), g = tanh(z e psi / (4 kT)),
//            n = 1000 N_A I / z^2 (number density of each ion);
//     spheres F = 128 pi a* n kT g1 g2 / kappa e^(-kappa h)  (= 2 pi a* W: Derjaguin)
//   constant potential (Hogg, Healy & Fuerstenau 1966, Trans. Faraday Soc. 62:1638), x = e^(-kh):
//     plates W = eps kappa [2 psi1 psi2 x - (psi1^2 + psi2^2) x^2] / (1 - x^2)
//     spheres F = 2 pi a* W; V = pi eps a* [2 psi1 psi2 ln((1+x)/(1-x)) + (psi1^2+psi2^2) ln(1-x^2)]
// Regularisation at contact (minimum gap): every law is evaluated at max(h, h_min) (h_min =
// 0.165 nm by default, Israelachvili's "contact" separation), so the force is constant below
// h_min and the stiffness bounded; the DEM contact law takes over at overlap. The energy is
// continued linearly below h_min (consistent with the constant force).
#include <string>

namespace hfdib::dem {

namespace physical {
inline constexpr double boltzmann = 1.380649e-23;          ///< J/K
inline constexpr double elementaryCharge = 1.602176634e-19; ///< C
inline constexpr double vacuumPermittivity = 8.8541878128e-12;  ///< F/m
inline constexpr double avogadro = 6.02214076e23;          ///< 1/mol
}  // namespace physical

enum class VanDerWaalsModel {
  HamakerExact,  ///< spheres: exact Hamaker form; other shapes: plate law (non-retarded)
  Derjaguin,     ///< spheres: -A a*/(6 h^2); other shapes: plate law (non-retarded)
  Retarded,      ///< Gregory (1981) for spheres and plates
};
enum class DoubleLayerModel { LinearSuperposition, ConstantPotential };

/// A symmetric z:z electrolyte.
struct Electrolyte {
  double ionicStrength_molar = 1e-3;  ///< mol/L
  double temperature_K = 298.15;
  double relativePermittivity = 78.5;  ///< of the solvent (water: 78.5 at 25 C)
  int valence = 1;                     ///< z
};

/// kT, J.
double thermalEnergy(const Electrolyte& e);
/// Debye length 1/kappa, m (1:1, 25 C: 9.62 nm at 1 mM).
double debyeLength(const Electrolyte& e);

/// Global settings of the colloidal forces.
struct ColloidOptions {
  Electrolyte electrolyte;
  VanDerWaalsModel vanDerWaals = VanDerWaalsModel::HamakerExact;
  DoubleLayerModel doubleLayer = DoubleLayerModel::LinearSuperposition;
  double retardationWavelength_m = 100e-9;  ///< lambda of the retarded form
  double minimumGap_m = 0.165e-9;           ///< h_min of the regularisation
  double cutoffDebyeLengths = 5;            ///< forces vanish beyond this many Debye lengths...
  double minimumCutoff_m = 0;               ///< ...or beyond this, whichever is larger
};

/// Everything one material pair needs, precomputed (SI).
struct ColloidLaw {
  double hamaker = 0;           ///< A, J (0: no van der Waals)
  double zetaA = 0, zetaB = 0;  ///< surface potentials, V
  double kappa = 0;             ///< inverse Debye length, 1/m
  double kT = 0;                ///< J
  double permittivity = 0;      ///< eps_r eps0, F/m
  double ionDensity = 0;        ///< n, 1/m^3
  double gammaA = 0, gammaB = 0;  ///< tanh(z e psi / 4 kT)
  VanDerWaalsModel vanDerWaals = VanDerWaalsModel::HamakerExact;
  DoubleLayerModel doubleLayer = DoubleLayerModel::LinearSuperposition;
  double lambda = 100e-9;       ///< retardation wavelength, m
  double minimumGap = 0.165e-9; ///< m
  double cutoff = 0;            ///< m
  bool active() const { return hamaker > 0 || (zetaA != 0 && zetaB != 0); }
};

/// The law of a pair of materials with Hamaker constant A (J) and zeta potentials (V).
/// Throws InputError for a negative Hamaker constant or a non-positive ionic strength,
/// temperature, permittivity, valence, minimum gap or cut-off.
ColloidLaw makeColloidLaw(double hamaker_J, double zetaA_V, double zetaB_V,
                          const ColloidOptions& options);

// Plate-plate laws at gap h (m), per unit area; regularised at the minimum gap.
/// Energy per unit area W(h), J/m^2.
double plateEnergy(const ColloidLaw& law, double h);
/// Pressure P(h) = -dW/dh, Pa (repulsive > 0).
double platePressure(const ColloidLaw& law, double h);

// Sphere-sphere laws (radii a1, a2, gap h), regularised at the minimum gap; no cut-off here.
/// Force along the line of centres, N (repulsive > 0).
double sphereForce(const ColloidLaw& law, double a1, double a2, double h);
/// Interaction energy, J.
double sphereEnergy(const ColloidLaw& law, double a1, double a2, double h);
/// |dF/dh| bound at the minimum gap (van der Waals and double layer summed in magnitude), N/m:
/// the stiffest the regularised law gets, for the stable time step.
double sphereStiffnessBound(const ColloidLaw& law, double a1, double a2);

// A sphere (radius a) and a surface at gap h whose mean curvature at the nearest point is H =
// (kappa_1 + kappa_2) / 2 (1/m; > 0 convex towards the sphere, 0 flat, < 0 concave), e.g. a
// level-set wall (a CT scan) where H is the Laplacian of its distance / 2: convex (a H > 1e-3)
// takes the sphere-sphere forms with a2 = 1/H; flat (|a H| <= 1e-3) the sphere-plate limit
// a2 -> infinity: van der Waals exact (Hamaker 1937),
//   F = -2 A a^3 / (3 h^2 (h + 2a)^2),  E = -(A/6) [a/h + a/(h + 2a) + ln(h / (h + 2a))],
// the double layer with a* = a; concave: Derjaguin with a* = a / (1 + a H) (a H capped at -0.9).
// Regularised at the minimum gap like the sphere forms; positive repels.
double sphereSurfaceForce(const ColloidLaw& law, double a, double h, double meanCurvature);
double sphereSurfaceEnergy(const ColloidLaw& law, double a, double h, double meanCurvature);

// The parts on their own, unregularised (tests, docs): h > 0.
double vdwSpherePlateForceHamaker(double hamaker, double a, double h);
double vdwSpherePlateEnergyHamaker(double hamaker, double a, double h);
double vdwSphereForceHamaker(double hamaker, double a1, double a2, double h);
double vdwSphereEnergyHamaker(double hamaker, double a1, double a2, double h);
double vdwSphereForceDerjaguin(double hamaker, double a1, double a2, double h);
double vdwSphereForceRetarded(double hamaker, double a1, double a2, double h, double lambda);
double vdwSphereEnergyRetarded(double hamaker, double a1, double a2, double h, double lambda);
double edlSphereForce(const ColloidLaw& law, double a1, double a2, double h);
double edlSphereEnergy(const ColloidLaw& law, double a1, double a2, double h);

std::string toString(VanDerWaalsModel m);
std::string toString(DoubleLayerModel m);

}  // namespace hfdib::dem

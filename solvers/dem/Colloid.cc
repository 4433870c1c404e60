#include "solvers/dem/Colloid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/Errors.h"

namespace hfdib::dem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGregoryB = 5.32;  // Gregory (1981)

double effectiveRadius(double a1, double a2) { return a1 * a2 / (a1 + a2); }

/// Van der Waals energy per unit area of two half-spaces, unregularised.
double vdwPlateEnergy(const ColloidLaw& l, double h) {
  const double w = -l.hamaker / (12 * kPi * h * h);
  if (l.vanDerWaals != VanDerWaalsModel::Retarded) return w;
  return w * l.lambda / (l.lambda + kGregoryB * h);
}

/// Its pressure -dW/dh.
double vdwPlatePressure(const ColloidLaw& l, double h) {
  if (l.vanDerWaals != VanDerWaalsModel::Retarded) return -l.hamaker / (6 * kPi * h * h * h);
  const double bh = kGregoryB * h;
  return -l.hamaker * l.lambda * (2 * l.lambda + 3 * bh) /
         (12 * kPi * h * h * h * (l.lambda + bh) * (l.lambda + bh));
}

/// Double-layer energy per unit area and its pressure, unregularised.
double edlPlateEnergy(const ColloidLaw& l, double h) {
  const double x = std::exp(-l.kappa * h);
  if (l.doubleLayer == DoubleLayerModel::LinearSuperposition)
    return 64 * l.ionDensity * l.kT * l.gammaA * l.gammaB / l.kappa * x;
  const double s = l.zetaA * l.zetaA + l.zetaB * l.zetaB, p = l.zetaA * l.zetaB;
  return l.permittivity * l.kappa * (2 * p * x - s * x * x) / (1 - x * x);
}

double edlPlatePressure(const ColloidLaw& l, double h) {
  const double x = std::exp(-l.kappa * h);
  if (l.doubleLayer == DoubleLayerModel::LinearSuperposition)
    return 64 * l.ionDensity * l.kT * l.gammaA * l.gammaB * x;
  const double s = l.zetaA * l.zetaA + l.zetaB * l.zetaB, p = l.zetaA * l.zetaB;
  const double d = 1 - x * x;
  return l.permittivity * l.kappa * l.kappa * x * (2 * p * (1 + x * x) - 2 * s * x) / (d * d);
}

double vdwSphereForce(const ColloidLaw& l, double a1, double a2, double h) {
  if (l.hamaker == 0) return 0;
  switch (l.vanDerWaals) {
    case VanDerWaalsModel::HamakerExact: return vdwSphereForceHamaker(l.hamaker, a1, a2, h);
    case VanDerWaalsModel::Derjaguin: return vdwSphereForceDerjaguin(l.hamaker, a1, a2, h);
    default: return vdwSphereForceRetarded(l.hamaker, a1, a2, h, l.lambda);
  }
}

double vdwSphereEnergy(const ColloidLaw& l, double a1, double a2, double h) {
  if (l.hamaker == 0) return 0;
  switch (l.vanDerWaals) {
    case VanDerWaalsModel::HamakerExact: return vdwSphereEnergyHamaker(l.hamaker, a1, a2, h);
    case VanDerWaalsModel::Derjaguin: return -l.hamaker * effectiveRadius(a1, a2) / (6 * h);
    default: return vdwSphereEnergyRetarded(l.hamaker, a1, a2, h, l.lambda);
  }
}

bool hasDoubleLayer(const ColloidLaw& l) { return l.zetaA != 0 && l.zetaB != 0; }

}  // namespace

double thermalEnergy(const Electrolyte& e) { return physical::boltzmann * e.temperature_K; }

double debyeLength(const Electrolyte& e) {
  using namespace physical;
  const double eps = e.relativePermittivity * vacuumPermittivity;
  const double kappa2 = 2 * elementaryCharge * elementaryCharge * avogadro * 1000 *
                        e.ionicStrength_molar / (eps * thermalEnergy(e));
  return 1 / std::sqrt(kappa2);
}

ColloidLaw makeColloidLaw(double hamaker, double zetaA, double zetaB, const ColloidOptions& o) {
  const Electrolyte& e = o.electrolyte;
  auto need = [](bool ok, const std::string& what, double v) {
    if (!ok) throw InputError(fmt::format("colloidal forces: {} (got {})", what, v));
  };
  need(hamaker >= 0, "the Hamaker constant must be >= 0 J", hamaker);
  need(e.ionicStrength_molar > 0, "the ionic strength must be > 0 mol/L", e.ionicStrength_molar);
  need(e.temperature_K > 0, "the temperature must be > 0 K", e.temperature_K);
  need(e.relativePermittivity > 0, "the relative permittivity must be > 0",
       e.relativePermittivity);
  need(e.valence >= 1, "the valence must be >= 1", e.valence);
  need(o.minimumGap_m > 0, "the minimum gap must be > 0 m", o.minimumGap_m);
  need(o.cutoffDebyeLengths > 0, "the cut-off must be > 0 Debye lengths", o.cutoffDebyeLengths);
  need(o.retardationWavelength_m > 0, "the retardation wavelength must be > 0 m",
       o.retardationWavelength_m);
  ColloidLaw l;
  l.hamaker = hamaker;
  l.zetaA = zetaA;
  l.zetaB = zetaB;
  l.kT = thermalEnergy(e);
  l.kappa = 1 / debyeLength(e);
  l.permittivity = e.relativePermittivity * physical::vacuumPermittivity;
  l.ionDensity = 1000 * physical::avogadro * e.ionicStrength_molar / (e.valence * e.valence);
  const double scale = e.valence * physical::elementaryCharge / (4 * l.kT);
  l.gammaA = std::tanh(scale * zetaA);
  l.gammaB = std::tanh(scale * zetaB);
  l.vanDerWaals = o.vanDerWaals;
  l.doubleLayer = o.doubleLayer;
  l.lambda = o.retardationWavelength_m;
  l.minimumGap = o.minimumGap_m;
  l.cutoff = std::max(o.cutoffDebyeLengths / l.kappa, o.minimumCutoff_m);
  need(l.cutoff > l.minimumGap, "the cut-off must exceed the minimum gap", l.cutoff);
  return l;
}

double plateEnergy(const ColloidLaw& l, double h) {
  const double he = std::max(h, l.minimumGap);
  double w = 0;
  if (l.hamaker > 0) w += vdwPlateEnergy(l, he);
  if (hasDoubleLayer(l)) w += edlPlateEnergy(l, he);
  return h < he ? w + platePressure(l, he) * (he - h) : w;
}

double platePressure(const ColloidLaw& l, double h) {
  const double he = std::max(h, l.minimumGap);
  double p = 0;
  if (l.hamaker > 0) p += vdwPlatePressure(l, he);
  if (hasDoubleLayer(l)) p += edlPlatePressure(l, he);
  return p;
}

double sphereForce(const ColloidLaw& l, double a1, double a2, double h) {
  const double he = std::max(h, l.minimumGap);
  return vdwSphereForce(l, a1, a2, he) + edlSphereForce(l, a1, a2, he);
}

double sphereEnergy(const ColloidLaw& l, double a1, double a2, double h) {
  const double he = std::max(h, l.minimumGap);
  const double v = vdwSphereEnergy(l, a1, a2, he) + edlSphereEnergy(l, a1, a2, he);
  return h < he ? v + sphereForce(l, a1, a2, he) * (he - h) : v;
}

double sphereStiffnessBound(const ColloidLaw& l, double a1, double a2) {
  // Central differences of each part at h_min (both parts are monotonic in h, steepest there).
  const double h = l.minimumGap, dh = 1e-3 * h;
  const double kv = std::abs(vdwSphereForce(l, a1, a2, h + dh) -
                             vdwSphereForce(l, a1, a2, h - dh)) / (2 * dh);
  const double ke = std::abs(edlSphereForce(l, a1, a2, h + dh) -
                             edlSphereForce(l, a1, a2, h - dh)) / (2 * dh);
  return kv + ke;
}

double vdwSphereForceHamaker(double A, double a1, double a2, double h) {
  const double r = h + a1 + a2;
  const double rs = h * (h + 2 * (a1 + a2));  // r^2 - (a1 + a2)^2
  const double rd = (h + 2 * a1) * (h + 2 * a2);  // r^2 - (a1 - a2)^2
  const double a3 = a1 * a2 * a1 * a2 * a1 * a2;
  return -32 * A * a3 * r / (3 * rs * rs * rd * rd);
}

double vdwSphereEnergyHamaker(double A, double a1, double a2, double h) {
  const double rs = h * (h + 2 * (a1 + a2));
  const double rd = (h + 2 * a1) * (h + 2 * a2);
  return -(A / 6) * (2 * a1 * a2 / rs + 2 * a1 * a2 / rd + std::log(rs / rd));
}

namespace {
/// van der Waals between curved surfaces of effective radius ae: Derjaguin, and Gregory's
/// retarded form (force N, energy J); the sphere pairs and the sphere-surface forms share them.
double vdwDerjaguinForce(double A, double ae, double h) { return -A * ae / (6 * h * h); }
double vdwDerjaguinEnergy(double A, double ae, double h) { return -A * ae / (6 * h); }
double vdwRetardedForce(double A, double ae, double h, double lambda) {
  return vdwDerjaguinForce(A, ae, h) * lambda / (lambda + kGregoryB * h);
}
double vdwRetardedEnergy(double A, double ae, double h, double lambda) {
  const double u = kGregoryB * h / lambda;
  return vdwDerjaguinEnergy(A, ae, h) * (1 - u * std::log1p(1 / u));
}
}  // namespace

double vdwSphereForceDerjaguin(double A, double a1, double a2, double h) {
  return vdwDerjaguinForce(A, effectiveRadius(a1, a2), h);
}

double vdwSphereForceRetarded(double A, double a1, double a2, double h, double lambda) {
  return vdwRetardedForce(A, effectiveRadius(a1, a2), h, lambda);
}

double vdwSphereEnergyRetarded(double A, double a1, double a2, double h, double lambda) {
  return vdwRetardedEnergy(A, effectiveRadius(a1, a2), h, lambda);
}

namespace {
/// The double layer between curved surfaces of effective radius ae (Derjaguin), N and J.
double edlDerjaguinForce(const ColloidLaw& l, double ae, double h) {
  if (!hasDoubleLayer(l)) return 0;
  return 2 * kPi * ae * edlPlateEnergy(l, h);
}
double edlDerjaguinEnergy(const ColloidLaw& l, double ae, double h) {
  if (!hasDoubleLayer(l)) return 0;
  const double x = std::exp(-l.kappa * h);
  if (l.doubleLayer == DoubleLayerModel::LinearSuperposition)
    return 2 * kPi * ae * 64 * l.ionDensity * l.kT * l.gammaA * l.gammaB / (l.kappa * l.kappa) * x;
  const double s = l.zetaA * l.zetaA + l.zetaB * l.zetaB, p = l.zetaA * l.zetaB;
  return kPi * l.permittivity * ae * (2 * p * std::log((1 + x) / (1 - x)) + s * std::log1p(-x * x));
}

/// Below this |a H| a surface counts as flat (the plate limit of the sphere forms).
constexpr double kFlatCurvature = 1e-3;

/// The effective radius of a sphere against a flat or concave surface, a / (1 + a H), with the
/// concave curvature capped at -0.9 / a (a sphere in a pore of its own size).
double surfaceEffectiveRadius(double a, double H) { return a / (1 + std::max(a * H, -0.9)); }

double vdwSurfaceForce(const ColloidLaw& l, double a, double H, double h) {
  if (l.hamaker == 0) return 0;
  const double ae = surfaceEffectiveRadius(a, H);
  switch (l.vanDerWaals) {
    case VanDerWaalsModel::HamakerExact:
      if (std::abs(a * H) <= kFlatCurvature) return vdwSpherePlateForceHamaker(l.hamaker, a, h);
      return vdwDerjaguinForce(l.hamaker, ae, h);
    case VanDerWaalsModel::Derjaguin: return vdwDerjaguinForce(l.hamaker, ae, h);
    default: return vdwRetardedForce(l.hamaker, ae, h, l.lambda);
  }
}

double vdwSurfaceEnergy(const ColloidLaw& l, double a, double H, double h) {
  if (l.hamaker == 0) return 0;
  const double ae = surfaceEffectiveRadius(a, H);
  switch (l.vanDerWaals) {
    case VanDerWaalsModel::HamakerExact:
      if (std::abs(a * H) <= kFlatCurvature) return vdwSpherePlateEnergyHamaker(l.hamaker, a, h);
      return vdwDerjaguinEnergy(l.hamaker, ae, h);
    case VanDerWaalsModel::Derjaguin: return vdwDerjaguinEnergy(l.hamaker, ae, h);
    default: return vdwRetardedEnergy(l.hamaker, ae, h, l.lambda);
  }
}
}  // namespace

double edlSphereForce(const ColloidLaw& l, double a1, double a2, double h) {
  return edlDerjaguinForce(l, effectiveRadius(a1, a2), h);
}

double edlSphereEnergy(const ColloidLaw& l, double a1, double a2, double h) {
  return edlDerjaguinEnergy(l, effectiveRadius(a1, a2), h);
}

double vdwSpherePlateForceHamaker(double A, double a, double h) {
  const double s = h + 2 * a;
  return -2 * A * a * a * a / (3 * h * h * s * s);
}

double vdwSpherePlateEnergyHamaker(double A, double a, double h) {
  return -(A / 6) * (a / h + a / (h + 2 * a) + std::log(h / (h + 2 * a)));
}

double sphereSurfaceForce(const ColloidLaw& l, double a, double h, double H) {
  const double he = std::max(h, l.minimumGap);
  if (a * H > kFlatCurvature) return sphereForce(l, a, 1 / H, h);
  return vdwSurfaceForce(l, a, H, he) + edlDerjaguinForce(l, surfaceEffectiveRadius(a, H), he);
}

double sphereSurfaceEnergy(const ColloidLaw& l, double a, double h, double H) {
  if (a * H > kFlatCurvature) return sphereEnergy(l, a, 1 / H, h);
  const double he = std::max(h, l.minimumGap);
  const double v =
      vdwSurfaceEnergy(l, a, H, he) + edlDerjaguinEnergy(l, surfaceEffectiveRadius(a, H), he);
  return h < he ? v + sphereSurfaceForce(l, a, he, H) * (he - h) : v;
}

std::string toString(VanDerWaalsModel m) {
  return m == VanDerWaalsModel::HamakerExact ? "hamaker"
         : m == VanDerWaalsModel::Derjaguin  ? "derjaguin"
                                             : "retarded";
}

std::string toString(DoubleLayerModel m) {
  return m == DoubleLayerModel::LinearSuperposition ? "linear_superposition" : "constant_potential";
}

}  // namespace hfdib::dem

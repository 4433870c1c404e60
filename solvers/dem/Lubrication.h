#pragma once
// Sub-grid lubrication: the normal squeeze force between near-contacting surfaces that the fluid
// grid cannot resolve once their gap falls below about one cell.
//
// Leading term of the squeeze flow between two curved surfaces with effective radius R* at gap h
// approaching at speed v_n (Brenner 1961 for a sphere and a plane, R* = a; Jeffrey & Onishi
// 1984 / Kim & Karrila 1991 sec. 9 for two spheres, R* = a1 a2 / (a1 + a2)):
//   F = 6 pi mu R*^2 v_n / h.
// The resolved flow already carries the part down to the cut-off gap h_c (about one cell), so
// only the difference is added (the correction of Kempe & Froehlich / Brandle de Motta et al.
// 2013, J. Comput. Phys. 235:1-25 ... used in resolved suspension rheology, Gallier et al. 2014):
//   F = 6 pi mu R*^2 v_n (1 / max(h, h_min) - 1 / h_c),  h < h_c,
// saturated below h_min (roughness; in contact h < 0 the force stays at its h_min value), zero
// beyond h_c. Dissipative: the force opposes the normal relative velocity, both ways. It acts
// along the region's normal without a torque (exact for spheres; the squeeze torque of a
// non-spherical pair is neglected). The tangential (log 1/h) terms are in GapResistance.h.
#include <algorithm>
#include <numbers>

namespace hfdib::dem {

struct LubricationOptions {
  double dynamicViscosity = 0;  ///< mu, Pa s; 0: off
  double cutoff = 0;     ///< h_c, m (about one fluid cell)
  double minGap = 0.005; ///< h_min as a fraction of R*
  /// Also the tangential and rotational log terms (GapResistance.h); only the coupling's
  /// implicit update applies them.
  bool tangential = false;
  /// Their cut-off h_t between a body and a wall, m (0: the normal cut-off). The resolved flow
  /// carries the tangential resistance closer to contact than the squeeze (docs/VALIDATION.md,
  /// sliding sphere).
  double tangentialCutoff = 0;
  /// Their cut-off between two bodies, m (0: tangentialCutoff). The forcing's fade between two
  /// surfaces frees more of the gap than at a wall, so the resolved flow gives up the
  /// tangential resistance further out (docs/VALIDATION.md, two spheres sliding and rolling).
  double pairTangentialCutoff = 0;
  bool enabled() const { return dynamicViscosity > 0 && cutoff > 0; }
  /// h_t for a gap with a wall (wall = true) or between two bodies.
  double tangentialCutoffFor(bool wall) const {
    const double t = tangentialCutoff > 0 ? tangentialCutoff : cutoff;
    return !wall && pairTangentialCutoff > 0 ? pairTangentialCutoff : t;
  }
  /// The widest gap that takes any sub-grid load.
  double range() const {
    return tangential ? std::max({cutoff, tangentialCutoffFor(true), tangentialCutoffFor(false)})
                      : cutoff;
  }
};

/// The damping c = dF/dv_n (N s/m) of a surface pair at gap h (negative: in contact); 0 beyond
/// the cut-off.
inline double lubricationDampingAt(const LubricationOptions& o, double gap,
                                   double effectiveRadius) {
  if (!o.enabled() || gap >= o.cutoff || !(effectiveRadius > 0)) return 0;
  const double h = std::max(gap, o.minGap * effectiveRadius);
  if (h >= o.cutoff) return 0;
  return 6 * std::numbers::pi * o.dynamicViscosity * effectiveRadius * effectiveRadius *
         (1 / h - 1 / o.cutoff);
}

/// Force on B along the normal from A to B (positive: pushes B away) for a gap h (negative: in
/// contact) and approach speed v_n (positive: approaching).
inline double lubricationForce(const LubricationOptions& o, double gap, double effectiveRadius,
                               double approachSpeed) {
  return lubricationDampingAt(o, gap, effectiveRadius) * approachSpeed;
}

/// Largest lubrication damping coefficient dF/dv_n of a surface pair (at h_min), N s/m.
inline double lubricationDamping(const LubricationOptions& o, double effectiveRadius) {
  if (!o.enabled()) return 0;
  const double h = o.minGap * effectiveRadius;
  return h < o.cutoff
             ? 6 * std::numbers::pi * o.dynamicViscosity * effectiveRadius * effectiveRadius *
                   (1 / h - 1 / o.cutoff)
             : 0.0;
}

}  // namespace hfdib::dem

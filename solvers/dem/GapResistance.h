#pragma once
// The sub-grid resistance of a lubricated gap to tangential motion and rotation: the leading
// logarithmic terms of the two-sphere resistance functions Y^A, Y^B, Y^C (Jeffrey & Onishi 1984,
// J. Fluid Mech. 139:261; Kim & Karrila 1991, ch. 11), with a plane wall as the limit of an
// infinite second sphere (Goldman, Cox & Brenner 1967, Chem. Eng. Sci. 22:637: for a sphere of
// radius a translating at U along a wall at gap d, F = -6 pi mu a U (8/15) ln(a/d) + O(1),
// T = 8 pi mu a^2 U (1/10) ln(a/d); rotating at Omega, F = 6 pi mu a^2 Omega (2/15) ln(a/d),
// T = -8 pi mu a^3 Omega (2/5) ln(a/d)).
//
// Only the part of the gap the fluid grid does not resolve is added, as for the normal squeeze
// (Lubrication.h): the log factor is L = ln(h_t / max(h, h_min)) below the cut-off h_t, 0 beyond
// (h_t: LubricationOptions::tangentialCutoffFor, one for walls and one between bodies).
// For sphere alpha of radius a with unit normal n towards the other body (radius a_o,
// lambda = a_o / a, R* = a a_o / (a + a_o)), relative velocity dU = U_alpha - U_o and
// P = I - n n^T:
//   F_alpha = -L [k_A P dU - n x (g_alpha Omega_alpha + g_o Omega_o)],
//   T_alpha = -L [g_alpha n x dU + P (c_alpha Omega_alpha + c_ao Omega_o)],
//   k_A = 6 pi mu R* (4/15) (2 + lambda + 2 lambda^2) / (1 + lambda)^2       (Y^A_11),
//   g_alpha = (4/5) pi mu a^2 lambda (4 + lambda) / (1 + lambda)^2             (Y^B_11),
//   c_alpha = (16/5) pi mu a^3 lambda / (1 + lambda)                           (Y^C_11),
//   c_ao = (4/5) pi mu R*^2 (a + a_o),
// g_o being the other sphere's g. The cross term c_ao follows from the others, since a pair
// in contact moving as one rigid body feels no singular load; the unit test checks that for
// all six rigid motions, the symmetry of the resistance (reciprocity) and the wall limit.
// For non-spherical bodies the radii are those of the bounding spheres: an approximation.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "solvers/dem/Lubrication.h"

namespace hfdib::dem {

using Mat12 = Eigen::Matrix<double, 12, 12>;

/// L = ln(h_t / max(h, h_min R*)) for a gap h below the cut-off h_t (of a gap with a wall or
/// between two bodies), 0 beyond (or when off).
inline double tangentialLogFactor(const LubricationOptions& o, double gap, double effectiveRadius,
                                  bool wall) {
  const double cutoff = o.tangentialCutoffFor(wall);
  if (!o.enabled() || gap >= cutoff || !(effectiveRadius > 0)) return 0;
  const double h = std::max(gap, o.minGap * effectiveRadius);
  return h < cutoff ? std::log(cutoff / h) : 0.0;
}

namespace detail {

inline Eigen::Matrix3d cross(const Eigen::Vector3d& n) {
  Eigen::Matrix3d m;
  m << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return m;
}

/// g of a sphere of radius a whose partner has radius a_o (infinite: a wall).
inline double rotationCoupling(double mu, double a, double ao) {
  if (std::isinf(ao)) return 0.8 * std::numbers::pi * mu * a * a;
  const double l = ao / a;
  return 0.8 * std::numbers::pi * mu * a * a * l * (4 + l) / ((1 + l) * (1 + l));
}

/// c of a sphere of radius a whose partner has radius a_o (infinite: a wall).
inline double spinResistance(double mu, double a, double ao) {
  const double share = std::isinf(ao) ? 1.0 : (ao / a) / (1 + ao / a);
  return 3.2 * std::numbers::pi * mu * a * a * a * share;
}

}  // namespace detail

/// The resistance R of a gap between body A (radius radiusA) and body B (radiusB; infinity: a
/// plane wall), unit normal n from A to B, log factor L (tangentialLogFactor): the load the gap
/// exerts, (F_A, T_A, F_B, T_B) = -R (U_A, Omega_A, U_B, Omega_B), torques about the centres.
/// Between two bodies R is symmetric and positive semi-definite. For a wall the B rows and the
/// Omega_B columns are zero: the wall's translation enters through the U_B columns only.
inline Mat12 tangentialResistance(double mu, double radiusA, double radiusB,
                                  const Eigen::Vector3d& n, double logFactor) {
  Mat12 r = Mat12::Zero();
  if (!(logFactor > 0)) return r;
  const double pi = std::numbers::pi, a = radiusA, b = radiusB;
  const bool wall = std::isinf(b);
  const double l = wall ? std::numeric_limits<double>::infinity() : b / a;
  const double rStar = wall ? a : a * b / (a + b);
  const double shape = wall ? 8.0 / 15.0 : (4.0 / 15.0) * (2 + l + 2 * l * l) / ((1 + l) * (1 + l));
  const double kA = 6 * pi * mu * rStar * shape;
  const double gA = detail::rotationCoupling(mu, a, b);
  const double cA = detail::spinResistance(mu, a, b);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose(), N = detail::cross(n);
  // Rows of A (force, torque) against the columns (U_A, Omega_A, U_B, Omega_B).
  r.block<3, 3>(0, 0) = kA * P;
  r.block<3, 3>(0, 3) = -gA * N;
  r.block<3, 3>(0, 6) = -kA * P;
  r.block<3, 3>(3, 0) = gA * N;
  r.block<3, 3>(3, 3) = cA * P;
  r.block<3, 3>(3, 6) = -gA * N;
  if (!wall) {
    // B sees the normal -n and the relative velocity U_B - U_A.
    const double gB = detail::rotationCoupling(mu, b, a);
    const double cB = detail::spinResistance(mu, b, a);
    const double cAB = 0.8 * pi * mu * rStar * rStar * (a + b);
    r.block<3, 3>(0, 9) = -gB * N;
    r.block<3, 3>(3, 9) = cAB * P;
    r.block<3, 3>(6, 0) = -kA * P;
    r.block<3, 3>(6, 3) = gA * N;
    r.block<3, 3>(6, 6) = kA * P;
    r.block<3, 3>(6, 9) = gB * N;
    r.block<3, 3>(9, 0) = gB * N;
    r.block<3, 3>(9, 3) = cAB * P;
    r.block<3, 3>(9, 6) = -gB * N;
    r.block<3, 3>(9, 9) = cB * P;
  }
  return logFactor * r;
}

}  // namespace hfdib::dem

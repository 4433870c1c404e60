#pragma once
// Solid volume fraction of a cubic cell cut by a plane: the sub-cell indicator of the HFDIB
// coupling (lambda = 0 fluid, 1 solid).
//
// For the unit cube [0,1]^3 and the half-space n . x <= alpha with n_i > 0, inclusion-exclusion
// over the 8 vertices v in {0,1}^3 gives the exact volume
//   V(alpha) = sum_v (-1)^(v1+v2+v3) max(0, alpha - n . v)^3 / (6 n1 n2 n3)
// (the volume under a plane is the third finite difference of the cubic ramp; e.g. Scardovelli &
// Zaleski 2000, J. Comput. Phys. 164:228, who give the equivalent case-by-case form). Negative
// components are mirrored (V depends on |n_i| once alpha is measured from the cell centre), and
// components below 1e-4 are raised to it: the error is below 1e-4 of the cell volume, the
// cancellation error of the sum about 1e-16 / (6e-4^2) ~ 1e-9.
//
// The cell is a cube of edge h centred where the body's signed distance is phi (negative inside)
// with outward unit normal n: the solid is n . (x - c) <= -phi.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace hfdib::coupling {

/// Fraction of a cube of edge h centred at distance phi (signed, negative inside the solid) from
/// a plane with outward unit normal n that lies inside the solid.
inline double planeCutFraction(const Eigen::Vector3d& n, double phi, double h) {
  constexpr double kMin = 1e-4;
  double m[3];
  double l1 = 0;
  for (int a = 0; a < 3; ++a) {
    m[a] = std::max(std::abs(n[a]), kMin);
    l1 += m[a];
  }
  const double norm = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
  // Plane in unit-cube coordinates y = (x - c)/h + 1/2: m . y <= alpha.
  const double alpha = 0.5 * l1 - phi / h * norm;
  if (alpha <= 0) return 0;
  if (alpha >= l1) return 1;
  double sum = 0;
  for (int v = 0; v < 8; ++v) {
    const double s = alpha - ((v & 1) ? m[0] : 0) - ((v & 2) ? m[1] : 0) - ((v & 4) ? m[2] : 0);
    if (s <= 0) continue;
    const int parity = ((v & 1) + ((v >> 1) & 1) + ((v >> 2) & 1)) & 1;
    sum += (parity ? -1.0 : 1.0) * s * s * s;
  }
  return std::clamp(sum / (6 * m[0] * m[1] * m[2]), 0.0, 1.0);
}

/// Solid fraction of a cube of edge s centred at distance d from the centre of a sphere of
/// radius R (the direction r / d): the plane cut at the signed distance with the curvature shift
/// d - R + s^2 / (12 R) (the HFDIB indicator's), 1 deeper than half a diagonal inside, 0 beyond
/// it outside.
inline double sphereCellFraction(const Eigen::Vector3d& r, double d, double R, double s) {
  const double phi = d - R + (2 / R) * s * s / 24, reach = 0.5 * std::sqrt(3.0) * s;
  if (phi >= reach) return 0.0;
  if (phi <= -reach || d == 0) return 1.0;
  return planeCutFraction(r / d, phi, s);
}

}  // namespace hfdib::coupling

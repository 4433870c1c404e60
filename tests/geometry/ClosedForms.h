#pragma once
// Closed-form references for the geometry tests (independent of geometry/: written from the
// formulas, not from the library). Per unit density; body frame; z the symmetry axis.
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace hfdib::test {

struct ClosedForm {
  double volume;            // m^3
  Eigen::Vector3d inertia;  // principal moments about the centroid, per unit density, m^5
};

/// Sphere: V = 4/3 pi R^3, I = 2/5 V R^2.
inline ClosedForm sphereClosedForm(double r) {
  const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return {v, Eigen::Vector3d::Constant(0.4 * v * r * r)};
}

/// Ellipsoid, semi-axes a, b, c: V = 4/3 pi a b c, I_x = V (b^2 + c^2) / 5 (cyclic).
inline ClosedForm ellipsoidClosedForm(double a, double b, double c) {
  const double v = 4.0 / 3.0 * std::numbers::pi * a * b * c;
  return {v, {v * (b * b + c * c) / 5, v * (a * a + c * c) / 5, v * (a * a + b * b) / 5}};
}

/// Solid cylinder, radius R, length L along z: V = pi R^2 L, I_z = V R^2 / 2,
/// I_x = I_y = V (3 R^2 + L^2) / 12.
inline ClosedForm cylinderClosedForm(double r, double length) {
  const double v = std::numbers::pi * r * r * length;
  const double ix = v * (3 * r * r + length * length) / 12;
  return {v, {ix, ix, 0.5 * v * r * r}};
}

/// Box with full side lengths a, b, c: V = a b c, I_x = V (b^2 + c^2) / 12 (cyclic).
inline ClosedForm boxClosedForm(double a, double b, double c) {
  const double v = a * b * c;
  return {v, {v * (b * b + c * c) / 12, v * (a * a + c * c) / 12, v * (a * a + b * b) / 12}};
}

/// Spherocylinder (capsule), radius r, cylinder length L along z. Cylinder mass m_c = pi r^2 L,
/// hemisphere mass m_h = 2/3 pi r^3 (each, centroid 3r/8 from its flat face):
/// I_z = m_c r^2 / 2 + 2 (2/5 m_h r^2),
/// I_x = m_c (L^2/12 + r^2/4) + 2 m_h (2 r^2/5 + L^2/4 + 3 L r / 8) (parallel-axis theorem).
inline ClosedForm spherocylinderClosedForm(double r, double length) {
  const double mc = std::numbers::pi * r * r * length;
  const double mh = 2.0 / 3.0 * std::numbers::pi * r * r * r;
  const double iz = 0.5 * mc * r * r + 2 * 0.4 * mh * r * r;
  const double ix = mc * (length * length / 12 + r * r / 4) +
                    2 * mh * (0.4 * r * r + length * length / 4 + 3 * length * r / 8);
  return {mc + 2 * mh, {ix, ix, iz}};
}

/// Steiner formula for a convex core K dilated by a ball of radius e:
/// V = V_K + S_K e + M_K e^2 + 4/3 pi e^3 (M_K: integral of mean curvature).
/// Rounded box: core sides a, b, c: S = 2(ab + bc + ca), M = pi (a + b + c).
inline double roundedBoxVolume(double a, double b, double c, double e) {
  return a * b * c + 2 * (a * b + b * c + c * a) * e + std::numbers::pi * (a + b + c) * e * e +
         4.0 / 3.0 * std::numbers::pi * e * e * e;
}
/// Rounded cylinder: core radius rho, length l: S = 2 pi rho^2 + 2 pi rho l, M = pi l + pi^2 rho.
inline double roundedCylinderVolume(double rho, double l, double e) {
  const double pi = std::numbers::pi;
  return pi * rho * rho * l + (2 * pi * rho * rho + 2 * pi * rho * l) * e +
         (pi * l + pi * pi * rho) * e * e + 4.0 / 3.0 * pi * e * e * e;
}

/// Superquadric volume (Jaklic, Leonardis & Solina 2000, eq. 2.60):
/// V = 2 a b c e1 e2 B(e1/2 + 1, e1) B(e2/2, e2/2), B the beta function.
inline double superquadricVolume(double a, double b, double c, double e1, double e2) {
  auto beta = [](double x, double y) {
    return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
  };
  return 2 * a * b * c * e1 * e2 * beta(e1 / 2 + 1, e1) * beta(e2 / 2, e2 / 2);
}

/// Observed convergence order from errors at resolutions n1 < n2: log(e1/e2) / log(n2/n1).
inline double observedOrder(double error1, double error2, double n1, double n2) {
  return std::log(error1 / error2) / std::log(n2 / n1);
}

}  // namespace hfdib::test

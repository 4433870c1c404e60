// Signed-distance kernels of the analytic shapes.
#include "geometry/ShapeDistance.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hfdib::sdf {
namespace {

double robustLength(double a, double b) { return std::hypot(a, b); }
double robustLength(double a, double b, double c) { return std::hypot(a, b, c); }

/// Root of F(s) = sum_i (r_i z_i / (s + r_i))^2 - 1 = 0 (r_last = 1) bracketed as in Eberly
/// 2013 (GetRoot): s0 = z_last - 1 (F >= 0), s1 = 0 or |r z| - 1 (F <= 0). F is decreasing and
/// convex there, so Newton's method started at s0 climbs monotonically to the root (~5-10 steps
/// instead of Eberly's ~50-1000 bisections); bisection only as a fallback.
template <int N>
double ellipsoidRoot(const std::array<double, N>& r, const std::array<double, N>& z, double g) {
  std::array<double, N> n;
  for (int i = 0; i < N; ++i) n[i] = r[i] * z[i];
  double s0 = z[N - 1] - 1.0;
  double s1 = 0.0;
  if (g >= 0) {
    s1 = (N == 2) ? robustLength(n[0], n[1]) - 1.0 : robustLength(n[0], n[1], n[2]) - 1.0;
  }
  auto value = [&](double s, double* slope) {
    double f = -1.0, df = 0.0;
    for (int i = 0; i < N; ++i) {
      const double ratio = n[i] / (s + r[i]);
      f += ratio * ratio;
      df -= 2.0 * ratio * ratio / (s + r[i]);
    }
    *slope = df;
    return f;
  };
  double s = s0;
  for (int iter = 0; iter < 60; ++iter) {
    double slope = 0;
    const double f = value(s, &slope);
    if (f <= 0.0 || slope >= 0.0) return s;
    const double next = std::min(s - f / slope, s1);
    if (next - s <= 1e-14 * std::max(1.0, std::abs(s))) return next;
    s = next;
  }
  for (int iter = 0; iter < 2200; ++iter) {  // fallback: Eberly's bisection
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    double slope = 0;
    const double gs = value(s, &slope);
    if (gs > 0)
      s0 = s;
    else if (gs < 0)
      s1 = s;
    else
      break;
  }
  return s;
}

/// Distance from (y0, y1) >= 0 to the ellipse with semi-axes e0 >= e1 > 0.
double ellipseDistance(double e0, double e1, double y0, double y1) {
  if (y1 > 0) {
    if (y0 > 0) {
      const double z0 = y0 / e0, z1 = y1 / e1;
      const double g = z0 * z0 + z1 * z1 - 1.0;
      if (g == 0) return 0.0;
      const double r0 = (e0 / e1) * (e0 / e1);
      const double sbar = ellipsoidRoot<2>({r0, 1.0}, {z0, z1}, g);
      const double x0 = r0 * y0 / (sbar + r0), x1 = y1 / (sbar + 1.0);
      return std::hypot(x0 - y0, x1 - y1);
    }
    return std::abs(y1 - e1);
  }
  const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    const double x0 = e0 * xde0, x1 = e1 * std::sqrt(1.0 - xde0 * xde0);
    return std::hypot(x0 - y0, x1);
  }
  return std::abs(y0 - e0);
}

/// Distance from y >= 0 (componentwise) to the ellipsoid with semi-axes e0 >= e1 >= e2 > 0.
double ellipsoidDistance(const std::array<double, 3>& e, const std::array<double, 3>& y) {
  if (y[2] > 0) {
    if (y[1] > 0) {
      if (y[0] > 0) {
        const std::array<double, 3> z{y[0] / e[0], y[1] / e[1], y[2] / e[2]};
        const double g = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] - 1.0;
        if (g == 0) return 0.0;
        const std::array<double, 3> r{(e[0] / e[2]) * (e[0] / e[2]), (e[1] / e[2]) * (e[1] / e[2]),
                                      1.0};
        const double sbar = ellipsoidRoot<3>(r, z, g);
        double d2 = 0;
        for (int i = 0; i < 3; ++i) {
          const double xi = r[i] * y[i] / (sbar + r[i]);
          d2 += (xi - y[i]) * (xi - y[i]);
        }
        return std::sqrt(d2);
      }
      return ellipseDistance(e[1], e[2], y[1], y[2]);
    }
    if (y[0] > 0) return ellipseDistance(e[0], e[2], y[0], y[2]);
    return std::abs(y[2] - e[2]);
  }
  const double denom0 = e[0] * e[0] - e[2] * e[2], denom1 = e[1] * e[1] - e[2] * e[2];
  const double numer0 = e[0] * y[0], numer1 = e[1] * y[1];
  if (numer0 < denom0 && numer1 < denom1) {
    const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
    const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
    if (discr > 0) {
      const double x0 = e[0] * xde0, x1 = e[1] * xde1, x2 = e[2] * std::sqrt(discr);
      return std::sqrt((x0 - y[0]) * (x0 - y[0]) + (x1 - y[1]) * (x1 - y[1]) + x2 * x2);
    }
  }
  return ellipseDistance(e[0], e[1], y[0], y[1]);
}

}  // namespace

double sphere(const Vec3& p, double radius) { return p.norm() - radius; }

double ellipsoid(const Vec3& p, const Vec3& semiAxes) {
  // Sort the axes descending and carry the point's coordinates along (abs: symmetry).
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return semiAxes[a] > semiAxes[b]; });
  std::array<double, 3> e, y;
  double f = 0;
  for (int i = 0; i < 3; ++i) {
    e[i] = semiAxes[order[i]];
    y[i] = std::abs(p[order[i]]);
    f += (y[i] / e[i]) * (y[i] / e[i]);
  }
  const double d = ellipsoidDistance(e, y);
  return f < 1.0 ? -d : d;
}

double spherocylinder(const Vec3& p, double radius, double cylinderLength) {
  const Vec3 q(p.x(), p.y(), std::max(std::abs(p.z()) - 0.5 * cylinderLength, 0.0));
  return q.norm() - radius;
}

double roundedCylinder(const Vec3& p, double radius, double thickness, double edgeRadius) {
  const double qr = std::hypot(p.x(), p.y()) - (radius - edgeRadius);
  const double qz = std::abs(p.z()) - (0.5 * thickness - edgeRadius);
  const double outside = std::hypot(std::max(qr, 0.0), std::max(qz, 0.0));
  return std::min(std::max(qr, qz), 0.0) + outside - edgeRadius;
}

double roundedBox(const Vec3& p, const Vec3& halfExtents, double edgeRadius) {
  const Vec3 q = p.cwiseAbs() - (halfExtents - Vec3::Constant(edgeRadius));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - edgeRadius;
}

double superquadricRadial(const Vec3& p, const Vec3& semiAxes, double e1, double e2) {
  const double r = p.norm();
  if (r == 0) return -semiAxes.minCoeff();
  const double xy = std::pow(std::abs(p.x() / semiAxes.x()), 2.0 / e2) +
                    std::pow(std::abs(p.y() / semiAxes.y()), 2.0 / e2);
  const double f = std::pow(xy, e2 / e1) + std::pow(std::abs(p.z() / semiAxes.z()), 2.0 / e1);
  return r * (1.0 - std::pow(f, -0.5 * e1));
}

}  // namespace hfdib::sdf

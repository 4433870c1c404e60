#include "solvers/dem/NarrowPhase.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace hfdib::dem {
namespace {

struct Candidate {
  Vec3 world;
  double distance;  // in the other's field
  double area;
};

/// Penetrating points of a region (weights: area x depth).
struct Spread {
  Vec3 weightedSum = Vec3::Zero();  // sum a_i d_i x_i
  double weight = 0;                // sum a_i d_i
  double area = 0;                  // sum a_i
  std::vector<Vec3> points;         // penetrating candidates, world
  std::vector<double> depths;       // their penetrations d_i
  std::vector<double> areas;        // their areas a_i
  void add(const Spread& o) {
    weightedSum += o.weightedSum;
    weight += o.weight;
    area += o.area;
    points.insert(points.end(), o.points.begin(), o.points.end());
    depths.insert(depths.end(), o.depths.begin(), o.depths.end());
    areas.insert(areas.end(), o.areas.begin(), o.areas.end());
  }
};

/// One side's view of a region: the deepest point of the body's surface in the other's field.
struct SideRegion {
  Vec3 deepest = Vec3::Zero();  // world, on the body's surface
  double distance = 0;          // other's distance there (negative: penetrating)
  Spread spread;
  int count = 0;
};

std::vector<Candidate> gatherCandidates(const PlacedBody& a, const DistanceField& other,
                                        const Vec3& otherCentre, double otherRadius,
                                        double margin) {
  std::vector<Candidate> out;
  const ContactShape& shape = *a.shape;
  for (const PointCluster& c : shape.clusters) {
    const Vec3 cw = a.pose.toWorld(c.centre);
    if (otherRadius > 0 && (cw - otherCentre).norm() > otherRadius + c.radius + margin) continue;
    // Screening with the trilinear distance (8 voxels instead of 27); its error, ~h^2/(8R) (a
    // few % of h for R >= 4 h), is covered by a slack of a quarter voxel. 1-Lipschitz: no point
    // of the cluster is closer than the centre's distance minus the cluster radius.
    const double slack = 0.25 * other.voxelSize();
    if (other.screeningDistance(cw) > c.radius + margin + slack) continue;
    for (int i = c.begin; i < c.end; ++i) {
      const Vec3 w = a.pose.toWorld(shape.points[i].position_m);
      if (other.screeningDistance(w) > margin + slack) continue;
      const double d = other.distance(w);
      if (d < margin) out.push_back({w, d, shape.points[i].area_m2});
    }
  }
  return out;
}

/// Groups candidates linked within `link` (union-find; the candidate sets are small).
std::vector<std::vector<int>> groupCandidates(const std::vector<Candidate>& cands, double link) {
  const int n = static_cast<int>(cands.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double link2 = link * link;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((cands[i].world - cands[j].world).squaredNorm() < link2) {
        const int ri = find(i), rj = find(j);
        if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
      }
  std::vector<std::vector<int>> groups;
  std::vector<int> groupOf(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (groupOf[r] < 0) {
      groupOf[r] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[groupOf[r]].push_back(i);
  }
  return groups;
}

Vec3 projectOnto(const DistanceField& self, const Vec3& x) {
  Vec3 n;
  const Vec3 x1 = x - self.distanceAndNormal(x, &n) * n;
  return x1 - self.distance(x1) * n;
}

/// Minimises f = other.distance over self's zero level set from x (projected descent): along the
/// surface tangent t of the other's gradient, f(s) ~ f0 - |t| s + c s^2 with the slope |t| from
/// the gradient and the curvature c from one probe; the Newton move s = |t| / (2c) is accepted if
/// f decreases (else the probe is halved). Stops when the predicted decrease |t| s / 2 is below
/// 1e-9 spacings (overlap error ~1e-10 R; the deepest point's tangential position, the lever arm
/// of a spurious torque, to ~1e-5 R in a Hertzian contact) or after maxIterations.
Vec3 refineDeepest(const DistanceField& self, const DistanceField& other, Vec3 x, double step,
                   int maxIterations, double* distanceOut) {
  const double tolerance = 2e-9 * step;  // step = half a spacing
  x = projectOnto(self, x);
  Vec3 g;
  double f0 = other.distanceAndNormal(x, &g);
  for (int it = 0; it < maxIterations; ++it) {
    const Vec3 n = self.normal(x);
    Vec3 t = g - g.dot(n) * n;
    const double slope = t.norm();
    if (slope < 1e-10) break;
    t /= slope;
    const double fm = other.distance(projectOnto(self, x - step * t));
    const double c = (fm - f0 + slope * step) / (step * step);
    const double s = c > 0 ? std::min(slope / (2 * c), 2 * step) : 2 * step;
    const Vec3 xn = projectOnto(self, x - s * t);
    Vec3 gn;
    const double fn = other.distanceAndNormal(xn, &gn);
    if (fn < f0) {
      x = xn;
      f0 = fn;
      g = gn;
      if (0.5 * slope * s < tolerance) break;
      step = std::max(s, 1e-3 * step);
    } else {
      step *= 0.5;
      if (step < 1e-6 * s + 1e-12) break;
    }
  }
  *distanceOut = f0;
  return x;
}

std::vector<SideRegion> side(const PlacedBody& a, const DistanceField& other,
                             const Vec3& otherCentre, double otherRadius,
                             const NarrowPhaseOptions& options) {
  const double spacing = a.shape->spacing;
  const std::vector<Candidate> cands =
      gatherCandidates(a, other, otherCentre, otherRadius, options.margin);
  std::vector<SideRegion> regions;
  if (cands.empty()) return regions;
  const DistanceField self = a.field();
  for (const std::vector<int>& group : groupCandidates(cands, 2.5 * spacing)) {
    SideRegion r;
    int deepest = group.front();
    for (int i : group) {
      if (cands[i].distance < cands[deepest].distance) deepest = i;
      if (cands[i].distance >= 0) continue;
      const double w = cands[i].area * -cands[i].distance;
      r.spread.weightedSum += w * cands[i].world;
      r.spread.weight += w;
      r.spread.area += cands[i].area;
      r.spread.depths.push_back(-cands[i].distance);
      r.spread.areas.push_back(cands[i].area);
      r.spread.points.push_back(cands[i].world);
    }
    r.count = static_cast<int>(group.size());
    // Between points the surface can come closer than the nearest point by about
    // spacing^2 / (8 R*); a region whose nearest point is more than a quarter spacing beyond the
    // margin of interest (adhesion range, or contact) cannot touch and is not refined.
    if (cands[deepest].distance > options.refineBelow + 0.25 * spacing) continue;
    r.deepest = refineDeepest(self, other, cands[deepest].world, 0.5 * spacing,
                              options.maxRefineIterations, &r.distance);
    if (r.distance < options.refineBelow) regions.push_back(r);
  }
  return regions;
}

/// Where the force acts and with which overlap. A smooth (Hertzian) contact has its centre of
/// pressure at the deepest point, which refinement finds to sub-sample accuracy (the weighted
/// centroid of a few points would add sampling noise and a spurious torque); its overlap is the
/// refined depth. A flat or conforming contact (a face on a plane, also tilted) has no unique
/// deepest point: it is treated as a bed of springs, overlap = the area-weighted mean penetration
/// sum a_i d_i / sum a_i, acting at the penetration-weighted centroid sum a_i d_i x_i / sum a_i d_i.
/// That pair is the gradient of U = k/(2A) sum a_i d_i^2 with respect to the body's normal
/// displacement and tilt, so the contact is conservative (with the deepest point it was not, and
/// a box on an incline rocked itself into creep).
/// The two are told apart by fitting the penetration over the region's points with a quadratic in
/// the tangential coordinates u, d = c + g.u - u^T H u / 2 (area-weighted least squares): a
/// Hertzian gap has H positive definite and its penetrating region is the ellipse of area
/// A_H = 2 pi c / sqrt(det H); a flat contact has H ~ 0 and a region far larger than A_H. The
/// ratio q = A_points / A_H (points' area over the Hertz area) is ~1 for a Hertzian contact of
/// any aspect ratio (rods crossing at a small angle included) and ~0 for a flat one; the blend
/// beta = clamp((0.6 - q) / 0.3, 0, 1) moves point and overlap continuously between them.
/// Regions of fewer than 8 points are treated as Hertzian.
double flatness(const Vec3& mid, const Vec3& normal, const Spread& spread) {
  const std::size_t n = spread.points.size();
  if (n < 8) return 0;
  const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  double l2 = 0;  // coordinates scaled by the RMS radius: the normal matrix is O(1)
  for (const Vec3& p : spread.points) l2 += (p - mid).squaredNorm();
  const double l = std::sqrt(l2 / static_cast<double>(n));
  if (!(l > 0)) return 0;
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 r = (spread.points[i] - mid) / l;
    const double u = r.dot(t1), v = r.dot(t2);
    Eigen::Matrix<double, 6, 1> row;
    row << 1, u, v, -0.5 * u * u, -u * v, -0.5 * v * v;
    ata += spread.areas[i] * row * row.transpose();
    atb += spread.areas[i] * spread.depths[i] * row;
  }
  // Points on one ring (a small Hertzian region sampled by a few points) cannot separate the
  // constant from the curvature: an ill-conditioned fit is taken as Hertzian.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(ata);
  if (eig.eigenvalues()[0] < 1e-6 * eig.eigenvalues()[5]) return 0;
  const Eigen::Matrix<double, 6, 1> x = ata.ldlt().solve(atb);
  const double c = x[0], det = (x[3] * x[5] - x[4] * x[4]) / (l * l * l * l);
  if (!(c > 0) || !std::isfinite(det)) return 0;
  // |det|: a flat face gives H ~ 0 with noise of either sign.
  const double hertzArea = 2 * std::numbers::pi * c / std::sqrt(std::max(std::abs(det), 1e-300));
  const double q = spread.area / hertzArea;
  return std::clamp((0.6 - q) / 0.3, 0.0, 1.0);
}

/// Returns the flatness beta (0: Hertzian).
double blendFlatContact(const Vec3& mid, const Vec3& normal, const Spread& spread,
                        ContactRegion& c) {
  c.point = mid;
  if (spread.weight <= 0 || c.overlap <= 0) return 0;
  const double beta = flatness(mid, normal, spread);
  if (beta == 0) return 0;
  Vec3 offset = spread.weightedSum / spread.weight - mid;
  offset -= offset.dot(normal) * normal;
  c.point = mid + beta * offset;
  c.overlap = (1 - beta) * c.overlap + beta * spread.weight / spread.area;
  return beta;
}

double effectiveRadius(double kappaA, double kappaB, double cap) {
  const double inv = 0.5 * (std::max(kappaA, 0.0) + std::max(kappaB, 0.0));
  return inv > 1 / cap ? 1 / inv : cap;
}

}  // namespace

double DistanceField::distance(const Vec3& world) const {
  if (!sampler_) return normal_.dot(world - point_);
  if (dense_) return dense_->distance(pose_.toBody(world));
  return sampler_->distance(pose_.toBody(world));
}

double DistanceField::screeningDistance(const Vec3& world) const {
  if (!sampler_) return normal_.dot(world - point_);
  if (dense_) return dense_->distanceTrilinear(pose_.toBody(world));
  return sampler_->distanceTrilinear(pose_.toBody(world));
}

Vec3 DistanceField::normal(const Vec3& world) const {
  Vec3 n;
  distanceAndNormal(world, &n);
  return n;
}

Vec3 DistanceField::smoothNormal(const Vec3& world) const {
  if (!sampler_) return normal_;
  const double step = 0.5 * h_;
  Vec3 g;
  for (int a = 0; a < 3; ++a)
    g[a] = distance(world + step * Vec3::Unit(a)) - distance(world - step * Vec3::Unit(a));
  const double n = g.norm();
  return n > 0 ? Vec3(g / n) : Vec3::UnitZ();
}

double DistanceField::distanceAndNormal(const Vec3& world, Vec3* normal) const {
  if (!sampler_) {
    *normal = normal_;
    return normal_.dot(world - point_);
  }
  Vec3 g;
  const double d = dense_ ? dense_->distanceAndGradient(pose_.toBody(world), &g)
                          : sampler_->distanceAndGradient(pose_.toBody(world), &g);
  g = pose_.rotation * g;
  const double n = g.norm();
  *normal = n > 0 ? Vec3(g / n) : Vec3::UnitZ();
  return d;
}

double DistanceField::curvature(const Vec3& world) const {
  if (!sampler_) return 0;
  const Vec3 p = pose_.toBody(world);
  auto phi = [&](const Vec3& q) { return dense_ ? dense_->distance(q) : sampler_->distance(q); };
  double sum = -6 * phi(p);
  for (int a = 0; a < 3; ++a) sum += phi(p + h_ * Vec3::Unit(a)) + phi(p - h_ * Vec3::Unit(a));
  return sum / (h_ * h_);
}

std::vector<ContactRegion> contactBodyWall(const PlacedBody& a, const DistanceField& wall,
                                           const NarrowPhaseOptions& options) {
  std::vector<ContactRegion> out;
  const DistanceField self = a.field();
  for (const SideRegion& r : side(a, wall, Vec3::Zero(), 0, options)) {
    ContactRegion c;
    c.overlap = -r.distance;
    c.normal = -wall.smoothNormal(r.deepest);
    const Vec3 mid = r.deepest - 0.5 * c.overlap * c.normal;
    c.effectiveRadius =
        effectiveRadius(self.curvature(r.deepest), wall.curvature(r.deepest),
                        a.shape->boundingRadius);
    c.flatness = blendFlatContact(mid, c.normal, r.spread, c);
    c.radiusCap = 4 * a.shape->boundingRadius;
    c.points = r.count;
    out.push_back(c);
  }
  return out;
}

std::vector<ContactRegion> contactBodyBody(const PlacedBody& a, const PlacedBody& b,
                                           const NarrowPhaseOptions& options) {
  const DistanceField fa = a.field(), fb = b.field();
  const std::vector<SideRegion> ra =
      side(a, fb, b.pose.position_m, b.shape->boundingRadius, options);
  const std::vector<SideRegion> rb =
      side(b, fa, a.pose.position_m, a.shape->boundingRadius, options);
  const double cap = std::min(a.shape->boundingRadius, b.shape->boundingRadius);
  const double matchDistance = 4 * std::max(a.shape->spacing, b.shape->spacing);
  std::vector<ContactRegion> out;
  std::vector<bool> usedB(rb.size(), false);
  for (const SideRegion& sa : ra) {
    int best = -1;
    double bestDistance = matchDistance;
    for (std::size_t j = 0; j < rb.size(); ++j) {
      const double d = (rb[j].deepest - sa.deepest).norm();
      if (!usedB[j] && d < bestDistance) bestDistance = d, best = static_cast<int>(j);
    }
    ContactRegion c;
    const Vec3 nA = -fb.smoothNormal(sa.deepest);
    if (best >= 0) {
      const SideRegion& sb = rb[best];
      usedB[best] = true;
      c.overlap = -0.5 * (sa.distance + sb.distance);
      c.normal = (nA + fa.smoothNormal(sb.deepest)).normalized();
      const Vec3 mid = 0.5 * (sa.deepest + sb.deepest);
      c.effectiveRadius =
          effectiveRadius(fa.curvature(sa.deepest), fb.curvature(sb.deepest), cap);
      Spread both = sa.spread;
      both.add(sb.spread);
      c.flatness = blendFlatContact(mid, c.normal, both, c);
      c.points = sa.count + sb.count;
    } else {
      c.overlap = -sa.distance;
      c.normal = nA;
      c.effectiveRadius = effectiveRadius(fa.curvature(sa.deepest), fb.curvature(sa.deepest), cap);
      c.flatness =
          blendFlatContact(sa.deepest - 0.5 * c.overlap * c.normal, c.normal, sa.spread, c);
      c.points = sa.count;
    }
    c.radiusCap = 4 * cap;
    out.push_back(c);
  }
  for (std::size_t j = 0; j < rb.size(); ++j) {
    if (usedB[j]) continue;
    const SideRegion& sb = rb[j];
    ContactRegion c;
    c.overlap = -sb.distance;
    c.normal = fa.smoothNormal(sb.deepest);
    c.effectiveRadius = effectiveRadius(fa.curvature(sb.deepest), fb.curvature(sb.deepest), cap);
    c.flatness =
        blendFlatContact(sb.deepest + 0.5 * c.overlap * c.normal, c.normal, sb.spread, c);
    c.points = sb.count;
    c.radiusCap = 4 * cap;
    out.push_back(c);
  }
  return out;
}

std::vector<ContactRegion> contactSphereSphere(const Vec3& centreA, double radiusA,
                                               const Vec3& centreB, double radiusB,
                                               const NarrowPhaseOptions& options) {
  const Vec3 d = centreB - centreA;
  const double distance = d.norm();
  const double gap = distance - radiusA - radiusB;
  if (!(gap < options.refineBelow) || !(distance > 0)) return {};
  ContactRegion c;
  c.normal = d / distance;
  c.overlap = -gap;
  c.point = centreA + (radiusA - 0.5 * c.overlap) * c.normal;
  c.effectiveRadius = radiusA * radiusB / (radiusA + radiusB);
  c.radiusCap = 4 * std::min(radiusA, radiusB);
  c.points = 1;
  return {c};
}

std::vector<ContactRegion> contactSpherePlane(const Vec3& centre, double radius,
                                              const Vec3& normal, const Vec3& point,
                                              const NarrowPhaseOptions& options) {
  const Vec3 n = normal.normalized();
  const double gap = n.dot(centre - point) - radius;
  if (!(gap < options.refineBelow)) return {};
  ContactRegion c;
  c.normal = -n;  // from the body into the wall
  c.overlap = -gap;
  c.point = centre + (radius - 0.5 * c.overlap) * c.normal;
  c.effectiveRadius = radius;
  c.radiusCap = 4 * radius;
  c.points = 1;
  return {c};
}

double clearanceAlong(const PlacedBody& a, const PlacedBody& b, const Vec3& direction,
                      double start, const NarrowPhaseOptions& options) {
  auto overlapsAt = [&](double shift) {
    PlacedBody moved = a;
    moved.pose.position_m += shift * direction;
    for (const ContactRegion& r : contactBodyBody(moved, b, options))
      if (r.overlap > 0) return true;
    return false;
  };
  // Beyond `reach` the bounding spheres are apart whatever the direction.
  const double reach = 2 * (a.shape->boundingRadius + b.shape->boundingRadius);
  double lo = 0, hi = std::min(std::max(start, 1e-12), reach);
  while (overlapsAt(hi)) {
    if (hi >= reach) return reach;
    lo = hi;
    hi = std::min(2 * hi, reach);
  }
  while (hi - lo > 1e-3 * hi) {
    const double mid = 0.5 * (lo + hi);
    (overlapsAt(mid) ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace hfdib::dem

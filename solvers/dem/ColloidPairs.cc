#include "solvers/dem/ColloidPairs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <queue>
#include <unordered_map>
#include <vector>

namespace hfdib::dem {
namespace {

/// What one side integrates: force and torque on the integrated body (self), the torque of the
/// reaction on the other body, the energy.
struct Moments {
  Vec3 forceOnSelf = Vec3::Zero(), torqueOnSelf = Vec3::Zero(), torqueOnOther = Vec3::Zero();
  double energy = 0;
  Moments& operator+=(const Moments& o) {
    forceOnSelf += o.forceOnSelf;
    torqueOnSelf += o.torqueOnSelf;
    torqueOnOther += o.torqueOnOther;
    energy += o.energy;
    return *this;
  }
  Moments scaled(double s) const {
    return {s * forceOnSelf, s * torqueOnSelf, s * torqueOnOther, s * energy};
  }
};

struct SideResult {
  Moments moments;
  double minimumGap = 1e300;
  int samples = 0;
};

/// One side of a pair: S's surface integrated in O's field.
struct Side {
  const ColloidLaw& law;
  const PlacedBody& self;
  const DistanceField& selfField;
  const PlacedBody& other;
  const DistanceField& otherField;
};

struct Candidate {
  Vec3 world;
  double gap;
};

/// S's surface points closer than `reach` to O (cluster bounding spheres and the 1-Lipschitz
/// distance at the cluster centre reject most clusters without touching their points).
std::vector<Candidate> facingPoints(const Side& s, double reach) {
  std::vector<Candidate> out;
  const ContactShape& shape = *s.self.shape;
  const Vec3 oc = s.other.pose.position_m;
  const double orad = s.other.shape->boundingRadius;
  const double slack = 0.25 * s.otherField.voxelSize();
  for (const PointCluster& c : shape.clusters) {
    const Vec3 cw = s.self.pose.toWorld(c.centre);
    if ((cw - oc).norm() > orad + c.radius + reach) continue;
    if (s.otherField.screeningDistance(cw) > c.radius + reach + slack) continue;
    for (int i = c.begin; i < c.end; ++i) {
      const Vec3 w = s.self.pose.toWorld(shape.points[i].position_m);
      if (s.otherField.screeningDistance(w) > reach + slack) continue;
      const double d = s.otherField.distance(w);
      if (d < reach) out.push_back({w, d});
    }
  }
  return out;
}

/// Groups candidates linked within `link` (union-find; neighbours found through a hash of cubes
/// of edge `link`, so a flat face of many candidates stays linear).
std::vector<std::vector<int>> linkRegions(const std::vector<Candidate>& c, double link) {
  const int n = static_cast<int>(c.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto cube = [&](const Vec3& x, int dx, int dy, int dz) {
    const auto k = [&](double v, int d) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / link)) + d +
                                        (1 << 20)) & 0x1FFFFF;
    };
    return (k(x.x(), dx) << 42) | (k(x.y(), dy) << 21) | k(x.z(), dz);
  };
  std::unordered_map<std::uint64_t, std::vector<int>> cubes;
  for (int i = 0; i < n; ++i) cubes[cube(c[i].world, 0, 0, 0)].push_back(i);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 27; ++d) {
      const auto it = cubes.find(cube(c[i].world, d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1));
      if (it == cubes.end()) continue;
      for (int j : it->second)
        if (j > i && (c[i].world - c[j].world).squaredNorm() < link * link) {
          const int ri = root(i), rj = root(j);
          if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
        }
    }
  std::vector<std::vector<int>> groups;
  std::vector<int> index(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = root(i);
    if (index[r] < 0) index[r] = static_cast<int>(groups.size()), groups.emplace_back();
    groups[index[r]].push_back(i);
  }
  return groups;
}

Vec3 projectOnSurface(const DistanceField& f, Vec3 x) {
  for (int k = 0; k < 2; ++k) {
    Vec3 n;
    const double d = f.distanceAndNormal(x, &n);
    x -= d * n;
  }
  return x;
}

/// The point of S nearest to O from p, by alternating projections (convex surfaces); p itself if
/// they wander off (flat or overlapping patches, where any anchor will do).
Vec3 nearestPoint(const Side& s, const Vec3& p, double spacing) {
  Vec3 x = p;
  for (int it = 0; it < 16; ++it) {
    Vec3 g;
    const double d = s.otherField.distanceAndNormal(x, &g);
    const Vec3 next = projectOnSurface(s.selfField, x - d * g);
    const double move = (next - x).norm();
    x = next;
    if (move < 1e-7 * spacing) break;
  }
  return (x - p).norm() < 3 * spacing ? x : p;
}

/// Adaptive cubature of one region over the tangent plane at its anchor x0 (normal n0).
class PatchIntegrator {
 public:
  PatchIntegrator(const Side& side, const Vec3& x0, double rootCell,
                  const SurfaceIntegrationOptions& o)
      : side_(side), x0_(x0), spacing_(rootCell), options_(o),
        rootUnits_(2LL << o.maxDepth), unit_(rootCell / double(2LL << o.maxDepth)) {
    n0_ = side.selfField.normal(x0);
    t1_ = n0_.unitOrthogonal();
    t2_ = n0_.cross(t1_);
  }
  Vec3 tangentU() const { return t1_; }
  Vec3 tangentV() const { return t2_; }
  const Vec3& anchor() const { return x0_; }
  /// Integrates over the root cells covering [u0, u1] x [v0, v1] (plane coordinates, m).
  SideResult integrate(double u0, double u1, double v0, double v1);

 private:
  struct Sample {
    Moments m;
    double gap = 1e300;
  };
  struct Cell {
    long long i, j, size;
    Moments estimate;
    double error, magnitude;
    bool operator<(const Cell& o) const { return error < o.error; }
  };
  const Sample& sampleAt(long long i, long long j);
  Sample evaluate(double u, double v) const;
  Cell makeCell(long long i, long long j, long long size);

  const Side& side_;
  Vec3 x0_, n0_, t1_, t2_;
  double spacing_;  // root cell, m
  SurfaceIntegrationOptions options_;
  long long rootUnits_;  // a root cell in lattice units
  double unit_;          // lattice unit, m
  std::unordered_map<std::uint64_t, Sample> cache_;
};

/// Sample at plane point (u, v): S's surface point above it (Newton along n0), its gap to O and
/// the element's force, torques and energy per unit plane area.
PatchIntegrator::Sample PatchIntegrator::evaluate(double u, double v) const {
  Sample out;
  const Vec3 q = x0_ + u * t1_ + v * t2_;
  double s = 0;
  Vec3 n = n0_;
  bool converged = false;
  for (int it = 0; it < 10 && !converged; ++it) {
    const double d = side_.selfField.distanceAndNormal(q + s * n0_, &n);
    const double slope = n.dot(n0_);
    if (slope < 0.2) return out;  // the surface turns away: not a height field here
    s -= d / slope;
    converged = std::abs(d) < 1e-9 * spacing_;
  }
  if (!converged || std::abs(s) > 3 * spacing_) return out;
  const Vec3 x = q + s * n0_;
  Vec3 g;
  const double h = side_.otherField.distanceAndNormal(x, &g);
  out.gap = h;
  const ColloidLaw& law = side_.law;
  const double facing = -n.dot(g);
  if (h > law.cutoff || facing <= 0) return out;
  const double weight = facing / n.dot(n0_);  // cos(theta) dA per unit plane area
  const Vec3 f = platePressure(law, h) * weight * g;
  const Vec3 y = x - h * g;  // where the reaction acts on O
  out.m.forceOnSelf = f;
  out.m.torqueOnSelf = (x - side_.self.pose.position_m).cross(f);
  out.m.torqueOnOther = (y - side_.other.pose.position_m).cross(-f);
  out.m.energy = plateEnergy(law, h) * weight;
  return out;
}

const PatchIntegrator::Sample& PatchIntegrator::sampleAt(long long i, long long j) {
  const std::uint64_t key = (static_cast<std::uint64_t>(i + (1LL << 31)) << 32) |
                            static_cast<std::uint64_t>(j + (1LL << 31));
  const auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  return cache_.emplace(key, evaluate(double(i) * unit_, double(j) * unit_)).first->second;
}

/// Cell estimate (2 M + T) / 3 from the centre (M) and the corners (T); error |M - T| / 3.
PatchIntegrator::Cell PatchIntegrator::makeCell(long long i, long long j, long long size) {
  const double area = double(size) * unit_ * double(size) * unit_;
  const long long half = size / 2;
  Moments corners = sampleAt(i, j).m;
  corners += sampleAt(i + size, j).m;
  corners += sampleAt(i, j + size).m;
  corners += sampleAt(i + size, j + size).m;
  const Moments centre = sampleAt(i + half, j + half).m;
  Cell c{i, j, size, {}, 0, 0};
  const Moments mid = centre.scaled(area), trap = corners.scaled(0.25 * area);
  c.estimate = mid.scaled(2.0 / 3.0);
  c.estimate += trap.scaled(1.0 / 3.0);
  c.error = (mid.forceOnSelf - trap.forceOnSelf).norm() / 3;
  c.magnitude = mid.forceOnSelf.norm() + trap.forceOnSelf.norm();
  return c;
}

SideResult PatchIntegrator::integrate(double u0, double u1, double v0, double v1) {
  const double root = spacing_;
  std::priority_queue<Cell> open;
  std::vector<Cell> done;
  double error = 0, magnitude = 0;
  const long long iu0 = std::llround(u0 / root), iu1 = std::llround(u1 / root);
  const long long iv0 = std::llround(v0 / root), iv1 = std::llround(v1 / root);
  for (long long ku = iu0; ku <= iu1; ++ku)
    for (long long kv = iv0; kv <= iv1; ++kv) {
      const Cell c = makeCell(ku * rootUnits_ - rootUnits_ / 2, kv * rootUnits_ - rootUnits_ / 2,
                              rootUnits_);
      error += c.error, magnitude += c.magnitude;
      open.push(c);
    }
  int cells = static_cast<int>(open.size());
  while (!open.empty() && cells + 3 <= options_.maxCells &&
         error > options_.relativeTolerance * magnitude) {
    const Cell c = open.top();
    open.pop();
    error -= c.error, magnitude -= c.magnitude;
    if (c.size <= 2) {  // finest level: keep as is
      done.push_back(c);
      continue;
    }
    const long long h = c.size / 2;
    for (int q = 0; q < 4; ++q) {
      const Cell child = makeCell(c.i + (q & 1) * h, c.j + (q >> 1) * h, h);
      error += child.error, magnitude += child.magnitude;
      open.push(child);
    }
    cells += 3;
  }
  SideResult out;
  for (const Cell& c : done) out.moments += c.estimate;
  for (; !open.empty(); open.pop()) out.moments += open.top().estimate;
  for (const auto& [key, s] : cache_) out.minimumGap = std::min(out.minimumGap, s.gap);
  out.samples = static_cast<int>(cache_.size());
  return out;
}

/// S's surface in O's field: every facing region, integrated on its own tangent plane.
SideResult integrateSide(const Side& s, const SurfaceIntegrationOptions& o) {
  const double spacing = s.self.shape->spacing;
  const std::vector<Candidate> cands = facingPoints(s, s.law.cutoff + spacing);
  SideResult total;
  for (const std::vector<int>& region : linkRegions(cands, 2.5 * spacing)) {
    int best = region.front();
    for (int k : region)
      if (cands[k].gap < cands[best].gap) best = k;
    PatchIntegrator patch(s, nearestPoint(s, cands[best].world, spacing), o.rootCell * spacing,
                          o);
    double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    for (int k : region) {
      const Vec3 d = cands[k].world - patch.anchor();
      const double u = d.dot(patch.tangentU()), v = d.dot(patch.tangentV());
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    const SideResult r = patch.integrate(u0 - spacing, u1 + spacing, v0 - spacing, v1 + spacing);
    total.moments += r.moments;
    total.minimumGap = std::min(total.minimumGap, r.minimumGap);
    total.samples += r.samples;
  }
  return total;
}

}  // namespace

ColloidPairForce colloidSpheres(const ColloidLaw& law, const Vec3& xa, double ra, const Vec3& xb,
                                double rb) {
  ColloidPairForce out;
  const Vec3 d = xb - xa;
  const double r = d.norm(), h = r - ra - rb;
  out.minimumGap = h;
  if (h > law.cutoff || !(r > 0)) return out;
  out.interacting = true;
  out.forceOnB = sphereForce(law, ra, rb, h) / r * d;
  out.energy = sphereEnergy(law, ra, rb, h);
  return out;
}

ColloidPairForce colloidSphereSurface(const ColloidLaw& law, const Vec3& x, double a,
                                      const PlacedBody& surface, bool sphereIsB) {
  ColloidPairForce out;
  const DistanceField field = surface.field();
  Vec3 n;
  const double d = field.distanceAndNormal(x, &n);
  const double band = surface.shape->levelSet.halfWidth() - surface.shape->levelSet.voxelSize();
  const double h = d - a;
  if (!(d < band) || h > law.cutoff || !(n.norm() > 0)) return out;
  n.normalize();
  const Vec3 nearest = x - d * n;
  const double H = 0.5 * field.curvature(nearest);
  const double f = sphereSurfaceForce(law, a, h, H);  // repulsive > 0: along +n on the sphere
  const Vec3 onSphere = f * n;
  const Vec3 arm = nearest - surface.pose.position_m;
  out.forceOnB = sphereIsB ? onSphere : Vec3(-onSphere);
  if (sphereIsB) out.torqueOnA = arm.cross(-onSphere);
  else out.torqueOnB = arm.cross(-onSphere);
  out.energy = sphereSurfaceEnergy(law, a, h, H);
  out.minimumGap = h;
  out.interacting = true;
  return out;
}

ColloidPairForce colloidSurfaceIntegration(const ColloidLaw& law, const PlacedBody& a,
                                           const PlacedBody& b,
                                           const SurfaceIntegrationOptions& options) {
  ColloidPairForce out;
  const double reach = a.shape->boundingRadius + b.shape->boundingRadius + law.cutoff;
  if ((b.pose.position_m - a.pose.position_m).norm() > reach) return out;
  const DistanceField fa = a.field(), fb = b.field();
  const SideResult sa = integrateSide({law, a, fa, b, fb}, options);
  const SideResult sb = integrateSide({law, b, fb, a, fa}, options);
  out.forceOnB = 0.5 * (sb.moments.forceOnSelf - sa.moments.forceOnSelf);
  out.torqueOnA = 0.5 * (sa.moments.torqueOnSelf + sb.moments.torqueOnOther);
  out.torqueOnB = 0.5 * (sa.moments.torqueOnOther + sb.moments.torqueOnSelf);
  out.energy = 0.5 * (sa.moments.energy + sb.moments.energy);
  out.minimumGap = std::min(sa.minimumGap, sb.minimumGap);
  out.samples = sa.samples + sb.samples;
  out.interacting = out.minimumGap <= law.cutoff;
  return out;
}

}  // namespace hfdib::dem

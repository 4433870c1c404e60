#include "solvers/dem/DemCasePour.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <unordered_map>

#include "engine/Errors.h"

namespace hfdib::dem {
namespace {

/// Bounding spheres in a hash of cubic cells of edge h >= twice the largest radius.
class SphereHash {
 public:
  explicit SphereHash(double h) : h_(h) {}
  void insert(const PlacedSphere& s) {
    cells_[key(s.centre)].push_back(static_cast<int>(spheres_.size()));
    spheres_.push_back(s);
  }
  bool overlaps(const Vec3& c, double r) const {
    const Eigen::Vector3i base = cell(c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(pack(base + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (int j : it->second) {
            const PlacedSphere& s = spheres_[j];
            if ((s.centre - c).squaredNorm() < (s.radius + r) * (s.radius + r)) return true;
          }
        }
    return false;
  }

 private:
  Eigen::Vector3i cell(const Vec3& x) const {
    return Eigen::Vector3i(int(std::floor(x.x() / h_)), int(std::floor(x.y() / h_)),
                           int(std::floor(x.z() / h_)));
  }
  static std::uint64_t pack(const Eigen::Vector3i& c) {
    const auto u = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & 0x1FFFFF); };
    return u(c.x()) | (u(c.y()) << 21) | (u(c.z()) << 42);
  }
  std::uint64_t key(const Vec3& x) const { return pack(cell(x)); }

  double h_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  std::vector<PlacedSphere> spheres_;
};

/// Uniformly random rotation (Shoemake 1992).
Quat randomOrientation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double u1 = u(rng), u2 = 2 * std::numbers::pi * u(rng), u3 = 2 * std::numbers::pi * u(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Quat(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)).normalized();
}

Vec3 randomVelocity(std::mt19937_64& rng, double maxSpeed) {
  if (maxSpeed <= 0) return Vec3::Zero();
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  Vec3 d(g(rng), g(rng), g(rng));
  if (d.norm() == 0) d = Vec3::UnitZ();
  return d.normalized() * maxSpeed * u(rng);
}

/// True when a sphere at c touches a wall (level sets: where the band tells).
bool touchesWall(const Vec3& c, double r, const std::vector<Wall>& walls,
                 const std::vector<std::unique_ptr<LevelSetSampler>>& samplers) {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    if (wall.kind == Wall::Kind::Plane) {
      if (wall.normal.normalized().dot(c - wall.point) < r) return true;
    } else {
      const double d = samplers[w]->distance(wall.pose.toBody(c));
      if (d < r && d < wall.levelSet.halfWidth() * (1 - 1e-9)) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<PourBody> pourBodies(const PourRequest& q, double r,
                                 const std::vector<PlacedSphere>& existing,
                                 const std::vector<Wall>& walls, const PeriodicBox& box) {
  // Along a periodic axis that the region spans, centres may lie anywhere (the images keep the
  // bodies apart across the seam); elsewhere a body stays inside the region.
  Vec3 lo = q.lo + Vec3::Constant(r), hi = q.hi - Vec3::Constant(r);
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a] && q.lo[a] <= box.lo[a] && q.hi[a] >= box.hi[a]) {
      lo[a] = box.lo[a];
      hi[a] = box.hi[a];
    }
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] >= lo[a]))
      throw InputError(fmt::format(
          "{}: region [{}, {}] along {} is narrower than a body (bounding diameter {:.4g} m)",
          q.name, q.lo[a], q.hi[a], "xyz"[a], 2 * r));
  double rMax = r;
  for (const PlacedSphere& s : existing) rMax = std::max(rMax, s.radius);
  SphereHash hash(2 * rMax * (1 + 1e-9));
  for (const PlacedSphere& s : existing) hash.insert(s);
  std::vector<std::unique_ptr<LevelSetSampler>> samplers;
  for (const Wall& w : walls)
    samplers.push_back(w.kind == Wall::Kind::LevelSet ? std::make_unique<LevelSetSampler>(w.levelSet)
                                                      : nullptr);
  std::vector<Vec3> images;  // periodic image shifts
  for (int code = 0; code < 27; ++code) {
    const int s[3] = {code % 3 - 1, code / 3 % 3 - 1, code / 9 - 1};
    bool ok = true;
    for (int a = 0; a < 3; ++a) ok = ok && (s[a] == 0 || box.periodic[a]);
    if (ok) images.emplace_back(Vec3(s[0], s[1], s[2]).cwiseProduct(box.length()));
  }
  std::mt19937_64 rng(q.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<PourBody> out;
  out.reserve(static_cast<std::size_t>(q.count));
  for (long long n = 0; n < q.count; ++n) {
    bool placed = false;
    for (long long t = 0; t < q.maxTries && !placed; ++t) {
      Vec3 c;
      for (int a = 0; a < 3; ++a) c[a] = lo[a] + (hi[a] - lo[a]) * u(rng);
      bool free = !touchesWall(c, r, walls, samplers);
      for (std::size_t k = 0; free && k < images.size(); ++k) free = !hash.overlaps(c + images[k], r);
      if (!free) continue;
      hash.insert({c, r});
      out.push_back({c, randomOrientation(rng), randomVelocity(rng, q.maxSpeed)});
      placed = true;
    }
    if (!placed)
      throw InputError(fmt::format(
          "{}: only {} of {} bodies fitted in the region lo = [{}, {}, {}], hi = [{}, {}, {}] "
          "(no free place for the next one in max_tries = {} tries; bounding radius {:.4g} m): "
          "enlarge the region or lower count",
          q.name, n, q.count, q.lo.x(), q.lo.y(), q.lo.z(), q.hi.x(), q.hi.y(), q.hi.z(),
          q.maxTries, r));
  }
  return out;
}

}  // namespace hfdib::dem

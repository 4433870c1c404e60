#include "solvers/coupling/StaticWalls.h"

#include <cmath>
#include <functional>
#include <limits>

namespace hfdib::coupling {

StaticWalls::StaticWalls(const FluidSolver& fluid, const std::vector<ImmersedBody>& bodies)
    : walls_(bodies.size()), removed_(bodies.size()), viscous_(bodies.size()) {
  const BlockTopology& topo = fluid.topology();
  const double h = topo.voxelSize();
  const auto& solid = fluid.fluidCase().solid;
  for (const ImmersedBody& b : bodies) centres_.push_back(b.pose.position_m);
  if (!solid) return;
  // Each body's box in cells; a core cell is tested only against the bodies whose box holds it
  // (a core cell tested against every body cost cores x bodies lookups at start-up).
  struct CellBox {
    std::array<int, 3> lo{}, hi{};
    bool holds(int i, int j, int k) const {
      return i >= lo[0] && i <= hi[0] && j >= lo[1] && j <= hi[1] && k >= lo[2] && k <= hi[2];
    }
  };
  std::vector<CellBox> boxes(bodies.size());
  std::vector<std::unique_ptr<LevelSetSampler>> samplers;
  for (size_t b = 0; b < bodies.size(); ++b) {
    const ImmersedBody& body = bodies[b];
    samplers.push_back(std::make_unique<LevelSetSampler>(body.levelSet));
    const Aabb box =
        mappedBounds(body.levelSet.bounds(), [&](const Vec3& p) { return body.pose.toWorld(p); });
    for (int a = 0; a < 3; ++a) {
      boxes[b].lo[a] = static_cast<int>(std::floor(box.min[a] / h));
      boxes[b].hi[a] = static_cast<int>(std::ceil(box.max[a] / h));
    }
  }
  // The body a core cell belongs to: the one it lies deepest in, among those whose box holds it.
  auto ownerOf = [&](int i, int j, int k) {
    const Vec3 centre((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h);
    size_t owner = bodies.size();
    double best = std::numeric_limits<double>::infinity();
    for (size_t o = 0; o < bodies.size(); ++o) {
      if (!boxes[o].holds(i, j, k)) continue;
      const double d = samplers[o]->distance(bodies[o].pose.toBody(centre));
      if (d < best) best = d, owner = o;
    }
    return owner;
  };
  collectViscousWalls(fluid, ownerOf);
  for (size_t b = 0; b < bodies.size(); ++b) {
    const CellBox& cb = boxes[b];
    for (int i = cb.lo[0]; i <= cb.hi[0]; ++i)
      for (int j = cb.lo[1]; j <= cb.hi[1]; ++j)
        for (int k = cb.lo[2]; k <= cb.hi[2]; ++k) {
          if (!topo.insideBox(i, j, k) || !solid(i, j, k)) continue;
          if (ownerOf(i, j, k) != b) continue;
          const Vec3 centre((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h);
          for (int a = 0; a < 3; ++a) {
            // The cell's low a-face is removed; its high one too, counted here unless the cell
            // above is a core cell (whose low face it is).
            // (Above the box: a periodic wrap, or a wall face, which is not an unknown either way.)
            std::array<int, 3> up{i, j, k};
            up[a] += 1;
            const int n = fluid.fluidCase().cells[a];
            if (up[a] >= n && fluid.fluidCase().periodic(a)) up[a] -= n;
            const bool upSolid = !topo.insideBox(up[0], up[1], up[2]) || solid(up[0], up[1], up[2]);
            for (int high = 0; high < (upSolid ? 1 : 2); ++high) {
              Vec3 x = centre;
              x[a] += (high - 0.5) * h;
              removed_[b].count[a] += 1;
              removed_[b].arms[a] += x - centres_[b];
            }
          }
          for (int a = 0; a < 3; ++a)
            for (int side : {-1, 1}) {
              std::array<int, 3> n{i, j, k};
              n[a] += side;
              const int64_t c = topo.cellIndex(n[0], n[1], n[2]);
              if (!topo.isFluid(c)) continue;
              // The wall between fluid cell n and core cell (i, j, k); normal into the core.
              Vec3 w = centre;
              w[a] += 0.5 * side * h;
              walls_[b].push_back({c, w, -side * Vec3::Unit(a)});
            }
        }
  }
}

void StaticWalls::collectViscousWalls(const FluidSolver& fluid,
                                      const std::function<size_t(int, int, int)>& ownerOf) {
  // An unknown a-face next to a core reads, across it, either a fixed face at rest (flux
  // nu (0 - u) / h, weight 1) or an inactive one (ghost -u: nu (-2 u) / h, weight 2), exactly as
  // MacGrid's Laplacian; the fluid loses that momentum to the core's owner.
  const BlockTopology& topo = fluid.topology();
  const MacGrid& mac = fluid.mac();
  const auto& solid = fluid.fluidCase().solid;
  const double h = topo.voxelSize();
  auto coreCell = [&](Coord3 q) -> bool {
    if (!topo.insideBox(q[0], q[1], q[2])) return false;
    for (int a = 0; a < 3; ++a) {
      const int n = fluid.fluidCase().cells[a];
      q[a] = ((q[a] % n) + n) % n;
    }
    return solid(q[0], q[1], q[2]);
  };
  for (int a = 0; a < 3; ++a) {
    const auto& kind = mac.kind(a);
    for (size_t c = 0; c < kind.size(); ++c) {
      if (kind[c] != kUnknown) continue;
      const Coord3 g = topo.cellCoord(int64_t(c));
      for (int d = 0; d < 3; ++d)
        for (const int side : {-1, 1}) {
          Coord3 q = g;
          q[d] += side;
          // The neighbour a-face lies between cells q - e_a and q: next to a core if either is.
          Coord3 below = q;
          below[a] -= 1;
          Coord3 core = q;
          if (!coreCell(q)) {
            if (!coreCell(below)) continue;
            core = below;
          }
          const size_t owner = ownerOf(core[0], core[1], core[2]);
          if (owner >= viscous_.size()) continue;
          const int64_t nb = topo.cellIndex(q[0], q[1], q[2]);
          const double weight = (nb >= 0 && kind[nb] != kInactive) ? 1.0 : 2.0;
          Vec3 x((g[0] + 0.5) * h, (g[1] + 0.5) * h, (g[2] + 0.5) * h);
          x[a] -= 0.5 * h;
          viscous_[owner].push_back({int64_t(c), a, weight, x - centres_[owner]});
        }
    }
  }
}

std::vector<HydroLoad> StaticWalls::loads(const FluidSolver& fluid, double density) const {
  const double h = fluid.topology().voxelSize(), h2 = h * h;
  const std::vector<double>& p = fluid.pressureKinematic();
  const Vec3d& g = fluid.fluidCase().bodyForce;
  std::vector<HydroLoad> out(walls_.size());
  for (size_t b = 0; b < walls_.size(); ++b) {
    for (const WallFace& w : walls_[b]) {
      const Vec3 f = density * p[w.fluidCell] * h2 * w.normal;
      const Vec3 r = w.centre - centres_[b];
      out[b].force += f;
      out[b].torque += r.cross(f);
      out[b].moment += r * f.transpose();
    }
    const double nu = fluid.fluidCase().kinematicViscosity;
    for (const ViscousFace& v : viscous_[b]) {
      const Vec3 f = density * nu * h * v.weight * fluid.velocity()[v.component][v.face] *
                     Vec3::Unit(v.component);
      out[b].force += f;
      out[b].torque += v.arm.cross(f);
      out[b].moment += v.arm * f.transpose();
    }
    for (int a = 0; a < 3; ++a) {
      const double perFace = density * g[a] * h2 * h;
      if (perFace == 0) continue;
      const Vec3 ea = Vec3::Unit(a);
      out[b].force += perFace * removed_[b].count[a] * ea;
      out[b].torque += perFace * removed_[b].arms[a].cross(ea);
      out[b].moment.col(a) += perFace * removed_[b].arms[a];
    }
  }
  return out;
}

size_t StaticWalls::wallCount() const {
  size_t n = 0;
  for (const auto& w : walls_) n += w.size();
  return n;
}

}  // namespace hfdib::coupling

#include "solvers/fluid/MacGrid.h"

#include <cmath>

#include "engine/ParallelOps.h"

namespace hfdib {
namespace {

constexpr int kDirs[6][2] = {{0, -1}, {0, 1}, {1, -1}, {1, 1}, {2, -1}, {2, 1}};  // axis, side

inline Coord3 shifted(Coord3 g, int axis, int side) {
  g[axis] += side;
  return g;
}

/// van Leer limiter psi(r) = (r + |r|) / (1 + |r|) (van Leer 1974).
inline double vanLeer(double r) { return (r + std::abs(r)) / (1.0 + std::abs(r)); }

/// Limited upwind-biased face value between uUp (upwind) and uDown, with uFar one cell further
/// upwind: phi = uUp + psi(r)/2 (uDown - uUp), r = (uUp - uFar) / (uDown - uUp).
inline double musclValue(double uFar, double uUp, double uDown) {
  const double d = uDown - uUp;
  if (std::abs(d) < 1e-300) return uUp;
  return uUp + 0.5 * vanLeer((uUp - uFar) / d) * d;
}

}  // namespace

MacGrid::MacGrid(std::shared_ptr<const BlockTopology> topo,
                 const std::array<BoundaryFace, 6>& faces, bool vanLeer)
    : topo_(std::move(topo)), faces_(faces), vanLeer_(vanLeer) {
  const BlockTopology& t = *topo_;
  const size_t n = t.cellCount();
  for (int a = 0; a < 3; ++a) {
    kind_[a].assign(n, kInactive);
    lapDiag_[a].assign(n, 0);
  }
  // Face kinds.
  for (int a = 0; a < 3; ++a) {
    for (size_t c = 0; c < n; ++c) {
      const Coord3 g = t.cellCoord(int64_t(c));
      if (!t.isReal(g)) continue;
      const Coord3 lo = shifted(g, a, -1);
      const bool fluidLo = t.isFluid(t.cellIndex(lo[0], lo[1], lo[2]));
      const bool fluidHi = t.isFluid(int64_t(c));
      if (fluidLo && fluidHi) {
        kind_[a][c] = kUnknown;
        continue;
      }
      if (!fluidLo && !fluidHi) continue;
      int boxFace = -1;
      if (fluidHi && !t.insideBox(lo[0], lo[1], lo[2])) boxFace = 2 * a;
      if (fluidLo && !t.insideBox(g[0], g[1], g[2])) boxFace = 2 * a + 1;
      if (boxFace >= 0 && faces_[boxFace].type == BoundaryType::Outlet) {
        kind_[a][c] = kOutlet;
        const Coord3 in = fluidHi ? shifted(g, a, 1) : shifted(g, a, -1);
        outletSrc_[a].push_back({int64_t(c), t.cellIndex(in[0], in[1], in[2])});
        continue;
      }
      kind_[a][c] = kFixed;
      const double value = boxFace >= 0 ? faces_[boxFace].velocity[a] : 0.0;
      fixedValue_[a].push_back({int64_t(c), value});
    }
  }
  // Laplacian diagonal and wall terms at unknown faces.
  for (int a = 0; a < 3; ++a) {
    for (size_t c = 0; c < n; ++c) {
      if (kind_[a][c] != kUnknown) continue;
      const Coord3 g = t.cellCoord(int64_t(c));
      int diag = 0;
      double wall = 0;
      for (const auto& d : kDirs) {
        const Coord3 q = shifted(g, d[0], d[1]);
        const int64_t nb = t.cellIndex(q[0], q[1], q[2]);
        if (nb >= 0 && kind_[a][nb] != kInactive) {
          diag += 1;
          continue;
        }
        if (!t.insideBox(q[0], q[1], q[2])) {
          const BoundaryFace& f = faces_[2 * d[0] + (d[1] > 0)];
          if (f.type == BoundaryType::Outlet) continue;  // ghost = u: no contribution
          diag += 2;
          wall += 2 * f.velocity[a];
        } else {
          diag += 2;  // solid: ghost = -u
        }
      }
      lapDiag_[a][c] = uint8_t(diag);
      if (wall != 0) lapWall_[a].push_back({int64_t(c), wall});
    }
  }
  t.halo(1);
  t.halo(2);
  buildWallStencils();
}

FaceField MacGrid::makeFaceField() const {
  FaceField f;
  for (auto& c : f) c.assign(topo_->cellCount(), 0.0);
  return f;
}

void MacGrid::applyFixedValues(FaceField& u) const {
  for (int a = 0; a < 3; ++a)
    for (const auto& [c, v] : fixedValue_[a]) u[a][c] = v;
}

void MacGrid::extrapolateOutlets(FaceField& u) const {
  for (int a = 0; a < 3; ++a)
    for (const auto& [c, src] : outletSrc_[a]) u[a][c] = src >= 0 ? u[a][src] : 0.0;
}

double MacGrid::ghost(int a, int b, int side, const Coord3& g, double u) const {
  const Coord3 q = shifted(g, b, side);
  if (topo_->insideBox(q[0], q[1], q[2])) return -u;  // internal solid at rest
  const BoundaryFace& f = faces_[2 * b + (side > 0)];
  if (f.type == BoundaryType::Outlet) return u;
  return 2 * f.velocity[a] - u;
}

void MacGrid::laplacian(const FaceField& u, FaceField& out, bool withWalls) const {
  const BlockTopology& t = *topo_;
  for (int a = 0; a < 3; ++a) {
    const auto& diag = lapDiag_[a];
    const auto& kind = kind_[a];
    auto& o = out[a];
    forEachLeaf(t.leafCount(), [&](size_t leaf) {
      forEachCellInLeaf7(t, leaf, u[a].data(),
                         [&](size_t c, double v, double xm, double xp, double ym, double yp,
                             double zm, double zp) {
                           o[c] = kind[c] == kUnknown
                                      ? (xm + xp) + (ym + yp) + (zm + zp) - double(diag[c]) * v
                                      : 0.0;
                         });
    });
    if (withWalls)
      for (const auto& [c, w] : lapWall_[a]) o[c] += w;
  }
}

double MacGrid::helmholtz(const FaceField& in, double k, FaceField& out) const {
  const BlockTopology& t = *topo_;
  std::vector<double> partial(t.leafCount() * 3, 0.0);  // per leaf and component: in . out
  for (int a = 0; a < 3; ++a) {
    const auto& diag = lapDiag_[a];
    const auto& kind = kind_[a];
    auto& o = out[a];
    forEachLeaf(t.leafCount(), [&](size_t leaf) {
      double sum = 0;
      forEachCellInLeaf7(t, leaf, in[a].data(),
                         [&](size_t c, double v, double xm, double xp, double ym, double yp,
                             double zm, double zp) {
                           const double lap =
                               (xm + xp) + (ym + yp) + (zm + zp) - double(diag[c]) * v;
                           const double r = kind[c] == kUnknown ? v - k * lap : 0.0;
                           o[c] = r;
                           sum += v * r;
                         });
      partial[leaf * 3 + a] = sum;
    });
  }
  double total = 0;  // fixed order: deterministic for any thread count
  for (double p : partial) total += p;
  return total;
}

void MacGrid::advection(const FaceField& u, FaceField& out) const {
  const BlockTopology& t = *topo_;
  const HaloTable& h = t.halo(2);
  const int s = h.side;
  const int R = h.radius;
  const int stride[3] = {s * s, s, 1};
  const double invH = 1.0 / t.voxelSize();
  forEachLeaf(t.leafCount(), [&](size_t leaf) {
    thread_local std::array<std::vector<double>, 3> pu;
    thread_local std::array<std::vector<uint8_t>, 3> pk;
    for (int a = 0; a < 3; ++a) {
      pu[a].resize(size_t(s) * s * s);
      pk[a].resize(size_t(s) * s * s);
      gatherPadded(h, leaf, u[a].data(), pu[a].data());
      gatherPadded(h, leaf, kind_[a].data(), pk[a].data());
    }
    const Coord3& o = t.leafOrigin(leaf);
    // Flux of u_a through the (b) face of its control volume between faces p0 and p0 + e_b.
    auto flux = [&](int a, int b, int p0, const Coord3& g0) {
      const int p1 = p0 + stride[b];
      const double* ua = pu[a].data();
      const uint8_t* ka = pk[a].data();
      const double vel = a == b ? 0.5 * (ua[p0] + ua[p1])
                                : 0.5 * (pu[b][p1] + pu[b][p1 - stride[a]]);
      double phi;
      if (ka[p0] == kInactive && ka[p1] == kInactive) return 0.0;
      if (ka[p1] == kInactive) {
        phi = 0.5 * (ua[p0] + ghost(a, b, +1, g0, ua[p0]));
      } else if (ka[p0] == kInactive) {
        phi = 0.5 * (ua[p1] + ghost(a, b, -1, shifted(g0, b, 1), ua[p1]));
      } else if (vanLeer_) {
        if (vel >= 0) {
          const int pf = p0 - stride[b];
          phi = ka[pf] != kInactive ? musclValue(ua[pf], ua[p0], ua[p1]) : 0.5 * (ua[p0] + ua[p1]);
        } else {
          const int pf = p1 + stride[b];
          phi = ka[pf] != kInactive ? musclValue(ua[pf], ua[p1], ua[p0]) : 0.5 * (ua[p0] + ua[p1]);
        }
      } else {
        phi = 0.5 * (ua[p0] + ua[p1]);
      }
      return vel * phi;
    };
    // Each flux is computed once, at the positions p with local coordinate -1..7 along b (the
    // flux between faces p and p + e_b), then differenced: N_a = sum_b (F(p) - F(p - e_b)) / h.
    thread_local std::vector<double> flx, acc;
    flx.resize(size_t(s) * s * s);
    acc.resize(kLeafCells);
    for (int a = 0; a < 3; ++a) {
      std::fill(acc.begin(), acc.end(), 0.0);
      for (int b = 0; b < 3; ++b) {
        int lo[3] = {0, 0, 0};
        lo[b] = -1;
        for (int x = lo[0]; x < kLeafDim; ++x)
          for (int y = lo[1]; y < kLeafDim; ++y)
            for (int z = lo[2]; z < kLeafDim; ++z) {
              const int p = ((x + R) * s + (y + R)) * s + (z + R);
              flx[p] = flux(a, b, p, Coord3{o[0] + x, o[1] + y, o[2] + z});
            }
        for (int x = 0; x < kLeafDim; ++x)
          for (int y = 0; y < kLeafDim; ++y)
            for (int z = 0; z < kLeafDim; ++z) {
              const int p = ((x + R) * s + (y + R)) * s + (z + R);
              acc[leafOffset(x, y, z)] += flx[p] - flx[p - stride[b]];
            }
      }
      for (int off = 0; off < kLeafCells; ++off) {
        const size_t c = leaf * kLeafCells + off;
        out[a][c] = kind_[a][c] == kUnknown ? acc[off] * invH : 0.0;
      }
    }
  });
}

void MacGrid::divergence(const FaceField& u, std::vector<double>& div) const {
  const BlockTopology& t = *topo_;
  const HaloTable& h = t.halo(1);
  const int s = h.side;
  const int stride[3] = {s * s, s, 1};
  const double invH = 1.0 / t.voxelSize();
  forEachLeaf(t.leafCount(), [&](size_t leaf) {
    thread_local std::array<std::vector<double>, 3> pu;
    for (int a = 0; a < 3; ++a) {
      pu[a].resize(size_t(s) * s * s);
      gatherPadded(h, leaf, u[a].data(), pu[a].data());
    }
    for (int x = 0; x < kLeafDim; ++x)
      for (int y = 0; y < kLeafDim; ++y)
        for (int z = 0; z < kLeafDim; ++z) {
          const size_t c = leaf * kLeafCells + leafOffset(x, y, z);
          if (!t.isFluid(int64_t(c))) {
            div[c] = 0;
            continue;
          }
          const int p = ((x + 1) * s + (y + 1)) * s + (z + 1);
          double d = 0;
          for (int a = 0; a < 3; ++a) d += pu[a][p + stride[a]] - pu[a][p];
          div[c] = d * invH;
        }
  });
}

template <typename Fn>
void MacGrid::forEachFaceGradient(const std::vector<double>& phi, Fn&& fn) const {
  const BlockTopology& t = *topo_;
  const HaloTable& h = t.halo(1);
  const int s = h.side;
  const int stride[3] = {s * s, s, 1};
  const double invH = 1.0 / t.voxelSize();
  forEachLeaf(t.leafCount(), [&](size_t leaf) {
    thread_local std::vector<double> pad;
    pad.resize(size_t(s) * s * s);
    gatherPadded(h, leaf, phi.data(), pad.data());
    for (int x = 0; x < kLeafDim; ++x)
      for (int y = 0; y < kLeafDim; ++y)
        for (int z = 0; z < kLeafDim; ++z) {
          const size_t c = leaf * kLeafCells + leafOffset(x, y, z);
          const int p = ((x + 1) * s + (y + 1)) * s + (z + 1);
          for (int a = 0; a < 3; ++a) {
            const uint8_t k = kind_[a][c];
            double g = 0;
            if (k == kUnknown) {
              g = (pad[p] - pad[p - stride[a]]) * invH;
            } else if (k == kOutlet) {
              // phi = 0 on the outlet face, half a cell from the fluid cell centre.
              g = t.isFluid(int64_t(c)) ? 2 * pad[p] * invH : -2 * pad[p - stride[a]] * invH;
            }
            fn(a, c, k, g);
          }
        }
  });
}

void MacGrid::gradient(const std::vector<double>& phi, FaceField& out) const {
  forEachFaceGradient(phi, [&](int a, size_t c, uint8_t, double g) { out[a][c] = g; });
}

void MacGrid::subtractGradient(const std::vector<double>& phi, double scale, FaceField& u) const {
  forEachFaceGradient(phi, [&](int a, size_t c, uint8_t k, double g) {
    if (k == kUnknown || k == kOutlet) u[a][c] -= scale * g;
  });
}

void MacGrid::buildWallStencils() {
  // For each wall face of the box: the wall-adjacent velocity faces of each tangential component,
  // each weighted by the share of wall area it represents (1/2 from each of the two cells whose
  // boundary it is), and the number of wall cells (the wall area in h^2).
  const BlockTopology& t = *topo_;
  for (int face = 0; face < 6; ++face) {
    auto& w = walls_[face];
    if (faces_[face].type != BoundaryType::Wall) continue;
    const int b = face / 2;
    const int layer = (face % 2) ? t.cells()[b] - 1 : 0;
    for (size_t c = 0; c < t.cellCount(); ++c) {
      if (!t.isFluid(int64_t(c))) continue;
      const Coord3 g = t.cellCoord(int64_t(c));
      if (g[b] != layer) continue;
      w.cells += 1;
      for (int a = 0; a < 3; ++a) {
        if (a == b) continue;
        for (int up = 0; up < 2; ++up) {
          const Coord3 fg = shifted(g, a, up);
          const int64_t f = t.cellIndex(fg[0], fg[1], fg[2]);
          if (f >= 0 && kind_[a][f] != kInactive) w.faces[a].push_back(f);
        }
      }
    }
  }
}

Vec3d MacGrid::wallShearStress(const FaceField& u, int face, double viscosity) const {
  Vec3d tau{0, 0, 0};
  const WallStencil& w = walls_[face];
  if (w.cells == 0) return tau;
  const double uWall[3] = {faces_[face].velocity[0], faces_[face].velocity[1],
                           faces_[face].velocity[2]};
  const double h = topo_->voxelSize();
  for (int a = 0; a < 3; ++a) {
    // The scheme's own wall flux (ghost 2 u_w - u half a cell beyond): du/dn = 2 (u1 - u_w) / h.
    // It is what the discrete momentum balance uses, so the wall stress balances the body force
    // and the momentum flux exactly (a one-sided higher-order gradient does not), as long as no
    // forcing moves the faces next to the wall (FluidSolver::stepWallShearStress).
    double sum = 0;
    for (int64_t f : w.faces[a]) sum += 0.5 * 2 * (u[a][f] - uWall[a]) / h;
    tau[a] = viscosity * sum / double(w.cells);
  }
  return tau;
}

Vec3d MacGrid::maxVelocity(const FaceField& u) const {
  Vec3d m{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    m[a] = parallelMax(u[a].size(), [&](size_t c) { return std::abs(u[a][c]); });
    for (const auto& f : faces_)
      if (f.type == BoundaryType::Wall || f.type == BoundaryType::Inlet)
        m[a] = std::max(m[a], std::abs(f.velocity[a]));
  }
  return m;
}

size_t MacGrid::memoryBytes() const {
  size_t b = 0;
  for (int a = 0; a < 3; ++a)
    b += kind_[a].size() + lapDiag_[a].size() +
         (lapWall_[a].size() + fixedValue_[a].size() + outletSrc_[a].size()) * 16;
  return b;
}

}  // namespace hfdib

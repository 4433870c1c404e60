// Lid-driven cavity at Re = 100 on a composite grid refined near the walls (quasi-2D: periodic in
// z) against Ghia, Ghia & Shin (1982, Tables I and II; tests/data/ghia1982_cavity.csv), beside
// the uniform fine grid of the same scheme.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "solvers/amr/CompositeFluid.h"
#include "solvers/amr/Regrid.h"
#include "tests/support/ValidationSummary.h"

using namespace hfdib;
using test::referencePath;

namespace {

struct Ghia {
  std::vector<double> y, u, x, v;
};

Ghia readGhia() {
  std::ifstream in(referencePath("ghia1982_cavity.csv"));
  Ghia g;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'y') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double y, u100, u1000, x, v100, v1000;
    ss >> y >> u100 >> u1000 >> x >> v100 >> v1000;
    g.y.push_back(y), g.u.push_back(u100), g.x.push_back(x), g.v.push_back(v100);
  }
  return g;
}

/// Linear interpolation in a sorted (position -> value) profile with wall values at 0 and 1.
double at(std::map<double, double> profile, double s, double low, double high) {
  profile[0.0] = low;
  profile[1.0] = high;
  auto hi = profile.lower_bound(s);
  if (hi == profile.begin()) return hi->second;
  auto lo = std::prev(hi);
  return lo->second + (hi->second - lo->second) * (s - lo->first) / (hi->first - lo->first);
}

struct CavityResult {
  double maxU = 0, maxV = 0, divergence = 0, seconds = 0;
  size_t cells = 0;
  std::vector<size_t> perLevel;
};

/// vorticity > 0: regrid every regridEvery steps on |curl u| > vorticity as well (Regrid.h).
CavityResult cavity(int n, int levels, double bandCells, double vorticity = 0,
                    int regridEvery = 20) {
  const double h = 1.0 / n;
  auto wallDistance = [](const std::array<double, 3>& x) {
    return std::min(std::min(x[0], 1 - x[0]), std::min(x[1], 1 - x[1]));
  };
  const auto walls = surfaceBandCriterion(wallDistance, h, bandCells * h);
  auto hier = AmrHierarchy::build({n, n, 8}, {false, false, true}, h, levels, walls);
  CompositeFluidSettings s;
  for (int f = 0; f < 4; ++f) s.faces[f].type = BoundaryType::Wall;
  s.faces[3].velocity = {1, 0, 0};  // the lid, y = 1
  s.faces[4].type = s.faces[5].type = BoundaryType::Periodic;
  s.viscosity = 0.01;  // Re = U L / nu = 100
  s.pressureTolerance = 1e-8;
  s.momentumTolerance = 1e-9;
  std::array<BoundaryType, 6> t;
  for (int f = 0; f < 6; ++f) t[f] = s.faces[f].type;
  auto fluidPtr = std::make_unique<CompositeFluid>(std::make_shared<CompositeGrid>(hier, t), s);
  const double dt = 0.4 * h;  // Courant 0.4 on the lid
  const int steps = int(30.0 / dt);  // t = 30: steady to 1e-4 (the MAC cavity runs to 40)
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    if (vorticity > 0 && k > 0 && k % regridEvery == 0)
      fluidPtr = regridOnVorticity(*fluidPtr, walls, vorticity, t, s);
    fluidPtr->step(dt);
  }
  const CompositeFluid& fluid = *fluidPtr;
  hier = fluid.grid().hierarchyPtr();
  CavityResult r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Centre-line profiles: the leaves on either side of x = 0.5 (y = 0.5), averaged at equal
  // height (position), in the plane z < h.
  std::map<double, double> u, v;
  std::map<double, int> nu, nv;
  for (size_t c = 0; c < hier->leafCount(); ++c) {
    const auto x = hier->centre(c);
    const double s2 = 0.5 * hier->voxelSize(hier->leaf(c).level);
    if (x[2] - s2 > 1e-12) continue;
    if (std::abs(std::abs(x[0] - 0.5) - s2) < 1e-12) {
      u[x[1]] += fluid.velocity()[0][c];
      ++nu[x[1]];
    }
    if (std::abs(std::abs(x[1] - 0.5) - s2) < 1e-12) {
      v[x[0]] += fluid.velocity()[1][c];
      ++nv[x[0]];
    }
  }
  for (auto& [k, val] : u) val /= nu[k];
  for (auto& [k, val] : v) val /= nv[k];
  const Ghia g = readGhia();
  for (size_t i = 0; i < g.y.size(); ++i) {
    r.maxU = std::max(r.maxU, std::abs(at(u, g.y[i], 0, 1) - g.u[i]));
    r.maxV = std::max(r.maxV, std::abs(at(v, g.x[i], 0, 0) - g.v[i]));
  }
  r.divergence = fluid.maxDivergence();
  r.cells = hier->leafCount();
  r.perLevel = hier->leavesPerLevel();
  return r;
}

}  // namespace

TEST(CompositeCavity, Re100NearWallRefinement) {
  int levels = 2;
  double band = 4;
  if (const char* e = std::getenv("HFDIB_AMR_LEVELS")) levels = std::atoi(e);
  if (const char* e = std::getenv("HFDIB_AMR_BAND")) band = std::atof(e);
  // The uniform 64 x 64 grid of the same scheme (one level) gives 0.0040 / 0.0082 (170 s; the
  // MAC solver's 0.0045 / 0.0082), so only the composite grid runs here.
  const CavityResult adaptive = cavity(64, levels, band);
  std::printf("composite 64, %d levels, band %.0f cells at the walls: max |u - Ghia| %.4f, "
              "|v - Ghia| %.4f (%zu cells of 32768:",
              levels, band, adaptive.maxU, adaptive.maxV, adaptive.cells);
  for (size_t p : adaptive.perLevel) std::printf(" %zu", p);
  std::printf("; %.1f s); max div %.2e\n", adaptive.seconds, adaptive.divergence);
  // Issue 8: within 0.01 U of Ghia.
  EXPECT_LT(adaptive.maxU, 0.01);
  EXPECT_LT(adaptive.maxV, 0.01);
  test::recordValidation("amr_cavity_re100_walls", "max_dev_u_centreline_over_U", adaptive.maxU,
                         0, 0.01, "1", adaptive.maxU < 0.01);
  test::recordValidation("amr_cavity_re100_walls", "max_dev_v_centreline_over_U", adaptive.maxV,
                         0, 0.01, "1", adaptive.maxV < 0.01);
}

TEST(CompositeCavity, Re100VorticityRegrid) {
  // 3 levels (core at 16 cells across: 0.011 off Ghia with the wall band alone), the band of 4
  // cells at the walls, and the cells where |curl u| > 2 U/L kept fine, regridded every 20
  // steps as the vortex forms.
  const CavityResult r = cavity(64, 3, 4, 2.0, 20);
  std::printf("composite 64, 3 levels, wall band 4 + |curl u| > 2: max |u - Ghia| %.4f, "
              "|v - Ghia| %.4f (%zu leaves at the end:", r.maxU, r.maxV, r.cells);
  for (size_t p : r.perLevel) std::printf(" %zu", p);
  std::printf("; %.1f s); max div %.2e\n", r.seconds, r.divergence);
  EXPECT_LT(r.maxU, 0.01);
  EXPECT_LT(r.maxV, 0.01);
  EXPECT_LT(r.divergence, 1e-6);
  test::recordValidation("amr_cavity_re100_vorticity_regrid", "max_dev_u_centreline_over_U",
                         r.maxU, 0, 0.01, "1", r.maxU < 0.01);
  test::recordValidation("amr_cavity_re100_vorticity_regrid", "max_dev_v_centreline_over_U",
                         r.maxV, 0, 0.01, "1", r.maxV < 0.01);
}

// Lid-driven cavity (quasi-2D: periodic in z) against Ghia, Ghia & Shin 1982 (Tables I, II):
// u along the vertical centre line x = 0.5 and v along the horizontal centre line y = 0.5.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

using namespace hfdib;
using namespace hfdib::test;

namespace {

struct GhiaRow {
  double y, u100, u1000, x, v100, v1000;
};

std::vector<GhiaRow> readGhia() {
  std::ifstream in(referencePath("ghia1982_cavity.csv"));
  std::vector<GhiaRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'y') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    GhiaRow r;
    ss >> r.y >> r.u100 >> r.u1000 >> r.x >> r.v100 >> r.v1000;
    rows.push_back(r);
  }
  return rows;
}

// Linear interpolation of samples (pos[i], val[i]) sorted by pos, with the wall value at ends.
double interpolate(const std::vector<double>& pos, const std::vector<double>& val, double at,
                   double lowWall, double highWall) {
  std::vector<double> p{0.0}, v{lowWall};
  p.insert(p.end(), pos.begin(), pos.end());
  v.insert(v.end(), val.begin(), val.end());
  p.push_back(1.0);
  v.push_back(highWall);
  for (size_t i = 0; i + 1 < p.size(); ++i)
    if (at <= p[i + 1]) return v[i] + (v[i + 1] - v[i]) * (at - p[i]) / (p[i + 1] - p[i]);
  return v.back();
}

void runCavity(int re, int n, double tolerance, double endTime, const std::string& scheme,
               double steadyTolerance) {
  const std::string cells = "domain.cells=[" + std::to_string(n) + "," + std::to_string(n) + ",8]";
  const std::string size = "domain.size=[1,1," + fmt::format("{:.17g}", 8.0 / n) + "]";
  FluidSolver s(fluidCase({cells, size, "boundary.y_max.velocity=[1,0,0]",
                           "fluid.viscosity=" + fmt::format("{:.17g}", 1.0 / re),
                           "fluid.advection=" + scheme}));
  const auto r = advance(s, endTime, 1.0, 0.5, 1e3, 0, steadyTolerance, 2000);
  const auto& t = s.topology();
  const double h = t.voxelSize();
  // u on faces x = n/2 (x = 0.5), z = 0; v on faces y = n/2.
  std::vector<double> yu, uu, xv, vv;
  for (int j = 0; j < n; ++j) {
    yu.push_back((j + 0.5) * h);
    uu.push_back(s.velocity()[0][t.cellIndex(n / 2, j, 0)]);
  }
  for (int i = 0; i < n; ++i) {
    xv.push_back((i + 0.5) * h);
    vv.push_back(s.velocity()[1][t.cellIndex(i, n / 2, 0)]);
  }
  const std::string name =
      "cavity_re" + std::to_string(re) + "_n" + std::to_string(n) + "_" + scheme;
  double devU = 0, devV = 0;
  std::ofstream csv(validationDir("cavity") + "/" + name + "_centrelines.csv");
  csv << "y,u,u_ghia,x,v,v_ghia\n";
  for (const auto& g : readGhia()) {
    const double u = interpolate(yu, uu, g.y, 0, 1), v = interpolate(xv, vv, g.x, 0, 0);
    const double ur = re == 100 ? g.u100 : g.u1000, vr = re == 100 ? g.v100 : g.v1000;
    devU = std::max(devU, std::abs(u - ur));
    devV = std::max(devV, std::abs(v - vr));
    csv << g.y << "," << u << "," << ur << "," << g.x << "," << v << "," << vr << "\n";
  }
  std::printf("cavity Re=%d %dx%dx8: %ld steps to t=%.2f, %.1f s; max |u-u_ghia| %.4f, "
              "max |v-v_ghia| %.4f, max div h/U %.2e\n",
              re, n, n, r.steps, s.time(), r.wallSeconds, devU, devV, r.maxDivergenceScaled);
  recordValidation(name, "max_dev_u_centreline_over_U", devU, 0, tolerance, "-", devU <= tolerance);
  recordValidation(name, "max_dev_v_centreline_over_U", devV, 0, tolerance, "-", devV <= tolerance);
  recordValidation(name, "max_divergence_h_over_U", r.maxDivergenceScaled, 0, 1e-6, "-",
                   r.maxDivergenceScaled <= 1e-6);
  EXPECT_LE(devU, tolerance);
  EXPECT_LE(devV, tolerance);
  EXPECT_LE(r.maxDivergenceScaled, 1e-6);
}

}  // namespace

// Tolerances from the issue: 0.01 U at Re = 100, 0.02 U at Re = 1000.
// Steady when max |du| h / (dt U^2) < tolerance: 1e-7 at Re = 100; at Re = 1000 the slow
// secondary vortices settle much later, 1e-6 (or t = 80) is reached with centre lines converged
// to 1e-3 (checked against a run to t = 150).
TEST(Cavity, Re100) { runCavity(100, 64, 0.01, 40.0, "van_leer", 1e-7); }
TEST(Cavity, Re1000) { runCavity(1000, 128, 0.02, 80.0, "central", 1e-6); }
TEST(Cavity, Re1000VanLeer) { runCavity(1000, 128, 0.02, 80.0, "van_leer", 1e-6); }

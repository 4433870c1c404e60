// Validation: the permeability of a random sphere pack made by the DEM, against Carman-Kozeny
// (../shared/reference/filter_walls.md): k = d^2 eps^3 / (180 (1 - eps)^2); resolved simulations
// of random packs at eps = 0.36-0.45 sit within about 10-15 % of it. The washcoat run's Darcy
// permeability (washcoat.json) is measured the same way (the flux the fixed solid lets through
// under a known pressure gradient).
//
// Pack: 31 equal spheres at random centres in a triply periodic cube of 3 diameters (solid
// fraction 0.601, eps = 0.399), pushed apart by the DEM (soft Hertz, exact spheres, quenched to
// rest every 50 steps) until the largest overlap is below 1 % of the radius (31 spheres at 0.6 jam
// near 0.5 %; the solid volume then differs from the spheres' by under 0.1 %). Flow: the pack
// held fixed (their cores left out of the grid), Stokes flow driven by a body force g along x,
// from the Carman-Kozeny velocity to steady; k = nu U / g with U the superficial velocity.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "geometry/Shapes.h"
#include "run/Simulation.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/dem/DemSystem.h"
#include "solvers/fluid/FluidCase.h"
#include "solvers/fluid/FluidSolver.h"
#include "tests/support/ValidationSummary.h"
#include "tests/validation/FluidHarness.h"

namespace hfdib::washcoat {
namespace {

constexpr double kPi = std::numbers::pi;

/// Sphere centres of a random pack of n spheres of diameter d in the periodic cube of side L.
std::vector<Vec3> randomPack(int n, double d, double L, std::uint64_t seed) {
  dem::DemOptions o;
  o.closedFormSpheres = true;
  o.referenceSpeed = 0.1;
  o.box.periodic = {true, true, true};
  o.box.hi = Vec3::Constant(L);
  dem::DemSystem dem(o);
  dem::ContactShape shape = dem::makeContactShape(
      "sphere", buildLevelSet(SphereShape{0.5 * d}, {16, 3}), d / 16);
  shape.sphereRadius = 0.5 * d;
  const int s = dem.addShape(shape);
  dem::Material m;
  m.density = 1000;
  m.youngsModulus = 1e6;
  m.restitution = 0.1;
  m.friction = 0;
  const int mat = dem.addMaterial(m);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, L);
  for (int i = 0; i < n; ++i) dem.addBody(s, mat, Vec3(u(rng), u(rng), u(rng)), dem::Quat::Identity());
  const double dt = dem.stableTimeStep();
  for (int cycle = 0; cycle < 2000; ++cycle) {
    for (int k = 0; k < 50; ++k) dem.step(dt);
    for (dem::RigidBody& b : dem.bodies()) b.state.velocity = Vec3::Zero();
    if (dem.statistics().maxOverlapRatio < 0.01) break;
  }
  EXPECT_LT(dem.statistics().maxOverlapRatio, 0.01);
  std::vector<Vec3> out;
  for (const dem::RigidBody& b : dem.bodies()) out.push_back(b.state.position);
  return out;
}

double carmanKozeny(double d, double eps) {
  return d * d * eps * eps * eps / (180 * (1 - eps) * (1 - eps));
}

struct PackFlow {
  double k = 0, eps = 0;
  long steps = 0;
};

PackFlow packFlow(const std::vector<Vec3>& centres, double d, double L, int cellsPerDiameter) {
  const double nu = 1, g = 1e-3, h = d / cellsPerDiameter;
  const int n = int(std::lround(L / h));
  ParameterSet p = makeParameterSet();
  for (const std::string& o :
       {fmt::format("domain.cells=[{},{},{}]", n, n, n),
        fmt::format("domain.size=[{:.17g},{:.17g},{:.17g}]", n * h, n * h, n * h),
        fmt::format("fluid.viscosity={}", nu), fmt::format("fluid.body_force=[{},0,0]", g),
        std::string("pressure.tolerance=1e-9"), std::string("momentum.tolerance=1e-9")})
    p.applyOverride(o);
  for (const char* f : {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"})
    p.applyOverride(fmt::format("boundary.{}.type=periodic", f));
  FluidCase fc = fluidCaseFromParameters(p);
  std::vector<coupling::ImmersedBody> bodies(centres.size());
  const LevelSet sphere = buildLevelSet(SphereShape{0.5 * d}, coupling::couplingResolution(cellsPerDiameter));
  for (size_t i = 0; i < centres.size(); ++i) {
    bodies[i].levelSet = sphere;
    bodies[i].sphereRadius = 0.5 * d;
    bodies[i].pose.position_m = centres[i];
  }
  fc.solid = coupling::staticSolidCells(bodies, h);
  FluidSolver solver(fc);
  coupling::ImmersedBoundary ib(solver.mac(), 1.0, nu);
  ib.project(bodies);
  solver.setSource([&](FaceField& rhs, double dt) { ib.addSource(rhs, dt); });
  solver.setForcing([&](FaceField& u, double dt) { ib.applyForcing(u, dt, bodies); });
  // From the Carman-Kozeny superficial velocity to steady, at nu dt / h^2 = 4 (the coupling's
  // default cap; the steady state does not depend on the step, docs/VALIDATION.md issue 28).
  PackFlow out;
  out.eps = 1 - centres.size() * kPi / 6 * d * d * d / (L * L * L);
  const double u0 = g * carmanKozeny(d, out.eps) / nu;
  solver.setVelocity([&](int a, double, double, double) { return a == 0 ? u0 : 0.0; });
  const auto r = test::advance(solver, 2.0 * L * L / nu, u0, 0.5, 4.0, 0, 1e-7);
  out.steps = r.steps;
  double flux = 0;
  const auto& topo = solver.topology();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int64_t c = topo.cellIndex(i, j, k);
        if (c >= 0) flux += solver.velocity()[0][c];
      }
  const double U = flux / (double(n) * n * n);  // the mean over every x-plane of the box
  out.k = nu * U / g;
  return out;
}

void checkPack(const std::vector<int>& resolutions) {
  const double d = 1, L = 3 * d;
  const std::vector<Vec3> pack = randomPack(31, d, L, 1);
  for (int cpd : resolutions) {
    const PackFlow f = packFlow(pack, d, L, cpd);
    const double ref = carmanKozeny(d, f.eps), err = f.k / ref - 1;
    std::printf("pack eps %.4f at %d cells/d: k = %.5g d^2, Carman-Kozeny %.5g (%+.2f %%), %ld steps\n",
                f.eps, cpd, f.k, ref, 100 * err, f.steps);
    test::recordValidation(fmt::format("pack_permeability_{}cpd", cpd), "k_over_carman_kozeny",
                           f.k / ref, 1.0, 0.15, "-", std::abs(err) <= 0.15);
    EXPECT_LE(std::abs(err), 0.15) << cpd;
  }
}

TEST(PackPermeability, CarmanKozeny) { checkPack({8, 12}); }
TEST(PackPermeability, Fine) { checkPack({16}); }

}  // namespace
}  // namespace hfdib::washcoat

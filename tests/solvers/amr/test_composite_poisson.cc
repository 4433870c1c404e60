// Composite grid of an adaptive hierarchy: the operator's structure (symmetric, D G = -A,
// conservative), the projection's mass conservation, and the pressure Poisson problem against a
// closed-form solution with the coarse-fine interface crossing it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "solvers/amr/CompositeGrid.h"
#include "solvers/amr/CompositeMultigrid.h"
#include "tests/support/ValidationSummary.h"

using namespace hfdib;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::array<BoundaryType, 6> walls() {
  std::array<BoundaryType, 6> b;
  b.fill(BoundaryType::Wall);
  return b;
}

/// Unit box, n finest cells per side, `levels` levels; level 0 in a band of `bandCells` finest
/// cells around the sphere of radius 0.3 at the centre.
std::shared_ptr<const AmrHierarchy> sphereBand(int n, int levels, double bandCells,
                                               std::array<bool, 3> periodic = {false, false,
                                                                               false}) {
  const double h = 1.0 / n;
  auto d = [](const std::array<double, 3>& x) {
    const double r = std::sqrt((x[0] - 0.5) * (x[0] - 0.5) + (x[1] - 0.5) * (x[1] - 0.5) +
                               (x[2] - 0.5) * (x[2] - 0.5));
    return std::abs(r - 0.3);
  };
  return AmrHierarchy::build({n, n, n}, periodic, h, levels,
                             surfaceBandCriterion(d, h, bandCells * h));
}

struct PoissonError {
  double maxError = 0, l2Error = 0;
  int iterations = 0;
  size_t cells = 0;
  double seconds = 0;
};

/// -Laplacian p = 3 pi^2 p with p = cos(pi x) cos(pi y) cos(pi z): zero normal gradient on the
/// walls of the unit box and zero mean, so it is the closed box's solution.
PoissonError solveCosine(std::shared_ptr<const AmrHierarchy> h) {
  auto grid = std::make_shared<CompositeGrid>(h, walls());
  CompositeMultigrid mg(*grid);
  const size_t n = grid->cellCount();
  std::vector<double> b(n), x(n, 0.0), exact(n);
  for (size_t c = 0; c < n; ++c) {
    const auto p = h->centre(c);
    exact[c] = std::cos(kPi * p[0]) * std::cos(kPi * p[1]) * std::cos(kPi * p[2]);
    b[c] = grid->volumes()[c] * 3 * kPi * kPi * exact[c];
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto stats = mg.solve(b, x, 1e-10, 200);
  PoissonError e;
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(stats.converged);
  e.iterations = stats.iterations;
  e.cells = n;
  // The discrete solution is defined up to a constant: compare after removing the volume mean
  // of the difference.
  double mean = 0, vol = 0;
  for (size_t c = 0; c < n; ++c) {
    mean += grid->volumes()[c] * (x[c] - exact[c]);
    vol += grid->volumes()[c];
  }
  mean /= vol;
  for (size_t c = 0; c < n; ++c) {
    const double d = x[c] - exact[c] - mean;
    e.maxError = std::max(e.maxError, std::abs(d));
    e.l2Error += grid->volumes()[c] * d * d;
  }
  e.l2Error = std::sqrt(e.l2Error / vol);
  return e;
}

}  // namespace

TEST(CompositeGrid, OperatorIsSymmetricConservativeAndMinusDivGrad) {
  auto h = sphereBand(32, 3, 2, {true, false, false});
  std::array<BoundaryType, 6> bc = walls();
  bc[0] = bc[1] = BoundaryType::Periodic;
  bc[3] = BoundaryType::Outlet;
  CompositeGrid g(h, bc);
  const auto& a = g.laplacian();
  const double asym = (CompositeGrid::Matrix(a.transpose()) - a).norm() / a.norm();
  std::printf("%zu leaves, %zu faces; ||A - A^T|| / ||A|| = %.2e\n", g.cellCount(),
              g.faces().size(), asym);
  EXPECT_EQ(asym, 0.0);  // assembled from symmetric face terms: exactly symmetric
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> p(g.cellCount()), ap, grad, div;
  for (double& v : p) v = U(rng);
  multiply(a, p, ap);
  g.gradient(p, grad);
  g.divergence(grad, div);
  double worst = 0, scale = 0;
  for (size_t c = 0; c < p.size(); ++c) {
    worst = std::max(worst, std::abs(div[c] + ap[c]));
    scale = std::max(scale, std::abs(ap[c]));
  }
  std::printf("max |D G p + A p| / max |A p| = %.2e\n", worst / scale);
  EXPECT_LT(worst / scale, 1e-13);  // the same face terms in another order: round-off
  // Conservation: sum of D u over all leaves = the net flux through the box faces only (the
  // interior faces, coarse-fine included, cancel).
  std::vector<double> u(g.faces().size());
  for (double& v : u) v = U(rng);
  g.divergence(u, div);
  double total = 0, boundary = 0;
  for (double d : div) total += d;
  for (size_t f = 0; f < u.size(); ++f) {
    const auto& fc = g.faces()[f];
    if (fc.nLo == 0) boundary -= fc.area * u[f];
    if (fc.nHi == 0) boundary += fc.area * u[f];
  }
  std::printf("sum D u = %.6e, flux through the box faces = %.6e\n", total, boundary);
  EXPECT_NEAR(total, boundary, 1e-12);
}

TEST(CompositeGrid, ProjectionConservesMassOnEveryLeaf) {
  // A random velocity projected on the composite grid: D u is the solver's residual on every
  // leaf, and the net flux out of any set of leaves (here the refined shell) is the sum of it.
  auto h = sphereBand(32, 3, 2);
  auto g = std::make_shared<CompositeGrid>(h, walls());
  CompositeMultigrid mg(*g);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> u(g->faces().size()), div, phi(g->cellCount(), 0.0), grad;
  for (size_t f = 0; f < u.size(); ++f) u[f] = g->faces()[f].wall ? 0.0 : U(rng);
  g->divergence(u, div);
  double before = 0;
  for (double d : div) before = std::max(before, std::abs(d));
  const double tol = 1e-10;
  std::vector<double> rhs(div.size());
  for (size_t c = 0; c < div.size(); ++c) rhs[c] = -div[c];  // A phi = -D u: D (u - G phi) = 0
  const auto stats = mg.solve(rhs, phi, tol, 200);
  ASSERT_TRUE(stats.converged);
  g->gradient(phi, grad);
  for (size_t f = 0; f < u.size(); ++f) u[f] -= grad[f];
  g->divergence(u, div);
  double after = 0, shell = 0, norm = 0;
  for (size_t c = 0; c < div.size(); ++c) {
    after = std::max(after, std::abs(div[c]));
    norm += div[c] * div[c];
    if (h->leaf(c).level == 0) shell += div[c];
  }
  std::printf("max |D u| before %.3e, after %.3e (%d MGPCG iterations); net flux out of the "
              "fine shell %.3e\n",
              before, after, stats.iterations, shell);
  // The residual norm is at most tol ||b||; its largest entry cannot exceed that norm.
  EXPECT_LT(after, tol * before * std::sqrt(double(div.size())));
  EXPECT_LT(std::abs(shell), tol * before * std::sqrt(double(div.size())));
  test::recordValidation("amr_projection_sphere_band", "max_divergence_over_initial",
                         after / before, 0, 1e-8, "1", after / before < 1e-8);
}

TEST(CompositeGrid, PoissonAgainstClosedForm) {
  // Uniform grids of 16, 32, 64 cells and composite grids with the finest level 32 / 64 in a
  // band of 4 cells around the sphere r = 0.3 (3 levels: h, 2h, 4h).
  std::printf("grid              cells   iters  max error  L2 error   s\n");
  auto row = [](const char* name, const PoissonError& e) {
    std::printf("%-16s %7zu %6d  %.3e  %.3e  %.2f\n", name, e.cells, e.iterations, e.maxError,
                e.l2Error, e.seconds);
  };
  const PoissonError u16 = solveCosine(sphereBand(16, 1, 4));
  const PoissonError u32 = solveCosine(sphereBand(32, 1, 4));
  const PoissonError u64 = solveCosine(sphereBand(64, 1, 4));
  const PoissonError c32 = solveCosine(sphereBand(32, 3, 4));
  const PoissonError c64 = solveCosine(sphereBand(64, 3, 4));
  row("uniform 16", u16);
  row("uniform 32", u32);
  row("uniform 64", u64);
  row("composite 32/3", c32);
  row("composite 64/3", c64);
  const double orderUniform = std::log2(u32.maxError / u64.maxError);
  const double orderComposite = std::log2(c32.maxError / c64.maxError);
  const double orderCompositeL2 = std::log2(c32.l2Error / c64.l2Error);
  std::printf("order (max): uniform %.2f, composite %.2f (L2 %.2f)\n", orderUniform,
              orderComposite, orderCompositeL2);
  // Second order on the uniform grid (the 7-point Laplacian with midpoint right-hand side).
  EXPECT_GT(orderUniform, 1.8);
  // The composite grid: the solution is smooth everywhere, so the refinement near the sphere
  // does not help and the composite error is that of its coarsest spacing (4 h = 1/16); what is
  // tested is that the coarse-fine faces add no error of their own: within 1.5x of the uniform
  // grid of 16 (measured 0.96), converging at least at order 1.2 (measured 1.45 from 32 to 64;
  // the Losasso two-point flux, tried first, gave 0.67 and a 10x larger error).
  const double ratio = c64.maxError / u16.maxError;
  std::printf("composite 64/3 max error / uniform 16 = %.3f\n", ratio);
  EXPECT_LT(ratio, 1.5);
  EXPECT_GT(orderComposite, 1.2);
  test::recordValidation("amr_poisson_cosine", "order_max_composite", orderComposite, 1.45, 0.25,
                         "1", orderComposite > 1.2);
  test::recordValidation("amr_poisson_cosine", "order_max_uniform", orderUniform, 2.0, 0.2, "1",
                         orderUniform > 1.8);
  test::recordValidation("amr_poisson_cosine", "max_error_composite64_over_uniform16", ratio, 1.0,
                         1.5, "1", ratio < 1.5);
  // MGPCG with the levels as multigrid: iterations stay bounded as the grid is refined.
  EXPECT_LE(c64.iterations, c32.iterations + 8);
}

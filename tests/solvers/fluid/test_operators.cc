// MAC operators: the projection is exact (div grad = the Poisson operator), Laplacian and
// advection against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solvers/fluid/MacGrid.h"
#include "solvers/fluid/PoissonMultigrid.h"

using namespace hfdib;

namespace {

std::array<BoundaryFace, 6> faces(BoundaryType x, BoundaryType y, BoundaryType z) {
  std::array<BoundaryFace, 6> f{};
  f[0].type = f[1].type = x;
  f[2].type = f[3].type = y;
  f[4].type = f[5].type = z;
  return f;
}

}  // namespace

TEST(MacGrid, DivergenceOfGradientIsThePoissonOperator) {
  // With an outlet on y+, walls elsewhere and a solid block inside: -h^2 div(grad p) = A p.
  auto bc = faces(BoundaryType::Wall, BoundaryType::Wall, BoundaryType::Periodic);
  bc[3].type = BoundaryType::Outlet;
  auto t = BlockTopology::build({16, 16, 8}, {false, false, true}, 0.1, [](int i, int j, int) {
    return !(i >= 5 && i < 9 && j >= 4 && j < 7);
  });
  MacGrid mac(t, bc, false);
  PoissonMultigrid mg(t, {false, false, false, true, false, false});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> p(t->cellCount(), 0.0), ap(p.size()), div(p.size());
  for (size_t c = 0; c < p.size(); ++c)
    if (t->isFluid(int64_t(c))) p[c] = U(rng);
  FaceField g = mac.makeFaceField();
  mac.gradient(p, g);
  mac.divergence(g, div);
  mg.apply(p, ap);
  double maxDiff = 0;
  for (size_t c = 0; c < p.size(); ++c)
    if (t->isFluid(int64_t(c))) maxDiff = std::max(maxDiff, std::abs(-0.01 * div[c] - ap[c]));
  std::printf("max | -h^2 div grad p - A p | = %.3e\n", maxDiff);
  EXPECT_LT(maxDiff, 1e-12);  // identical up to round-off of O(1) values
}

TEST(MacGrid, LaplacianExactForQuadraticProfile) {
  // u_x = y^2 between no-slip walls moving with u_x = y^2 at the walls (y = 0: 0; y = H: H^2):
  // the ghost treatment 2 u_wall - u is exact for a quadratic up to O(h^2) at the first face;
  // interior faces must give exactly Laplacian = 2.
  const int n = 16;
  const double h = 1.0 / n;
  auto bc = faces(BoundaryType::Periodic, BoundaryType::Wall, BoundaryType::Periodic);
  bc[3].velocity = {1.0, 0, 0};
  auto t = BlockTopology::build({8, n, 8}, {true, false, true}, h, [](int, int, int) { return true; });
  MacGrid mac(t, bc, false);
  FaceField u = mac.makeFaceField(), lap = mac.makeFaceField();
  for (size_t c = 0; c < t->cellCount(); ++c)
    if (mac.kind(0)[c] == kUnknown) {
      const double y = (t->cellCoord(int64_t(c))[1] + 0.5) * h;
      u[0][c] = y * y;
    }
  mac.laplacian(u, lap, true);
  double interior = 0, wall = 0;
  for (size_t c = 0; c < t->cellCount(); ++c) {
    if (mac.kind(0)[c] != kUnknown) continue;
    const int j = t->cellCoord(int64_t(c))[1];
    const double err = std::abs(lap[0][c] / (h * h) - 2.0);
    (j == 0 || j == n - 1 ? wall : interior) = std::max(j == 0 || j == n - 1 ? wall : interior, err);
  }
  std::printf("Laplacian of y^2: interior error %.2e, wall-face error %.3f\n", interior, wall);
  EXPECT_LT(interior, 1e-9);
  // At the first face the ghost 2 u_w - u gives (u2 - 3 u1 + 2 u_w) / h^2 = 1.5 instead of 2 for
  // u = y^2 (both walls): the O(1) local truncation error of the ghost-cell method, which still
  // gives a second-order solution (Poiseuille validation). Closed form: error exactly 0.5.
  EXPECT_NEAR(wall, 0.5, 1e-9);
}

TEST(MacGrid, AdvectionOfUniformFlowVanishes) {
  // A uniform periodic flow has div(u u) = 0 exactly, for both convective schemes.
  for (bool vanLeer : {false, true}) {
    auto bc = faces(BoundaryType::Periodic, BoundaryType::Periodic, BoundaryType::Periodic);
    auto t = BlockTopology::build({8, 12, 8}, {true, true, true}, 0.1,
                                  [](int, int, int) { return true; });
    MacGrid mac(t, bc, vanLeer);
    FaceField u = mac.makeFaceField(), adv = mac.makeFaceField();
    for (int a = 0; a < 3; ++a)
      for (size_t c = 0; c < t->cellCount(); ++c)
        if (mac.kind(a)[c] == kUnknown) u[a][c] = 0.3 + 0.2 * a;
    mac.advection(u, adv);
    double m = 0;
    for (int a = 0; a < 3; ++a)
      for (double v : adv[a]) m = std::max(m, std::abs(v));
    EXPECT_LT(m, 1e-12) << "vanLeer=" << vanLeer;
  }
}

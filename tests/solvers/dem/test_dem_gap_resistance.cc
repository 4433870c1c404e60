// The tangential sub-grid resistance of a gap (GapResistance.h) against its independent
// properties: the plane-wall limit's log coefficients of Goldman, Cox & Brenner (1967), the
// equal-sphere coefficients of Jeffrey & Onishi (1984), reciprocity (a symmetric resistance),
// dissipation (positive semi-definite) and no singular load for a pair in contact moving as
// one rigid body (all six rigid motions, several size ratios).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <numbers>

#include "solvers/dem/GapResistance.h"

namespace hfdib::dem {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kMu = 0.7, kPi = std::numbers::pi;
const Vec3 kNormal = Vec3(0.3, -0.5, 0.8).normalized();

using Vec12 = Eigen::Matrix<double, 12, 1>;

Vec12 velocities(const Vec3& ua, const Vec3& wa, const Vec3& ub, const Vec3& wb) {
  Vec12 v;
  v << ua, wa, ub, wb;
  return v;
}

TEST(GapResistance, WallLimitHasGoldmanCoxBrennerLogCoefficients) {
  // Sphere of radius a above a wall below it (normal from the sphere to the wall: -z).
  const double a = 2e-3, L = 1.7;
  const Mat12 r = tangentialResistance(kMu, a, std::numeric_limits<double>::infinity(),
                                       -Vec3::UnitZ(), L);
  const Vec12 translate = velocities(Vec3::UnitX(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  const Vec12 rotate = velocities(Vec3::Zero(), Vec3::UnitY(), Vec3::Zero(), Vec3::Zero());
  const Vec12 lt = -r * translate, lr = -r * rotate;
  // GCB 1967: F = -6 pi mu a U (8/15) L, T_y = +8 pi mu a^2 U (1/10) L (the wall drags the
  // bottom back); F_x = +6 pi mu a^2 Omega (2/15) L, T_y = -8 pi mu a^3 Omega (2/5) L.
  const double fT = lt[0] / (-6 * kPi * kMu * a * L), tT = lt[4] / (8 * kPi * kMu * a * a * L);
  const double fR = lr[0] / (6 * kPi * kMu * a * a * L), tR = lr[4] / (-8 * kPi * kMu * a * a * a * L);
  fmt::print("wall: F_t {:.6f} (8/15), T_t {:.6f} (1/10), F_r {:.6f} (2/15), T_r {:.6f} (2/5)\n",
             fT, tT, fR, tR);
  EXPECT_NEAR(fT, 8.0 / 15, 1e-12);
  EXPECT_NEAR(tT, 0.1, 1e-12);
  EXPECT_NEAR(fR, 2.0 / 15, 1e-12);
  EXPECT_NEAR(tR, 0.4, 1e-12);
  // No load along the normal, none from a normal spin; the wall's own sliding is relative.
  EXPECT_NEAR(lt[2], 0, 1e-15);
  EXPECT_NEAR((r * velocities(Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero())).norm(), 0,
              1e-15);
  EXPECT_NEAR((r * velocities(Vec3::UnitX(), Vec3::Zero(), Vec3::UnitX(), Vec3::Zero())).norm(), 0,
              1e-15);
  // A very large second sphere tends to the wall.
  const Mat12 big = tangentialResistance(kMu, a, 1e7 * a, -Vec3::UnitZ(), L);
  const double bigError = (big.topLeftCorner<6, 6>() - r.topLeftCorner<6, 6>()).norm();
  const double wallNorm = r.topLeftCorner<6, 6>().norm();
  EXPECT_LT(bigError, 1e-6 * wallNorm);
}

TEST(GapResistance, EqualSpheresHaveJeffreyOnishiLogCoefficients) {
  // Jeffrey & Onishi 1984 at lambda = 1: Y^A_11 = (1/6) ln, Y^B_11 = -(1/4) ln (4 pi mu a^2),
  // Y^C_11 = (1/5) ln (8 pi mu a^3), Y^C_12 = (1/20) ln ... in the pair's units
  // (pi mu (a1 + a2)^3 = 8 pi mu a^3).
  const double a = 1e-3, L = 2.3;
  const Mat12 r = tangentialResistance(kMu, a, a, Vec3::UnitZ(), L);
  const double yA = r(0, 0) / (6 * kPi * kMu * a * L);
  const double yB = r(3, 1) / (4 * kPi * kMu * a * a * L);  // T = -Y^B (U x n) 4 pi mu a^2
  const double yC11 = r(3, 3) / (8 * kPi * kMu * a * a * a * L);
  const double yC12 = r(3, 9) / (8 * kPi * kMu * a * a * a * L);
  fmt::print("equal spheres: Y^A_11 {:.6f} (1/6), Y^B_11 {:.6f} (-1/4), Y^C_11 {:.6f} (1/5), "
             "Y^C_12 {:.6f} (1/20)\n", yA, yB, yC11, yC12);
  EXPECT_NEAR(yA, 1.0 / 6, 1e-12);
  EXPECT_NEAR(yB, -0.25, 1e-12);
  EXPECT_NEAR(yC11, 0.2, 1e-12);
  EXPECT_NEAR(yC12, 0.05, 1e-12);
}

TEST(GapResistance, SymmetricDissipativeAndBlindToRigidMotion) {
  for (const double ratio : {1.0, 0.4, 3.0, 25.0}) {
    const double a = 1e-3, b = ratio * a, L = 1.3;
    const Mat12 r = tangentialResistance(kMu, a, b, kNormal, L);
    const double scale = r.norm();
    EXPECT_LT((r - r.transpose()).norm(), 1e-14 * scale) << ratio;
    const Eigen::SelfAdjointEigenSolver<Mat12> eig(r);
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * scale) << ratio;
    // The pair in contact: B's centre at (a + b) n from A's. Rigid motions about A's centre.
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k);
      worst = std::max(worst, (r * velocities(e, Vec3::Zero(), e, Vec3::Zero())).norm());
      worst = std::max(worst, (r * velocities(Vec3::Zero(), e, e.cross((a + b) * kNormal), e)).norm());
    }
    fmt::print("b / a = {}: min eigenvalue / |R| {:.2e}, rigid-motion load / |R| {:.2e}\n", ratio,
               eig.eigenvalues().minCoeff() / scale, worst / scale);
    EXPECT_LT(worst, 1e-12 * scale) << ratio;
  }
}

TEST(GapResistance, LogFactorStartsAtTheCutOffAndSaturates) {
  LubricationOptions o{1e-3, 1e-4, 0.01};
  const double rStar = 5e-4;  // h_min = 5e-6
  for (const bool wall : {true, false}) {
    EXPECT_EQ(tangentialLogFactor(o, 1e-4, rStar, wall), 0);
    EXPECT_EQ(tangentialLogFactor(o, 2e-4, rStar, wall), 0);
    EXPECT_NEAR(tangentialLogFactor(o, 2e-5, rStar, wall), std::log(5.0), 1e-14);
    EXPECT_NEAR(tangentialLogFactor(o, 1e-7, rStar, wall), std::log(20.0), 1e-14);
    EXPECT_NEAR(tangentialLogFactor(o, -1e-5, rStar, wall), std::log(20.0), 1e-14);  // contact
    EXPECT_EQ(tangentialLogFactor(LubricationOptions{}, 1e-6, rStar, wall), 0);
  }
  o.tangentialCutoff = 4e-5;  // its own cut-off, for walls and (unset) pairs
  for (const bool wall : {true, false}) {
    EXPECT_EQ(tangentialLogFactor(o, 5e-5, rStar, wall), 0);
    EXPECT_NEAR(tangentialLogFactor(o, 2e-5, rStar, wall), std::log(2.0), 1e-14);
  }
  o.tangential = true;
  EXPECT_DOUBLE_EQ(o.range(), 1e-4);
  o.pairTangentialCutoff = 1.6e-4;  // between two bodies only
  EXPECT_NEAR(tangentialLogFactor(o, 2e-5, rStar, false), std::log(8.0), 1e-14);
  EXPECT_NEAR(tangentialLogFactor(o, 2e-5, rStar, true), std::log(2.0), 1e-14);
  EXPECT_GT(tangentialLogFactor(o, 1.2e-4, rStar, false), 0);  // beyond the squeeze's cut-off
  EXPECT_DOUBLE_EQ(o.range(), 1.6e-4);  // the links' search reaches it
}

}  // namespace
}  // namespace hfdib::dem

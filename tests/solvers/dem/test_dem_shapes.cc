// Validation: contact of non-spherical level-set bodies.
//  (a) An ellipsoid (semi-axes 6, 4, 3 mm) released in a tilted orientation onto a plane comes to
//      rest in its stable orientation, the shortest axis vertical, with its centre at the smallest
//      semi-axis (the only minimum of the potential energy m g h(n), h(n) = sqrt(sum a_i^2 n_i^2)
//      the support height along the vertical n in the body frame).
//  (b) Static narrow phase of spherocylinders (rods) against the closed forms of two cylinders
//      crossing: the contact normal is the common perpendicular of the axes (a x b), the point the
//      midpoint of the closest points of the axes, the overlap 2 r - (axis distance); crossing at
//      a cap (sphere against cylinder); and a non-convex body (a U of two parallel rods) under a
//      rod lying across both arms: two regions, each with its own point.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/Errors.h"
#include "geometry/BodyFrame.h"
#include "solvers/dem/NarrowPhase.h"
#include "tests/geometry/ClosedForms.h"
#include "tests/solvers/dem/DemTestUtil.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::dem {
namespace {

constexpr double kG = 9.81;

double deg(double d) { return d * std::numbers::pi / 180; }

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Without rolling resistance the ellipsoid rolls and rocks without slipping, which dissipates
// almost nothing (the total energy went from 1.61 to 1.55 m g a_min in 4 s; rest: 1.0); with the
// type-C rolling and twisting resistance (mu_r = 0.1, ContactLaw.h) it comes to rest.
TEST(DemShapes, EllipsoidSettlesOnItsShortAxis) {
  const auto t0 = std::chrono::steady_clock::now();
  const Vec3 axes(6e-3, 4e-3, 3e-3);
  // 16 voxels across the smallest dimension (6 mm), points every a_min / 8.
  ContactShape shape =
      makeContactShape("ellipsoid", buildLevelSet(EllipsoidShape{axes}, {16, 3}), axes.z() / 8);
  DemOptions o;
  o.law = NormalLaw::LinearSpringDashpot;
  o.gravity = Vec3(0, 0, -kG);
  DemSystem dem(o);
  const int s = dem.addShape(std::move(shape));
  Material m;
  m.name = "ellipsoid";
  m.density = 2500;
  m.linearStiffness = 1000;  // pair 500 N/m: static overlap m g / k = 1.5e-5 m = 0.5 % of a_min
  m.restitution = 0.3;
  m.friction = 0.5;
  m.rollingFriction = 0.1;
  const int mat = dem.addMaterial(m);
  dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
  // Long axis 40 deg below the horizontal, then turned 30 deg about it: the short axis is 41 deg
  // from the vertical and no principal axis is horizontal-symmetric to the drop.
  const Quat q = Quat(Eigen::AngleAxisd(deg(40), Vec3::UnitY())) *
                 Quat(Eigen::AngleAxisd(deg(30), Vec3::UnitX()));
  const Vec3 up = q.toRotationMatrix().transpose() * Vec3::UnitZ();  // vertical in the body frame
  const double support = axes.cwiseProduct(up).norm();               // lowest point depth
  const double drop = 2e-3;
  const int b = dem.addBody(s, mat, Vec3(0, 0, support + drop), q);
  const double mass = dem.bodies()[b].mass;
  const double energyScale = mass * kG * axes.z();
  const double threshold = 1e-8 * energyScale;
  const double dt = dem.stableTimeStep();
  // Settled: the kinetic energy stays below 1e-8 m g a_min for 0.1 s (rocking passes through zero
  // kinetic energy twice per period, so a single sample below the threshold is not rest). The
  // settling time is the last time the energy was above it.
  const double hold = 0.1, tMax = 4.0;
  double lastAbove = 0;
  int steps = 0;
  while (dem.time() < tMax && dem.time() - lastAbove < hold) {
    dem.step(dt);
    ++steps;
    if (dem.kineticEnergy() >= threshold) lastAbove = dem.time();
  }
  const RigidBody& body = dem.bodies()[b];
  const Mat3 r = body.rotation();
  const double axisZ = std::abs(r.col(2).z());
  const double overlap = mass * kG / 500;
  const double height = body.state.position.z();
  const double heightErr = std::abs((height + overlap) / axes.z() - 1);
  const bool settled = dem.time() - lastAbove >= hold;
  fmt::print("ellipsoid: settled {} at t = {:.4f} s ({} steps, dt {:.2e} s), KE/(m g a) = {:.2e}; "
             "|short axis . z| = {:.7f}, |long axis . z| = {:.2e}; centre height {:.5e} m, "
             "a_min - overlap = {:.5e} m (error {:.2e}); {:.2f} s\n",
             settled, lastAbove, steps, dt, dem.kineticEnergy() / energyScale, axisZ,
             std::abs(r.col(0).z()), height, axes.z() - overlap, heightErr, seconds(t0));
  hfdib::test::recordValidation("dem_ellipsoid_settle", "settling_time", lastAbove, 0, tMax - hold,
                                "s", settled);
  hfdib::test::recordValidation("dem_ellipsoid_settle", "short_axis_vertical_error", 1 - axisZ, 0,
                                1e-3, "-", 1 - axisZ < 1e-3);
  hfdib::test::recordValidation("dem_ellipsoid_settle", "centre_height_rel_error", heightErr, 0,
                                0.01, "-", heightErr <= 0.01);
  EXPECT_TRUE(settled);
  EXPECT_GT(axisZ, 0.999);
  EXPECT_LE(heightErr, 0.01);
}

// ---- Rods ----------------------------------------------------------------------------------

constexpr double kRodRadius = 2e-3, kRodLength = 12e-3;  // cylinder part; aspect ratio 4

ContactShape rodShape() {
  // 16 voxels across the diameter, points every r / 8.
  return makeContactShape("rod",
                          buildLevelSet(SpherocylinderShape{kRodRadius, kRodLength}, {16, 3}),
                          kRodRadius / 8);
}

TEST(DemShapes, RodMomentsAboutItsOwnAxes) {
  // The rigid-body update takes principalMoments about body x, y, z. A spherocylinder keeps its
  // axis along z, so its moments must be (I_t, I_t, I_a), not sorted (I_a, I_t, I_t): sorted, a
  // rod of aspect ratio 4 gets a tenth of its inertia about body x and, coupled to a fluid, tumbles
  // unstably (sessions 1-10 had this). Closed form: tests/geometry/ClosedForms.h.
  const ContactShape rod = rodShape();
  const double r = kRodRadius, l = kRodLength;
  const Vec3 exact = hfdib::test::spherocylinderClosedForm(r, l).inertia;
  double worst = 0;
  for (int a = 0; a < 3; ++a)
    worst = std::max(worst, std::abs(rod.principalMoments[a] / exact[a] - 1));
  fmt::print("rod moments about x, y, z: {:.5g} {:.5g} {:.5g} m^5 (exact {:.5g} {:.5g} {:.5g}); "
             "largest error {:.2e}\n",
             rod.principalMoments.x(), rod.principalMoments.y(), rod.principalMoments.z(),
             exact.x(), exact.y(), exact.z(), worst);
  // 5e-3: the level-set integration's moments are good to ~1e-3 at 16 voxels across (the
  // geometry tests hold 1e-2 at 10); the sorted moments were off by a factor 10.
  hfdib::test::recordValidation("dem_rod_body_moments", "moment_rel_error", worst, 0, 5e-3, "-",
                                worst <= 5e-3);
  EXPECT_LE(worst, 5e-3);

  // The same rod tilted in its level set (axis 30 deg off z) is not in its body frame: refused.
  const Mat3 tilt = Eigen::AngleAxisd(deg(30), Vec3::UnitX()).toRotationMatrix();
  const auto tilted = [&](const Vec3& p) {
    const Vec3 q = tilt.transpose() * p;
    const double along = std::clamp(q.z(), -l / 2, l / 2);
    return (q - Vec3(0, 0, along)).norm() - r;
  };
  const double half = l / 2 + 2 * r;
  const LevelSet ls = buildLevelSetFromDistance(tilted, Aabb{Vec3::Constant(-half),
                                                             Vec3::Constant(half)}, r / 8);
  EXPECT_THROW(makeContactShape("tilted rod", ls, r / 8), hfdib::InputError);
}

/// Rotation taking the body z axis (the rod's) to `axis`.
Mat3 alongAxis(const Vec3& axis) {
  return Quat::FromTwoVectors(Vec3::UnitZ(), axis.normalized()).toRotationMatrix();
}

std::vector<ContactRegion> regions(const ContactShape& sa, const RigidPose& pa,
                                   const ContactShape& sb, const RigidPose& pb) {
  LevelSetSampler samplerA(sa.levelSet), samplerB(sb.levelSet);
  NarrowPhaseOptions npo;
  npo.margin = std::max(sa.spacing, sb.spacing);  // what DemSystem uses without adhesion
  return contactBodyBody(PlacedBody{&sa, pa, &samplerA}, PlacedBody{&sb, pb, &samplerB}, npo);
}

struct Expected {
  Vec3 point, normal;
  double overlap;
};

/// Compares one region with the closed form; records and asserts. Tolerances (the issue names
/// none): point within 1e-2 r, overlap within 1 %, normal within 3e-3 rad: the level set's own
/// normals at 8 voxels per radius are good to 9.2e-4 rad (max over the rod's surface, 4.4e-4
/// rms, measured with central differences over half a voxel), and a refined point off the true
/// one by up to 7e-3 r (shallow crossings, where the gap is nearly flat along the crossing) tilts
/// a cylinder's normal by as much again.
void checkRegion(const std::string& name, const ContactRegion& c, const Expected& e) {
  const double angle = std::acos(std::min(1.0, std::abs(c.normal.dot(e.normal))));
  const double pointErr = (c.point - e.point).norm() / kRodRadius;
  const double overlapErr = std::abs(c.overlap / e.overlap - 1);
  fmt::print("{}: normal ({:+.6f}, {:+.6f}, {:+.6f}) angle error {:.2e} rad; point error {:.2e} r; "
             "overlap {:.5e} m, reference {:.5e} m (error {:.2e}); {} points\n",
             name, c.normal.x(), c.normal.y(), c.normal.z(), angle, pointErr, c.overlap, e.overlap,
             overlapErr, c.points);
  hfdib::test::recordValidation(name, "normal_angle_error", angle, 0, 3e-3, "rad", angle < 3e-3);
  hfdib::test::recordValidation(name, "point_error_over_radius", pointErr, 0, 1e-2, "-",
                                pointErr < 1e-2);
  hfdib::test::recordValidation(name, "overlap_rel_error", overlapErr, 0, 0.01, "-",
                                overlapErr <= 0.01);
  EXPECT_LT(angle, 3e-3) << name;
  EXPECT_LT(pointErr, 1e-2) << name;
  EXPECT_LE(overlapErr, 0.01) << name;
}

TEST(DemShapes, CrossingRodsContact) {
  const auto t0 = std::chrono::steady_clock::now();
  const ContactShape rod = rodShape();
  const double delta = 0.01 * kRodRadius;  // overlap 1 % of the radius
  for (double phi : {90.0, 60.0, 30.0}) {
    // Rod A along x at the origin, rod B in the horizontal plane at phi from A, above it.
    const Vec3 a = Vec3::UnitX(), bAxis(std::cos(deg(phi)), std::sin(deg(phi)), 0);
    const double d = 2 * kRodRadius - delta;  // axis distance
    const RigidPose pa{alongAxis(a), Vec3::Zero()}, pb{alongAxis(bAxis), Vec3(0, 0, d)};
    const std::vector<ContactRegion> c = regions(rod, pa, rod, pb);
    const std::string name = fmt::format("dem_rods_cross_{:.0f}deg", phi);
    ASSERT_EQ(c.size(), 1u) << name;
    checkRegion(name, c[0], {Vec3(0, 0, 0.5 * d), a.cross(bAxis).normalized(), delta});
  }
  {
    // Crossing at a cap: rod B (along y) passes over the end of rod A, its axis 0.5 r beyond the
    // centre of A's end hemisphere: a sphere of radius r against a cylinder, the normal along
    // their centre-to-axis line (in the x-z plane), tilted 14.5 deg from the vertical.
    const Vec3 cap(0.5 * kRodLength, 0, 0);
    const double dx = 0.5 * kRodRadius, d = 2 * kRodRadius - delta;
    const Vec3 bCentre = cap + Vec3(dx, 0, std::sqrt(d * d - dx * dx));
    const RigidPose pa{alongAxis(Vec3::UnitX()), Vec3::Zero()};
    const RigidPose pb{alongAxis(Vec3::UnitY()), bCentre};
    const std::vector<ContactRegion> c = regions(rod, pa, rod, pb);
    const Vec3 n = (bCentre - cap).normalized();
    ASSERT_EQ(c.size(), 1u);
    checkRegion("dem_rods_cross_cap", c[0], {cap + 0.5 * d * n, n, delta});
  }
  fmt::print("crossing rods: {:.2f} s\n", seconds(t0));
}

TEST(DemShapes, RodAcrossNonConvexBodyGivesTwoRegions) {
  const auto t0 = std::chrono::steady_clock::now();
  // A "U" (staple) of three rods of radius r: two parallel arms along x at y = +-s, joined by a
  // bar along y at x = -L/2; built from the exact signed distance of the union of capsules (min
  // of the distances to the three segments, minus r).
  const double r = kRodRadius, s = 4e-3, half = 0.5 * kRodLength;
  struct Segment { Vec3 p, q; };
  const std::vector<Segment> segments{{Vec3(-half, -s, 0), Vec3(half, -s, 0)},
                                      {Vec3(-half, s, 0), Vec3(half, s, 0)},
                                      {Vec3(-half, -s, 0), Vec3(-half, s, 0)}};
  auto sdf = [&](const Vec3& x) {
    double best = 1e300;
    for (const Segment& g : segments) {
      const Vec3 e = g.q - g.p;
      const double t = std::clamp((x - g.p).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (x - g.p - t * e).norm());
    }
    return best - r;
  };
  const double h = 2 * r / 16;  // the rods' resolution
  const Aabb box{Vec3(-half - r, -s - r, -r), Vec3(half + r, s + r, r)};
  // The DEM takes shapes in their body frame (centroid at the origin): the staple's sits 0.9 mm
  // towards its bar, so it is moved there and placed back by its pose.
  const BodyFrameLevelSet body = toBodyFrame(buildLevelSetFromDistance(sdf, box, h, 3));
  const ContactShape staple = makeContactShape("staple", body.levelSet, r / 8);
  const ContactShape rod = rodShape();
  // Rod C along y lying across both arms at x = 2 mm, overlapping each by 1 % of r.
  const double delta = 0.01 * r, d = 2 * r - delta, xc = 2e-3;
  const RigidPose pu = body.bodyToInput;
  const RigidPose pc{alongAxis(Vec3::UnitY()), Vec3(xc, 0, d)};
  std::vector<ContactRegion> c = regions(staple, pu, rod, pc);
  ASSERT_EQ(c.size(), 2u);
  std::sort(c.begin(), c.end(),
            [](const ContactRegion& p, const ContactRegion& q) { return p.point.y() < q.point.y(); });
  checkRegion("dem_rod_on_staple_arm_minus", c[0], {Vec3(xc, -s, 0.5 * d), Vec3::UnitZ(), delta});
  checkRegion("dem_rod_on_staple_arm_plus", c[1], {Vec3(xc, s, 0.5 * d), Vec3::UnitZ(), delta});
  fmt::print("rod on staple: {:.2f} s\n", seconds(t0));
}

}  // namespace
}  // namespace hfdib::dem

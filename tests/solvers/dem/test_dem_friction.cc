// Validation: Coulomb friction on an incline (../shared/reference/contact_mechanics.md, Friction).
// The incline is the plane wall z = 0 (normal +z) with gravity tilted to
// g (sin theta, 0, -cos theta); friction mu = 0.5 (friction angle atan 0.5 = 26.57 deg).
//   Box (rounded box): sticks for tan theta < mu, else slides with a = g (sin theta - mu cos theta).
//   Sphere: rolls without slipping for tan theta < 7/2 mu with a = 5/7 g sin theta; above, slides
//   with a = g (sin theta - mu cos theta) and angular acceleration 5 mu g cos theta / (2 R).
//
// Protocol (every case): the body starts on the plane at its nominal equilibrium overlap, settles
// under g along -z for 30 contact durations (normal damping, restitution 0.5), then the
// gravity vector is turned from 0 to theta with a smooth ramp (3 s^2 - 2 s^3) over 60 ms, several
// periods of the tangential spring (a step load would overshoot the static tangential force by
// 1 + e = 1.5 and slip a box that should stick: tan 20 deg x 1.5 = 0.55 > mu). Gravity is passed
// as the external force of DemSystem::advance (one sub-step per call), which is what lets it turn
// during the run. Accelerations are least-squares slopes of velocity against time over a window
// that starts 40 ms after the ramp (about three decay times 1/(zeta omega) of the slowest
// tangential oscillation, 14 ms for the box), so they measure the steady motion.
//
// Law: linear spring-dashpot, k = 500 N/m per pair (the static overlap of the 5 mm sphere is
// 0.5 % of R, well above the level set's surface error at 16 voxels, ~1e-6 m), restitution 0.5.
// In steady sliding or rolling the closed forms are exact for the rigid body (the normal force is
// m g cos theta once the normal oscillation has decayed), so the 1 % tolerance of the issue is
// left for the discretisation: the level-set mass and inertia (16 voxels across, ~0.1-0.5 %) and
// the lever arm R - delta/2 of the contact force (0.25 %).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "tests/solvers/dem/DemTestUtil.h"
#include "tests/support/ValidationSummary.h"

namespace hfdib::dem {
namespace {

constexpr double kG = 9.81, kMu = 0.5, kRadius = 5e-3;
constexpr double kRamp = 0.06, kSettleContacts = 30, kWindowDelay = 0.04, kWindow = 0.12;

double deg(double d) { return d * std::numbers::pi / 180; }

Material inclineMaterial() {
  Material m;
  m.name = "incline";
  m.density = 2500;
  m.linearStiffness = 1000;  // pair: 500 N/m (series)
  m.restitution = 0.5;
  m.friction = kMu;
  return m;
}

struct Sample {
  double t, x, vx, wy;
  double tilt;  // angle of the body's z axis from the plane normal, rad
};

struct InclineRun {
  std::vector<Sample> samples;  // from the start of the ramp (t = 0)
  double mass = 0;
  Vec3 inertia = Vec3::Zero();
  double x0 = 0;  // x at the start of the ramp
  int steps = 0;
};

/// Runs a body of `shape` (lowest point at z = -restBottom in its frame) on the incline.
InclineRun runIncline(ContactShape shape, double restBottom, double thetaDeg) {
  DemOptions o;
  o.law = NormalLaw::LinearSpringDashpot;
  o.gravity = Vec3::Zero();  // passed as an external force (below)
  DemSystem dem(o);
  const int s = dem.addShape(std::move(shape));
  const int mat = dem.addMaterial(inclineMaterial());
  dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
  const int b = dem.addBody(s, mat, Vec3(0, 0, restBottom), Quat::Identity());
  InclineRun run;
  run.mass = dem.bodies()[b].mass;
  run.inertia = dem.bodies()[b].principalInertia;
  const double k = 500;  // pair stiffness
  dem.bodies()[b].state.position.z() = restBottom - run.mass * kG / k;
  const double dt = dem.stableTimeStep();
  const double tc = dt * o.stepsPerContact;
  std::vector<Vec3> ext(1);
  auto gravityAt = [&](double tilt) {
    const double th = deg(thetaDeg) * tilt;
    return Vec3(kG * std::sin(th), 0, -kG * std::cos(th));
  };
  const int settle = static_cast<int>(kSettleContacts * tc / dt);
  for (int i = 0; i < settle; ++i) {
    ext[0] = run.mass * gravityAt(0);
    dem.advance(dt, &ext);
  }
  const double tEnd = kRamp + kWindowDelay + kWindow;
  run.x0 = dem.bodies()[b].state.position.x();
  const int n = static_cast<int>(std::ceil(tEnd / dt));
  for (int i = 0; i < n; ++i) {
    // Gravity at the middle of the step.
    const double r = std::clamp((i + 0.5) * dt / kRamp, 0.0, 1.0);
    ext[0] = run.mass * gravityAt(r * r * (3 - 2 * r));
    dem.advance(dt, &ext);
    const RigidBody& body = dem.bodies()[b];
    const double cosTilt = std::clamp((body.rotation() * Vec3::UnitZ()).z(), -1.0, 1.0);
    run.samples.push_back({(i + 1) * dt, body.state.position.x() - run.x0, body.state.velocity.x(),
                           body.angularVelocity().y(), std::acos(cosTilt)});
  }
  run.steps = settle + n;
  return run;
}

/// Least-squares slope of y(t) over t in [t0, t1].
template <class F>
double slope(const std::vector<Sample>& s, double t0, double t1, F y) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (const Sample& p : s) {
    if (p.t < t0 || p.t > t1) continue;
    const double v = y(p);
    n += 1, st += p.t, sy += v, stt += p.t * p.t, sty += p.t * v;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

double fitAcceleration(const InclineRun& r) {
  return slope(r.samples, kRamp + kWindowDelay, kRamp + kWindowDelay + kWindow,
               [](const Sample& p) { return p.vx; });
}
double fitAngularAcceleration(const InclineRun& r) {
  return slope(r.samples, kRamp + kWindowDelay, kRamp + kWindowDelay + kWindow,
               [](const Sample& p) { return p.wy; });
}

ContactShape boxShape() {
  // 10 x 10 x 5 mm, edges rounded by 0.5 mm; 16 voxels across the 5 mm thickness, points every
  // 0.625 mm (256 on the bottom face).
  return makeContactShape("box",
                          buildLevelSet(RoundedBoxShape{Vec3(5e-3, 5e-3, 2.5e-3), 0.5e-3}, {16, 3}),
                          0.625e-3);
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Box cases: at the time of writing both fail on the DEM, not on the physics figures' tolerance:
// after the tilt the box rocks about y with a growing amplitude (|omega_y| up to 0.75 rad/s at
// 20 deg and 4.2 rad/s at 35 deg, normal force oscillating 0.7-1.1 m g) and creeps at 20 deg.
// A flat-face region gets the force k x (deepest overlap) at the depth-weighted centroid, which is
// not a conservative force field in (z, tilt) (see the report of this test's author).
TEST(DemFriction, BoxSticksBelowFrictionAngle) {
  const auto t0 = std::chrono::steady_clock::now();
  const double theta = 20;  // tan 20 = 0.364 < mu
  const InclineRun r = runIncline(boxShape(), 2.5e-3, theta);
  // Sticking: after the ramp the box holds still on its tangential spring (static deflection
  // m g sin theta / k_t = 3e-5 m). Criterion of the issue: |v| < 1e-3 of the free-slide speed
  // g sin theta t; the displacement is compared with 1e-3 of the free slide 1/2 g sin theta t^2
  // (the static deflection is 5e-4 of it at t = 0.22 s).
  const Sample& last = r.samples.back();
  const double gs = kG * std::sin(deg(theta));
  double worstRatio = 0;
  for (const Sample& p : r.samples)
    if (p.t > kRamp + kWindowDelay) worstRatio = std::max(worstRatio, std::abs(p.vx) / (gs * p.t));
  const double dispRatio = std::abs(last.x) / (0.5 * gs * last.t * last.t);
  fmt::print("box theta {} deg: x = {:.3e} m after {:.3f} s (free slide {:.3e} m), ratio {:.2e}; "
             "max |v| / (g sin t) after the transient {:.2e}; {} steps, {:.2f} s\n",
             theta, last.x, last.t, 0.5 * gs * last.t * last.t, dispRatio, worstRatio, r.steps,
             seconds(t0));
  hfdib::test::recordValidation("dem_incline_box_stick_20deg", "velocity_over_free_slide",
                                worstRatio, 0, 1e-3, "-", worstRatio < 1e-3);
  hfdib::test::recordValidation("dem_incline_box_stick_20deg", "displacement_over_free_slide",
                                dispRatio, 0, 1e-3, "-", dispRatio < 1e-3);
  EXPECT_LT(worstRatio, 1e-3);
  EXPECT_LT(dispRatio, 1e-3);
}

TEST(DemFriction, BoxSlidesAboveFrictionAngle) {
  const auto t0 = std::chrono::steady_clock::now();
  const double theta = 35;  // tan 35 = 0.700 > mu
  const InclineRun r = runIncline(boxShape(), 2.5e-3, theta);
  const double a = fitAcceleration(r);
  const double ref = kG * (std::sin(deg(theta)) - kMu * std::cos(deg(theta)));
  const double err = std::abs(a / ref - 1);
  // The box must not tip while sliding: the friction moment mu N h is carried by the shift of
  // the normal force's point, well inside the face (mu h = 1.25 mm < 5 mm), which needs a tilt
  // of only ~(mu N h) / (k L^2 / 3) ~ 1e-3 rad of the bed of springs. When sliding starts the
  // moment appears abruptly and the tilt rings about that value (omega_y up to ~0.2 rad/s: the
  // only damping of the tilt is the normal dashpot at the centre of pressure); the tilt must stay
  // below 1e-2 rad (the box would tip over at atan(L/h) = 1.1 rad).
  double maxSpin = 0, maxTilt = 0;
  for (const Sample& p : r.samples) {
    maxSpin = std::max(maxSpin, std::abs(p.wy));
    maxTilt = std::max(maxTilt, p.tilt);
  }
  fmt::print("box theta {} deg: a = {:.5f} m/s^2, reference g (sin - mu cos) = {:.5f} "
             "(error {:.2e}); max |omega_y| {:.2e} rad/s, max tilt {:.2e} rad; {} steps, {:.2f} s\n",
             theta, a, ref, err, maxSpin, maxTilt, r.steps, seconds(t0));
  hfdib::test::recordValidation("dem_incline_box_slide_35deg", "acceleration_rel_error", err, 0,
                                0.01, "-", err <= 0.01);
  EXPECT_LE(err, 0.01);
  hfdib::test::recordValidation("dem_incline_box_slide_35deg", "max_tilt_rad", maxTilt, 0, 1e-2,
                                "rad", maxTilt < 1e-2);
  EXPECT_LT(maxTilt, 1e-2);
}

TEST(DemFriction, SphereRollsWithoutSlipping) {
  const auto t0 = std::chrono::steady_clock::now();
  const double theta = 35;  // tan 35 = 0.700 < 7/2 mu = 1.75: rolls (while the box slides)
  const InclineRun r = runIncline(testutil::sphereShape(kRadius, 16, kRadius / 8), kRadius, theta);
  const double a = fitAcceleration(r), alpha = fitAngularAcceleration(r);
  const double ref = 5.0 / 7.0 * kG * std::sin(deg(theta));
  const double err = std::abs(a / ref - 1);
  // Rolling: the contact point does not slip, v = omega R (to the lever arm R - delta/2, 0.25 %).
  const Sample& last = r.samples.back();
  const double slip = std::abs(last.vx - last.wy * kRadius) / std::abs(last.vx);
  const double iRatio = r.inertia.x() / (r.mass * kRadius * kRadius);
  fmt::print("sphere theta {} deg: a = {:.5f} m/s^2, reference 5/7 g sin = {:.5f} (error {:.2e}); "
             "alpha R / a = {:.5f}; slip (v - omega R)/v = {:.2e}; I/(m R^2) = {:.5f}; "
             "{} steps, {:.2f} s\n",
             theta, a, ref, err, alpha * kRadius / a, slip, iRatio, r.steps, seconds(t0));
  hfdib::test::recordValidation("dem_incline_sphere_roll_35deg", "acceleration_rel_error", err, 0,
                                0.01, "-", err <= 0.01);
  hfdib::test::recordValidation("dem_incline_sphere_roll_35deg", "slip_ratio", slip, 0, 0.01, "-",
                                slip <= 0.01);
  EXPECT_LE(err, 0.01);
  EXPECT_LE(slip, 0.01);
}

TEST(DemFriction, SphereSlidesAboveRollingLimit) {
  const auto t0 = std::chrono::steady_clock::now();
  const double theta = 65;  // tan 65 = 2.145 > 7/2 mu = 1.75: slides while spinning up
  const InclineRun r = runIncline(testutil::sphereShape(kRadius, 16, kRadius / 8), kRadius, theta);
  const double a = fitAcceleration(r), alpha = fitAngularAcceleration(r);
  const double ref = kG * (std::sin(deg(theta)) - kMu * std::cos(deg(theta)));
  const double refAlpha = 5 * kMu * kG * std::cos(deg(theta)) / (2 * kRadius);
  const double err = std::abs(a / ref - 1), errAlpha = std::abs(alpha / refAlpha - 1);
  const Sample& last = r.samples.back();
  fmt::print("sphere theta {} deg: a = {:.5f} m/s^2, reference {:.5f} (error {:.2e}); "
             "alpha = {:.3f} rad/s^2, reference 5 mu g cos / (2R) = {:.3f} (error {:.2e}); "
             "v - omega R at the end {:.3e} m/s; {} steps, {:.2f} s\n",
             theta, a, ref, err, alpha, refAlpha, errAlpha, last.vx - last.wy * kRadius, r.steps,
             seconds(t0));
  hfdib::test::recordValidation("dem_incline_sphere_slide_65deg", "acceleration_rel_error", err, 0,
                                0.01, "-", err <= 0.01);
  hfdib::test::recordValidation("dem_incline_sphere_slide_65deg",
                                "angular_acceleration_rel_error", errAlpha, 0, 0.01, "-",
                                errAlpha <= 0.01);
  EXPECT_LE(err, 0.01);
  EXPECT_LE(errAlpha, 0.01);
}

// A sphere at rest on a plane that starts sliding at V along x (a conveyor belt; the
// rheometer's plates are such walls, Wall::velocity). Friction accelerates it at mu g and spins
// it at 5 mu g / (2 R) until its contact point moves with the belt, at t* = 2 V / (7 mu g); then
// it rolls at 2 V / 7 (the angular momentum about the contact point is conserved: closed form).
TEST(DemFriction, SphereOnASlidingWallRollsAtTwoSevenths) {
  DemOptions o;
  o.law = NormalLaw::LinearSpringDashpot;
  o.gravity = Vec3(0, 0, -kG);
  DemSystem dem(o);
  const int s = dem.addShape(testutil::sphereShape(kRadius, 16, kRadius / 8));
  const int mat = dem.addMaterial(inclineMaterial());
  dem.addWall({Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, mat});
  const int b = dem.addBody(s, mat, Vec3(0, 0, kRadius), Quat::Identity());
  dem.bodies()[b].state.position.z() = kRadius - dem.bodies()[b].mass * kG / 500;
  const double dt = dem.stableTimeStep(), tc = dt * o.stepsPerContact;
  for (int i = 0; i < static_cast<int>(kSettleContacts * tc / dt); ++i) dem.advance(dt);
  const double belt = 0.05;  // m/s: t* = 2.9 ms, about 10 contact durations
  dem.setWallVelocity(0, Vec3(belt, 0, 0.3));  // the normal part is dropped
  const double tStar = 2 * belt / (7 * kMu * kG);
  for (int i = 0; i < static_cast<int>(std::ceil(5 * tStar / dt)); ++i) dem.advance(dt);
  const RigidBody& body = dem.bodies()[b];
  const double v = body.state.velocity.x(), ref = 2 * belt / 7;
  const double contact = v - body.angularVelocity().y() * kRadius;  // moves with the belt
  const double err = std::abs(v / ref - 1);
  fmt::print("sphere on a belt at {} m/s: v = {:.6f} m/s, 2 V / 7 = {:.6f} (error {:.2e}); "
             "contact point {:.6f} m/s; wall normal velocity {:.1e}\n", belt, v, ref, err, contact,
             dem.walls()[0].velocity.z());
  hfdib::test::recordValidation("dem_sphere_on_sliding_wall", "speed_rel_error", err, 0, 0.01, "-",
                                err <= 0.01);
  // 1 %: the level-set inertia (16 voxels, ~0.5 %) and the lever arm R - delta / 2 (0.25 %).
  EXPECT_LE(err, 0.01);
  EXPECT_NEAR(contact / belt, 1, 0.01);
  EXPECT_EQ(dem.walls()[0].velocity.z(), 0);
}

}  // namespace
}  // namespace hfdib::dem

#include "solvers/rheology/Seeding.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "solvers/dem/DemCasePour.h"
#include "solvers/dem/DemSystem.h"

namespace hfdib::rheology {
namespace {

using dem::Vec3;

/// Relaxation steps per contact duration of the linear spring: the step is the DEM's stable
/// step at this count. Only the end state matters, not the dynamics' accuracy (50 steps):
/// velocity Verlet is stable up to omega dt = 2, a contact resolved by 1.6 steps; 10 leave room
/// for a body pressed by 12 neighbours (omega up to sqrt(12) times the pair's).
constexpr int kStepsPerContact = 10;

dem::PeriodicBox periodicBox(const SeedingRequest& q, double height) {
  dem::PeriodicBox box;
  box.periodic = {true, true, false};
  box.hi = Vec3(q.lengthX, q.lengthY, height);
  return box;
}

/// Random sequential addition of the bounding spheres into the box of height `height`.
std::vector<BodyPose> addSequentially(const dem::ContactShape& shape, const SeedingRequest& q,
                                      double height) {
  dem::PourRequest r;
  r.name = "rheometer.seeding (random sequential addition before the compression)";
  r.count = q.count;
  r.hi = Vec3(q.lengthX, q.lengthY, height);
  r.seed = q.seed;
  r.maxTries = q.maxTries;
  std::vector<BodyPose> poses;
  for (const dem::PourBody& b :
       dem::pourBodies(r, shape.boundingRadius, {}, {}, periodicBox(q, height)))
    poses.push_back({b.position, b.orientation});
  return poses;
}

/// The poses with every centre's z scaled by `factor` (affine compression towards z = 0).
std::vector<BodyPose> compressed(std::vector<BodyPose> poses, double factor) {
  for (BodyPose& p : poses) p.position.z() *= factor;
  return poses;
}

/// A frictionless DEM of the poses between plane walls at z = 0 and z = height, periodic in x
/// and y, no gravity: linear springs without dashpot (the quench removes the energy), forces
/// evaluated (finalize) so that statistics() holds the overlaps of the poses.
std::unique_ptr<dem::DemSystem> relaxationSystem(const dem::ContactShape& shape,
                                                 const SeedingRequest& q, double height,
                                                 const std::vector<BodyPose>& poses) {
  dem::DemOptions o;
  o.law = dem::NormalLaw::LinearSpringDashpot;
  o.box = periodicBox(q, height);
  o.stepsPerContact = kStepsPerContact;
  auto dem = std::make_unique<dem::DemSystem>(o);
  const int s = dem->addShape(shape);
  dem::Material m;  // density and stiffness only scale the time: the end state is geometric
  m.name = "seeding";
  m.density = 1000;
  m.linearStiffness = 1e3;
  m.restitution = 1;
  m.friction = 0;
  const int material = dem->addMaterial(m);
  dem->addWall({dem::Wall::Kind::Plane, Vec3::UnitZ(), Vec3::Zero(), {}, {}, material});
  dem->addWall({dem::Wall::Kind::Plane, -Vec3::UnitZ(), Vec3(0, 0, height), {}, {}, material});
  for (const BodyPose& p : poses) dem->addBody(s, material, p.position, p.orientation);
  dem->finalize();
  return dem;
}

/// The quench of FIRE (Bitzek et al. 2006, Phys. Rev. Lett. 97:170201) without its mixing: when
/// the power P = sum F . v + T . omega of the contact forces turns negative (the bodies move
/// uphill), every velocity and angular momentum is zeroed.
void quench(dem::DemSystem& dem) {
  double power = 0;
  for (std::size_t i = 0; i < dem.bodies().size(); ++i) {
    const dem::RigidBody& b = dem.bodies()[i];
    power += dem.contactForces()[i].dot(b.state.velocity) +
             dem.contactTorques()[i].dot(b.angularVelocity());
  }
  if (power >= 0) return;
  for (dem::RigidBody& b : dem.bodies()) {
    b.state.velocity.setZero();
    b.state.angularMomentum.setZero();
  }
}

/// DEM steps with the quench until the largest overlap is below tolerance. Returns the steps
/// taken; *converged tells whether the tolerance was reached within maxSteps. A relaxation
/// whose elastic energy has not halved over the last kStallWindow steps has stalled (a jammed
/// packing keeps a finite energy) and stops early.
long long relax(dem::DemSystem& dem, double tolerance, long long maxSteps, bool* converged) {
  constexpr long long kStallWindow = 500;
  *converged = dem.statistics().maxOverlapRatio < tolerance;
  if (*converged) return 0;
  const double dt = dem.stableTimeStep();
  std::vector<double> energy{dem.elasticEnergy()};  // at every kStallWindow / 5 steps
  for (long long s = 1; s <= maxSteps; ++s) {
    dem.step(dt);
    quench(dem);
    if (dem.statistics().maxOverlapRatio < tolerance) {
      *converged = true;
      return s;
    }
    if (s % (kStallWindow / 5) != 0) continue;
    energy.push_back(dem.elasticEnergy());
    if (energy.size() > 5 && energy.back() > 0.5 * energy[energy.size() - 6]) return s;
  }
  return maxSteps;
}

std::vector<BodyPose> posesOf(const dem::DemSystem& dem) {
  std::vector<BodyPose> poses;
  for (const dem::RigidBody& b : dem.bodies())
    poses.push_back({b.state.position, b.state.orientation.normalized()});
  return poses;
}

[[noreturn]] void notReached(const SeedingRequest& q, double volume, double height,
                             const std::string& limit) {
  const double box = q.lengthX * q.lengthY;
  throw InputError(fmt::format(
      "rheometer.volume_fraction = {:.4g} ({} bodies) is not reached by rheometer.seeding = "
      "\"compress\": the compression stopped at phi = {:.4g} (top at {:.4g} H): {}, the "
      "overlaps not relaxing below {:.3g} of the bounding radius (a jammed packing: random "
      "close packing is ~0.64 for spheres, less for elongated shapes and between close "
      "plates); lower rheometer.volume_fraction",
      q.count * volume / (box * q.gap), q.count, q.count * volume / (box * height),
      height / q.gap, limit, q.overlapTolerance));
}

}  // namespace

SeedingResult seedByCompression(const dem::ContactShape& shape, const SeedingRequest& q) {
  const auto start = std::chrono::steady_clock::now();
  if (!(q.lengthX > 0 && q.lengthY > 0 && q.gap > 0) || q.count < 1)
    throw InputError(fmt::format("rheometer seeding: box {} x {} x {} m with {} bodies: sizes "
                                 "must be > 0 and at least one body given",
                                 q.lengthX, q.lengthY, q.gap, q.count));
  const double box = q.lengthX * q.lengthY * q.gap, rb = shape.boundingRadius;
  const double bounding = q.count * 4.0 / 3.0 * std::numbers::pi * rb * rb * rb / box;
  SeedingResult out;
  out.heightRatio = std::max(1.0, bounding / q.rsaFraction);
  double height = q.gap * out.heightRatio;
  std::vector<BodyPose> poses = addSequentially(shape, q, height);
  // A compression's overlaps must lie inside the narrow band for their depth to be measured.
  const double stageLimit = std::min(q.stageOverlap, 0.5 * shape.levelSet.halfWidth() / rb);
  // Stages before the last relax to a tenth of the limit (the next compression makes far deeper
  // overlaps anyway); the last one, at the gap, to the tolerance.
  const double stageTolerance = std::max(q.overlapTolerance, 0.1 * stageLimit);
  double shrink = 0.1;  // the fraction of the height the next stage removes
  int tried = 0;
  while (height > q.gap) {
    if (tried++ >= q.maxStages)
      notReached(q, shape.volume, height, fmt::format("the limit of {} stages", q.maxStages));
    if (out.steps >= q.maxSteps)
      notReached(q, shape.volume, height,
                 fmt::format("the limit of {} relaxation steps", q.maxSteps));
    if (shrink < 1e-3)
      notReached(q, shape.volume, height, "compressions by 0.1 % of the height were undone");
    const double next = std::max(q.gap, height * (1 - shrink));
    const auto dem = relaxationSystem(shape, q, next, compressed(poses, next / height));
    const double initial = dem->statistics().maxOverlapRatio;
    bool converged = false;
    long long steps = 0;
    if (initial <= stageLimit)
      steps = relax(*dem, next > q.gap ? stageTolerance : q.overlapTolerance,
                    std::min(q.maxStepsPerStage, q.maxSteps - out.steps), &converged);
    out.steps += steps;
    if (!converged) {
      ++out.undone;
      logger().debug("seeding: compression to {:.4g} H undone (overlap {:.3g} of the bounding "
                     "radius{}); retrying with half of it",
                     next / q.gap, initial, initial <= stageLimit ? ", not relaxed" : "");
      shrink *= 0.5;
      continue;
    }
    poses = posesOf(*dem);
    height = next;
    ++out.stages;
    out.maxOverlapRatio = dem->statistics().maxOverlapRatio;
    logger().info("seeding: stage {}: top at {:.4g} H, phi = {:.4f}, overlap {:.3g} -> {:.3g} of "
                  "the bounding radius in {} steps",
                  out.stages, height / q.gap, q.count * shape.volume / (box * height / q.gap),
                  initial, out.maxOverlapRatio, steps);
    // Overlaps grow with the compression: aim the next at 0.7 of the limit, within 2x.
    const double aim = initial > 0 ? 0.7 * stageLimit / initial : 2.0;
    shrink = std::min(0.5, shrink * std::clamp(aim, 0.5, 2.0));
  }
  out.poses = std::move(poses);
  out.volumeFraction = q.count * shape.volume / box;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  logger().info("seeding: {} bodies at phi = {:.4f} by compression from {:.3g} H in {} stages ({} "
                "undone), {} DEM steps; largest overlap {:.2g} of the bounding radius; {:.2f} s",
                q.count, out.volumeFraction, out.heightRatio, out.stages, out.undone, out.steps,
                out.maxOverlapRatio, out.seconds);
  return out;
}

}  // namespace hfdib::rheology

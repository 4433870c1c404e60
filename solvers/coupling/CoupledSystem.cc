#include "solvers/coupling/CoupledSystem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "engine/Errors.h"
#include "solvers/dem/GapResistance.h"

namespace hfdib::coupling {

CoupledSystem::CoupledSystem(FluidSolver& fluid, dem::DemSystem& dem, double fluidDensity,
                             double virtualMass, BodyUpdate update)
    : fluid_(fluid), dem_(dem), density_(fluidDensity),
      virtualMass_(update == BodyUpdate::Implicit ? 0.0 : virtualMass), update_(update),
      ib_(fluid.mac(), fluidDensity, fluid.fluidCase().kinematicViscosity) {
  fluid_.setSource([this](FaceField& rhs, double dt) { ib_.addSource(rhs, dt); });
  fluid_.setForcing([this](FaceField& u, double dt) { ib_.applyForcing(u, dt, bodies_); });
  slideWallsWithTheBox();
  if (fluid_.fluidCase().solid) {
    syncBodies();
    walls_ = std::make_unique<StaticWalls>(fluid_, bodies_);
  }
}

ImmersedBody immersedBody(const dem::DemSystem& dem, size_t i) {
  const dem::RigidBody& b = dem.bodies()[i];
  ImmersedBody ib;
  ib.levelSet = dem.shapes()[b.shape].levelSet;
  ib.dense = dem.shapes()[b.shape].dense.get();
  if (dem.options().closedFormSpheres) ib.sphereRadius = dem.shapes()[b.shape].sphereRadius;
  ib.pose = RigidPose{b.rotation(), b.state.position};
  ib.velocity = b.state.velocity;
  ib.angularVelocity = b.angularVelocity();
  return ib;
}

void CoupledSystem::syncBodies() {
  bodies_.resize(dem_.bodies().size());
  for (size_t i = 0; i < bodies_.size(); ++i) {
    bodies_[i] = immersedBody(dem_, i);
    const dem::RigidBody& b = dem_.bodies()[i];
    if (update_ != BodyUpdate::Implicit || !b.movesFreely()) continue;
    // The body's equation for the implicit update: the DEM adds m g to the load less the
    // buoyancy handed to it (demLoads).
    ImmersedBody::Dynamics& d = bodies_[i].dynamics;
    const dem::Mat3 R = b.rotation();
    d.mass = b.mass;
    d.inertia = R * b.principalInertia.asDiagonal() * R.transpose();
    d.force = (b.mass - density_ * dem_.shapes()[b.shape].volume) * dem_.gravity();
    // Euler's equations in the world frame, I dOmega/dt = T - Omega x (I Omega): the DEM
    // integrates the angular momentum, so without the gyroscopic term a non-spherical body's
    // target spin would differ from the DEM's by O(dt Omega^2) (zero for a sphere).
    const Vec3 omega = b.angularVelocity();
    d.torque = -omega.cross(d.inertia * omega);
  }
}

void CoupledSystem::setLubrication(const dem::LubricationOptions& options) {
  if (options.enabled() && update_ != BodyUpdate::Implicit)
    throw InputError("coupling.lubrication in the coupling's solve needs coupling.body_update = "
                     "\"implicit\" (the explicit update integrates it in the DEM's sub-steps)");
  lubrication_ = options;
}

void CoupledSystem::slideWallsWithTheBox() {
  // A plane DEM wall on a face of the box slides with that face's no-slip velocity (the
  // rheometer's plates), so that its contacts, friction and lubrication links see the surface
  // the fluid sees.
  const FluidCase& fc = fluid_.fluidCase();
  const auto& walls = dem_.walls();
  for (size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].kind != dem::Wall::Kind::Plane) continue;
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(std::abs(walls[w].normal[axis]) - 1) > 1e-9) continue;
      const bool low = walls[w].normal[axis] > 0;  // the normal points into the domain
      const double face = low ? 0.0 : fc.cells[axis] * fc.voxelSize;
      const BoundaryFace& bf = fc.faces[2 * axis + (low ? 0 : 1)];
      if (bf.type == BoundaryType::Wall &&
          std::abs(walls[w].point[axis] - face) < 1e-6 * fc.voxelSize)
        dem_.setWallVelocity(w, Vec3(bf.velocity[0], bf.velocity[1], bf.velocity[2]));
    }
  }
}

void CoupledSystem::linkBodies() {
  const std::vector<dem::LubricationLink> found = dem_.lubricationLinks(lubrication_);
  std::vector<ImmersedBoundary::Link> links;
  links.reserve(found.size());
  const auto& bodies = dem_.bodies();
  const double inf = std::numeric_limits<double>::infinity();
  auto radius = [&](int b) { return dem_.shapes()[bodies[b].shape].boundingRadius; };
  for (const dem::LubricationLink& f : found) {
    ImmersedBoundary::Link l;
    l.a = f.a;
    l.b = f.b;  // -1: a wall
    l.wall = f.wall;
    l.armA = f.point - bodies[f.a].state.position;
    if (f.b >= 0) l.armB = f.point - (bodies[f.b].state.position + f.shift);
    else l.wallVelocity = dem_.walls()[f.wall].velocity;
    // The normal squeeze, F_b = -c n n^T (U_b - U_a), through the centres.
    const Eigen::Matrix3d p = f.damping * f.normal * f.normal.transpose();
    l.resistance.block<3, 3>(0, 0) = p;
    l.resistance.block<3, 3>(0, 6) = -p;
    if (f.b >= 0) {
      l.resistance.block<3, 3>(6, 0) = -p;
      l.resistance.block<3, 3>(6, 6) = p;
    }
    if (lubrication_.tangential)
      l.resistance += dem::tangentialResistance(
          lubrication_.dynamicViscosity, radius(f.a), f.b >= 0 ? radius(f.b) : inf, f.normal,
          dem::tangentialLogFactor(lubrication_, f.gap, f.effectiveRadius, f.b < 0));
    links.push_back(l);
  }
  linkCount_ = links.size();
  ib_.setLinks(std::move(links));
}

double rotationalRelaxationTime(const dem::DemSystem& dem, size_t i, double fluidDensity,
                                double viscosity) {
  if (viscosity <= 0) return 1e300;
  const dem::RigidBody& b = dem.bodies()[i];
  const double volume = dem.shapes()[b.shape].volume;
  const double ratio = b.mass / (fluidDensity * volume);
  const double r = std::cbrt(3 * volume / (4 * std::numbers::pi));
  return ratio * r * r / (15 * viscosity);  // rotational relaxation time of a sphere
}

double maxBodySpeed(const dem::DemSystem& dem) {
  double vmax = 0;
  for (const dem::RigidBody& b : dem.bodies()) {
    const double r = dem.shapes()[b.shape].boundingRadius;
    vmax = std::max(vmax, b.state.velocity.norm() + b.angularVelocity().norm() * r);
  }
  return vmax;
}

double CoupledSystem::relaxationTime(size_t i) const {
  return rotationalRelaxationTime(dem_, i, density_, fluid_.fluidCase().kinematicViscosity);
}

double CoupledSystem::minRelaxationTime() const {
  double tau = 1e300;
  for (size_t i = 0; i < dem_.bodies().size(); ++i)
    if (dem_.bodies()[i].movesFreely()) tau = std::min(tau, relaxationTime(i));
  return tau;
}

void CoupledSystem::checkStability(double dt) const {
  const double nu = fluid_.fluidCase().kinematicViscosity;
  for (size_t i = 0; i < dem_.bodies().size(); ++i) {
    const dem::RigidBody& b = dem_.bodies()[i];
    if (!b.movesFreely()) continue;
    const double volume = dem_.shapes()[b.shape].volume;
    const double ratio = b.mass / (density_ * volume);
    if (ratio < minDensityRatio())
      throw InputError(fmt::format(
          "body {}: density ratio rho_p / rho_f = {:.4g} is below {}: the HFDIB coupling has not been "
          "measured stable there (coupling.body_update = \"implicit\" down to 0.5; \"explicit\" "
          "with the virtual mass, coupling.virtual_mass: rising spheres at 0.5 to 0.01 and "
          "spheres in shear at 0.5 and 0.2 are stable; docs/VALIDATION.md)", i, ratio,
          minDensityRatio()));
    if (nu <= 0) continue;
    const double tau = relaxationTime(i);
    if (dt > maxStepOverRelaxation() * tau)
      throw SimulationError(fmt::format(
          "fluid step dt = {:.4g} s exceeds {} x the rotational relaxation time (rho_p/rho_f) r^2 / "
          "(15 nu) = {:.4g} s of body {}: the coupling is unstable or inaccurate there (measured "
          "at density ratio 1: explicit with the virtual mass, 1.5 x is 29 % off and 2 x blows "
          "up; implicit, 16 x is 6.6 % off and 8 x within 0.1 %); lower the time step",
          dt, maxStepOverRelaxation(), tau, i));
  }
}

int CoupledSystem::step(double dt) {
  checkStability(dt);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  syncBodies();
  if (lubrication_.enabled()) linkBodies();
  ib_.project(bodies_);
  timings_.indicatorSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
  try {
    fluid_.step(dt);
  } catch (const SimulationError& e) {
    // Say what the coupling was doing, and advise by the cause: a blow-up with a large Courant
    // number or relaxation ratio is a step too long for the explicit advection or coupling
    // (docs/VALIDATION.md, stability rows); with all of them small a shorter step will not help.
    const Vec3d v = fluid_.maxVelocity();
    const double courant = dt * std::max({v[0], v[1], v[2]}) / fluid_.topology().voxelSize();
    const double relaxation = dt / minRelaxationTime();
    const bool stepTooLong = courant > 0.5 || bodyCourant(dt) > 0.5 ||
                             relaxation > 0.5 * maxStepOverRelaxation();
    throw SimulationError(fmt::format(
        "{} [coupled step at t = {:.4g} s, dt = {:.4g} s: fluid Courant max|u_a| dt / h = {:.3g}, "
        "body Courant {:.3g} cells, dt / relaxation time = {:.3g}; {}]",
        e.what(), fluid_.time(), dt, courant, bodyCourant(dt), relaxation,
        stepTooLong ? "a shorter step is the usual remedy (time.cfl, coupling.max_body_cells, "
                      "time.dt_fixed)"
                    : "the step is short already (every Courant number and the relaxation ratio "
                      "are small), so a shorter one will not help: the linear solve itself did "
                      "not converge; raise pressure.max_iterations or momentum.max_iterations, "
                      "or loosen the tolerance, and report the case"));
  }
  loads_ = ib_.loads();
  if (walls_) {
    const std::vector<HydroLoad> w = walls_->loads(fluid_, density_);
    for (size_t b = 0; b < loads_.size() && b < w.size(); ++b) {
      loads_[b].force += w[b].force;
      loads_[b].torque += w[b].torque;
      loads_[b].moment += w[b].moment;
    }
  }
  std::vector<Vec3> force, torque;
  virtualMass_.demLoads(dem_, loads_, density_, force, torque);
  const auto t1 = Clock::now();
  const int sub = dem_.advance(dt, &force, &torque);
  timings_.demSeconds += std::chrono::duration<double>(Clock::now() - t1).count();
  return sub;
}

void CoupledSystem::renumberBodies(const std::vector<int>& newOfOld) {
  std::vector<int> previousOf(dem_.bodies().size(), -1);
  for (size_t i = 0; i < newOfOld.size(); ++i)
    if (newOfOld[i] >= 0 && size_t(newOfOld[i]) < previousOf.size()) previousOf[newOfOld[i]] = int(i);
  ib_.renumber(previousOf);
  virtualMass_.renumber(previousOf);
  std::vector<HydroLoad> loads(previousOf.size());
  for (size_t i = 0; i < previousOf.size(); ++i)
    if (previousOf[i] >= 0 && size_t(previousOf[i]) < loads_.size()) loads[i] = loads_[previousOf[i]];
  loads_ = std::move(loads);
  syncBodies();
}

double CoupledSystem::bodyCourant(double dt) const {
  return maxBodySpeed(dem_) * dt / fluid_.topology().voxelSize();
}

}  // namespace hfdib::coupling

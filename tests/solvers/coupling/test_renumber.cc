// Bodies that come and go in a coupled run (washcoating's inlet and outlet;
// CoupledSystem::renumberBodies): renumbering with nothing changed leaves the run bitwise as it
// was, and removing a body mid-run keeps the others' coupling state (the carried forcing, the
// inside momentum, the explicit update's virtual mass) bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "geometry/Shapes.h"
#include "run/Simulation.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/fluid/FluidCase.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib::coupling {
namespace {

struct Scene {
  std::unique_ptr<FluidSolver> fluid;
  std::unique_ptr<dem::DemSystem> dem;
  std::unique_ptr<CoupledSystem> coupled;
};

/// Two spheres settling side by side in a closed 16^3 box (8 cells per diameter), implicit or
/// explicit update.
Scene scene(bool implicit) {
  ParameterSet p = makeParameterSet();
  p.applyOverride("domain.cells=[16,16,16]");
  p.applyOverride("domain.size=[0.04,0.04,0.04]");
  p.applyOverride("fluid.viscosity=1e-4");
  p.applyOverride("fluid.density=1000");
  for (const char* f : {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"}) {
    p.applyOverride(std::string("boundary.") + f + ".type=wall");
    p.applyOverride(std::string("boundary.") + f + ".velocity=[0,0,0]");
  }
  Scene s;
  s.fluid = std::make_unique<FluidSolver>(fluidCaseFromParameters(p));
  dem::DemOptions o;
  o.gravity = Vec3(0, 0, -9.81);
  s.dem = std::make_unique<dem::DemSystem>(o);
  const double D = 0.02;
  const int shape = s.dem->addShape(dem::makeContactShape(
      "sphere", buildLevelSet(SphereShape{0.5 * D / 2}, couplingResolution(8)), D / 32));
  dem::Material m;
  m.density = 2000;
  m.youngsModulus = 1e7;
  const int mat = s.dem->addMaterial(m);
  s.dem->addBody(shape, mat, Vec3(0.012, 0.02, 0.025), dem::Quat::Identity());
  s.dem->addBody(shape, mat, Vec3(0.028, 0.02, 0.025), dem::Quat::Identity());
  s.coupled = std::make_unique<CoupledSystem>(
      *s.fluid, *s.dem, 1000, CoupledSystem::kDefaultVirtualMass,
      implicit ? BodyUpdate::Implicit : BodyUpdate::Explicit);
  return s;
}

std::vector<dem::BodyState> states(const dem::DemSystem& d) {
  std::vector<dem::BodyState> out;
  for (const dem::RigidBody& b : d.bodies()) out.push_back(b.state);
  return out;
}

TEST(Renumber, IdentityIsANoOp) {
  for (bool implicit : {false, true}) {
    Scene a = scene(implicit), b = scene(implicit);
    for (int i = 0; i < 12; ++i) {
      a.coupled->step(2e-3);
      b.coupled->step(2e-3);
      b.coupled->renumberBodies({0, 1});
    }
    const auto sa = states(*a.dem), sb = states(*b.dem);
    for (size_t k = 0; k < sa.size(); ++k) {
      EXPECT_EQ(sa[k].position, sb[k].position) << implicit;
      EXPECT_EQ(sa[k].velocity, sb[k].velocity) << implicit;
    }
    EXPECT_EQ(a.fluid->velocity()[2], b.fluid->velocity()[2]) << implicit;
  }
}

TEST(Renumber, RemovingABodyKeepsTheOthersState) {
  // A fixed body far outside the fluid box covers no face and feels nothing: a run with it that
  // removes it after 6 steps must continue bitwise like the run that never had it, which holds
  // only if the others keep their carried forcing, inside momentum and virtual-mass
  // accelerations through the renumbering (without it they restart from none).
  for (bool implicit : {false, true}) {
    Scene plain = scene(implicit), with = scene(implicit);
    plain.dem->removeBodies({0, 1});  // one sphere, before any step
    with.dem->removeBodies({0, 1});
    with.dem->addBody(0, 0, Vec3(0.02, 0.02, 10.0), dem::Quat::Identity(), dem::BodyKind::Fixed);
    plain.coupled->renumberBodies({-1, 0});
    with.coupled->renumberBodies({-1, 0});
    for (int i = 0; i < 12; ++i) {
      if (i == 6) with.coupled->renumberBodies(with.dem->removeBodies({0, 1}));
      plain.coupled->step(2e-3);
      with.coupled->step(2e-3);
    }
    ASSERT_EQ(with.dem->bodies().size(), 1u);
    EXPECT_EQ(plain.dem->bodies()[0].state.position, with.dem->bodies()[0].state.position)
        << implicit;
    EXPECT_EQ(plain.dem->bodies()[0].state.velocity, with.dem->bodies()[0].state.velocity)
        << implicit;
    EXPECT_EQ(plain.fluid->velocity()[2], with.fluid->velocity()[2]) << implicit;
  }
}

}  // namespace
}  // namespace hfdib::coupling

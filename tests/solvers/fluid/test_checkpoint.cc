// Checkpoint and restart: 20 steps + save + load + 10 steps equals 30 uninterrupted steps, bit
// for bit (the reference is the uninterrupted run of the same code, an exact identity).
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/Checkpoint.h"
#include "engine/Errors.h"
#include "engine/Output.h"
#include "run/Simulation.h"
#include "solvers/fluid/FluidSolver.h"

using namespace hfdib;

namespace {
FluidCase cavity(int n) {
  ParameterSet p = makeParameterSet();
  p.applyOverride("domain.cells=[" + std::to_string(n) + ",16,8]");
  p.applyOverride("domain.size=[" + std::to_string(n / 16.0) + ",1,0.5]");
  p.applyOverride("boundary.y_max.velocity=[1,0,0]");  // the lid
  return fluidCaseFromParameters(p);
}
}  // namespace

TEST(Checkpoint, RestartIsBitwiseIdentical) {
  const double dt = 0.01;
  FluidSolver straight(cavity(16));
  for (int i = 0; i < 30; ++i) straight.step(i < 15 ? dt : 0.7 * dt);  // a step change, for AB2
  FluidSolver first(cavity(16));
  for (int i = 0; i < 20; ++i) first.step(i < 15 ? dt : 0.7 * dt);
  const std::string path = (std::filesystem::temp_directory_path() / "hfdib_fluid_ck.h5").string();
  {
    CheckpointWriter out(path, "fluid");
    first.save(out, "fluid");
    out.commit();
  }
  FluidSolver resumed(cavity(16));
  resumed.restore(CheckpointReader(path), "fluid");
  EXPECT_EQ(resumed.stepCount(), 20);
  for (int i = 20; i < 30; ++i) resumed.step(0.7 * dt);
  double maxDiff = 0;
  for (int a = 0; a < 3; ++a)
    for (size_t c = 0; c < straight.velocity()[a].size(); ++c)
      maxDiff = std::max(maxDiff, std::abs(straight.velocity()[a][c] - resumed.velocity()[a][c]));
  std::printf("max |u_straight - u_restarted| = %.3e\n", maxDiff);
  EXPECT_EQ(maxDiff, 0.0);
  EXPECT_EQ(straight.time(), resumed.time());
}

TEST(Checkpoint, GridMismatchIsAnInputError) {
  FluidSolver a(cavity(16));
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / "hfdib_fluid_ck16.h5").string();
  {
    CheckpointWriter out(path, "fluid");
    a.save(out, "fluid");
    out.commit();
  }
  FluidSolver b(cavity(32));
  EXPECT_THROW(b.restore(CheckpointReader(path), "fluid"), InputError);
  const std::string garbage = (dir / "hfdib_garbage.h5").string();
  writeFileAtomic(garbage, "not a checkpoint");
  EXPECT_THROW(CheckpointReader{garbage}, InputError);
  EXPECT_THROW(CheckpointReader(path).expectKind("coupled"), InputError);
}

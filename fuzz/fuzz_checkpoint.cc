// Fuzz target: the checkpoint reader (engine/Checkpoint.h) and a fluid solver's restore from it
// (a 4 x 4 x 4 cavity).
#include <memory>

#include "engine/Checkpoint.h"
#include "fuzz/FuzzSupport.h"
#include "run/Simulation.h"
#include "solvers/fluid/FluidSolver.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hfdib;
  static std::unique_ptr<FluidSolver> solver = [] {
    fuzz::quiet();
    ParameterSet p = makeParameterSet();
    p.applyOverride("domain.cells=[4,4,4]");
    p.applyOverride("domain.size=[1,1,1]");
    return std::make_unique<FluidSolver>(fluidCaseFromParameters(p));
  }();
  const std::string path = fuzz::writeInput(data, size, ".h5");
  fuzz::expectCleanErrors([&] {
    const CheckpointReader in(path);
    in.expectKind("fluid");
    (void)in.integer("loop/step");
    (void)in.real("loop/time");
    solver->restore(in, "fluid");
  });
  return 0;
}

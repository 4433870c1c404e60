// Fuzz target: the case-file parser (TOML, keys, ranges, overrides) and the fluid case built
// from it.
#include "fuzz/FuzzSupport.h"
#include "run/Simulation.h"
#include "solvers/fluid/FluidCase.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hfdib;
  static bool once = (fuzz::quiet(), true);
  (void)once;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectCleanErrors([&] {
    ParameterSet p = makeParameterSet();
    p.readString(text, "fuzz.toml");
    const FluidCase fc = fluidCaseFromParameters(p);
    (void)fc;
    (void)p.toToml(false);
  });
  return 0;
}

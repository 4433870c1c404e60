// Fuzz target: the .vdb level-set reader (LevelSet::read, what a `kind = "vdb"` shape or a
// level-set wall loads).
#include "fuzz/FuzzSupport.h"
#include "geometry/LevelSet.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hfdib;
  const std::string path = fuzz::writeInput(data, size, ".vdb");
  fuzz::expectCleanErrors([&] { (void)LevelSet::read(path, "surface"); });
  return 0;
}

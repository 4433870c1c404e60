// Fuzz target: the mesh importer (STL, ASCII or binary; OBJ). The first byte picks the format.
#include "fuzz/FuzzSupport.h"
#include "geometry/MeshImport.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hfdib;
  static bool once = (fuzz::quiet(), true);
  (void)once;
  if (size < 1) return 0;
  const std::string path = fuzz::writeInput(data + 1, size - 1, data[0] % 2 ? ".obj" : ".stl");
  fuzz::expectCleanErrors([&] { (void)readMeshFile(path); });
  return 0;
}

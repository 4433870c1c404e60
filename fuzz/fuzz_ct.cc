// Fuzz target: the CT readers. The first byte picks the format (TIFF, .mhd header with a raw
// file, detached NRRD header .nhdr, .mha with its data inside); the rest is the file (for the
// detached headers: the header text, whose data file may be a fixed 8 x 8 x 8 raw volume next to
// it, `volume.raw`).
#include <fstream>
#include <vector>

#include "fuzz/FuzzSupport.h"
#include "geometry/CtImport.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace hfdib;
  static bool once = (fuzz::quiet(), true);
  (void)once;
  if (size < 1) return 0;
  static const char* kSuffix[4] = {".tif", ".mhd", ".nhdr", ".mha"};
  const int format = data[0] % 4;
  {
    std::ofstream raw(fuzz::scratch() + "/volume.raw", std::ios::binary);
    const std::vector<char> voxels(8 * 8 * 8 * 2, 7);
    raw.write(voxels.data(), std::streamsize(voxels.size()));
  }
  const std::string path = fuzz::writeInput(data + 1, size - 1, kSuffix[format]);
  fuzz::expectCleanErrors([&] {
    auto reader = openVolume(path, format == 0 ? 1e-6 : 0);
    const VolumeInfo& info = reader->info();
    // Read a few slices only: a header may claim a huge volume.
    if (double(info.dims[0]) * info.dims[1] > 1e6) return;
    std::vector<std::uint16_t> slice;
    for (int z = 0; z < std::min(info.dims[2], 4); ++z) reader->readSlice(z, slice);
  });
  return 0;
}

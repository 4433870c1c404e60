#pragma once
// An 8-bit RGB raster written as a PNG file (libpng), atomically (PATH.tmp, renamed): the
// slices and maps runs write for a quick look without a viewer.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hfdib {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major from the top row, 3 bytes per pixel
  RgbImage(int w, int h, std::array<std::uint8_t, 3> fill = {255, 255, 255});
  void set(int x, int y, std::array<std::uint8_t, 3> c);
};

/// Writes `image` to `path`. Throws IoError naming the path.
void writePng(const std::string& path, const RgbImage& image);

}  // namespace hfdib

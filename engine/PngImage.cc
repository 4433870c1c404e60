#include "engine/PngImage.h"

#include <png.h>

#include <cstdio>

#include <fmt/format.h>

#include "engine/Errors.h"
#include "engine/Output.h"

namespace hfdib {

RgbImage::RgbImage(int w, int h, std::array<std::uint8_t, 3> fill) : width(w), height(h) {
  pixels.resize(size_t(w) * size_t(h) * 3);
  for (size_t i = 0; i < pixels.size(); i += 3)
    pixels[i] = fill[0], pixels[i + 1] = fill[1], pixels[i + 2] = fill[2];
}

void RgbImage::set(int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const size_t i = (size_t(y) * size_t(width) + size_t(x)) * 3;
  pixels[i] = c[0], pixels[i + 1] = c[1], pixels[i + 2] = c[2];
}

void writePng(const std::string& path, const RgbImage& image) {
  PendingFile pending(path);
  FILE* f = std::fopen(pending.tmp().c_str(), "wb");
  if (!f) throw IoError(fmt::format("cannot write PNG image '{}'", path));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw IoError(fmt::format("cannot write PNG image '{}'", path));
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.pixels.data() + size_t(y) * size_t(image.width) * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) throw IoError(fmt::format("cannot write PNG image '{}'", path));
  pending.commit();
}

}  // namespace hfdib

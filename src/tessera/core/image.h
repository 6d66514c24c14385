// Images: width × height pixels of N channels, rows top to bottom (image y points down, as
// the camera conventions of seed 002 §1 map it), with PNG write and PNG/JPEG read through stb.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"

namespace tessera {

// 8-bit RGBA image, the renderer's output format.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 4;             // 1 (grey), 2 (grey+alpha), 3 (RGB) or 4 (RGBA)
  std::vector<uint8_t> pixels;  // row-major, width * height * channels

  Image() = default;
  Image(int w, int h, int c = 4) : width(w), height(h), channels(c), pixels(size_t(w) * h * c) {}

  uint8_t* at(int x, int y) { return &pixels[(size_t(y) * width + x) * channels]; }
  const uint8_t* at(int x, int y) const { return &pixels[(size_t(y) * width + x) * channels]; }
  void fill(const uint8_t* value);
  bool operator==(const Image&) const = default;
};

// Writes a PNG. Errors name the file.
Status writePng(const std::string& path, const Image& image);
// Encodes a PNG in memory.
std::vector<uint8_t> encodePng(const Image& image);
// Reads PNG or JPEG (whatever stb_image decodes); `channels` 0 keeps the file's channel count.
// Refuses images over `max_pixels` before decoding them.
Expected<Image> readImage(const std::string& path, int channels = 0,
                          int64_t max_pixels = int64_t(1) << 28);
Expected<Image> decodeImage(const uint8_t* data, size_t size, const std::string& name,
                            int channels = 0, int64_t max_pixels = int64_t(1) << 28);

}  // namespace tessera

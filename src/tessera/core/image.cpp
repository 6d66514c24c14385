#include "tessera/core/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <fstream>
#include <iterator>

namespace tessera {

void Image::fill(const uint8_t* value) {
  for (size_t i = 0; i < pixels.size(); i += channels) std::memcpy(&pixels[i], value, channels);
}

namespace {
void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  auto* bytes = static_cast<const uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}
}  // namespace

std::vector<uint8_t> encodePng(const Image& image) {
  std::vector<uint8_t> out;
  if (image.width <= 0 || image.height <= 0) return out;
  stbi_write_png_to_func(appendBytes, &out, image.width, image.height, image.channels,
                         image.pixels.data(), image.width * image.channels);
  return out;
}

Status writePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels)
    return Status::errorf("{}: cannot write an empty or inconsistent {}x{}x{} image", path,
                          image.width, image.height, image.channels);
  std::vector<uint8_t> png = encodePng(image);
  if (png.empty()) return Status::errorf("{}: PNG encoding failed", path);
  std::ofstream f(path, std::ios::binary);
  if (!f) return Status::errorf("{}: cannot open for writing", path);
  f.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  if (!f) return Status::errorf("{}: write failed", path);
  return Status::ok();
}

Expected<Image> decodeImage(const uint8_t* data, size_t size, const std::string& name, int channels,
                            int64_t max_pixels) {
  if (size > size_t(INT_MAX)) return Status::errorf("{}: file too large", name);
  int w = 0, h = 0, n = 0;
  if (!stbi_info_from_memory(data, int(size), &w, &h, &n))
    return Status::errorf("{}: not a readable image ({})", name, stbi_failure_reason());
  if (int64_t(w) * h > max_pixels)
    return Status::errorf("{}: image is {}x{}, over the limit of {} pixels", name, w, h,
                          max_pixels);
  stbi_uc* pixels = stbi_load_from_memory(data, int(size), &w, &h, &n, channels);
  if (!pixels) return Status::errorf("{}: decoding failed ({})", name, stbi_failure_reason());
  Image image(w, h, channels ? channels : n);
  std::memcpy(image.pixels.data(), pixels, image.pixels.size());
  stbi_image_free(pixels);
  return image;
}

Expected<Image> readImage(const std::string& path, int channels, int64_t max_pixels) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Status::errorf("{}: cannot open", path);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return decodeImage(bytes.data(), bytes.size(), path, channels, max_pixels);
}

}  // namespace tessera

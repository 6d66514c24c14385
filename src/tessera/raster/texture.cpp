// See texture.h.
#include "tessera/raster/texture.h"

#include <algorithm>
#include <cmath>

namespace tessera {

namespace {

Image toRgba(const Image& in) {
  Image out(std::max(1, in.width), std::max(1, in.height), 4);
  if (in.width <= 0 || in.height <= 0 || in.pixels.empty()) {
    std::fill(out.pixels.begin(), out.pixels.end(), uint8_t(255));
    return out;
  }
  for (int y = 0; y < in.height; ++y) {
    for (int x = 0; x < in.width; ++x) {
      const uint8_t* s = in.at(x, y);
      uint8_t* d = out.at(x, y);
      switch (in.channels) {
        case 1:
          d[0] = d[1] = d[2] = s[0], d[3] = 255;
          break;
        case 2:
          d[0] = d[1] = d[2] = s[0], d[3] = s[1];
          break;
        case 3:
          d[0] = s[0], d[1] = s[1], d[2] = s[2], d[3] = 255;
          break;
        default:
          d[0] = s[0], d[1] = s[1], d[2] = s[2], d[3] = s[3];
      }
    }
  }
  return out;
}

Image halve(const Image& in) {
  const int w = std::max(1, in.width / 2), h = std::max(1, in.height / 2);
  Image out(w, h, 4);
  for (int y = 0; y < h; ++y) {
    // Source rows of this block: 2y, 2y+1, and the last odd row folded into the last block.
    const int y0 = std::min(2 * y, in.height - 1);
    const int y1 = (y == h - 1) ? in.height - 1 : std::min(2 * y + 1, in.height - 1);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::min(2 * x, in.width - 1);
      const int x1 = (x == w - 1) ? in.width - 1 : std::min(2 * x + 1, in.width - 1);
      for (int c = 0; c < 4; ++c) {
        unsigned sum = 0, count = 0;
        for (int yy = y0; yy <= y1; ++yy)
          for (int xx = x0; xx <= x1; ++xx, ++count) sum += in.at(xx, yy)[c];
        out.at(x, y)[c] = uint8_t((sum + count / 2) / count);
      }
    }
  }
  return out;
}

// Wraps an integer texel coordinate into [0, n).
inline int wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

Texture Texture::fromImage(const Image& image) {
  Texture t;
  t.levels_.push_back(toRgba(image));
  while (t.levels_.back().width > 1 || t.levels_.back().height > 1)
    t.levels_.push_back(halve(t.levels_.back()));
  return t;
}

Vec4f Texture::sampleBilinear(int level, float u, float v) const {
  if (levels_.empty()) return {1, 1, 1, 1};
  const Image& im = levels_[size_t(std::clamp(level, 0, levels() - 1))];
  // Non-finite or huge coordinates: wrap what floor gives, clamped to a safe int range.
  const float fx = std::clamp(u * float(im.width) - 0.5f, -1e7f, 1e7f);
  const float fy = std::clamp(v * float(im.height) - 0.5f, -1e7f, 1e7f);
  if (!(fx == fx) || !(fy == fy)) return {0, 0, 0, 1};
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float ax = fx - x0f, ay = fy - y0f;
  const int x0 = wrap(int(x0f), im.width), x1 = wrap(int(x0f) + 1, im.width);
  const int y0 = wrap(int(y0f), im.height), y1 = wrap(int(y0f) + 1, im.height);
  const uint8_t *p00 = im.at(x0, y0), *p10 = im.at(x1, y0), *p01 = im.at(x0, y1),
                *p11 = im.at(x1, y1);
  float out[4];
  for (int c = 0; c < 4; ++c) {
    const float top = float(p00[c]) + (float(p10[c]) - float(p00[c])) * ax;
    const float bottom = float(p01[c]) + (float(p11[c]) - float(p01[c])) * ax;
    out[c] = (top + (bottom - top) * ay) * (1.0f / 255.0f);
  }
  return {out[0], out[1], out[2], out[3]};
}

Vec4f Texture::sample(float u, float v, float lod) const {
  if (levels_.empty()) return {1, 1, 1, 1};
  if (!(lod > 0)) return sampleBilinear(0, u, v);
  const float top = float(levels() - 1);
  if (lod >= top) return sampleBilinear(levels() - 1, u, v);
  const int l0 = int(lod);
  const float t = lod - float(l0);
  const Vec4f a = sampleBilinear(l0, u, v), b = sampleBilinear(l0 + 1, u, v);
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t,
          a.w + (b.w - a.w) * t};
}

}  // namespace tessera

// Index-buffer fixtures the strip and vertex-cache tests share.
#pragma once

#include <cstdint>
#include <vector>

namespace tessera::testing {

// W × H quads on a (W+1) × (H+1) vertex grid, row by row, each split into two
// counter-clockwise triangles (a b c) and (a c d).
inline std::vector<uint32_t> gridTriangles(uint32_t w, uint32_t h) {
  std::vector<uint32_t> idx;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      uint32_t a = y * (w + 1) + x, b = a + 1, c = a + w + 2, d = a + w + 1;
      idx.insert(idx.end(), {a, b, c, a, c, d});
    }
  return idx;
}

}  // namespace tessera::testing

// One row of a block of a triangle's pixels — seed 004 slides 19–21 (edge functions, z-buffer,
// Gouraud and flat shading): coverage from the edge values, z′ from the barycentrics, the
// depth test, the perspective-correct Gouraud colour, the RGBA8 write. A SIMD version
// (Highway, runtime dispatch) runs lanes of consecutive pixels with exactly the arithmetic of
// the scalar per-pixel code in pipeline.cpp (the same operations in the same order, int32
// edge values converted to float as the scalar code converts its int64 ones), so the image is
// the same bits either way (tests/raster/pipeline_test.cpp, with SIMD on and off).
#pragma once

#include <cstddef>
#include <cstdint>

namespace tessera::detail {

struct PixelRow {
  // Edge values at the row's first pixel, bias included, and their step per pixel in x; the
  // caller guarantees |e| + 8·|step| < 2^31 (so every value of the row fits int32).
  int32_t e[3], step[3], bias[3];
  float inv_area;
  float z[3], iw[3];
  float attr[9];  // per vertex r, g, b (Gouraud)
  float flat[3];  // flat colour
  bool gouraud = true;
  bool depth_test = true;
  bool reversed = false;
  int count = 0;             // pixels in the row (1..8)
  float* depth = nullptr;    // first pixel's depth
  uint8_t* color = nullptr;  // first pixel's RGBA
};

// Shades the row; returns the bit mask of pixels written (bit i = pixel i).
uint32_t shadePixelRow(const PixelRow& row);

}  // namespace tessera::detail

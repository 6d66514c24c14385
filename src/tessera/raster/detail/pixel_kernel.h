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

#include "tessera/raster/detail/vertex_kernel.h"

namespace tessera::detail {

// A rectangle of up to 8 × 8 pixels (one block, clipped): rows × count pixels.
struct PixelRow {
  // Edge values at the first pixel, bias included, and their steps per pixel in x and y; the
  // caller guarantees every value over the rectangle fits int32 (it checks the corners).
  int32_t e[3], step[3], row_step[3], bias[3];
  // wide: the values do not fit int32; e64/step64/row_step64 hold them (bias included).
  bool wide = false;
  int64_t e64[3], step64[3], row_step64[3];
  float inv_area;
  float z[3], iw[3];
  float attr[9];  // per vertex r, g, b (Gouraud)
  float flat[3];  // flat colour
  bool gouraud = true;
  // Phong: attr holds the vertex normals; lit per pixel with the light kernel's formula
  // (detail/vertex_kernel.h, equal to detail/shading.h's shade()); normal negated for back
  // faces. Integer shininess ≤ 256 only (the caller keeps other exponents scalar).
  bool phong = false;
  bool front = true;
  float world[9];  // per vertex x, y, z
  const LightKernelParams* light = nullptr;
  bool depth_test = true;
  bool reversed = false;
  int count = 0;             // pixels per row (1..8)
  int rows = 1;              // rows (1..8)
  size_t stride = 0;         // pixels from one row to the next
  float* depth = nullptr;    // first pixel's depth
  uint8_t* color = nullptr;  // first pixel's RGBA
};

// Shades the rectangle; returns the bit masks of pixels written, 8 bits a row (bit 8·r + i =
// pixel i of row r).
uint64_t shadePixelRow(const PixelRow& row);

}  // namespace tessera::detail

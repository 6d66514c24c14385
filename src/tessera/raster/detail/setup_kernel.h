// A SIMD pre-pass of triangle set-up (seed 004 slides 18–19: back-face culling by the signed
// area, the bounding box of covered pixel centres; seed 000 "Back-face culling"): classifies a
// run of triangles so that the ones that are certainly rejected, culled or cover no pixel centre
// are counted without going through the scalar set-up, and the survivors it can decide leave
// it set up; the scalar set-up sees only the rest. The kept triangles come as a compact list
// (so the set-up loop does not branch on every triangle's class) in their original order, so
// the triangles a tile receives and their order do not change.
//
// The SIMD path (Highway, runtime dispatch) decides only triangles whose fixed-point edge
// vectors are below 2^15 subpixels (128 pixels), where the area fits int32 exactly, and also
// tests the centre of a one-pixel bounding box as the set-up does; larger
// ones, ones needing clipping and ones with an index ≥ vertex_count are left to the scalar set-up
// (kTriKeep). The scalar path classifies exactly (int64). Either way the counts and the surviving
// triangles are those the scalar set-up alone would give.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "tessera/raster/detail/vertex_kernel.h"

namespace tessera::detail {

enum : int32_t { kTriKeep = 0, kTriRejected = 1, kTriDegenerate = 2, kTriCulled = 3 };

struct SetupKernelParams {
  const int32_t* xy = nullptr;     // per vertex (fx, fy), 8-byte aligned; kScreenSentinel when
                                   // the vertex needs clipping
  const uint32_t* code = nullptr;  // per vertex outcode
  uint32_t base = 0;               // first vertex of the draw call in `xy` and `code`
  uint32_t vertex_count = 0;       // of the draw call
  int cull = 1;                    // 0 none, 1 back faces, 2 front faces
  bool front_ccw = true;           // front faces appear counter-clockwise on the image
  int32_t width = 1, height = 1;
};

// Pixel bounding box of a triangle in fixed point (8 subpixel bits): pixel i is a candidate
// when its centre i + ½ lies in [min, max], i.e. i from ⌊(min − ½ − 1/256)⌋ + 1 to ⌊max − ½⌋
// (arithmetic shift = floor division), clamped to the image. Empty when x0 > x1 or y0 > y1.
inline void pixelBox(const int32_t x[3], const int32_t y[3], int32_t width, int32_t height,
                     int32_t& x0, int32_t& x1, int32_t& y0, int32_t& y1) {
  const int32_t xmin = std::min({x[0], x[1], x[2]}), xmax = std::max({x[0], x[1], x[2]});
  const int32_t ymin = std::min({y[0], y[1], y[2]}), ymax = std::max({y[0], y[1], y[2]});
  x0 = std::max(0, ((xmin - 129) >> 8) + 1);
  x1 = std::min(width - 1, (xmax - 128) >> 8);
  y0 = std::max(0, ((ymin - 129) >> 8) + 1);
  y1 = std::min(height - 1, (ymax - 128) >> 8);
}

inline int32_t classifyTriangleScalar(const SetupKernelParams& p, const uint32_t* idx) {
  if (idx[0] >= p.vertex_count || idx[1] >= p.vertex_count || idx[2] >= p.vertex_count)
    return kTriKeep;  // the scalar set-up reports it
  const int32_t* a = p.xy + 2 * size_t(p.base + idx[0]);
  const int32_t* b = p.xy + 2 * size_t(p.base + idx[1]);
  const int32_t* c = p.xy + 2 * size_t(p.base + idx[2]);
  const uint32_t ca = p.code[p.base + idx[0]], cb = p.code[p.base + idx[1]],
                 cc = p.code[p.base + idx[2]];
  if ((ca & cb & cc & kOutVolume) || ((ca | cb | cc) & kInvalid)) return kTriRejected;
  if ((ca | cb | cc) & kNeedsClip) return kTriKeep;
  const int64_t area = (int64_t(b[0]) - a[0]) * (int64_t(c[1]) - a[1]) -
                       (int64_t(b[1]) - a[1]) * (int64_t(c[0]) - a[0]);
  if (area == 0) return kTriDegenerate;
  const bool front = (area < 0) == p.front_ccw;
  if ((p.cull == 1 && !front) || (p.cull == 2 && front)) return kTriCulled;
  const int32_t xs[3] = {a[0], b[0], c[0]}, ys[3] = {a[1], b[1], c[1]};
  int32_t px0, px1, py0, py1;
  pixelBox(xs, ys, p.width, p.height, px0, px1, py0, py1);
  if (px0 > px1 || py0 > py1) return kTriDegenerate;
  return kTriKeep;
}

// Triangles decided without the scalar set-up, by class.
struct ClassifyCounts {
  uint64_t rejected = 0, degenerate = 0, culled = 0;
};

// The triangles classification keeps, entry k for the k-th kept one. Each array has room for
// count + kClassifyPadding entries (whole vectors are stored).
inline constexpr size_t kClassifyPadding = 64;
enum : uint32_t { kKeptDecided = 1, kKeptFront = 2 };
inline constexpr int kKeptCoverShift = 2;  // flags >> 2: the cover bits of a tiny box
struct ClassifyOut {
  uint32_t* keep;   // triangle number t
  uint32_t* flags;  // kKeptDecided: the SIMD pass set the triangle up (fields below); else the
                    // scalar set-up must. kKeptFront: it faces the viewer; bits from
                    // kKeptCoverShift: the covered centres of a box of ≤ 2 × 2 pixels
                    // (SetupTri::cover) (decided ones).
  // Decided ones: the set-up record, vertices ordered to a positive area.
  int32_t *x[3], *y[3];
  uint32_t* v[3];           // vertex numbers, base included
  uint32_t *box_x, *box_y;  // pixel box: first | last << 16
  int32_t* e[3];            // boxes of ≤ 2 × 2: the edge values at the first centre
};

// Triangle t by the scalar classification: counted, or appended to the kept ones for the
// scalar set-up.
inline void classifyOneScalar(const SetupKernelParams& p, const uint32_t* indices, uint32_t t,
                              const ClassifyOut& out, size_t& kept, ClassifyCounts& counts) {
  switch (classifyTriangleScalar(p, indices + 3 * size_t(t))) {
    case kTriRejected:
      ++counts.rejected;
      break;
    case kTriDegenerate:
      ++counts.degenerate;
      break;
    case kTriCulled:
      ++counts.culled;
      break;
    default:
      out.keep[kept] = t;
      out.flags[kept++] = 0;
  }
}

// Classifies triangles 0 .. count − 1 (indices 3t .. 3t + 2): adds the decided ones to
// `counts` and writes the others to `out`, in increasing order of t; returns how many.
size_t classifyTriangles(const SetupKernelParams& p, const uint32_t* indices, size_t count,
                         const ClassifyOut& out, ClassifyCounts& counts, bool simd);

}  // namespace tessera::detail

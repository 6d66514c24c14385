// The hidden-surface methods other than the z-buffer — seed 004 slides 21–47 (painter's, back-
// face culling, scanline, list priority, BSP, Warnock, Appel, and their comparison table). They
// all read one form of the scene, an HsrScene: the triangles the rasterizer would draw, clipped to
// the near plane, projected with the rasterizer's mapping and snapped to its fixed-point grid,
// each with its flat-shaded colour. A pixel is inside a triangle by the rasterizer's rule (its
// centre, exact integer edge functions, top-left fill rule), so where two methods agree on which
// triangle is nearest they write the same byte, and an image differs from the z-buffer's only
// where the method decides visibility differently (along edges, for the area and span methods).
//
// The methods (raster/hsr_*.cpp) each fill an HsrResult; hsrZBuffer here is the reference they
// are tested against (the same coverage and depth as Rasterizer with Shading::kFlat).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/image.h"
#include "tessera/core/vec.h"
#include "tessera/raster/pipeline.h"
#include "tessera/scene/camera.h"

namespace tessera {

enum class HsrMethod { kZBuffer, kPainter, kBsp, kScanline, kRaycast, kListPriority, kWarnock };

// "zbuffer", "painter", "bsp", "scanline", "raycast", "listpriority", "warnock".
std::string_view hsrMethodName(HsrMethod method);
Expected<HsrMethod> parseHsrMethod(std::string_view name);

inline constexpr uint32_t kNoTriangle = UINT32_MAX;

// One triangle of the scene as every method reads it.
struct HsrTriangle {
  Vec3f world[3];  // world-space corners (planes for BSP, painter's and list priority)
  Vec3f view[3];  // camera space: (L·(p−E), U·(p−E), D·(p−E)); view[k].z > near, the depth
  // Screen position in pixels (x right, y down; pixel (i, j) has its centre at (i + ½, j + ½)),
  // unsnapped, and snapped to 1/2^kSubpixelBits as the rasterizer snaps it.
  Vec2f screen[3];
  int32_t fx[3], fy[3];
  float zs[3];  // z′ (the depth-buffer value: smaller is nearer, reversed depth aside)
  float iw[3];  // 1/w (1 in orthographic): depth and attributes are linear in screen space
                // after dividing by it
  Vec4f color;  // flat-shaded colour, linear [0, 1]; alpha < 1: transparent
  bool front_facing = true;  // counter-clockwise on the image (seen from its front side)
  uint32_t object = 0;       // the draw call it came from (one object = one mesh instance)
  uint32_t source = 0;       // its triangle index within that draw call's triangles
};

struct HsrScene {
  int width = 0, height = 0;
  bool perspective = true;
  bool reversed_depth = false;         // DepthRange::kReversed: larger z′ is nearer
  Vec3f eye{0, 0, 0};                  // world
  Vec3f view_dir{0, 0, 1};             // world, unit
  Vec3f background{1, 1, 1};           // linear [0, 1]
  std::vector<HsrTriangle> triangles;  // in draw-call order, then triangle order
};

// The HsrScene of `calls` seen by `camera`: each triangle's flat colour is the rasterizer's flat
// shading (face normal towards the eye, lit at the centroid) with the draw call's material
// (alpha = base_color.w); triangles behind the eye or cut by the near plane are clipped there
// (a clipped quadrilateral becomes two triangles); triangles wholly outside the view volume,
// and those with zero snapped area, are dropped; back faces are dropped where the call culls
// them (CullMode::kBack), kept with front_facing = false otherwise.
Expected<HsrScene> buildHsrScene(const Camera& camera, std::span<const DrawCall> calls,
                                 std::span<const RasterLight> lights, const RasterOptions& options);

struct HsrStats {
  double preprocess_ms = 0;     // view-independent work (BSP build, face priorities); 0 if none
  double draw_ms = 0;           // the per-view work
  uint64_t memory_bytes = 0;    // peak working memory of the method (buffers, trees, lists)
  uint64_t pixels_written = 0;  // writes to the frame buffer (> pixels for object-order methods)
  uint64_t splits = 0;          // polygons split (painter's cycles, BSP), areas split (Warnock)
};

struct HsrResult {
  Image image;                    // RGBA8, the background where nothing is visible
  std::vector<uint32_t> visible;  // per pixel (row-major): index into HsrScene::triangles of the
                                  // nearest opaque triangle there, or kNoTriangle
  HsrStats stats;
};

// Pixel (px, py) of the image is covered by t: the rasterizer's test at the pixel centre, in
// exact integer arithmetic with the top-left rule. Orientation-independent (either winding).
bool hsrCovers(const HsrTriangle& t, int px, int py);

// The pixel rows and spans t covers, clamped to the image: calls f(px, py) for every covered
// pixel in row order, left to right. Exactly the pixels hsrCovers accepts.
template <typename F>
void hsrForEachPixel(const HsrTriangle& t, int width, int height, F&& f);

// z′ of t at the centre of pixel (px, py) (perspective-correct: 1/w-weighted barycentrics, the
// rasterizer's formula), valid inside t and extrapolated outside it.
float hsrDepthAt(const HsrTriangle& t, int px, int py);

// a is nearer than b in z′ (the scene's depth range decides the direction).
inline bool hsrNearer(const HsrScene& scene, float a, float b) {
  return scene.reversed_depth ? a > b : a < b;
}

// Colour byte conversion shared by every method (the rasterizer's rounding).
void hsrWritePixel(Image& image, int px, int py, const Vec4f& rgba_linear);
// `over` blended onto the image pixel with its alpha (back-to-front methods draw transparency).
void hsrBlendPixel(Image& image, int px, int py, const Vec4f& over);

// A fresh result: image filled with the background, `visible` all kNoTriangle.
HsrResult hsrBlankResult(const HsrScene& scene);

// The reference: a z-buffer over the HsrScene (opaque triangles by depth test; transparent ones
// ignored by `visible` and blended in draw order after the opaque pass, as a z-buffer without
// sorting does).
HsrResult hsrZBuffer(const HsrScene& scene);

// Number of pixels whose `visible` triangle differs between a and b.
uint64_t hsrDifferingPixels(const HsrResult& a, const HsrResult& b);

// ---- implementation of the template ----

namespace detail {
struct HsrEdgeSetup {
  int64_t dx[3], dy[3], e0[3];  // edge functions at the centre of pixel (x0, y0), with bias
  int x0, y0, x1, y1;           // clamped pixel bounding box, inclusive; empty if x1 < x0
};
// The rasterizer's set-up of t's edge functions (vertex order made counter-clockwise on the
// image, top-left bias folded in). Returns false for a zero-area or off-image triangle.
bool hsrEdgeSetup(const HsrTriangle& t, int width, int height, HsrEdgeSetup& s);
}  // namespace detail

template <typename F>
void hsrForEachPixel(const HsrTriangle& t, int width, int height, F&& f) {
  detail::HsrEdgeSetup s;
  if (!detail::hsrEdgeSetup(t, width, height, s)) return;
  constexpr int64_t kOne = int64_t(1) << kSubpixelBits;
  for (int y = s.y0; y <= s.y1; ++y) {
    const int64_t ry = int64_t(y - s.y0) * kOne;
    int64_t e[3];
    for (int k = 0; k < 3; ++k) e[k] = s.e0[k] + s.dx[k] * ry;
    for (int x = s.x0; x <= s.x1; ++x) {
      const int64_t rx = int64_t(x - s.x0) * kOne;
      if (e[0] - s.dy[0] * rx >= 0 && e[1] - s.dy[1] * rx >= 0 && e[2] - s.dy[2] * rx >= 0) f(x, y);
    }
  }
}

}  // namespace tessera

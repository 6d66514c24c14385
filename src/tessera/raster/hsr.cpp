// The common form of the hidden-surface methods and the z-buffer reference — seed 004 slides
// 21–26 (z-buffer) and 42–47 (the analysis the methods are compared by). See hsr.h.
#include "tessera/raster/hsr.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "tessera/raster/detail/setup_kernel.h"
#include "tessera/raster/detail/shading.h"
#include "tessera/raster/detail/vertex_kernel.h"

namespace tessera {

namespace {

constexpr std::array<std::string_view, 7> kMethodNames = {
    "zbuffer", "painter", "bsp", "scanline", "raycast", "listpriority", "warnock"};

constexpr int64_t kOne = int64_t(1) << kSubpixelBits;
constexpr int64_t kHalf = kOne / 2;

// A corner during near-plane clipping: world, camera and clip coordinates, all linear in the
// world position, so a clipped corner interpolates each of them with the same parameter.
struct Corner {
  Vec3f world, view;
  Vec4f clip;
};

Corner lerp(const Corner& a, const Corner& b, float t) {
  return {a.world + (b.world - a.world) * t, a.view + (b.view - a.view) * t,
          a.clip + (b.clip - a.clip) * t};
}

// Sutherland–Hodgman against view.z ≥ near: up to 4 corners out.
int clipNear(const Corner in[3], float near, Corner out[4]) {
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const Corner& a = in[k];
    const Corner& b = in[(k + 1) % 3];
    const bool a_in = a.view.z >= near, b_in = b.view.z >= near;
    if (a_in) out[n++] = a;
    if (a_in != b_in) out[n++] = lerp(a, b, (near - a.view.z) / (b.view.z - a.view.z));
  }
  return n;
}

// Outcode bits of a clip-space point against the four side planes and the far plane.
uint32_t outcode(const Vec4f& c) {
  return (c.x < -c.w ? 1u : 0u) | (c.x > c.w ? 2u : 0u) | (c.y < -c.w ? 4u : 0u) |
         (c.y > c.w ? 8u : 0u);
}

}  // namespace

std::string_view hsrMethodName(HsrMethod method) {
  return kMethodNames[size_t(method)];
}

Expected<HsrMethod> parseHsrMethod(std::string_view name) {
  for (size_t k = 0; k < kMethodNames.size(); ++k)
    if (kMethodNames[k] == name) return HsrMethod(k);
  return Status::errorf(
      "unknown hidden-surface method '{}' (zbuffer, painter, bsp, scanline, raycast, "
      "listpriority or warnock)",
      name);
}

Expected<HsrScene> buildHsrScene(const Camera& camera, std::span<const DrawCall> calls,
                                 std::span<const RasterLight> lights,
                                 const RasterOptions& options) {
  const int width = camera.imageWidth(), height = camera.imageHeight();
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide)
    return Status::errorf("image size {}x{} is outside 1..{}", width, height, kMaxImageSide);
  HsrScene scene;
  scene.width = width;
  scene.height = height;
  scene.perspective = camera.projection() == ProjectionKind::kPerspective;
  scene.reversed_depth = camera.depthRange() == DepthRange::kReversed;
  scene.eye = camera.eye();
  scene.view_dir = camera.direction();
  scene.background = options.background;
  const bool front_ccw = camera.frontFaceWinding() == ImageWinding::kCounterClockwise;
  const Mat4f view_projection = camera.viewProjectionMatrix();
  const Vec3f eye = camera.eye(), l = camera.left(), u = camera.up(), d = camera.direction();
  const float near = camera.nearDistance();
  const float half_w = 0.5f * float(width), half_h = 0.5f * float(height);

  std::vector<uint32_t> storage;
  for (size_t c = 0; c < calls.size(); ++c) {
    const DrawCall& call = calls[c];
    if (!call.mesh) continue;
    const TriangleMesh& m = *call.mesh;
    const std::span<const uint32_t> list = drawCallTriangles(call, storage);
    const size_t total = list.size() / 3;
    const size_t first = std::min<size_t>(call.first_triangle, total);
    const size_t count = std::min<size_t>(call.triangle_count, total - first);
    ShadeContext sc;
    sc.material = &call.material;
    sc.lights = call.lights.empty() ? lights : call.lights;
    sc.ambient = options.ambient;
    sc.eye = eye;
    sc.view_dir = d;
    sc.perspective = scene.perspective;
    const Mat4f mvp = view_projection * call.world.toMatrix();
    for (size_t tri = first; tri < first + count; ++tri) {
      const uint32_t* idx = list.data() + 3 * tri;
      if (idx[0] >= m.positions.size() || idx[1] >= m.positions.size() ||
          idx[2] >= m.positions.size())
        continue;  // a bad index is skipped, as the rasterizer does
      Corner in[3];
      bool finite = true;
      for (int k = 0; k < 3; ++k) {
        const Vec3f& p = m.positions[idx[k]];
        in[k].world = call.world.applyPoint(p);
        const Vec3f r = in[k].world - eye;
        in[k].view = {dot(l, r), dot(u, r), dot(d, r)};
        in[k].clip = mvp * Vec4f{p.x, p.y, p.z, 1};
        finite = finite && std::isfinite(in[k].clip.x) && std::isfinite(in[k].clip.y) &&
                 std::isfinite(in[k].clip.z) && std::isfinite(in[k].clip.w);
      }
      if (!finite) continue;
      if (outcode(in[0].clip) & outcode(in[1].clip) & outcode(in[2].clip)) continue;
      Corner poly[4];
      const int n = clipNear(in, near, poly);
      for (int k = 1; k + 1 < n; ++k) {
        const Corner* pc[3] = {&poly[0], &poly[k], &poly[k + 1]};
        HsrTriangle t;
        for (int j = 0; j < 3; ++j) {
          const Vec4f& cl = pc[j]->clip;
          t.world[j] = pc[j]->world;
          t.view[j] = pc[j]->view;
          detail::projectClip(cl.x, cl.y, cl.z, cl.w, half_w, half_h, scene.perspective, t.fx[j],
                              t.fy[j], t.zs[j], t.iw[j]);
          const float iw = 1.0f / cl.w;
          t.screen[j] = {(cl.x * iw + 1.0f) * half_w, (1.0f - cl.y * iw) * half_h};
        }
        const int64_t area = (int64_t(t.fx[1]) - t.fx[0]) * (int64_t(t.fy[2]) - t.fy[0]) -
                             (int64_t(t.fy[1]) - t.fy[0]) * (int64_t(t.fx[2]) - t.fx[0]);
        if (area == 0) continue;
        // Image y points down: counter-clockwise on the image is area < 0.
        t.front_facing = (area < 0) == front_ccw;
        if ((call.cull == CullMode::kBack && !t.front_facing) ||
            (call.cull == CullMode::kFront && t.front_facing))
          continue;
        const Vec3f rgb = shadeFlat(sc, t.world[0], t.world[1], t.world[2]);  // the rasterizer's
        t.color = {rgb.x, rgb.y, rgb.z, call.material.base_color.w};
        t.object = uint32_t(c);
        t.source = uint32_t(tri);
        scene.triangles.push_back(t);
      }
    }
  }
  return scene;
}

namespace detail {

bool hsrEdgeSetup(const HsrTriangle& t, int width, int height, HsrEdgeSetup& s) {
  const int64_t area = (int64_t(t.fx[1]) - t.fx[0]) * (int64_t(t.fy[2]) - t.fy[0]) -
                       (int64_t(t.fy[1]) - t.fy[0]) * (int64_t(t.fx[2]) - t.fx[0]);
  if (area == 0) return false;
  int32_t x0, x1, y0, y1;
  pixelBox(t.fx, t.fy, width, height, x0, x1, y0, y1);
  if (x0 > x1 || y0 > y1) return false;
  // Reorder to a positive area (the rasterizer's A, B, C), edge k from vertex k+1 to k+2.
  const int o1 = area < 0 ? 2 : 1, o2 = area < 0 ? 1 : 2;
  const int order[3] = {0, o1, o2};
  const int64_t px0 = int64_t(x0) * kOne + kHalf, py0 = int64_t(y0) * kOne + kHalf;
  for (int k = 0; k < 3; ++k) {
    const int a = order[(k + 1) % 3], b = order[(k + 2) % 3];
    s.dx[k] = int64_t(t.fx[b]) - t.fx[a];
    s.dy[k] = int64_t(t.fy[b]) - t.fy[a];
    const bool top_left = s.dy[k] < 0 || (s.dy[k] == 0 && s.dx[k] > 0);
    s.e0[k] = s.dx[k] * (py0 - t.fy[a]) - s.dy[k] * (px0 - t.fx[a]) + (top_left ? 0 : -1);
  }
  s.x0 = x0, s.x1 = x1, s.y0 = y0, s.y1 = y1;
  return true;
}

}  // namespace detail

bool hsrCovers(const HsrTriangle& t, int px, int py) {
  const int64_t area = (int64_t(t.fx[1]) - t.fx[0]) * (int64_t(t.fy[2]) - t.fy[0]) -
                       (int64_t(t.fy[1]) - t.fy[0]) * (int64_t(t.fx[2]) - t.fx[0]);
  if (area == 0) return false;
  const int o1 = area < 0 ? 2 : 1, o2 = area < 0 ? 1 : 2;
  const int order[3] = {0, o1, o2};
  const int64_t cx = int64_t(px) * kOne + kHalf, cy = int64_t(py) * kOne + kHalf;
  for (int k = 0; k < 3; ++k) {
    const int a = order[(k + 1) % 3], b = order[(k + 2) % 3];
    const int64_t dx = int64_t(t.fx[b]) - t.fx[a], dy = int64_t(t.fy[b]) - t.fy[a];
    const bool top_left = dy < 0 || (dy == 0 && dx > 0);
    const int64_t e = dx * (cy - t.fy[a]) - dy * (cx - t.fx[a]) + (top_left ? 0 : -1);
    if (e < 0) return false;
  }
  return true;
}

float hsrDepthAt(const HsrTriangle& t, int px, int py) {
  // Unbiased edge functions at the pixel centre over twice the area: the screen-space
  // barycentrics, in which z′ is linear (the rasterizer's interpolateDepth).
  const int64_t cx = int64_t(px) * kOne + kHalf, cy = int64_t(py) * kOne + kHalf;
  int64_t e[3];
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    e[k] = (int64_t(t.fx[b]) - t.fx[a]) * (cy - t.fy[a]) -
           (int64_t(t.fy[b]) - t.fy[a]) * (cx - t.fx[a]);
  }
  const int64_t area = e[0] + e[1] + e[2];
  if (area == 0) return t.zs[0];
  const float inv = 1.0f / float(area);
  return t.zs[0] * (float(e[0]) * inv) + t.zs[1] * (float(e[1]) * inv) +
         t.zs[2] * (float(e[2]) * inv);
}

void hsrWritePixel(Image& image, int px, int py, const Vec4f& c) {
  uint8_t* p = image.at(px, py);
  p[0] = toByte(c.x);
  p[1] = toByte(c.y);
  p[2] = toByte(c.z);
  p[3] = 255;
}

void hsrBlendPixel(Image& image, int px, int py, const Vec4f& c) {
  if (c.w >= 1) return hsrWritePixel(image, px, py, c);
  uint8_t* p = image.at(px, py);
  const float a = std::clamp(c.w, 0.0f, 1.0f);
  for (int k = 0; k < 3; ++k) {
    const float under = float(p[k]) * (1.0f / 255.0f);
    const float over = k == 0 ? c.x : k == 1 ? c.y : c.z;
    p[k] = toByte(over * a + under * (1.0f - a));
  }
  p[3] = 255;
}

HsrResult hsrBlankResult(const HsrScene& scene) {
  HsrResult r;
  r.image = Image(scene.width, scene.height, 4);
  const uint8_t bg[4] = {toByte(scene.background.x), toByte(scene.background.y),
                         toByte(scene.background.z), 255};
  r.image.fill(bg);
  r.visible.assign(size_t(scene.width) * scene.height, kNoTriangle);
  return r;
}

HsrResult hsrZBuffer(const HsrScene& scene) {
  HsrResult r = hsrBlankResult(scene);
  const float far = scene.reversed_depth ? -INFINITY : INFINITY;
  std::vector<float> depth(size_t(scene.width) * scene.height, far);
  const size_t n = scene.triangles.size();
  for (int pass = 0; pass < 2; ++pass) {  // opaque, then transparent in draw order
    for (size_t i = 0; i < n; ++i) {
      const HsrTriangle& t = scene.triangles[i];
      const bool opaque = t.color.w >= 1;
      if (opaque != (pass == 0)) continue;
      hsrForEachPixel(t, scene.width, scene.height, [&](int x, int y) {
        const size_t pix = size_t(y) * scene.width + x;
        const float z = hsrDepthAt(t, x, y);
        if (!hsrNearer(scene, z, depth[pix])) return;
        ++r.stats.pixels_written;
        if (opaque) {
          depth[pix] = z;
          r.visible[pix] = uint32_t(i);
          hsrWritePixel(r.image, x, y, t.color);
        } else {
          hsrBlendPixel(r.image, x, y, t.color);
        }
      });
    }
  }
  r.stats.memory_bytes =
      depth.size() * sizeof(float) + r.visible.size() * sizeof(uint32_t) + r.image.pixels.size();
  return r;
}

uint64_t hsrDifferingPixels(const HsrResult& a, const HsrResult& b) {
  if (a.visible.size() != b.visible.size()) return std::max(a.visible.size(), b.visible.size());
  uint64_t n = 0;
  for (size_t k = 0; k < a.visible.size(); ++k) n += a.visible[k] != b.visible[k];
  return n;
}

}  // namespace tessera

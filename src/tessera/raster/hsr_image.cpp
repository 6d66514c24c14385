// Scanline hidden-surface removal (seed 004 slide 27) and Warnock's area subdivision with
// quadrant or vertex splits (slides 38–41), compared by slides 42–47. See hsr_image.h.
#include "tessera/raster/hsr_image.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

namespace tessera {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr int64_t kOne = int64_t(1) << kSubpixelBits;
constexpr int64_t kHalf = kOne / 2;

int64_t floorDiv(int64_t a, int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// z′ of t over the screen as a double-precision plane z′(px, py) = za·px + zb·py + zc in pixel
// indices (the centre offset folded into zc). It is hsrDepthAt's formula — screen-space
// barycentrics weighting the corners' z′ — without its float rounding: z′ = z_ndc is affine in
// screen space for a planar triangle, so three samples fix it.
struct DepthPlane {
  double za = 0, zb = 0, zc = 0;
  double at(double px, double py) const { return za * px + zb * py + zc; }
};

double depthD(const HsrTriangle& t, int64_t px, int64_t py) {
  const int64_t cx = px * kOne + kHalf, cy = py * kOne + kHalf;
  double e[3];
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    e[k] = double((int64_t(t.fx[b]) - t.fx[a]) * (cy - t.fy[a]) -
                  (int64_t(t.fy[b]) - t.fy[a]) * (cx - t.fx[a]));
  }
  const double area = e[0] + e[1] + e[2];
  if (area == 0) return t.zs[0];
  return (double(t.zs[0]) * e[0] + double(t.zs[1]) * e[1] + double(t.zs[2]) * e[2]) / area;
}

DepthPlane depthPlane(const HsrTriangle& t, int px0, int py0) {
  const double z0 = depthD(t, px0, py0);
  DepthPlane p;
  p.za = depthD(t, int64_t(px0) + 1, py0) - z0;
  p.zb = depthD(t, px0, int64_t(py0) + 1) - z0;
  p.zc = z0 - p.za * px0 - p.zb * py0;
  return p;
}

// A triangle as both methods hold it: the rasterizer's edge set-up (clamped pixel box, edge
// functions at its first centre) and its depth plane.
struct SetupTri {
  detail::HsrEdgeSetup s;
  DepthPlane plane;
  uint32_t index;  // into HsrScene::triangles
  bool opaque;
};

std::vector<SetupTri> setUp(const HsrScene& scene, bool opaque_only) {
  std::vector<SetupTri> out;
  out.reserve(scene.triangles.size());
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    const HsrTriangle& t = scene.triangles[i];
    const bool opaque = t.color.w >= 1;
    if (opaque_only && !opaque) continue;
    SetupTri st;
    if (!detail::hsrEdgeSetup(t, scene.width, scene.height, st.s)) continue;
    st.plane = depthPlane(t, st.s.x0, st.s.y0);
    st.index = uint32_t(i);
    st.opaque = opaque;
    out.push_back(st);
  }
  return out;
}

// Edge function k of s at the centre of pixel (px, py), exactly as hsrForEachPixel steps it.
int64_t edgeAt(const detail::HsrEdgeSetup& s, int k, int px, int py) {
  return s.e0[k] + s.dx[k] * (int64_t(py - s.y0) * kOne) - s.dy[k] * (int64_t(px - s.x0) * kOne);
}

// The exact covered pixels of row y (inside the pixel box): e_k(x) = E_k − D_k·(x − x0) ≥ 0 with
// D_k = dy_k·2^bits is one bound on x per edge — x − x0 ≤ ⌊E_k / D_k⌋ for D_k > 0, ≥ ⌈E_k / D_k⌉
// for D_k < 0, all or nothing for D_k = 0 — and a triangle is convex, so the row's covered set
// is the interval between the bounds. Returns false when it is empty.
bool rowSpan(const detail::HsrEdgeSetup& s, int y, int& l, int& r) {
  int64_t lo = 0, hi = int64_t(s.x1) - s.x0;
  const int64_t ry = int64_t(y - s.y0) * kOne;
  for (int k = 0; k < 3; ++k) {
    const int64_t e = s.e0[k] + s.dx[k] * ry;
    const int64_t d = s.dy[k] * kOne;
    if (d == 0) {
      if (e < 0) return false;
    } else if (d > 0) {
      hi = std::min(hi, floorDiv(e, d));
    } else {
      lo = std::max(lo, -floorDiv(e, -d));  // ⌈e / d⌉ = −⌊e / −d⌋
    }
  }
  if (lo > hi) return false;
  l = s.x0 + int(lo);
  r = s.x0 + int(hi);
  return true;
}

float farDepth(const HsrScene& scene) {
  return scene.reversed_depth ? -INFINITY : INFINITY;
}

// The z-buffer's winner among candidates at one pixel: nearest z′ (strictly nearer than the
// far clear value), an exact tie to the earlier triangle.
struct Nearest {
  uint32_t best = kNoTriangle;
  float z = 0;
  void offer(const HsrScene& scene, uint32_t index, float zi) {
    if (best == kNoTriangle) {
      if (hsrNearer(scene, zi, farDepth(scene))) best = index, z = zi;
    } else if (hsrNearer(scene, zi, z) || (zi == z && index < best)) {
      best = index, z = zi;
    }
  }
};

}  // namespace

// ---- scanline ----

HsrResult hsrScanline(const HsrScene& scene) {
  const Clock::time_point t0 = Clock::now();
  HsrResult r = hsrBlankResult(scene);
  const int width = scene.width, height = scene.height;
  const std::vector<SetupTri> tris = setUp(scene, false);
  const float sgn = scene.reversed_depth ? -1.0f : 1.0f;

  // Edge table, counts → offsets → data: the triangles by the first row of their pixel box.
  std::vector<uint32_t> row_start(size_t(height) + 1, 0);
  for (const SetupTri& t : tris) ++row_start[size_t(t.s.y0) + 1];
  for (int y = 0; y < height; ++y) row_start[size_t(y) + 1] += row_start[size_t(y)];
  std::vector<uint32_t> bucket(tris.size());
  {
    std::vector<uint32_t> fill(row_start.begin(), row_start.end() - 1);
    for (size_t i = 0; i < tris.size(); ++i) bucket[fill[size_t(tris[i].s.y0)]++] = uint32_t(i);
  }

  struct Span {
    int32_t l, r;
    uint32_t tri;  // into tris
  };
  std::vector<uint32_t> active;  // the active polygon table: triangles whose rows include y
  std::vector<Span> spans;       // this row's spans, by l
  std::vector<uint32_t> cover;   // spans over the current pixel
  std::vector<std::pair<float, uint32_t>> layers;  // transparent layers of one pixel
  Image scratch(1, 1, 4);
  size_t peak_active = 0, peak_spans = 0;

  for (int y = 0; y < height; ++y) {
    std::erase_if(active, [&](uint32_t a) { return tris[a].s.y1 < y; });
    for (uint32_t k = row_start[size_t(y)]; k < row_start[size_t(y) + 1]; ++k)
      active.push_back(bucket[k]);
    spans.clear();
    for (uint32_t a : active) {
      int l, rr;
      if (rowSpan(tris[a].s, y, l, rr)) spans.push_back({l, rr, a});
    }
    std::sort(spans.begin(), spans.end(),
              [](const Span& a, const Span& b) { return a.l != b.l ? a.l < b.l : a.tri < b.tri; });
    peak_active = std::max(peak_active, active.size());
    peak_spans = std::max(peak_spans, spans.size());

    // Walk the row from event to event: between two events the spans over the pixel and the
    // visible polygon stay the same.
    size_t next = 0;
    cover.clear();
    int x = 0;
    while (x < width) {
      if (cover.empty()) {
        if (next == spans.size()) break;
        x = spans[next].l;
      }
      std::erase_if(cover, [&](uint32_t c) { return spans[c].r < x; });
      while (next < spans.size() && spans[next].l <= x) cover.push_back(uint32_t(next++));
      if (cover.empty()) continue;

      // The visible polygon at this event, by depth at the pixel centre.
      Nearest nearest;
      uint32_t visible_tri = kNoTriangle;  // into tris
      bool transparent = false;
      for (uint32_t c : cover) {
        const SetupTri& t = tris[spans[c].tri];
        if (!t.opaque) {
          transparent = true;
          continue;
        }
        const uint32_t before = nearest.best;
        nearest.offer(scene, t.index, hsrDepthAt(scene.triangles[t.index], x, y));
        if (nearest.best != before) visible_tri = spans[c].tri;
      }

      // The next event: a span end, a span start, or where another span's plane comes in front
      // of the visible one. g(x′) = ±(z_T − z_V) is linear along the row and T is nearer where
      // g < 0; from its zero x* the row is re-evaluated at ⌊x*⌋ − 1 and then pixel by pixel
      // until the order has changed, so float rounding of hsrDepthAt near x* is followed.
      int nx = width;
      for (uint32_t c : cover) nx = std::min(nx, spans[c].r + 1);
      if (next < spans.size()) nx = std::min(nx, int(spans[next].l));
      if (visible_tri != kNoTriangle) {
        const DepthPlane& pv = tris[visible_tri].plane;
        const double zv = pv.at(x, y);
        for (uint32_t c : cover) {
          const SetupTri& t = tris[spans[c].tri];
          if (!t.opaque || spans[c].tri == visible_tri) continue;
          const double m = double(sgn) * (t.plane.za - pv.za);
          if (m >= 0) continue;  // never comes in front along this row
          const double g0 = double(sgn) * (t.plane.at(x, y) - zv);
          const double cross = double(x) + std::max(0.0, g0) / -m;
          if (cross < double(nx)) nx = std::max(x + 1, int(std::floor(cross)) - 1);
        }
      }

      const HsrTriangle* vt =
          nearest.best == kNoTriangle ? nullptr : &scene.triangles[nearest.best];
      for (int px = x; px < nx; ++px) {
        const size_t pix = size_t(y) * width + px;
        if (!transparent) {
          if (!vt) continue;
          hsrWritePixel(r.image, px, y, vt->color);
          r.visible[pix] = nearest.best;
          ++r.stats.pixels_written;
          continue;
        }
        // Transparent layers over this pixel: nearer than the opaque winner, back to front,
        // composited in a scratch pixel and written once.
        std::memcpy(scratch.at(0, 0), r.image.at(px, y), 4);
        const float zv = vt ? hsrDepthAt(*vt, px, y) : farDepth(scene);
        if (vt) hsrWritePixel(scratch, 0, 0, vt->color);
        layers.clear();
        for (uint32_t c : cover) {
          const SetupTri& t = tris[spans[c].tri];
          if (t.opaque) continue;
          const float z = hsrDepthAt(scene.triangles[t.index], px, y);
          if (hsrNearer(scene, z, zv)) layers.push_back({z, t.index});
        }
        std::sort(layers.begin(), layers.end(), [&](const auto& a, const auto& b) {
          return a.first != b.first ? hsrNearer(scene, b.first, a.first) : a.second < b.second;
        });
        for (const auto& layer : layers)
          hsrBlendPixel(scratch, 0, 0, scene.triangles[layer.second].color);
        if (!vt && layers.empty()) continue;
        std::memcpy(r.image.at(px, y), scratch.at(0, 0), 4);
        if (vt) r.visible[pix] = nearest.best;
        ++r.stats.pixels_written;
      }
      x = nx;
    }
  }
  r.stats.memory_bytes = tris.size() * sizeof(SetupTri) + row_start.size() * sizeof(uint32_t) +
                         bucket.size() * sizeof(uint32_t) + peak_active * sizeof(uint32_t) +
                         peak_spans * (sizeof(Span) + sizeof(uint32_t)) +
                         r.visible.size() * sizeof(uint32_t) + r.image.pixels.size();
  r.stats.draw_ms = msSince(t0);
  return r;
}

// ---- Warnock ----

namespace {

enum class AreaClass : uint8_t { kDisjoint, kIntersecting, kContained, kSurrounding };

// An inclusive pixel rectangle and the triangles its parent found not disjoint from it, in the
// arena at [off, off + n); `mark` is the arena's size when it was pushed.
struct Area {
  int x0, y0, x1, y1;
  size_t off, n, mark;
};

AreaClass classify(const detail::HsrEdgeSetup& s, const Area& a) {
  if (s.x1 < a.x0 || s.x0 > a.x1 || s.y1 < a.y0 || s.y0 > a.y1) return AreaClass::kDisjoint;
  bool surrounds = true;
  for (int k = 0; k < 3; ++k) {
    const int64_t e00 = edgeAt(s, k, a.x0, a.y0), e10 = edgeAt(s, k, a.x1, a.y0);
    const int64_t e01 = edgeAt(s, k, a.x0, a.y1), e11 = edgeAt(s, k, a.x1, a.y1);
    if (e00 < 0 && e10 < 0 && e01 < 0 && e11 < 0) return AreaClass::kDisjoint;
    surrounds = surrounds && e00 >= 0 && e10 >= 0 && e01 >= 0 && e11 >= 0;
  }
  if (surrounds) return AreaClass::kSurrounding;
  if (s.x0 >= a.x0 && s.x1 <= a.x1 && s.y0 >= a.y0 && s.y1 <= a.y1) return AreaClass::kContained;
  return AreaClass::kIntersecting;
}

// `front`'s plane is nearer than `other`'s at the four corner centres of the area by more than
// a few float ulps: then it is nearer at every centre inside (their difference is affine), for
// hsrDepthAt's float values as well.
bool nearerOverArea(float sgn, const DepthPlane& front, const DepthPlane& other, const Area& a) {
  const int xs[2] = {a.x0, a.x1}, ys[2] = {a.y0, a.y1};
  for (int px : xs)
    for (int py : ys) {
      const double zf = front.at(px, py), zo = other.at(px, py);
      const double margin = 1e-6 * (std::abs(zf) + std::abs(zo)) + 1e-30;
      if (!(double(sgn) * (zo - zf) > margin)) return false;
    }
  return true;
}

}  // namespace

HsrResult hsrWarnock(const HsrScene& scene, WarnockSplit split) {
  const Clock::time_point t0 = Clock::now();
  HsrResult r = hsrBlankResult(scene);
  const int width = scene.width;
  const std::vector<SetupTri> tris = setUp(scene, true);
  const float sgn = scene.reversed_depth ? -1.0f : 1.0f;

  auto writeTri = [&](int px, int py, uint32_t ti) {
    const uint32_t index = tris[ti].index;
    hsrWritePixel(r.image, px, py, scene.triangles[index].color);
    r.visible[size_t(py) * width + px] = index;
    ++r.stats.pixels_written;
  };

  std::vector<uint32_t> arena(tris.size());  // triangle lists of the areas on the stack
  for (size_t i = 0; i < tris.size(); ++i) arena[i] = uint32_t(i);
  std::vector<AreaClass> cls;
  std::vector<Area> stack;
  size_t peak_arena = arena.size(), peak_stack = 0;
  if (!tris.empty() && scene.width > 0 && scene.height > 0)
    stack.push_back({0, 0, scene.width - 1, scene.height - 1, 0, tris.size(), tris.size()});

  while (!stack.empty()) {
    const Area a = stack.back();
    stack.pop_back();
    arena.resize(a.mark);
    const size_t rel = arena.size();
    cls.clear();
    size_t surrounding = 0;
    for (size_t i = a.off; i < a.off + a.n; ++i) {
      const uint32_t ti = arena[i];
      const AreaClass c = classify(tris[ti].s, a);
      if (c == AreaClass::kDisjoint) continue;
      arena.push_back(ti);
      cls.push_back(c);
      surrounding += c == AreaClass::kSurrounding;
    }
    const size_t n = arena.size() - rel;
    peak_arena = std::max(peak_arena, arena.size());
    if (n == 0) continue;  // only disjoint polygons: the background stays

    if (n == 1) {
      const uint32_t ti = arena[rel];
      if (cls[0] == AreaClass::kSurrounding) {  // a single surrounding polygon: fill
        for (int py = a.y0; py <= a.y1; ++py)
          for (int px = a.x0; px <= a.x1; ++px) writeTri(px, py, ti);
      } else {  // one intersecting or contained polygon: scan-convert it clipped to the area
        const detail::HsrEdgeSetup& s = tris[ti].s;
        for (int py = std::max(a.y0, s.y0); py <= std::min(a.y1, s.y1); ++py) {
          int l, rr;
          if (!rowSpan(s, py, l, rr)) continue;
          for (int px = std::max(l, a.x0); px <= std::min(rr, a.x1); ++px) writeTri(px, py, ti);
        }
      }
      continue;
    }

    if (a.x0 == a.x1 && a.y0 == a.y1) {
      // One pixel: every remaining triangle covers its centre (for a 1 × 1 area the
      // classification is the coverage test); the nearest there wins, as in the z-buffer.
      Nearest nearest;
      uint32_t win = kNoTriangle;
      for (size_t i = rel; i < arena.size(); ++i) {
        const uint32_t before = nearest.best;
        const uint32_t index = tris[arena[i]].index;
        nearest.offer(scene, index, hsrDepthAt(scene.triangles[index], a.x0, a.y0));
        if (nearest.best != before) win = arena[i];
      }
      if (win != kNoTriangle) writeTri(a.x0, a.y0, win);
      continue;
    }

    if (surrounding > 0) {
      // The surrounding polygon nearest at the area's centre is the only one that can be in
      // front of all others over the whole area; fill with it if it is.
      const double cx = 0.5 * (a.x0 + a.x1), cy = 0.5 * (a.y0 + a.y1);
      uint32_t front = kNoTriangle;
      double zf = 0;
      for (size_t i = 0; i < n; ++i) {
        if (cls[i] != AreaClass::kSurrounding) continue;
        const double z = double(sgn) * tris[arena[rel + i]].plane.at(cx, cy);
        if (front == kNoTriangle || z < zf) front = arena[rel + i], zf = z;
      }
      bool in_front = true;
      for (size_t i = rel; i < arena.size() && in_front; ++i)
        if (arena[i] != front)
          in_front = nearerOverArea(sgn, tris[front].plane, tris[arena[i]].plane, a);
      if (in_front) {
        for (int py = a.y0; py <= a.y1; ++py)
          for (int px = a.x0; px <= a.x1; ++px) writeTri(px, py, front);
        continue;
      }
    }

    // Subdivide. Pixel boundary sx splits columns [x0, sx) and [sx, x1].
    int sx = (a.x0 + a.x1 + 1) / 2, sy = (a.y0 + a.y1 + 1) / 2;
    if (split == WarnockSplit::kVertices) {
      // The vertex in the middle half of the area nearest its centre, rounded to a pixel
      // boundary (a vertex near a side would leave a sliver to split again).
      const double cx = 0.5 * (a.x0 + a.x1 + 1), cy = 0.5 * (a.y0 + a.y1 + 1);
      double best = INFINITY;
      for (size_t i = rel; i < arena.size(); ++i) {
        const HsrTriangle& t = scene.triangles[tris[arena[i]].index];
        for (int k = 0; k < 3; ++k) {
          const int vx = int((int64_t(t.fx[k]) + kHalf) >> kSubpixelBits);
          const int vy = int((int64_t(t.fy[k]) + kHalf) >> kSubpixelBits);
          const bool ok_x = a.x0 == a.x1 || (vx > a.x0 && vx <= a.x1);
          const bool ok_y = a.y0 == a.y1 || (vy > a.y0 && vy <= a.y1);
          if (!ok_x || !ok_y) continue;
          if (std::abs(vx - cx) > 0.25 * (a.x1 - a.x0 + 1) ||
              std::abs(vy - cy) > 0.25 * (a.y1 - a.y0 + 1))
            continue;  // keep the parts balanced: only the middle half of the area
          const double d = (vx - cx) * (vx - cx) + (vy - cy) * (vy - cy);
          if (d < best) best = d, sx = vx, sy = vy;
        }
      }
    }
    ++r.stats.splits;
    const size_t mark = arena.size();
    const int xs[3] = {a.x0, sx, a.x1 + 1}, ys[3] = {a.y0, sy, a.y1 + 1};
    const int nxs = a.x0 == a.x1 ? 1 : 2, nys = a.y0 == a.y1 ? 1 : 2;
    for (int j = nys - 1; j >= 0; --j)
      for (int i = nxs - 1; i >= 0; --i) {
        const int x0 = nxs == 1 ? a.x0 : xs[i], x1 = nxs == 1 ? a.x1 : xs[i + 1] - 1;
        const int y0 = nys == 1 ? a.y0 : ys[j], y1 = nys == 1 ? a.y1 : ys[j + 1] - 1;
        stack.push_back({x0, y0, x1, y1, rel, n, mark});
      }
    peak_stack = std::max(peak_stack, stack.size());
  }

  // Transparency, which Warnock's method does not handle: blended afterwards in draw order
  // where nearer than the visible surface, as the z-buffer does.
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    const HsrTriangle& t = scene.triangles[i];
    if (t.color.w >= 1) continue;
    hsrForEachPixel(t, scene.width, scene.height, [&](int px, int py) {
      const uint32_t v = r.visible[size_t(py) * width + px];
      const float zv = v == kNoTriangle ? farDepth(scene) : hsrDepthAt(scene.triangles[v], px, py);
      if (!hsrNearer(scene, hsrDepthAt(t, px, py), zv)) return;
      hsrBlendPixel(r.image, px, py, t.color);
      ++r.stats.pixels_written;
    });
  }
  r.stats.memory_bytes = tris.size() * sizeof(SetupTri) + peak_arena * sizeof(uint32_t) +
                         peak_stack * sizeof(Area) + r.visible.size() * sizeof(uint32_t) +
                         r.image.pixels.size();
  r.stats.draw_ms = msSince(t0);
  return r;
}

}  // namespace tessera

// Tests of the image-order hidden-surface methods (src/tessera/raster/hsr_image.cpp): scanline
// and Warnock (quadrant and vertex splits) against the z-buffer reference on the shared scenes
// and on random intersecting triangles, and their bookkeeping (one write per pixel, splits).
#include "tessera/raster/hsr_image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>

#include "hsr_scenes.h"

namespace tessera {
namespace {

using test::HsrTestScene;

uint64_t coveredByOpaque(const HsrResult& z) {
  uint64_t n = 0;
  for (uint32_t v : z.visible) n += v != kNoTriangle;
  return n;
}

uint64_t coveredByAny(const HsrScene& scene) {
  std::vector<uint8_t> hit(size_t(scene.width) * scene.height, 0);
  for (const HsrTriangle& t : scene.triangles)
    hsrForEachPixel(t, scene.width, scene.height,
                    [&](int x, int y) { hit[size_t(y) * scene.width + x] = 1; });
  uint64_t n = 0;
  for (uint8_t h : hit) n += h;
  return n;
}

// Pixels where both name the same visible triangle but the bytes differ.
uint64_t colourMismatchesWhereVisibleAgrees(const HsrResult& a, const HsrResult& b) {
  uint64_t n = 0;
  for (size_t k = 0; k < a.visible.size(); ++k)
    if (a.visible[k] == b.visible[k])
      n += !std::equal(a.image.pixels.begin() + 4 * k, a.image.pixels.begin() + 4 * k + 4,
                       b.image.pixels.begin() + 4 * k);
  return n;
}

std::vector<HsrTestScene> sharedScenes() {
  std::vector<HsrTestScene> s;
  s.push_back(test::solidsScene());
  s.push_back(test::intersectingScene());
  s.push_back(test::cyclicScene());
  s.push_back(test::transparentScene());
  return s;
}

// Random triangles at random depths per corner on a small image: many pairs pierce each
// other. Built directly in the HsrScene form (orthographic: 1/w = 1).
HsrScene randomScene(uint32_t seed, int count, int w, int h) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(-8, float(w) + 8), uy(-8, float(h) + 8), uz(0.1f, 0.9f),
      uc(0, 1);
  HsrScene s;
  s.width = w, s.height = h;
  s.perspective = false;
  for (int i = 0; i < count; ++i) {
    HsrTriangle t;
    for (int k = 0; k < 3; ++k) {
      t.screen[k] = {ux(rng), uy(rng)};
      t.fx[k] = int32_t(std::floor(t.screen[k].x * 256 + 0.5f));
      t.fy[k] = int32_t(std::floor(t.screen[k].y * 256 + 0.5f));
      t.zs[k] = uz(rng);
      t.iw[k] = 1;
    }
    const int64_t area = (int64_t(t.fx[1]) - t.fx[0]) * (int64_t(t.fy[2]) - t.fy[0]) -
                         (int64_t(t.fy[1]) - t.fy[0]) * (int64_t(t.fx[2]) - t.fx[0]);
    if (area == 0) continue;
    t.color = {uc(rng), uc(rng), uc(rng), 1};
    t.source = uint32_t(i);
    s.triangles.push_back(t);
  }
  return s;
}

TEST(HsrScanline, AgreesWithTheZBufferExceptAlongEdges) {
  for (const HsrTestScene& ts : sharedScenes()) {
    const HsrScene scene = ts.build();
    const HsrResult z = hsrZBuffer(scene);
    const HsrResult s = hsrScanline(scene);
    const uint64_t covered = coveredByOpaque(z), diff = hsrDifferingPixels(s, z);
    std::printf("[ scanline ] %-12s differing %llu of %llu covered pixels\n", ts.name.c_str(),
                (unsigned long long)diff, (unsigned long long)covered);
    // Span membership is exact and depth is evaluated as the z-buffer does at every event and
    // around every predicted crossing, so only float z-fighting could differ: ≤ 1% (in fact 0).
    EXPECT_LE(diff, covered / 100) << ts.name;
    if (ts.name != "transparent") {
      EXPECT_EQ(colourMismatchesWhereVisibleAgrees(s, z), 0u) << ts.name;
    }
  }
}

TEST(HsrScanline, WritesEachCoveredPixelOnce) {
  for (const HsrTestScene& ts : sharedScenes()) {
    const HsrScene scene = ts.build();
    const HsrResult s = hsrScanline(scene);
    EXPECT_EQ(s.stats.pixels_written, coveredByAny(scene)) << ts.name;
    EXPECT_GT(s.stats.memory_bytes, 0u);
  }
}

TEST(HsrScanline, TransparentPaneIsBlendedOverTheVisibleSurface) {
  const HsrScene scene = test::transparentScene().build();
  const HsrResult z = hsrZBuffer(scene);
  const HsrResult s = hsrScanline(scene);
  // One pane (no transparent layer over another): back-to-front equals draw order, so the
  // bytes agree wherever the opaque winner does.
  EXPECT_EQ(colourMismatchesWhereVisibleAgrees(s, z), 0u);
}

TEST(HsrScanline, RandomPiercingTrianglesMatchTheZBuffer) {
  for (uint32_t seed : {12111u, 7u, 2024u}) {
    const HsrScene scene = randomScene(seed, 60, 96, 64);
    const HsrResult z = hsrZBuffer(scene);
    const HsrResult s = hsrScanline(scene);
    const uint64_t covered = coveredByOpaque(z);
    EXPECT_LE(hsrDifferingPixels(s, z), covered / 200) << seed;
    EXPECT_EQ(s.stats.pixels_written, covered) << seed;
  }
}

TEST(HsrWarnock, BothSplitsAgreeWithTheZBufferExceptAlongEdges) {
  for (const HsrTestScene& ts : sharedScenes()) {
    const HsrScene scene = ts.build();
    const HsrResult z = hsrZBuffer(scene);
    const uint64_t covered = coveredByOpaque(z);
    for (WarnockSplit split : {WarnockSplit::kQuadrants, WarnockSplit::kVertices}) {
      const HsrResult w = hsrWarnock(scene, split);
      const uint64_t diff = hsrDifferingPixels(w, z);
      std::printf("[ warnock %s ] %-12s differing %llu of %llu covered, %llu splits\n",
                  split == WarnockSplit::kQuadrants ? "quad" : "vert", ts.name.c_str(),
                  (unsigned long long)diff, (unsigned long long)covered,
                  (unsigned long long)w.stats.splits);
      // Areas are filled by one polygon only when its plane is nearer than every other's at
      // the area's corners by a margin above hsrDepthAt's rounding; everything else comes down
      // to pixels decided by depth at the centre. ≤ 1% leaves room for z-fighting.
      EXPECT_LE(diff, covered / 100) << ts.name;
      EXPECT_EQ(colourMismatchesWhereVisibleAgrees(w, z), 0u) << ts.name;
      EXPECT_GT(w.stats.splits, 0u);
      // Areas are disjoint: each opaque pixel is written once, transparent blends on top.
      if (ts.name != "transparent") {
        EXPECT_EQ(w.stats.pixels_written, covered) << ts.name;
      }
    }
  }
}

TEST(HsrWarnock, RandomPiercingTrianglesMatchTheZBuffer) {
  for (uint32_t seed : {12111u, 7u, 2024u}) {
    const HsrScene scene = randomScene(seed, 60, 96, 64);
    const HsrResult z = hsrZBuffer(scene);
    for (WarnockSplit split : {WarnockSplit::kQuadrants, WarnockSplit::kVertices})
      EXPECT_LE(hsrDifferingPixels(hsrWarnock(scene, split), z), coveredByOpaque(z) / 200) << seed;
  }
}

// One triangle whose corners lie far outside the 8 × 8 image surrounds it: the root area is
// case 3 (a single surrounding polygon), filled without a split. Then a nearer triangle over
// the left half (columns 0–3) makes the root undecidable: one quadrant split, after which each
// quadrant is a surrounding polygon in front of the rest or alone.
//
//   +----+----+
//   | n  | t  |   n: z′ = 0.25 over columns 0–3
//   |    |    |   t: z′ = 0.5 everywhere
//   +----+----+
//   | n  | t  |
//   +----+----+
TEST(HsrWarnock, SingleSurroundingPolygonFillsWithoutSplitting) {
  HsrScene s;
  s.width = 8, s.height = 8;
  s.perspective = false;
  HsrTriangle t;
  const int big = 64 * 256;
  const int xs[3] = {-big, 3 * big, -big}, ys[3] = {-big, -big, 3 * big};
  for (int k = 0; k < 3; ++k) {
    t.fx[k] = xs[k], t.fy[k] = ys[k];
    t.screen[k] = {float(xs[k]) / 256, float(ys[k]) / 256};
    t.zs[k] = 0.5f, t.iw[k] = 1;
  }
  t.color = {1, 0, 0, 1};
  s.triangles.push_back(t);
  for (WarnockSplit split : {WarnockSplit::kQuadrants, WarnockSplit::kVertices}) {
    const HsrResult w = hsrWarnock(s, split);
    EXPECT_EQ(w.stats.splits, 0u);
    EXPECT_EQ(w.stats.pixels_written, 64u);
    for (uint32_t v : w.visible) EXPECT_EQ(v, 0u);
  }
  // A second, nearer triangle over the left half only: the big one is no longer alone and
  // not in front everywhere, so the image is split; the result is still the z-buffer's.
  HsrTriangle n = t;
  const int xs2[3] = {-big, 4 * 256, 4 * 256}, ys2[3] = {-big, -big, 3 * big};
  for (int k = 0; k < 3; ++k) n.fx[k] = xs2[k], n.fy[k] = ys2[k], n.zs[k] = 0.25f;
  n.color = {0, 1, 0, 1};
  s.triangles.push_back(n);
  const HsrResult z = hsrZBuffer(s);
  for (WarnockSplit split : {WarnockSplit::kQuadrants, WarnockSplit::kVertices}) {
    const HsrResult w = hsrWarnock(s, split);
    EXPECT_EQ(w.stats.splits, 1u);
    EXPECT_EQ(hsrDifferingPixels(w, z), 0u);
    EXPECT_EQ(w.image, z.image);
  }
  const HsrResult sl = hsrScanline(s);
  EXPECT_EQ(hsrDifferingPixels(sl, z), 0u);
  EXPECT_EQ(sl.image, z.image);
}

// Two overlapping screen-aligned rectangles with corners on pixel boundaries:
//
//   +---------------+            A: [10, 70] × [12, 50], z′ = 0.5
//   |  A            |            B: [37, 90] × [30, 61], z′ = 0.3 (in front)
//   |         +-----+-------+
//   |         |  B          |
//   +---------+             |
//             +-------------+
//
// Splitting at the rectangles' corners puts area borders on their edges, so only the
// rectangles' diagonals need pixel-sized areas; midpoint splits also chase the sides.
TEST(HsrWarnock, VertexSplitsNeedFewerSplitsForAlignedRectangles) {
  HsrScene s;
  s.width = 100, s.height = 80;
  s.perspective = false;
  auto rect = [&](int x0, int y0, int x1, int y1, float z, Vec4f color) {
    const int xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
    const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (const auto& c : tri) {
      HsrTriangle t;
      for (int k = 0; k < 3; ++k) {
        t.fx[k] = xs[c[k]] * 256, t.fy[k] = ys[c[k]] * 256;
        t.screen[k] = {float(xs[c[k]]), float(ys[c[k]])};
        t.zs[k] = z, t.iw[k] = 1;
      }
      t.color = color;
      s.triangles.push_back(t);
    }
  };
  rect(10, 12, 70, 50, 0.5f, {1, 0, 0, 1});
  rect(37, 30, 90, 61, 0.3f, {0, 0, 1, 1});
  const HsrResult z = hsrZBuffer(s);
  const HsrResult q = hsrWarnock(s, WarnockSplit::kQuadrants);
  const HsrResult v = hsrWarnock(s, WarnockSplit::kVertices);
  std::printf("[ warnock ] aligned rectangles: %llu splits at midpoints, %llu at vertices\n",
              (unsigned long long)q.stats.splits, (unsigned long long)v.stats.splits);
  EXPECT_EQ(q.image, z.image);
  EXPECT_EQ(v.image, z.image);
  EXPECT_LT(v.stats.splits, q.stats.splits);
}

TEST(HsrImage, ReversedDepthGivesTheSameVisibility) {
  HsrTestScene ts = test::intersectingScene();
  ts.camera.setDepthRange(DepthRange::kReversed);
  const HsrScene scene = ts.build();
  ASSERT_TRUE(scene.reversed_depth);
  const HsrResult z = hsrZBuffer(scene);
  EXPECT_GT(coveredByOpaque(z), 1000u);
  EXPECT_EQ(hsrDifferingPixels(hsrScanline(scene), z), 0u);
  EXPECT_EQ(hsrDifferingPixels(hsrWarnock(scene, WarnockSplit::kQuadrants), z), 0u);
  EXPECT_EQ(hsrDifferingPixels(hsrWarnock(scene, WarnockSplit::kVertices), z), 0u);
}

TEST(HsrImage, EmptySceneIsBackground) {
  HsrScene s;
  s.width = 5, s.height = 3;
  const HsrResult z = hsrZBuffer(s);
  for (const HsrResult& r : {hsrScanline(s), hsrWarnock(s, WarnockSplit::kQuadrants),
                             hsrWarnock(s, WarnockSplit::kVertices)}) {
    EXPECT_EQ(r.image, z.image);
    EXPECT_EQ(r.stats.pixels_written, 0u);
  }
}

TEST(HsrImage, TimingsOnTheSolidsAt320x200) {
  // Wall time of each method on the same HsrScene, best of five (the z-buffer reference does
  // not time itself).
  const HsrScene scene = test::solidsScene(320, 200).build();
  auto best = [&](auto&& run, HsrStats& st) {
    double ms = 1e30;
    for (int k = 0; k < 5; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const HsrResult r = run();
      const double t =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (t < ms) ms = t, st = r.stats;
    }
    return ms;
  };
  HsrStats z, s, wq, wv;
  const double tz = best([&] { return hsrZBuffer(scene); }, z);
  const double ts = best([&] { return hsrScanline(scene); }, s);
  const double twq = best([&] { return hsrWarnock(scene, WarnockSplit::kQuadrants); }, wq);
  const double twv = best([&] { return hsrWarnock(scene, WarnockSplit::kVertices); }, wv);
  std::printf("[ timing ] solids 320x200, %zu triangles (best of 5)\n", scene.triangles.size());
  const std::tuple<const char*, double, const HsrStats*> rows[] = {{"zbuffer", tz, &z},
                                                                   {"scanline", ts, &s},
                                                                   {"warnock-quad", twq, &wq},
                                                                   {"warnock-vert", twv, &wv}};
  for (const auto& [name, ms, st] : rows)
    std::printf(
        "[ timing ] %-13s %7.3f ms (%.2f x z-buffer) %7llu writes %6llu splits %7llu "
        "bytes\n",
        name, ms, ms / tz, (unsigned long long)st->pixels_written, (unsigned long long)st->splits,
        (unsigned long long)st->memory_bytes);
  EXPECT_GT(ts, 0);
}

}  // namespace
}  // namespace tessera

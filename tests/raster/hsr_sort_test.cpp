// Tests of the painter's, BSP and list-priority methods (src/tessera/raster/hsr_sort.cpp; seed
// 004 slides 22, 30–35, 42–47) on the shared scenes of hsr_scenes.h, against hsrZBuffer.
//
// The bound on differing pixels. The three methods cover pixels by the rasterizer's exact rule
// and choose the colour by an order of (pieces of) triangles, the z-buffer by comparing z′ at
// the pixel centre; where the order is right the two write the same triangle. They can differ
// only on pixels whose centre is (within float rounding) on a line where the nearest surface
// changes — the intersection line of two triangles, where a split plane and the z′ comparison
// may round opposite ways, and contacts like a solid standing on the ground — plus, for list
// priority, the documented limitation (clusters with no separating plane, ordered by farthest
// depth: the torus dips 0.2 into the ground slab). Those are curves, a few hundred pixels at
// most at 320×200, so the bound is 1% of the covered pixels; the measured counts are far lower
// for painter's and BSP (printed with TESSERA_HSR_REPORT=1).
#include "tessera/raster/hsr_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "hsr_scenes.h"

namespace tessera {
namespace {

using test::HsrTestScene;

uint64_t covered(const HsrResult& r) {
  uint64_t n = 0;
  for (uint32_t v : r.visible) n += v != kNoTriangle;
  return n;
}

void report(const char* method, const std::string& scene, uint64_t diff, uint64_t cov,
            const HsrStats& s) {
  if (!std::getenv("TESSERA_HSR_REPORT")) return;
  std::printf(
      "%-13s %-13s differing %5llu of %6llu covered; splits %5llu; preprocess %.2f ms, "
      "draw %.2f ms, %llu pixel writes, %.1f KiB\n",
      method, scene.c_str(), (unsigned long long)diff, (unsigned long long)cov,
      (unsigned long long)s.splits, s.preprocess_ms, s.draw_ms,
      (unsigned long long)s.pixels_written, double(s.memory_bytes) / 1024);
}

// The method's `visible` differs from the z-buffer's on at most 1% of the covered pixels.
void expectNearZBuffer(const char* method, const HsrTestScene& s, const HsrScene& scene,
                       const HsrResult& r) {
  const HsrResult z = hsrZBuffer(scene);
  ASSERT_EQ(r.visible.size(), z.visible.size());
  const uint64_t cov = covered(z);
  const uint64_t diff = hsrDifferingPixels(r, z);
  report(method, s.name, diff, cov, r.stats);
  EXPECT_GT(cov, 1000u) << s.name;
  EXPECT_LE(diff, cov / 100) << method << " on " << s.name;
  if (const char* dir = std::getenv("TESSERA_HSR_DUMP")) {
    EXPECT_TRUE(writePng(std::string(dir) + "/" + s.name + "_" + method + ".png", r.image).isOk());
  }
}

// Every pixel of every triangle is written exactly once, however it was split: the pieces of a
// triangle share out its pixels with no gap and no overlap.
uint64_t coveredPixelsOfAllTriangles(const HsrScene& scene) {
  uint64_t n = 0;
  for (const HsrTriangle& t : scene.triangles)
    hsrForEachPixel(t, scene.width, scene.height, [&](int, int) { ++n; });
  return n;
}

TEST(HsrSort, PainterMatchesTheZBufferOnTheSharedScenes) {
  for (const HsrTestScene& s : {test::solidsScene(), test::intersectingScene(), test::cyclicScene(),
                                test::transparentScene()}) {
    const HsrScene scene = s.build();
    const HsrResult r = hsrPainter(scene);
    expectNearZBuffer("painter", s, scene, r);
    EXPECT_EQ(r.stats.pixels_written, coveredPixelsOfAllTriangles(scene)) << s.name;
  }
}

TEST(HsrSort, BspMatchesTheZBufferOnTheSharedScenes) {
  for (const HsrTestScene& s : {test::solidsScene(), test::intersectingScene(), test::cyclicScene(),
                                test::transparentScene()}) {
    const HsrScene scene = s.build();
    const HsrResult r = hsrBsp(scene);
    expectNearZBuffer("bsp", s, scene, r);
    EXPECT_EQ(r.stats.pixels_written, coveredPixelsOfAllTriangles(scene)) << s.name;
  }
}

TEST(HsrSort, ListPriorityMatchesTheZBufferOnTheSolids) {
  const HsrTestScene s = test::solidsScene();
  const HsrScene scene = s.build();
  HsrListPriorityCache cache;
  const HsrResult r = hsrListPriority(scene, &cache);
  expectNearZBuffer("listpriority", s, scene, r);
  EXPECT_EQ(r.stats.pixels_written, coveredPixelsOfAllTriangles(scene));
  // Closed convex objects (the Platonic solids, the sphere, the ground slab) have one priority
  // level; the torus is not convex.
  ASSERT_EQ(cache.cluster_object.size(), 8u);
  for (uint32_t cl = 0; cl < 8; ++cl) {
    if (cache.cluster_object[cl] == 6) {
      EXPECT_GT(cache.cluster_levels[cl], 1u) << "torus";
    } else {
      EXPECT_EQ(cache.cluster_levels[cl], 1u) << "object " << cache.cluster_object[cl];
    }
  }
  if (std::getenv("TESSERA_HSR_REPORT")) {
    for (uint32_t cl = 0; cl < 8; ++cl) {
      uint64_t cyclic = 0, faces = cache.cluster_offsets[cl + 1] - cache.cluster_offsets[cl];
      for (uint32_t e = cache.cluster_offsets[cl]; e < cache.cluster_offsets[cl + 1]; ++e)
        cyclic += cache.face_component[cache.cluster_faces[e]] != kNoTriangle;
      std::printf("cluster %u: %llu faces, %u levels, %llu in cyclic components\n", cl,
                  (unsigned long long)faces, cache.cluster_levels[cl], (unsigned long long)cyclic);
    }
  }
  // Solids standing above the ground are separable from it.
  const size_t n = cache.cluster_object.size();
  for (uint32_t cl = 0; cl < 5; ++cl) EXPECT_TRUE(cache.pair_separable[cl * n + 7]) << cl;
  // The cache is reused: no preprocessing, the same image.
  const HsrResult again = hsrListPriority(scene, &cache);
  EXPECT_EQ(again.stats.preprocess_ms, 0.0);
  EXPECT_EQ(again.visible, r.visible);
  EXPECT_EQ(again.image.pixels, r.image.pixels);
}

TEST(HsrSort, ListPriorityCannotResolveTheCycle) {
  // The analysis table (slide 47): list priority does not split, so the three bars — three
  // clusters whose order from this eye is cyclic — come out wrong somewhere; the comparison
  // sees it (the bound above is not vacuous).
  const HsrTestScene s = test::cyclicScene();
  const HsrScene scene = s.build();
  HsrListPriorityCache cache;
  const HsrResult r = hsrListPriority(scene, &cache);
  const uint64_t diff = hsrDifferingPixels(r, hsrZBuffer(scene));
  report("listpriority", s.name, diff, covered(r), r.stats);
  EXPECT_GT(diff, 100u);
}

// Random intersecting triangles (no culling), a property test of the splitting methods.
HsrTestScene randomTriangles(uint32_t seed, int count) {
  HsrTestScene s;
  uint64_t state = seed * 0x9E3779B97F4A7C15ull + 7;
  const auto uniform = [&](float a, float b) {
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return a + (b - a) * float(double(state >> 11) * 0x1p-53);
  };
  for (int k = 0; k < count; ++k) {
    TriangleMesh m;
    const Vec3f c{uniform(-1.5f, 1.5f), uniform(-1.5f, 1.5f), uniform(-1.5f, 1.5f)};
    for (int j = 0; j < 3; ++j)
      m.positions.push_back(c + Vec3f{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)});
    m.indices = {0, 1, 2};
    const float a = uniform(0, 1) < 0.2f ? 0.5f : 1.0f;
    test::addMesh(s, std::move(m), test::placed({0, 0, 0}),
                  {uniform(0.1f, 1), uniform(0.1f, 1), uniform(0.1f, 1), a}, CullMode::kNone);
  }
  test::defaultLights(s);
  s.camera = test::hsrCamera({uniform(-2, 2), uniform(-2, 2), 7}, {0, 0, 0}, 160, 120);
  return s;
}

TEST(HsrSort, SplittingMethodsMatchTheZBufferOnRandomIntersectingTriangles) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const HsrTestScene s = randomTriangles(seed, 40);
    const HsrScene scene = s.build();
    const HsrResult z = hsrZBuffer(scene);
    const uint64_t cov = covered(z);
    for (const HsrResult& r : {hsrPainter(scene), hsrBsp(scene)}) {
      const uint64_t diff = hsrDifferingPixels(r, z);
      report("painter|bsp", "seed " + std::to_string(seed), diff, cov, r.stats);
      EXPECT_LE(diff, cov / 100) << "seed " << seed;
      EXPECT_EQ(r.stats.pixels_written, coveredPixelsOfAllTriangles(scene)) << "seed " << seed;
    }
  }
}

TEST(HsrSort, ListPriorityOfAConvexObjectIsOneLevel) {
  // A lone icosahedron: back-face culling alone is right (slide 24: "for convex objects, back
  // face culling is all that is needed"), so list priority equals the z-buffer up to ties.
  HsrTestScene s;
  test::addMesh(s, triangulate(platonicSolid(3, 5).value()), test::placed({0, 0, 0}),
                {0.7f, 0.6f, 0.3f, 1});
  test::defaultLights(s);
  s.camera = test::hsrCamera({1, 1.5f, 4}, {0, 0, 0}, 160, 120);
  const HsrScene scene = s.build();
  HsrListPriorityCache cache;
  const HsrResult r = hsrListPriority(scene, &cache);
  ASSERT_EQ(cache.cluster_levels.size(), 1u);
  EXPECT_EQ(cache.cluster_levels[0], 1u);
  for (uint32_t p : cache.face_priority) EXPECT_EQ(p, 1u);
  EXPECT_EQ(hsrDifferingPixels(r, hsrZBuffer(scene)), 0u);
}

TEST(HsrSort, CyclicOverlapIsResolvedBySplitting) {
  // No order of the whole bars is right; painter's must split (its cycle test), and the BSP
  // splits at build time.
  const HsrTestScene s = test::cyclicScene();
  const HsrScene scene = s.build();
  const HsrResult z = hsrZBuffer(scene);
  const HsrResult p = hsrPainter(scene);
  const HsrResult b = hsrBsp(scene);
  EXPECT_GT(p.stats.splits, 0u);
  EXPECT_GT(b.stats.splits, 0u);
  // Each bar is visible over a large area and hides the next: every object's triangles own
  // pixels, as in the z-buffer.
  for (const HsrResult* r : {&p, &b}) {
    std::vector<uint64_t> per_object(3, 0), ref(3, 0);
    for (size_t k = 0; k < z.visible.size(); ++k) {
      if (r->visible[k] != kNoTriangle) ++per_object[scene.triangles[r->visible[k]].object];
      if (z.visible[k] != kNoTriangle) ++ref[scene.triangles[z.visible[k]].object];
    }
    for (int o = 0; o < 3; ++o) EXPECT_NEAR(double(per_object[o]), double(ref[o]), 0.01 * ref[o]);
  }
}

TEST(HsrSort, IntersectingTrianglesAreSplitByEachOther) {
  const HsrTestScene s = test::intersectingScene();
  const HsrScene scene = s.build();
  ASSERT_EQ(scene.triangles.size(), 2u);
  const HsrResult p = hsrPainter(scene);
  const HsrResult b = hsrBsp(scene);
  EXPECT_GE(p.stats.splits, 1u);
  EXPECT_GE(b.stats.splits, 1u);
  // Along the intersection line at most a pixel per row can round either way.
  const HsrResult z = hsrZBuffer(scene);
  EXPECT_LE(hsrDifferingPixels(p, z), uint64_t(scene.height));
  EXPECT_LE(hsrDifferingPixels(b, z), uint64_t(scene.height));
}

// hsrBlendPixel by hand: over·α + under·(1 − α) per channel in float, rounded to a byte.
uint8_t byteOf(float v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  return uint8_t(int(v * 255.0f + 0.5f));
}
uint8_t blendByHand(uint8_t under, float over, float alpha) {
  return byteOf(over * alpha + float(under) * (1.0f / 255.0f) * (1.0f - alpha));
}

TEST(HsrSort, TransparencyIsBlendedBackToFront) {
  // An opaque red square at z = −2 behind two half-transparent squares, the NEAR one (z = 1)
  // drawn first and the far one (z = 0) second. Back to front the centre pixel is
  // near ∘ far ∘ red; the z-buffer blends in draw order (far ∘ near ∘ red), which differs.
  HsrTestScene s;
  const auto square = [](float z, float r) {
    TriangleMesh m;
    m.positions = {{-r, -r, z}, {r, -r, z}, {r, r, z}, {-r, r, z}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
  };
  test::addMesh(s, square(1, 0.6f), test::placed({0, 0, 0}), {0.1f, 0.2f, 0.9f, 0.5f},
                CullMode::kNone);
  test::addMesh(s, square(0, 0.8f), test::placed({0, 0, 0}), {0.1f, 0.9f, 0.2f, 0.4f},
                CullMode::kNone);
  test::addMesh(s, square(-2, 1.5f), test::placed({0, 0, 0}), {0.9f, 0.1f, 0.1f, 1},
                CullMode::kNone);
  test::defaultLights(s);
  s.camera = test::hsrCamera({0, 0, 6}, {0, 0, 0}, 64, 64);
  const HsrScene scene = s.build();
  const int cx = 32, cy = 32;
  const HsrTriangle* tri[3] = {};
  for (const HsrTriangle& t : scene.triangles)
    if (hsrCovers(t, cx, cy)) tri[t.object] = &t;
  ASSERT_TRUE(tri[0] && tri[1] && tri[2]);
  uint8_t want[3], zbuf[3];
  for (int k = 0; k < 3; ++k) {
    const uint8_t red = byteOf(tri[2]->color[k]);
    want[k] = blendByHand(blendByHand(red, tri[1]->color[k], 0.4f), tri[0]->color[k], 0.5f);
    zbuf[k] = blendByHand(blendByHand(red, tri[0]->color[k], 0.5f), tri[1]->color[k], 0.4f);
  }
  const HsrResult z = hsrZBuffer(scene);
  EXPECT_TRUE(std::equal(zbuf, zbuf + 3, z.image.at(cx, cy)));
  EXPECT_FALSE(std::equal(want, want + 3, zbuf));
  HsrListPriorityCache lp;
  for (const HsrResult& r : {hsrPainter(scene), hsrBsp(scene), hsrListPriority(scene, &lp)}) {
    const uint8_t* px = r.image.at(cx, cy);
    EXPECT_EQ(px[0], want[0]);
    EXPECT_EQ(px[1], want[1]);
    EXPECT_EQ(px[2], want[2]);
    // `visible` is the opaque square, the last opaque triangle drawn there.
    EXPECT_EQ(scene.triangles[r.visible[cy * 64 + cx]].object, 2u);
  }
}

TEST(HsrSort, TransparentPaneOverTheSolidsBlendsOnceOverTheVisibleSurface) {
  // One transparent layer: every back-to-front method writes pane ∘ (visible surface), which is
  // also the z-buffer's byte; check it by hand at the pane's centre.
  const HsrTestScene s = test::transparentScene();
  const HsrScene scene = s.build();
  const HsrResult z = hsrZBuffer(scene);
  // The pane is the last draw call (object 8): a pixel in its middle that one pane triangle
  // covers, over an opaque surface.
  int px = -1, py = -1;
  const HsrTriangle* pane = nullptr;
  for (int y = scene.height / 3; y < scene.height && px < 0; ++y)
    for (int x = scene.width / 4; x < scene.width && px < 0; ++x) {
      if (z.visible[size_t(y) * scene.width + x] == kNoTriangle) continue;
      int panes = 0;
      for (const HsrTriangle& t : scene.triangles)
        if (t.object == 8 && hsrCovers(t, x, y)) ++panes, pane = &t;
      if (panes == 1) px = x, py = y;
    }
  ASSERT_GE(px, 0);
  const HsrTriangle& under = scene.triangles[z.visible[size_t(py) * scene.width + px]];
  HsrListPriorityCache lp;
  for (const HsrResult& r : {hsrPainter(scene), hsrBsp(scene), hsrListPriority(scene, &lp)})
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(r.image.at(px, py)[k],
                blendByHand(byteOf(under.color[k]), pane->color[k], pane->color.w))
          << "channel " << k;
}

TEST(HsrSort, BspCacheIsReusedFromAnotherEye) {
  // The cyclic bars with no culling, all on screen from both eyes: the same triangles, so the
  // tree built for the first view serves the second.
  HsrTestScene s = test::cyclicScene();
  const HsrScene a = s.build();
  s.camera = test::hsrCamera({0.8f, -0.5f, 6.5f}, {0, 0, 0}, 200, 200);
  const HsrScene b = s.build();
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  HsrBspCache cache;
  const HsrResult ra = hsrBsp(a, &cache);
  EXPECT_TRUE(cache.built);
  EXPECT_GT(ra.stats.preprocess_ms, 0.0);
  const HsrResult rb = hsrBsp(b, &cache);
  EXPECT_EQ(rb.stats.preprocess_ms, 0.0);
  const HsrResult fresh = hsrBsp(b);
  EXPECT_EQ(rb.visible, fresh.visible);
  EXPECT_EQ(rb.image.pixels, fresh.image.pixels);
  EXPECT_LE(hsrDifferingPixels(rb, hsrZBuffer(b)), covered(fresh) / 100);
}

TEST(HsrSort, OrthographicCamera) {
  HsrTestScene s = test::solidsScene(160, 100);
  s.camera = Camera::orthographic(-7, 7, -4.4f, 4.4f, 0.1f, 100);
  s.camera.lookAt({2, 5, 9}, {0, 0.8f, -0.5f}, {0, 1, 0});
  s.camera.setImageSize(160, 100);
  const HsrScene scene = s.build();
  ASSERT_FALSE(scene.perspective);
  const HsrResult z = hsrZBuffer(scene);
  const uint64_t cov = covered(z);
  HsrListPriorityCache lp;
  for (const HsrResult& r : {hsrPainter(scene), hsrBsp(scene), hsrListPriority(scene, &lp)})
    EXPECT_LE(hsrDifferingPixels(r, z), cov / 100);
}

TEST(HsrSort, EmptySceneGivesTheBackground) {
  HsrScene scene;
  scene.width = 8, scene.height = 4;
  HsrListPriorityCache lp;
  for (const HsrResult& r : {hsrPainter(scene), hsrBsp(scene), hsrListPriority(scene, &lp)}) {
    EXPECT_EQ(covered(r), 0u);
    EXPECT_EQ(r.image.at(3, 2)[0], 255);
  }
}

TEST(HsrSort, TimingsOnTheSolids) {
  // Not a benchmark (bench/ holds those): the per-method figures the report quotes, the median
  // of five runs, printed with TESSERA_HSR_REPORT=1.
  const HsrTestScene s = test::solidsScene(320, 200);
  const HsrScene scene = s.build();
  HsrBspCache bc;
  HsrListPriorityCache lc;
  const HsrResult first_bsp = hsrBsp(scene, &bc);
  const HsrResult first_lp = hsrListPriority(scene, &lc);
  EXPECT_GT(first_bsp.stats.preprocess_ms, 0.0);
  std::vector<double> zb, pa, bs, lp;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const HsrResult z = hsrZBuffer(scene);
    zb.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    pa.push_back(hsrPainter(scene).stats.draw_ms);
    bs.push_back(hsrBsp(scene, &bc).stats.draw_ms);
    lp.push_back(hsrListPriority(scene, &lc).stats.draw_ms);
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  if (std::getenv("TESSERA_HSR_REPORT"))
    std::printf(
        "solids 320x200, %zu triangles: zbuffer %.2f ms; painter %.2f ms; bsp build %.2f ms "
        "(%llu splits, %llu fragments, depth %u), draw %.2f ms; list priority preprocess "
        "%.2f ms, draw %.2f ms\n",
        scene.triangles.size(), median(zb), median(pa), first_bsp.stats.preprocess_ms,
        (unsigned long long)bc.tree.stats.splits, (unsigned long long)bc.tree.stats.fragments,
        bc.tree.stats.depth, median(bs), first_lp.stats.preprocess_ms, median(lp));
}

}  // namespace
}  // namespace tessera

// Tests of the hidden-surface methods' common form (src/tessera/raster/hsr.cpp): the HsrScene
// and its z-buffer against the rasterizer itself (Shading::kFlat, the same scenes), and the
// coverage rule against the per-pixel test.
#include "tessera/raster/hsr.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "hsr_scenes.h"

namespace tessera {
namespace {

using test::HsrTestScene;

Image rasterize(const HsrTestScene& s) {
  Rasterizer r;
  RasterOptions o;
  Image out;
  EXPECT_TRUE(r.render(s.camera, s.calls, s.lights, o, out).isOk());
  return out;
}

uint64_t differingPixels(const Image& a, const Image& b) {
  uint64_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) n += !std::equal(a.at(x, y), a.at(x, y) + 4, b.at(x, y));
  return n;
}

TEST(Hsr, ZBufferEqualsTheRasterizerOnOpaqueScenes) {
  for (const HsrTestScene& s :
       {test::solidsScene(), test::intersectingScene(), test::cyclicScene()}) {
    const HsrScene scene = s.build();
    ASSERT_GE(scene.triangles.size(), 2u) << s.name;
    const HsrResult z = hsrZBuffer(scene);
    const Image ref = rasterize(s);
    if (const char* dir = std::getenv("TESSERA_HSR_DUMP")) {
      EXPECT_TRUE(writePng(std::string(dir) + "/" + s.name + ".png", z.image).isOk());
    }
    ASSERT_EQ(ref.width, z.image.width);
    // Coverage and colour are the rasterizer's; depth ties may resolve differently by an ulp.
    EXPECT_LE(differingPixels(ref, z.image), uint64_t(ref.width) * ref.height / 2000) << s.name;
    uint64_t covered = 0;
    for (uint32_t v : z.visible) covered += v != kNoTriangle;
    EXPECT_GT(covered, uint64_t(ref.width) * ref.height / 10) << s.name;
  }
}

TEST(Hsr, ForEachPixelVisitsExactlyTheCoveredPixels) {
  const HsrScene scene = test::solidsScene(96, 64).build();
  for (size_t i = 0; i < scene.triangles.size(); i += 7) {
    const HsrTriangle& t = scene.triangles[i];
    std::vector<uint8_t> seen(size_t(scene.width) * scene.height, 0);
    hsrForEachPixel(t, scene.width, scene.height,
                    [&](int x, int y) { ++seen[size_t(y) * scene.width + x]; });
    for (int y = 0; y < scene.height; ++y)
      for (int x = 0; x < scene.width; ++x)
        ASSERT_EQ(seen[size_t(y) * scene.width + x], hsrCovers(t, x, y) ? 1 : 0) << i;
  }
}

TEST(Hsr, SharedEdgesAreCoveredOnce) {
  // A fan of triangles tiling a disc: every pixel inside is covered exactly once.
  HsrTestScene s;
  TriangleMesh fan;
  fan.positions.push_back({0, 0, 0});
  const int n = 13;
  for (int k = 0; k <= n; ++k) {
    const float a = 2 * std::numbers::pi_v<float> * float(k % n) / float(n);
    fan.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int k = 0; k < n; ++k)
    fan.indices.insert(fan.indices.end(), {0, uint32_t(k + 1), uint32_t(k + 2)});
  test::addMesh(s, std::move(fan), {}, {1, 0, 0, 1}, CullMode::kNone);
  s.camera = test::hsrCamera({0.1f, 0.05f, 3}, {0, 0, 0}, 120, 120);
  const HsrScene scene = s.build();
  std::vector<int> count(120 * 120, 0);
  for (const HsrTriangle& t : scene.triangles)
    hsrForEachPixel(t, 120, 120, [&](int x, int y) { ++count[size_t(y) * 120 + x]; });
  int inside = 0;
  for (int c : count) {
    EXPECT_LE(c, 1);
    inside += c;
  }
  EXPECT_GT(inside, 1000);
}

TEST(Hsr, NearPlaneClipping) {
  // A triangle reaching behind the eye is clipped to the near plane: its pieces cover the pixels
  // the rasterizer covers.
  HsrTestScene s;
  TriangleMesh m;
  m.positions = {{-1, -0.5f, -3}, {1, -0.5f, -3}, {0, -0.5f, 10}};
  m.indices = {0, 1, 2};
  test::addMesh(s, std::move(m), {}, {0, 1, 0, 1}, CullMode::kNone);
  test::defaultLights(s);
  s.camera = test::hsrCamera({0, 0, 4}, {0, 0, 0}, 100, 80);
  const HsrScene scene = s.build();
  ASSERT_GE(scene.triangles.size(), 2u);
  for (const HsrTriangle& t : scene.triangles)
    for (int k = 0; k < 3; ++k) EXPECT_GE(t.view[k].z, s.camera.nearDistance() * 0.999f);
  const HsrResult z = hsrZBuffer(scene);
  EXPECT_LE(differingPixels(rasterize(s), z.image), 20u);
}

TEST(Hsr, MethodNames) {
  for (HsrMethod m :
       {HsrMethod::kZBuffer, HsrMethod::kPainter, HsrMethod::kBsp, HsrMethod::kScanline,
        HsrMethod::kRaycast, HsrMethod::kListPriority, HsrMethod::kWarnock})
    EXPECT_EQ(parseHsrMethod(hsrMethodName(m)).value(), m);
  EXPECT_FALSE(parseHsrMethod("zbuf").hasValue());
}

}  // namespace
}  // namespace tessera

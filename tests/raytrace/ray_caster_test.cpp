// Tests of the ray-casting renderer (src/tessera/raytrace/ray_caster.cpp) against the
// rasterizer on the same draw calls: depth equal on ≥ 99.5% of the pixels both cover, the same
// visible triangle, colours equal up to rounding, and the same image on any thread count.
#include "tessera/raytrace/ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../raster/hsr_scenes.h"
#include "tessera/core/parallel.h"
#include "tessera/mesh/normals.h"

namespace tessera {
namespace {

struct Compare {
  uint64_t both = 0, depth_equal = 0, colour_close = 0, only_one = 0;
};

Compare compare(const test::HsrTestScene& s, Shading shading) {
  std::vector<DrawCall> calls = s.calls;
  for (DrawCall& c : calls) c.shading = shading;
  Rasterizer raster;
  RasterOptions ro;
  Image ri;
  EXPECT_TRUE(raster.render(s.camera, calls, s.lights, ro, ri).isOk());
  const std::vector<float> rd = raster.depth();
  RayCaster rc;
  Image ci;
  EXPECT_TRUE(rc.render(s.camera, calls, s.lights, ro, {}, ci).isOk());
  const RayCastBuffers& b = rc.buffers();
  Compare c;
  for (size_t p = 0; p < rd.size(); ++p) {
    const bool r_cov = rd[p] < 1, c_cov = b.call[p] != kNoHit;
    if (r_cov != c_cov) {
      ++c.only_one;
      continue;
    }
    if (!r_cov) continue;
    ++c.both;
    // z′ to within a small relative tolerance: the two methods compute it differently (plane
    // interpolation vs the projected hit point).
    if (std::abs(rd[p] - b.depth[p]) <= 2e-4f * std::max(1e-3f, 1 - rd[p]) + 1e-6f) ++c.depth_equal;
    const uint8_t* a = &ri.pixels[4 * p];
    const uint8_t* d = &ci.pixels[4 * p];
    bool close = true;
    for (int k = 0; k < 3; ++k) close = close && std::abs(int(a[k]) - int(d[k])) <= 2;
    c.colour_close += close;
  }
  return c;
}

test::HsrTestScene smoothSolids() {
  test::HsrTestScene s = test::solidsScene(320, 200);
  for (auto& m : s.meshes)
    if (m->normals.size() != m->positions.size()) m->normals = vertexNormals(*m);
  return s;
}

TEST(RayCaster, DepthEqualsTheRasterizersOnCoveredPixels) {
  for (Shading shading : {Shading::kFlat, Shading::kGouraud, Shading::kPhong}) {
    const Compare c = compare(smoothSolids(), shading);
    ASSERT_GT(c.both, 10000u);
    EXPECT_GE(double(c.depth_equal), 0.995 * double(c.both)) << int(shading);
    EXPECT_GE(double(c.colour_close), 0.99 * double(c.both)) << int(shading);
    // Coverage differs only along silhouettes (the rasterizer snaps to 1/256 pixel).
    EXPECT_LE(double(c.only_one), 0.01 * double(c.both)) << int(shading);
  }
}

TEST(RayCaster, SameImageOnAnyThreadCountAndWithShadows) {
  const test::HsrTestScene s = smoothSolids();
  Image one, two;
  RayCastOptions o;
  o.shadows = true;
  {
    ThreadLimit limit(1);
    RayCaster rc;
    ASSERT_TRUE(rc.render(s.camera, s.calls, s.lights, {}, o, one).isOk());
  }
  {
    ThreadLimit limit(2);
    RayCaster rc;
    ASSERT_TRUE(rc.render(s.camera, s.calls, s.lights, {}, o, two).isOk());
  }
  EXPECT_TRUE(one == two);
  // Shadows darken some pixels of the ground and never brighten any.
  RayCaster rc;
  Image lit;
  ASSERT_TRUE(rc.render(s.camera, s.calls, s.lights, {}, {}, lit).isOk());
  int darker = 0, brighter = 0;
  for (size_t p = 0; p < lit.pixels.size(); p += 4) {
    darker += one.pixels[p] < lit.pixels[p];
    brighter += one.pixels[p] > lit.pixels[p];
  }
  EXPECT_GT(darker, 500);
  EXPECT_EQ(brighter, 0);
}

TEST(RayCaster, VisibleTrianglesEqualTheZBufferReference) {
  // The flat-shaded solids: the triangle each ray sees is the one the HSR z-buffer keeps,
  // except along edges.
  const test::HsrTestScene s = test::solidsScene(200, 120);
  const HsrScene hs = s.build();
  const HsrResult z = hsrZBuffer(hs);
  RayCaster rc;
  Image img;
  ASSERT_TRUE(rc.render(s.camera, s.calls, s.lights, {}, {}, img).isOk());
  uint64_t same = 0, covered = 0;
  for (size_t p = 0; p < z.visible.size(); ++p) {
    if (z.visible[p] == kNoTriangle) continue;
    ++covered;
    const HsrTriangle& t = hs.triangles[z.visible[p]];
    same += rc.buffers().call[p] == t.object && rc.buffers().triangle[p] == t.source;
  }
  EXPECT_GE(double(same), 0.98 * double(covered));
}

TEST(RayCaster, BadInput) {
  test::HsrTestScene s = test::solidsScene(10, 10);
  s.meshes[0]->positions[0].x = std::nanf("");
  RayCaster rc;
  Image img;
  EXPECT_FALSE(rc.render(s.camera, s.calls, s.lights, {}, {}, img).isOk());
}

}  // namespace
}  // namespace tessera

// Textures (src/tessera/raster/texture.cpp) and textured triangles in the pipeline — seed 004
// "Texture mapping". References: hand-computed mip levels and bilinear values, and ray casting
// for perspective-correct coordinates (the uv of the point each pixel's pick ray hits).
#include "tessera/raster/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tessera/raster/pipeline.h"

namespace tessera {
namespace {

TEST(Texture, MipLevelsHalveAndAverage) {
  Image im(5, 3, 3);  // odd sizes
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      uint8_t* p = im.at(x, y);
      p[0] = uint8_t(10 * x), p[1] = uint8_t(50 * y), p[2] = 200;
    }
  Texture t = Texture::fromImage(im);
  ASSERT_EQ(t.levels(), 3);  // 5×3, 2×1, 1×1
  EXPECT_EQ(t.level(1).width, 2);
  EXPECT_EQ(t.level(1).height, 1);
  EXPECT_EQ(t.level(2).width, 1);
  // Level 1 texel 0 averages x 0..1, y 0..2 (the odd last row folds in): red (0+10)/2 = 5,
  // green (0+50+100)/3 = 50; texel 1 averages x 2..4: red 30.
  EXPECT_EQ(t.level(1).at(0, 0)[0], 5);
  EXPECT_EQ(t.level(1).at(0, 0)[1], 50);
  EXPECT_EQ(t.level(1).at(1, 0)[0], 30);
  EXPECT_EQ(t.level(1).at(0, 0)[3], 255);
}

TEST(Texture, BilinearIsExactAtTexelCentresAndWraps) {
  Image im(4, 2, 1);
  const uint8_t g[8] = {0, 40, 80, 120, 200, 160, 120, 80};
  for (int i = 0; i < 8; ++i) im.pixels[size_t(i)] = g[i];
  Texture t = Texture::fromImage(im);
  // Centre of texel (1, 0): u = 1.5/4, v = 0.5/2.
  EXPECT_FLOAT_EQ(t.sampleBilinear(0, 1.5f / 4, 0.25f).x, 40.0f / 255);
  // Halfway between texels (1,0) and (2,0).
  EXPECT_FLOAT_EQ(t.sampleBilinear(0, 2.0f / 4, 0.25f).x, 60.0f / 255);
  // Halfway between the rows at texel column 0.
  EXPECT_FLOAT_EQ(t.sampleBilinear(0, 0.5f / 4, 0.5f).x, 100.0f / 255);
  // Wrapping: u and u + 3 sample the same.
  EXPECT_FLOAT_EQ(t.sampleBilinear(0, 0.3f, 0.7f).x, t.sampleBilinear(0, 3.3f, -0.3f).x);
  // Between texel 3 and texel 0 across the wrap: (120 + 0)/2.
  EXPECT_FLOAT_EQ(t.sampleBilinear(0, 0.0f, 0.25f).x, 60.0f / 255);
  // Non-finite coordinates do not crash.
  (void)t.sample(std::nanf(""), 0.5f, std::nanf(""));
  // An empty image is a white 1×1 texture.
  EXPECT_EQ(Texture::fromImage(Image()).sample(0.2f, 0.3f, 0).x, 1.0f);
}

// A 100 × 100 floor with u along x and v along z, textured by a linear gradient (red = u, green
// = v over one repeat), seen at a grazing angle: each pixel's colour equals the uv where its pick
// ray meets the floor (mip levels of a linear gradient are the same gradient away from the wrap).
TEST(TexturedTriangles, CoordinatesArePerspectiveCorrect) {
  Image grad(256, 256, 3);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      uint8_t* p = grad.at(x, y);
      p[0] = uint8_t(x), p[1] = uint8_t(y), p[2] = 0;
    }
  const Texture tex = Texture::fromImage(grad);
  TriangleMesh floor;
  floor.positions = {{0, 0, 0}, {100, 0, 0}, {100, 0, 100}, {0, 0, 100}};
  floor.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  floor.normals.assign(4, Vec3f{0, 1, 0});
  floor.addTriangle(0, 3, 2);
  floor.addTriangle(0, 2, 1);
  DrawCall call;
  call.mesh = &floor;
  call.material.base_color = {1, 1, 1, 1};
  call.material.texture = &tex;
  call.cull = CullMode::kNone;
  call.shading = Shading::kGouraud;
  RasterOptions o;
  o.ambient = {1, 1, 1};  // no lights: colour = texture
  Camera cam = Camera::perspective(1.0f, 1.5f, 0.1f, 500);
  cam.lookAt({50, 6, 2}, {50, 0, 60}, {0, 1, 0}, FrameHandedness::kLeftHanded);
  cam.setImageSize(240, 160);
  Rasterizer r;
  Image img;
  ASSERT_TRUE(r.render(cam, {&call, 1}, {}, o, img).isOk());
  size_t checked = 0;
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 240; ++x) {
      const Ray ray = cam.pickRay(float(x) + 0.5f, float(y) + 0.5f);
      if (ray.direction.y > -1e-3f) continue;
      const float t = -ray.origin.y / ray.direction.y;
      const Vec3f hit = ray.at(t);
      const float u = hit.x / 100, v = hit.z / 100;
      // Away from the wrap seams, the borders and the horizon (where lod gets large).
      if (u < 0.05f || u > 0.95f || v < 0.05f || v > 0.6f) continue;
      const uint8_t* p = img.at(x, y);
      ASSERT_NEAR(p[0], 255 * u, 3.0) << x << "," << y;
      ASSERT_NEAR(p[1], 255 * v, 3.0) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 5000u);
}

}  // namespace
}  // namespace tessera

// Discrete LOD from the decimator (tessera/scene/lod_levels.h, seed 002 §18): levels with fewer
// triangles and larger measured errors, ranges that tile [0, ∞) and keep each level's error
// under the pixel budget at every distance it is chosen, checked through Scene::selectLod.
#include "tessera/scene/lod_levels.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

TEST(DecimatedLod, LevelsAndRangesKeepTheErrorUnderThePixelBudget) {
  TriangleMesh mesh = *torus(2.0f, 0.7f, 64, 32);
  Scene scene;
  DecimatedLodOptions o;
  o.ratios = {0.5, 0.2, 0.05};
  auto lod = addDecimatedLod(scene, scene.root(), mesh, MaterialHandle{}, o);
  ASSERT_TRUE(lod) << lod.status().message();
  ASSERT_GE(lod->levels.size(), 3u);
  EXPECT_EQ(lod->triangles[0], mesh.triangleCount());
  for (size_t i = 1; i < lod->levels.size(); ++i) {
    EXPECT_LT(lod->triangles[i], lod->triangles[i - 1]);
    EXPECT_GT(lod->errors[i], lod->errors[i - 1]);
  }
  const LodParams& p = scene.lod(lod->lod);
  ASSERT_EQ(p.ranges.size(), lod->levels.size());
  EXPECT_EQ(p.ranges.front().near, 0.0f);
  for (size_t i = 1; i < p.ranges.size(); ++i) EXPECT_EQ(p.ranges[i].near, p.ranges[i - 1].far);
  const double pixel_angle = 2 * std::tan(0.5 * o.fovy_radians) / o.image_height;
  scene.update(0);
  for (double d = 0.5; d < 1e5; d *= 1.3) {
    scene.selectLod({0, 0, float(d)});
    uint32_t level = scene.activeChild(lod->lod);
    ASSERT_LT(level, lod->levels.size()) << "no level at distance " << d;
    // The chosen level's error spans at most pixel_error pixels at this distance.
    EXPECT_LE(lod->errors[level], o.pixel_error * pixel_angle * d * (1 + 1e-5)) << d;
    // And the next finer level was not needed: the coarsest that fits is chosen.
    if (level + 1 < lod->levels.size()) {
      EXPECT_GT(lod->errors[level + 1], o.pixel_error * pixel_angle * d * (1 - 1e-5)) << d;
    }
  }
}

TEST(DecimatedLod, BadOptionsAreErrors) {
  TriangleMesh mesh = *torus(2.0f, 0.7f, 16, 8);
  Scene scene;
  DecimatedLodOptions o;
  o.ratios = {0.5, 0.7};
  EXPECT_FALSE(addDecimatedLod(scene, scene.root(), mesh, MaterialHandle{}, o));
  o.ratios = {1.5};
  EXPECT_FALSE(addDecimatedLod(scene, scene.root(), mesh, MaterialHandle{}, o));
  o.ratios = {0.5};
  o.pixel_error = 0;
  EXPECT_FALSE(addDecimatedLod(scene, scene.root(), mesh, MaterialHandle{}, o));
}

}  // namespace
}  // namespace tessera

// Plane-at-a-time classification of spheres and boxes — seed 002 §2 "Hierarchical culling",
// seed 000 "View Frustum Culling".
#include "tessera/geometry/frustum.h"

#include <gtest/gtest.h>

#include <random>

namespace tessera {
namespace {

TEST(Frustum, SphereAgainstPlaneHandCases) {
  Plane p{{0, 0, 1}, 2};  // z ≥ 2 inside
  EXPECT_EQ(classify(p, Sphere{{0, 0, 5}, 1}), PlaneSide::kInside);
  EXPECT_EQ(classify(p, Sphere{{0, 0, 3}, 1}), PlaneSide::kInside);  // touching from inside
  EXPECT_EQ(classify(p, Sphere{{0, 0, 2.5f}, 1}), PlaneSide::kStraddling);
  EXPECT_EQ(classify(p, Sphere{{0, 0, 1}, 1}), PlaneSide::kStraddling);  // touching from outside
  EXPECT_EQ(classify(p, Sphere{{0, 0, 0.5f}, 1}), PlaneSide::kOutside);
}

// The box test |n|·e equals the corner test: outside iff all 8 corners are outside, inside iff
// all 8 corners are inside (strictly away from ties).
TEST(Frustum, BoxTestEqualsEightCornerTestOnRandomBoxes) {
  std::mt19937 rng(12111);
  std::uniform_real_distribution<float> u(-1, 1), e(0.01f, 2);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 20000; ++i) {
    Plane p = Plane::fromPointNormal({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
    Vec3f c{u(rng) * 3, u(rng) * 3, u(rng) * 3};
    Vec3f h{e(rng), e(rng), e(rng)};
    Aabb b;
    b.extend(c - h);
    b.extend(c + h);
    int in = 0, out = 0;
    float closest = 1e9f;
    for (int k = 0; k < 8; ++k) {
      Vec3f corner{k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z};
      float s = p.signedDistance(corner);
      closest = std::min(closest, std::abs(s));
      in += s >= 0;
      out += s < 0;
    }
    if (closest < 1e-4f) continue;
    PlaneSide want =
        in == 8 ? PlaneSide::kInside : (out == 8 ? PlaneSide::kOutside : PlaneSide::kStraddling);
    ASSERT_EQ(classify(p, b), want) << i;
    ++counts[static_cast<int>(want)];
  }
  for (int c : counts) EXPECT_GT(c, 1000);
}

TEST(Frustum, ClassifyReportsStraddledPlanesAndStopsAtOutside) {
  Frustum f;
  f.count = 3;
  f.planes[0] = {{1, 0, 0}, 0};    // x ≥ 0
  f.planes[1] = {{-1, 0, 0}, -4};  // x ≤ 4
  f.planes[2] = {{0, 1, 0}, 0};    // y ≥ 0
  uint32_t straddled = 99;
  EXPECT_EQ(f.classify(Sphere{{2, 2, 0}, 1}, f.allPlanesMask(), &straddled), PlaneSide::kInside);
  EXPECT_EQ(straddled, 0u);
  EXPECT_EQ(f.classify(Sphere{{3.5f, 0.5f, 0}, 1}, f.allPlanesMask(), &straddled),
            PlaneSide::kStraddling);
  EXPECT_EQ(straddled, 0b110u);
  EXPECT_EQ(f.classify(Sphere{{3.5f, 0.5f, 0}, 1}, 0b001u, &straddled), PlaneSide::kInside);
  EXPECT_EQ(f.classify(Sphere{{2, -5, 0}, 1}), PlaneSide::kOutside);
  EXPECT_TRUE(f.contains({1, 1, 7}));
  EXPECT_FALSE(f.contains({5, 1, 7}));
}

}  // namespace
}  // namespace tessera

// Tests of the ray batches (src/tessera/raytrace/ray_batch.cpp): the packets of primary rays
// give, pixel for pixel, the hit of the single ray Camera::pickRay makes there; incoherent
// batches equal one-by-one casting; the generator is seeded and platform-independent.
#include "tessera/raytrace/ray_batch.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tessera/core/parallel.h"
#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

TEST(RayBatch, PrimaryPacketsEqualSingleRaysThroughPixelCentres) {
  const TriangleMesh m = torus(1, 0.4f, 48, 24).value();
  const TriangleBvh bvh = TriangleBvh::build(m).value();
  for (int side : {37, 64}) {
    Camera cam = Camera::perspective(0.7f, 1.3f, 0.1f, 50);
    cam.lookAt({0.3f, 2.5f, 2.5f}, {0, 0, 0}, {0, 1, 0});
    cam.setImageSize(side + 13, side);  // partial packets at the right and bottom edges
    std::vector<float> t1, t2;
    RayBatchStats s1, s2;
    {
      ThreadLimit one(1);
      s1 = castPrimaryRays(bvh, cam, &t1);
    }
    {
      ThreadLimit two(2);
      s2 = castPrimaryRays(bvh, cam, &t2);
    }
    EXPECT_EQ(t1, t2);
    EXPECT_EQ(s1.hits, s2.hits);
    uint64_t hits = 0;
    for (int y = 0; y < cam.imageHeight(); ++y)
      for (int x = 0; x < cam.imageWidth(); ++x) {
        const RayHit h = bvh.intersect(cam.pickRay(float(x) + 0.5f, float(y) + 0.5f));
        const float t = t1[size_t(y) * cam.imageWidth() + x];
        ASSERT_TRUE(t == h.t || (std::isinf(t) && !h.hit())) << x << "," << y;
        hits += h.hit();
      }
    EXPECT_EQ(hits, s1.hits);
    EXPECT_GT(hits, uint64_t(side * side / 10));
  }
}

TEST(RayBatch, IncoherentRaysEqualOneByOne) {
  const TriangleMesh m = geodesicSphere(1, 3).value();
  const TriangleBvh bvh = TriangleBvh::build(m).value();
  const std::vector<Ray> rays = randomRays(bvh.bounds(), 5000, 42);
  EXPECT_EQ(randomRays(bvh.bounds(), 5000, 42)[4999].direction.x, rays[4999].direction.x);
  std::vector<RayHit> hits(rays.size());
  const RayBatchStats s = castRays(bvh, rays, hits);
  // Every ray from inside the sphere (π/6 ≈ 52% of its box) hits it, and some of the others.
  EXPECT_GE(s.hits, 5000u / 2);
  for (size_t i = 0; i < rays.size(); ++i)
    ASSERT_EQ(hits[i].triangle, bvh.intersect(rays[i]).triangle);
  for (const Ray& r : rays) EXPECT_NEAR(length(r.direction), 1, 1e-5);
}

}  // namespace
}  // namespace tessera

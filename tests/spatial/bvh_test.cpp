// Tests of the triangle BVH and the instance BVH (src/tessera/spatial/bvh.cpp) against brute
// force over every triangle with the same watertight test (exact equality of t and triangle),
// and the watertight property itself: rays aimed at the vertices and edges of closed meshes
// never slip through.
#include "tessera/spatial/bvh.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "tessera/core/parallel.h"
#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

RayHit bruteForce(const TriangleMesh& m, const Ray& ray, float t_min, float t_max) {
  const PreparedRay r(ray);
  RayHit best;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const BvhTriangle tri{m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                          m.positions[m.indices[3 * t + 2]], uint32_t(t)};
    intersectTriangle(r, tri, t_min, t_max, best);
  }
  return best;
}

TriangleMesh randomSoup(int n, uint32_t seed, float size = 0.2f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1), s(-size, size);
  TriangleMesh m;
  for (int t = 0; t < n; ++t) {
    const Vec3f c{u(rng), u(rng), u(rng)};
    for (int k = 0; k < 3; ++k) m.positions.push_back(c + Vec3f{s(rng), s(rng), s(rng)});
    m.addTriangle(uint32_t(3 * t), uint32_t(3 * t + 1), uint32_t(3 * t + 2));
  }
  return m;
}

Ray randomRay(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  const Vec3f o{u(rng), u(rng), u(rng)};
  Vec3f d{u(rng), u(rng), u(rng)};
  if (rng() % 8 == 0) d = Vec3f{0, 0, (rng() & 1) ? 1.0f : -1.0f};  // axis-parallel
  return {o, d};
}

void expectSameAsBruteForce(const TriangleMesh& m, const TriangleBvh& bvh, uint32_t seed, int rays,
                            int min_hits) {
  std::mt19937 rng(seed);
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    const Ray ray = randomRay(rng);
    const float t_max = (i % 3 == 0) ? 0.7f : std::numeric_limits<float>::infinity();
    const RayHit a = bvh.intersect(ray, 0, t_max), b = bruteForce(m, ray, 0, t_max);
    ASSERT_EQ(a.triangle, b.triangle) << i;
    if (b.hit()) {
      ++hits;
      ASSERT_EQ(a.t, b.t);
      ASSERT_EQ(a.u, b.u);
    }
    ASSERT_EQ(bvh.occluded(ray, 0, t_max), b.hit()) << i;
  }
  EXPECT_GE(hits, min_hits);
}

TEST(Bvh, ClosestAndAnyHitEqualBruteForce) {
  for (int n : {1, 3, 17, 500, 20000}) {
    const TriangleMesh m = randomSoup(n, uint32_t(n));
    const TriangleBvh bvh = TriangleBvh::build(m).value();
    EXPECT_EQ(bvh.triangleCount(), size_t(n));
    expectSameAsBruteForce(m, bvh, 7, n > 5000 ? 2000 : 4000, n >= 500 ? 400 : 1);
  }
}

TEST(Bvh, PacketsAndScalarReferenceGiveTheSameBits) {
  // Packets of neighbouring rays (coherent) and of random rays (mixed permutations: traced one
  // by one), against single rays through the SIMD kernel and the scalar reference.
  const TriangleMesh m = geodesicSphere(1, 4).value();
  const TriangleBvh bvh = TriangleBvh::build(m).value();
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-1, 1);
  int coherent = 0, hits = 0;
  for (int p = 0; p < 400; ++p) {
    RayPacket16 packet;
    Ray rays[16];
    const Vec3f eye{u(rng) * 3, u(rng) * 3, 4};
    for (int k = 0; k < 16; ++k) {
      rays[k] = p % 4 == 3 ? randomRay(rng)
                           : Ray{eye, Vec3f{u(rng) * 0.05f + float(k % 4) * 0.02f - eye.x * 0.2f,
                                            float(k / 4) * 0.02f - eye.y * 0.2f, -1}};
      packet.set(k, rays[k]);
    }
    packet.count = p % 7 == 0 ? 11 : 16;
    packet.prepare();
    coherent += packet.coherent;
    RayHit got[16];
    bvh.intersect(packet, got);
    for (int k = 0; k < packet.count; ++k) {
      const RayHit one = bvh.intersect(rays[k]);
      const RayHit ref = bvh.intersectScalar(rays[k]);
      ASSERT_EQ(got[k].triangle, one.triangle) << p << " " << k;
      ASSERT_EQ(one.triangle, ref.triangle);
      if (!one.hit()) continue;
      ++hits;
      ASSERT_EQ(std::memcmp(&got[k], &one, sizeof(RayHit)), 0);
      ASSERT_EQ(std::memcmp(&ref, &one, sizeof(RayHit)), 0);
    }
  }
  EXPECT_GT(coherent, 250);
  EXPECT_GT(hits, 2000);
}

TEST(Bvh, DegenerateInputs) {
  // Every triangle at one point, zero-area slivers, and an empty mesh.
  TriangleMesh same;
  for (int t = 0; t < 200; ++t) {
    for (int k = 0; k < 3; ++k) same.positions.push_back({0.1f, 0.2f, 0.3f});
    same.addTriangle(uint32_t(3 * t), uint32_t(3 * t + 1), uint32_t(3 * t + 2));
  }
  const TriangleBvh a = TriangleBvh::build(same).value();
  EXPECT_FALSE(a.intersect({{0, 0, -2}, {0.05f, 0.1f, 1.15f}}).hit());
  TriangleMesh slivers = randomSoup(300, 5);
  for (size_t v = 0; v < slivers.positions.size(); v += 3)
    slivers.positions[v + 2] = slivers.positions[v + 1];
  const TriangleBvh b = TriangleBvh::build(slivers).value();
  expectSameAsBruteForce(slivers, b, 3, 500, 0);  // zero-area: never hit
  const TriangleBvh empty = TriangleBvh::build(TriangleMesh{}).value();
  EXPECT_FALSE(empty.intersect({{0, 0, 0}, {1, 0, 0}}).hit());
  EXPECT_FALSE(empty.occluded({{0, 0, 0}, {1, 0, 0}}));
  // Errors: NaN, bad index, partial triangle.
  TriangleMesh bad = randomSoup(4, 1);
  bad.positions[5].y = std::nanf("");
  EXPECT_FALSE(TriangleBvh::build(bad).hasValue());
  bad = randomSoup(4, 1);
  bad.indices[7] = 99;
  EXPECT_FALSE(TriangleBvh::build(bad).hasValue());
  bad.indices.pop_back();
  EXPECT_FALSE(TriangleBvh::build(bad).hasValue());
}

TEST(Bvh, WatertightOnClosedMeshes) {
  // Rays from outside aimed exactly at every vertex and edge midpoint of a closed mesh hit it.
  const TriangleMesh m = geodesicSphere(1, 3).value();
  const TriangleBvh bvh = TriangleBvh::build(m).value();
  int misses = 0, rays = 0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1, 1);
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3f a = m.positions[m.indices[3 * t + k]];
      const Vec3f b = m.positions[m.indices[3 * t + (k + 1) % 3]];
      for (const Vec3f target : {a, (a + b) * 0.5f}) {
        const Vec3f o = Vec3f{u(rng), u(rng), u(rng)} * 0.2f + normalize(target) * 3.0f;
        misses += !bvh.intersect({o, target - o}).hit();
        ++rays;
      }
    }
  EXPECT_EQ(misses, 0) << rays;
}

TEST(Bvh, AllHitsAndBoxQueries) {
  const TriangleMesh m = randomSoup(3000, 9);
  const TriangleBvh bvh = TriangleBvh::build(m).value();
  std::mt19937 rng(2);
  std::vector<RayHit> all;
  for (int i = 0; i < 300; ++i) {
    const Ray ray = randomRay(rng);
    bvh.intersectAll(ray, 0, 10, all);
    const PreparedRay r(ray);
    std::vector<uint32_t> expect;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      RayHit h;
      const BvhTriangle tri{m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                            m.positions[m.indices[3 * t + 2]], uint32_t(t)};
      if (intersectTriangle(r, tri, 0, 10, h)) expect.push_back(uint32_t(t));
    }
    ASSERT_EQ(all.size(), expect.size());
    for (size_t k = 1; k < all.size(); ++k) ASSERT_LE(all[k - 1].t, all[k].t);
  }
  std::uniform_real_distribution<float> u(-1.2f, 1.2f), s(0, 0.5f);
  std::vector<uint32_t> got;
  for (int i = 0; i < 300; ++i) {
    Aabb box;
    const Vec3f c{u(rng), u(rng), u(rng)};
    box.extend(c);
    box.extend(c + Vec3f{s(rng), s(rng), s(rng)});
    bvh.overlapping(box, got);
    std::vector<uint32_t> expect;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      Aabb tb;
      for (int k = 0; k < 3; ++k) tb.extend(m.positions[m.indices[3 * t + k]]);
      if (tb.overlaps(box)) expect.push_back(uint32_t(t));
    }
    ASSERT_EQ(got, expect) << i;
  }
}

TEST(Bvh, RefitFollowsMovedVertices) {
  TriangleMesh m = randomSoup(2000, 4);
  TriangleBvh bvh = TriangleBvh::build(m).value();
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (Vec3f& p : m.positions) p = p * 1.3f + Vec3f{u(rng), u(rng), u(rng)};
  ASSERT_TRUE(bvh.refit(m.positions).isOk());
  expectSameAsBruteForce(m, bvh, 12, 2000, 200);
  EXPECT_FALSE(bvh.refit(std::span<const Vec3f>(m.positions.data(), 10)).isOk());
}

TEST(Bvh, SameTreeOnAnyThreadCount) {
  const TriangleMesh m = randomSoup(60000, 21);
  TriangleBvh one, two;
  {
    ThreadLimit limit(1);
    one = TriangleBvh::build(m).value();
  }
  {
    ThreadLimit limit(2);
    two = TriangleBvh::build(m).value();
  }
  ASSERT_EQ(one.nodes().size(), two.nodes().size());
  EXPECT_EQ(
      0, std::memcmp(one.nodes().data(), two.nodes().data(), one.nodes().size() * sizeof(BvhNode)));
  for (size_t i = 0; i < one.triangles().size(); ++i)
    ASSERT_EQ(one.triangles()[i].id, two.triangles()[i].id);
}

TEST(InstanceBvh, EqualsBruteForceOverTransformedCopies) {
  const TriangleMesh a = randomSoup(400, 1), b = geodesicSphere(0.5f, 2).value();
  const TriangleBvh ba = TriangleBvh::build(a).value(), bb = TriangleBvh::build(b).value();
  std::vector<BvhInstance> inst;
  std::vector<const TriangleMesh*> meshes;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-3, 3);
  for (int i = 0; i < 12; ++i) {
    const Quatf q = Quatf{u(rng), u(rng), u(rng), u(rng)}.normalized();
    inst.push_back({i % 2 ? &ba : &bb,
                    Transform::fromParts(q, 0.5f + 0.1f * float(i), {u(rng), u(rng), u(rng)}),
                    uint32_t(i)});
    meshes.push_back(i % 2 ? &a : &b);
  }
  const InstanceBvh tlas = InstanceBvh::build(inst).value();
  int hits = 0;
  for (int r = 0; r < 2000; ++r) {
    const Ray ray{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
    // Brute force: each instance's mesh in world space.
    float best = std::numeric_limits<float>::infinity();
    uint32_t best_inst = kNoHit;
    for (size_t i = 0; i < inst.size(); ++i) {
      const Transform inv = inst[i].world.inverse();
      const RayHit h =
          bruteForce(*meshes[i], {inv.applyPoint(ray.origin), inv.applyVector(ray.direction)}, 0,
                     std::numeric_limits<float>::infinity());
      if (h.hit() && h.t < best) best = h.t, best_inst = uint32_t(i);
    }
    const InstanceHit got = tlas.intersect(ray);
    ASSERT_EQ(got.instance, best_inst) << r;
    if (best_inst != kNoHit) {
      ++hits;
      EXPECT_EQ(got.hit.t, best);
    }
    EXPECT_EQ(tlas.occluded(ray), best_inst != kNoHit);
  }
  EXPECT_GT(hits, 100);
}

}  // namespace
}  // namespace tessera

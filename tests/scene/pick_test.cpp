// Tests of picking (src/tessera/scene/pick.cpp) against brute force over every triangle of
// every geometry leaf in world space, on a hierarchy of rotated, scaled and instanced meshes
// with a switch node; and the hit attributes against hand-computed values on a unit quad.
#include "tessera/scene/pick.h"

#include <gtest/gtest.h>

#include <random>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/normals.h"

namespace tessera {
namespace {

struct BruteHit {
  float t;
  NodeId node;
  uint32_t triangle;
};

// Every hit in world space (the leaf's triangles transformed), sorted by t.
std::vector<BruteHit> bruteForce(const Scene& scene, const Ray& ray, bool skip_inactive_child,
                                 NodeId inactive) {
  std::vector<BruteHit> out;
  const SceneArrays a = scene.arrays();
  const PreparedRay r({ray.origin, normalize(ray.direction)});
  for (size_t s = 0; s < a.size(); ++s) {
    if (a.kind[s] != NodeKind::kGeometry) continue;
    if (skip_inactive_child && a.id[s] == inactive) continue;
    const TriangleMesh& m = scene.mesh(scene.meshOf(a.id[s])).mesh;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      BvhTriangle tri{a.world[s].applyPoint(m.positions[m.indices[3 * t]]),
                      a.world[s].applyPoint(m.positions[m.indices[3 * t + 1]]),
                      a.world[s].applyPoint(m.positions[m.indices[3 * t + 2]]), uint32_t(t)};
      RayHit h;
      if (intersectTriangle(r, tri, 0, std::numeric_limits<float>::infinity(), h))
        out.push_back({h.t, a.id[s], uint32_t(t)});
    }
  }
  std::sort(out.begin(), out.end(), [](const BruteHit& x, const BruteHit& y) { return x.t < y.t; });
  return out;
}

TEST(Pick, EqualsBruteForceOverTheHierarchy) {
  Scene scene;
  TriangleMesh sphere_mesh = sphere(1, 16, 8).value();
  sphere_mesh.normals = vertexNormals(sphere_mesh);
  const MeshHandle sph = scene.addMesh(sphere_mesh);
  const MeshHandle tor = scene.addMesh(torus(1, 0.3f, 24, 8).value());
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-4, 4);
  NodeId inactive;
  for (int g = 0; g < 4; ++g) {
    const Quatf q = Quatf{u(rng), u(rng), u(rng), u(rng)}.normalized();
    const NodeId group = scene
                             .addGroup(scene.root(), Transform::fromParts(q, 0.8f + 0.2f * float(g),
                                                                          {u(rng), u(rng), u(rng)}))
                             .value();
    for (int k = 0; k < 3; ++k)
      scene
          .addGeometry(group, k % 2 ? sph : tor, {},
                       Transform::fromTranslation({u(rng) * 0.4f, u(rng) * 0.4f, u(rng) * 0.4f}))
          .value();
  }
  const NodeId sw = scene.addSwitch(scene.root()).value();
  scene.addGeometry(sw, sph, {}, Transform::fromTranslation({0, 0, 0})).value();
  inactive = scene.addGeometry(sw, tor, {}, Transform::fromTranslation({0, 0, 0.5f})).value();
  scene.update();
  ScenePicker picker;
  int hits = 0, checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const Ray ray{{u(rng) * 2, u(rng) * 2, u(rng) * 2}, {u(rng), u(rng), u(rng)}};
    const std::vector<BruteHit> ref = bruteForce(scene, ray, true, inactive);
    PickOptions all;
    all.all = true;
    const std::vector<PickHit> got_all = picker.pick(scene, ray, all).value();
    const std::vector<PickHit> got = picker.pick(scene, ray).value();
    // The world-space and model-space computations round differently: compare where the
    // nearest hit is separated from the next by more than the rounding.
    if (ref.size() >= 2 && ref[1].t - ref[0].t < 1e-3f) continue;
    ++checked;
    ASSERT_EQ(got.size(), ref.empty() ? 0u : 1u) << i;
    ASSERT_EQ(got_all.size(), ref.size()) << i;
    if (ref.empty()) continue;
    ++hits;
    EXPECT_EQ(got[0].node, ref[0].node);
    EXPECT_EQ(got[0].triangle, ref[0].triangle);
    EXPECT_NEAR(got[0].distance, ref[0].t, 1e-4f * std::max(1.0f, ref[0].t));
    for (size_t k = 1; k < got_all.size(); ++k)
      EXPECT_LE(got_all[k - 1].distance, got_all[k].distance);
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(checked, 2500);
}

TEST(Pick, HitAttributesOnAQuad) {
  Scene scene;
  TriangleMesh quad;
  quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  quad.indices = {0, 1, 2, 0, 2, 3};
  const MeshHandle h = scene.addMesh(quad);
  const NodeId leaf =
      scene.addGeometry(scene.root(), h, {}, Transform{Mat3f::identity(), 2, {0, 0, -5}}).value();
  scene.update();
  // World quad: [0, 2]² at z = −5; the ray hits (1.5, 0.5), i.e. model (0.75, 0.25), triangle 0.
  const auto hits = pick(scene, Ray{{1.5f, 0.5f, 0}, {0, 0, -3}}).value();
  ASSERT_EQ(hits.size(), 1u);
  const PickHit& p = hits[0];
  EXPECT_EQ(p.node, leaf);
  EXPECT_EQ(p.triangle, 0u);
  EXPECT_NEAR(p.distance, 5, 1e-5);
  EXPECT_NEAR(p.point.x, 1.5f, 1e-5);
  EXPECT_NEAR(p.uv.x, 0.75f, 1e-5);
  EXPECT_NEAR(p.uv.y, 0.25f, 1e-5);
  EXPECT_NEAR(p.barycentric.x, 0.25f, 1e-5);  // (0.75, 0.25) = 0.25·v0 + 0.5·v1 + 0.25·v2
  EXPECT_NEAR(p.barycentric.y, 0.5f, 1e-5);
  EXPECT_NEAR(p.normal.z, 1, 1e-6);  // facing the ray's origin
  EXPECT_TRUE(pick(scene, Ray{{3, 3, 0}, {0, 0, -1}}).value().empty());
  EXPECT_FALSE(pick(scene, Ray{{0, 0, 0}, {0, 0, 0}}).hasValue());
  Camera cam;
  cam.setImageSize(10, 10);
  EXPECT_FALSE(pick(scene, cam, 10, 0).hasValue());
}

}  // namespace
}  // namespace tessera

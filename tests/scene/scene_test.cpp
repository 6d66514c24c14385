// Tests of the scene hierarchy — seed 002 §2–4 "Scene graph management" (UpdateGS, UpdateRS,
// controllers) and seed 000 "Scene graphs". References are brute force: a pointer-style copy of
// the tree recomputed recursively from scratch, and root→node path walks.
#include "tessera/scene/scene.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "tessera/core/parallel.h"
#include "tessera/scene/bench_scene.h"

namespace tessera {
namespace {

// A 12-triangle box, min..max.
TriangleMesh boxMesh(Vec3f lo, Vec3f hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  const uint32_t f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    m.addTriangle(q[0], q[1], q[2]);
    m.addTriangle(q[0], q[2], q[3]);
  }
  return m;
}

TriangleMesh tetraMesh() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0.3f, 0.2f, 3}};
  m.addTriangle(0, 2, 1);
  m.addTriangle(0, 1, 3);
  m.addTriangle(1, 2, 3);
  m.addTriangle(2, 0, 3);
  return m;
}

Material colored(Vec4f c) {
  Material m;
  m.base_color = c;
  return m;
}

Transform randomTransform(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1), s(0.5f, 2), t(-10, 10), a(0, 6.28f);
  Vec3f axis{u(rng), u(rng), u(rng)};
  if (lengthSquared(axis) < 1e-3f) axis = {0, 0, 1};
  return Transform::fromParts(Quat<float>::fromAxisAngle(axis, a(rng)), s(rng),
                              {t(rng), t(rng), t(rng)});
}

bool near(const Vec3f& a, const Vec3f& b, float eps) {
  return std::abs(a.x - b.x) <= eps && std::abs(a.y - b.y) <= eps && std::abs(a.z - b.z) <= eps;
}
float scaleOf(const Vec3f& v) {
  return 1 + maxComponent(Vec3f{std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

// ---- Brute force: a pointer-style copy of the tree, recomputed recursively. ----
struct BruteNode {
  NodeId id;
  NodeKind kind = NodeKind::kGroup;
  Transform local, world;
  MeshHandle mesh;
  std::vector<std::unique_ptr<BruteNode>> children;
  std::vector<Vec3f> points;  // world positions of all descendant geometry
  Aabb box;                   // AABB of the transformed model boxes of descendant geometry
};

std::unique_ptr<BruteNode> copyTree(const Scene& scene, NodeId id) {
  auto n = std::make_unique<BruteNode>();
  n->id = id;
  n->kind = scene.kind(id);
  n->local = scene.local(id);
  if (n->kind == NodeKind::kGeometry) n->mesh = scene.meshOf(id);
  for (NodeId c : scene.children(id)) n->children.push_back(copyTree(scene, c));
  return n;
}

void bruteUpdate(const Scene& scene, BruteNode& n, const Transform* parent) {
  n.world = parent ? *parent * n.local : n.local;
  n.points.clear();
  n.box = Aabb{};
  if (n.kind == NodeKind::kGeometry) {
    const MeshResource& m = scene.mesh(n.mesh);
    for (const Vec3f& p : m.mesh.positions) n.points.push_back(n.world.applyPoint(p));
    for (int i = 0; i < 8; ++i) {
      const Aabb& b = m.model_box;
      n.box.extend(n.world.applyPoint(
          {i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z}));
    }
  }
  for (auto& c : n.children) {
    bruteUpdate(scene, *c, &n.world);
    n.points.insert(n.points.end(), c->points.begin(), c->points.end());
    n.box.extend(c->box);
  }
}

size_t countNodes(const BruteNode& n) {
  size_t k = 1;
  for (const auto& c : n.children) k += countNodes(*c);
  return k;
}

// Checks the scene against the brute force: pre-order layout, world transforms, bounds equal to
// the recomputation and containing all descendant geometry.
void expectMatchesBruteForce(const Scene& scene) {
  auto tree = copyTree(scene, scene.root());
  bruteUpdate(scene, *tree, nullptr);
  SceneArrays a = scene.arrays();
  ASSERT_EQ(a.size(), scene.nodeCount());
  ASSERT_EQ(a.size(), countNodes(*tree));
  uint32_t slot = 0;
  std::function<void(const BruteNode&, uint32_t)> visit = [&](const BruteNode& n, uint32_t par) {
    const uint32_t s = slot++;
    ASSERT_EQ(a.id[s], n.id);
    ASSERT_EQ(scene.slotOf(n.id), s);
    ASSERT_EQ(a.parent[s], par);
    ASSERT_EQ(a.subtree_size[s], countNodes(n));
    ASSERT_EQ(a.kind[s], n.kind);
    const Transform& w = a.world[s];
    float e = 1e-4f * scaleOf(n.world.translation) * std::max(1.f, n.world.scale);
    ASSERT_NEAR(w.scale, n.world.scale, 1e-5f * n.world.scale);
    ASSERT_TRUE(near(w.translation, n.world.translation, e)) << "slot " << s;
    for (int r = 0; r < 3; ++r) ASSERT_TRUE(near(w.rotation[r], n.world.rotation[r], 1e-4f));
    // Bounds: the box equals the brute-force union; both volumes hold every descendant vertex.
    const Aabb& box = a.world_box[s];
    const Sphere& sph = a.world_sphere[s];
    ASSERT_EQ(box.isEmpty(), n.box.isEmpty());
    ASSERT_EQ(sph.isEmpty(), n.points.empty());
    if (!n.box.isEmpty()) {
      float be = 1e-4f * (scaleOf(n.box.min) + scaleOf(n.box.max));
      ASSERT_TRUE(near(box.min, n.box.min, be)) << "slot " << s;
      ASSERT_TRUE(near(box.max, n.box.max, be)) << "slot " << s;
    }
    for (const Vec3f& p : n.points) {
      float pe = 1e-4f * scaleOf(p) * std::max(1.f, sph.radius);
      ASSERT_LE(length(p - sph.center), sph.radius + pe) << "slot " << s;
      ASSERT_TRUE(p.x >= box.min.x - pe && p.x <= box.max.x + pe && p.y >= box.min.y - pe &&
                  p.y <= box.max.y + pe && p.z >= box.min.z - pe && p.z <= box.max.z + pe);
    }
    for (const auto& c : n.children) visit(*c, s);
  };
  visit(*tree, kNoSlot);
}

// A random scene builder/editor over a fixed seed.
struct RandomScene {
  Scene scene;
  std::vector<MeshHandle> meshes;
  std::vector<NodeId> nodes;  // live nodes, root first
  std::mt19937 rng;

  explicit RandomScene(uint32_t seed) : rng(seed) {
    meshes.push_back(scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1})));
    meshes.push_back(scene.addMesh(tetraMesh()));
    meshes.push_back(scene.addMesh(boxMesh({2, 0, 0}, {3, 5, 1})));
    nodes.push_back(scene.root());
  }
  NodeId pick() { return nodes[std::uniform_int_distribution<size_t>(0, nodes.size() - 1)(rng)]; }
  NodeId pickInterior() {
    for (;;) {
      NodeId n = pick();
      NodeKind k = scene.kind(n);
      if (k == NodeKind::kGroup || k == NodeKind::kSwitch || k == NodeKind::kLod) return n;
    }
  }
  void add() {
    NodeId parent = pickInterior();
    Transform t = randomTransform(rng);
    int what = std::uniform_int_distribution<int>(0, 9)(rng);
    Expected<NodeId> n =
        what < 5   ? scene.addGeometry(parent, meshes[what % 3], {}, t)
        : what < 8 ? scene.addGroup(parent, t)
        : what < 9 ? scene.addSwitch(parent, t)
                   : scene.addLod(parent, LodParams{{0, 0, 0}, {{0, 10}, {10, 1e9f}}, 1}, t);
    ASSERT_TRUE(n.hasValue()) << n.status().message();
    nodes.push_back(*n);
  }
  void refreshNodes() {
    std::erase_if(nodes, [&](NodeId n) { return !scene.contains(n); });
  }
  void edit() {
    int what = std::uniform_int_distribution<int>(0, 9)(rng);
    if (what < 4) {
      add();
    } else if (what < 7) {
      ASSERT_TRUE(scene.setLocal(pick(), randomTransform(rng)).isOk());
    } else if (what < 8) {
      NodeId n = pick();
      if (n == scene.root()) return;
      ASSERT_TRUE(scene.remove(n).isOk());
      refreshNodes();
    } else {
      NodeId n = pick(), p = pickInterior();
      Status st = scene.reparent(n, p);
      // Valid unless the root is moved or p is inside n's subtree.
      bool inside = false;
      for (NodeId a = p; a.valid(); a = scene.parent(a)) inside |= a == n;
      ASSERT_EQ(st.isOk(), !inside && n != scene.root()) << st.message();
    }
  }
};

TEST(SceneUpdate, WorldTransformsAndBoundsEqualBruteForceOnRandomTrees) {
  for (uint32_t seed : {12111u, 7u, 99u}) {
    RandomScene rs(seed);
    for (int i = 0; i < 60; ++i) rs.add();
    rs.scene.update();
    expectMatchesBruteForce(rs.scene);
    for (int round = 0; round < 25; ++round) {
      for (int i = 0; i < 6; ++i) rs.edit();
      rs.scene.update();
      expectMatchesBruteForce(rs.scene);
      if (HasFatalFailure()) return;
    }
  }
}

TEST(SceneUpdate, BatchedEditsGiveTheSameSceneAsSingleEdits) {
  RandomScene rs(4242);
  {
    Scene::Batch batch(rs.scene);
    for (int i = 0; i < 200; ++i) rs.add();
    for (int i = 0; i < 100; ++i) rs.edit();
  }
  rs.scene.update();
  expectMatchesBruteForce(rs.scene);
}

TEST(SceneUpdate, DirtyUpdateRecomputesOnlyDirtyPathsAndSubtrees) {
  // root → g0, g1; each g → 3 geometry leaves.
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  NodeId g[2], leaf[2][3];
  for (int i = 0; i < 2; ++i) {
    g[i] = *scene.addGroup(scene.root(), Transform::fromTranslation({float(10 * i), 0, 0}));
    for (int j = 0; j < 3; ++j)
      leaf[i][j] =
          *scene.addGeometry(g[i], box, {}, Transform::fromTranslation({0, float(3 * j), 0}));
  }
  UpdateStats s = scene.update();
  EXPECT_EQ(s.update_roots, 1u);
  EXPECT_EQ(s.transforms_recomputed, 9u);
  EXPECT_EQ(s.bounds_recomputed, 9u);

  s = scene.update();  // clean: nothing
  EXPECT_EQ(s.update_roots, 0u);
  EXPECT_EQ(s.transforms_recomputed, 0u);
  EXPECT_EQ(s.bounds_recomputed, 0u);

  // One leaf: the leaf, then its group and the root (the path to the root), nothing else.
  ASSERT_TRUE(scene.setLocal(leaf[1][2], Transform::fromTranslation({0, 0, 5})).isOk());
  s = scene.update();
  EXPECT_EQ(s.update_roots, 1u);
  EXPECT_EQ(s.transforms_recomputed, 1u);
  EXPECT_EQ(s.bounds_recomputed, 3u);
  EXPECT_EQ(scene.worldSphere(leaf[1][2]).center, (Vec3f{10, 0, 5}));

  // A group and one of its own leaves: the leaf is inside the group's range (one update root).
  ASSERT_TRUE(scene.setLocal(g[0], Transform::fromTranslation({0, 1, 0})).isOk());
  ASSERT_TRUE(scene.setLocal(leaf[0][1], Transform::fromTranslation({0, 0, 0})).isOk());
  s = scene.update();
  EXPECT_EQ(s.update_roots, 1u);
  EXPECT_EQ(s.transforms_recomputed, 4u);
  EXPECT_EQ(s.bounds_recomputed, 5u);

  // Two leaves in different groups: two roots, shared ancestor (root) merged once.
  ASSERT_TRUE(scene.setLocal(leaf[0][0], Transform::fromTranslation({1, 0, 0})).isOk());
  ASSERT_TRUE(scene.setLocal(leaf[1][0], Transform::fromTranslation({1, 0, 0})).isOk());
  s = scene.update();
  EXPECT_EQ(s.update_roots, 2u);
  EXPECT_EQ(s.transforms_recomputed, 2u);
  EXPECT_EQ(s.bounds_recomputed, 5u);
  expectMatchesBruteForce(scene);
}

// setLocals = setLocal in a loop (repeated ids: the last wins); a bad entry changes nothing.
TEST(SceneEdits, SetLocalsEqualsSetLocalInALoopAndIsAllOrNothing) {
  RandomScene a(515), b(515);
  for (int i = 0; i < 300; ++i) {
    a.add();
    b.add();
  }
  a.scene.update();
  b.scene.update();
  std::mt19937 rng(3);
  std::vector<NodeId> ids;
  std::vector<Transform> ts;
  for (int i = 0; i < 200; ++i) {
    ids.push_back(a.pick());
    ts.push_back(randomTransform(rng));
  }
  for (size_t i = 0; i < ids.size(); ++i) ASSERT_TRUE(a.scene.setLocal(ids[i], ts[i]).isOk());
  ASSERT_TRUE(b.scene.setLocals(ids, ts).isOk());
  a.scene.update();
  b.scene.update();
  SceneArrays sa = a.scene.arrays(), sb = b.scene.arrays();
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t s = 0; s < sa.size(); ++s) {
    ASSERT_EQ(std::memcmp(&sa.world[s], &sb.world[s], sizeof(Transform)), 0) << s;
    ASSERT_EQ(std::memcmp(&sa.world_box[s], &sb.world_box[s], sizeof(Aabb)), 0) << s;
  }
  expectMatchesBruteForce(b.scene);

  // Entry 1 is a shear: an error naming the entry, and entry 0 was not applied either.
  const Transform before = b.scene.local(ids[0]);
  Transform shear = randomTransform(rng);
  shear.rotation[0][1] += 0.5f;
  std::vector<NodeId> two{ids[0], ids[1]};
  std::vector<Transform> bad{randomTransform(rng), shear};
  Status st = b.scene.setLocals(two, bad);
  ASSERT_FALSE(st.isOk());
  EXPECT_NE(st.message().find("entry 1"), std::string::npos) << st.message();
  EXPECT_EQ(std::memcmp(&b.scene.local(ids[0]), &before, sizeof(Transform)), 0);
  EXPECT_FALSE(b.scene.setLocals(two, std::span<const Transform>(bad).first(1)).isOk());
  EXPECT_FALSE(b.scene.setLocals(std::vector<NodeId>{NodeId{999999}}, bad).isOk());
  // Huge but finite translations are fine (the finiteness shortcut must not reject them).
  Transform far = randomTransform(rng);
  far.translation = {3e38f, 3e38f, -3e38f};
  EXPECT_TRUE(b.scene.setLocal(ids[0], far).isOk());
}

// Big enough for the parallel paths of update() (thousands of dirty leaves, more pending
// interior nodes than one chunk): equal to brute force, and bit-identical on 1 thread and on
// all of them.
TEST(SceneUpdate, ParallelUpdateIsBitIdenticalToOneThreadAndEqualsBruteForce) {
  const BenchmarkSceneData data = makeBenchmarkSceneData(benchmarkShape(20000), 77);
  const std::vector<LeafEdit> edits = makeLeafEdits(data, 0.3, 78);
  auto run = [&](int threads) {
    ThreadLimit limit(threads);
    auto bench = std::make_unique<BenchmarkScene>(makeBenchmarkScene(data));
    bench->scene.update();
    applyLeafEdits(*bench, makeLeafEditBatch(*bench, data, edits), /*restore=*/false);
    const UpdateStats& st = bench->scene.update();
    EXPECT_EQ(st.transforms_recomputed, edits.size());
    return bench;
  };
  auto one = run(1);
  auto all = run(0);
  expectMatchesBruteForce(all->scene);
  SceneArrays a = one->scene.arrays(), b = all->scene.arrays();
  ASSERT_EQ(a.size(), b.size());
  for (size_t s = 0; s < a.size(); ++s) {
    ASSERT_EQ(std::memcmp(&a.world[s], &b.world[s], sizeof(Transform)), 0) << s;
    ASSERT_EQ(std::memcmp(&a.world_box[s], &b.world_box[s], sizeof(Aabb)), 0) << s;
    ASSERT_EQ(std::memcmp(&a.world_sphere[s], &b.world_sphere[s], sizeof(Sphere)), 0) << s;
  }
}

TEST(SceneUpdate, RemovingAChildShrinksTheParentBound) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  NodeId g = *scene.addGroup(scene.root());
  NodeId a = *scene.addGeometry(g, box, {});
  NodeId b = *scene.addGeometry(g, box, {}, Transform::fromTranslation({10, 0, 0}));
  scene.update();
  EXPECT_EQ(scene.worldBox(g).max.x, 11);
  ASSERT_TRUE(scene.remove(b).isOk());
  scene.update();
  EXPECT_EQ(scene.worldBox(g).max.x, 1);
  EXPECT_EQ(scene.worldBox(scene.root()), scene.worldBox(a));
  ASSERT_TRUE(scene.remove(a).isOk());
  scene.update();
  EXPECT_TRUE(scene.worldBox(scene.root()).isEmpty());
  EXPECT_TRUE(scene.worldSphere(scene.root()).isEmpty());
}

TEST(SceneUpdate, InstancingSharesOneMesh) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  for (int i = 0; i < 5; ++i)
    ASSERT_TRUE(
        scene.addGeometry(scene.root(), box, {}, Transform::fromTranslation({3.f * i, 0, 0})));
  scene.update();
  EXPECT_EQ(scene.meshCount(), 1u);
  EXPECT_EQ(scene.worldBox(scene.root()).min.x, -1);
  EXPECT_EQ(scene.worldBox(scene.root()).max.x, 13);
}

// ---- Bad edits ----

TEST(SceneEdits, BadEditsGiveErrorsNotCrashes) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  NodeId g = *scene.addGroup(scene.root());
  NodeId h = *scene.addGroup(g);
  NodeId leaf = *scene.addGeometry(h, box, {});

  Status st = scene.reparent(g, h);
  EXPECT_FALSE(st.isOk());
  EXPECT_NE(st.message().find("cycle"), std::string::npos) << st.message();
  EXPECT_FALSE(scene.reparent(g, g).isOk());
  EXPECT_NE(scene.remove(scene.root()).message().find("root"), std::string::npos);
  EXPECT_FALSE(scene.reparent(scene.root(), g).isOk());
  EXPECT_FALSE(scene.setLocal(NodeId{}, Transform{}).isOk());
  EXPECT_FALSE(scene.setLocal(NodeId{12345}, Transform{}).isOk());
  EXPECT_FALSE(scene.addGroup(NodeId{999}).hasValue());
  Expected<NodeId> under_leaf = scene.addGroup(leaf);
  ASSERT_FALSE(under_leaf.hasValue());
  EXPECT_NE(under_leaf.status().message().find("cannot have children"), std::string::npos);
  EXPECT_FALSE(scene.addGeometry(g, MeshHandle{7}, {}).hasValue());
  EXPECT_FALSE(scene.addGeometry(g, box, MaterialHandle{3}).hasValue());

  // Removed ids stay invalid (ids are never reused).
  ASSERT_TRUE(scene.remove(h).isOk());
  EXPECT_FALSE(scene.contains(leaf));
  EXPECT_FALSE(scene.setLocal(leaf, Transform{}).isOk());
  EXPECT_FALSE(scene.remove(leaf).isOk());
  NodeId fresh = *scene.addGroup(g);
  EXPECT_NE(fresh, leaf);
  EXPECT_FALSE(scene.contains(leaf));
  EXPECT_EQ(scene.slotOf(leaf), kNoSlot);
  EXPECT_EQ(scene.nodeCount(), 3u);
}

TEST(SceneEdits, NonUniformScaleAndShearAreRejected) {
  Scene scene;
  NodeId g = *scene.addGroup(scene.root());
  Transform t;
  t.rotation = Mat3f::diagonal({1, 2, 1});  // non-uniform scale hidden in the matrix
  Status st = scene.setLocal(g, t);
  EXPECT_FALSE(st.isOk());
  EXPECT_NE(st.message().find("non-uniform"), std::string::npos) << st.message();
  t.rotation = Mat3f::diagonal({1, 1, -1});  // reflection
  EXPECT_FALSE(scene.setLocal(g, t).isOk());
  t = Transform{};
  t.scale = 0;
  EXPECT_FALSE(scene.setLocal(g, t).isOk());
  t.scale = std::nanf("");
  EXPECT_FALSE(scene.addGroup(g, t).hasValue());
  EXPECT_TRUE(
      scene
          .setLocal(g, Transform::fromParts(Quat<float>::fromAxisAngle({1, 2, 3}, 1), 3, {1, 2, 3}))
          .isOk());
}

// ---- Render state (UpdateRS) ----

TEST(SceneRenderState, PushPopEqualsBruteForcePathWalk) {
  RandomScene rs(555);
  Scene& scene = rs.scene;
  MaterialHandle mats[3] = {*scene.addMaterial({}), *scene.addMaterial(colored({1, 0, 0, 1})),
                            *scene.addMaterial(colored({0, 1, 0, 1}))};
  TextureHandle tex = scene.addTexture(Image(2, 2));
  MaterialHandle textured = *scene.addMaterial(Material{.texture = tex});
  for (int i = 0; i < 80; ++i) rs.add();
  std::vector<NodeId> lights;
  for (int i = 0; i < 4; ++i) lights.push_back(*scene.addLight(rs.pickInterior(), Light{}));
  std::uniform_int_distribution<int> u(0, 7);
  for (int i = 0; i < 60; ++i) {
    NodeId n = rs.pick();
    switch (u(rs.rng)) {
      case 0:
        ASSERT_TRUE(scene.attachMaterial(n, mats[u(rs.rng) % 3]).isOk());
        break;
      case 1:
        ASSERT_TRUE(scene.attachTexture(n, tex).isOk());
        break;
      case 2:
        ASSERT_TRUE(scene.attachLight(n, lights[u(rs.rng) % 4]).isOk());
        break;
      case 3:
        ASSERT_TRUE(scene.attachCullMode(n, CullMode(u(rs.rng) % 3)).isOk());
        break;
      case 4:
        ASSERT_TRUE(scene.attachDepthTest(n, u(rs.rng) & 1).isOk());
        break;
      case 5:
        ASSERT_TRUE(scene.attachWireframe(n, u(rs.rng) & 1).isOk());
        break;
      case 6:
        ASSERT_TRUE(scene.attachShading(n, Shading(u(rs.rng) % 3)).isOk());
        break;
      default:
        ASSERT_TRUE(scene.detach(n, StateType(u(rs.rng) % kStateTypeCount)).isOk());
    }
  }
  for (NodeId n : rs.nodes) {
    if (scene.kind(n) == NodeKind::kGeometry && (n.value & 1)) {
      ASSERT_TRUE(scene.setMaterial(n, textured).isOk());
    }
  }

  auto bruteState = [&](NodeId n) {
    std::vector<NodeId> path;
    for (NodeId a = n; a.valid(); a = scene.parent(a)) path.insert(path.begin(), a);
    RenderState r;
    for (NodeId a : path) {
      const StateAttachments* at = scene.attachments(a);
      if (!at) continue;
      if (at->has(StateType::kMaterial)) r.material = at->material;
      if (at->has(StateType::kTexture)) r.texture = at->texture;
      if (at->has(StateType::kCullMode)) r.cull_mode = at->cull_mode;
      if (at->has(StateType::kDepthTest)) r.depth_test = at->depth_test;
      if (at->has(StateType::kWireframe)) r.wireframe = at->wireframe;
      if (at->has(StateType::kShading)) r.shading = at->shading;
      if (at->has(StateType::kLights))
        for (NodeId l : at->lights)
          if (std::find(r.lights.begin(), r.lights.end(), l) == r.lights.end())
            r.lights.push_back(l);
    }
    if (scene.kind(n) == NodeKind::kGeometry) {
      if (!r.material.valid()) r.material = scene.materialOf(n);
      if (!r.texture.valid() && r.material.valid()) r.texture = scene.material(r.material).texture;
    }
    return r;
  };
  for (int round = 0; round < 3; ++round) {
    UpdateStats s = scene.update();
    EXPECT_TRUE(s.render_state_recomputed);
    EXPECT_FALSE(scene.update().render_state_recomputed);  // nothing changed: not recomputed
    for (NodeId n : rs.nodes) {
      Expected<RenderState> e = scene.effectiveState(n);
      ASSERT_TRUE(e.hasValue()) << e.status().message();
      ASSERT_EQ(*e, bruteState(n)) << "node " << n.value;
    }
    for (int i = 0; i < 10; ++i) rs.edit();
    rs.add();  // a topology change invalidates the states
    ASSERT_FALSE(scene.effectiveState(scene.root()).hasValue());
  }
}

TEST(SceneRenderState, DeeperStateOverridesAndLightsAccumulate) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  MaterialHandle own = *scene.addMaterial({}), red = *scene.addMaterial(colored({1, 0, 0, 1}));
  NodeId sun = *scene.addLight(scene.root(), Light{});
  NodeId lamp = *scene.addLight(scene.root(), Light{LightType::kPoint});
  NodeId g = *scene.addGroup(scene.root());
  NodeId leaf = *scene.addGeometry(g, box, own);
  ASSERT_TRUE(scene.attachLight(scene.root(), sun).isOk());
  ASSERT_TRUE(scene.attachLight(g, lamp).isOk());
  ASSERT_TRUE(scene.attachWireframe(scene.root(), true).isOk());
  ASSERT_TRUE(scene.attachWireframe(g, false).isOk());
  scene.update();
  RenderState r = *scene.effectiveState(leaf);
  EXPECT_EQ(r.lights, (std::vector<NodeId>{sun, lamp}));
  EXPECT_FALSE(r.wireframe);
  EXPECT_EQ(r.material, own);
  ASSERT_TRUE(scene.attachMaterial(g, red).isOk());
  scene.update();
  EXPECT_EQ(scene.effectiveState(leaf)->material, red);
  ASSERT_TRUE(scene.detach(g, StateType::kWireframe).isOk());
  ASSERT_TRUE(scene.remove(lamp).isOk());  // references to a removed light are dropped
  scene.update();
  r = *scene.effectiveState(leaf);
  EXPECT_TRUE(r.wireframe);
  EXPECT_EQ(r.lights, (std::vector<NodeId>{sun}));
  EXPECT_FALSE(scene.attachLight(g, leaf).isOk());  // not a light
  EXPECT_FALSE(scene.attachMaterial(g, MaterialHandle{}).isOk());
}

// ---- Switch, LOD, billboard, camera ----

TEST(SceneSwitch, ActiveChildIsValidatedAndNeedsNoBoundUpdate) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  NodeId sw = *scene.addSwitch(scene.root());
  ASSERT_TRUE(scene.addGeometry(sw, box, {}));
  ASSERT_TRUE(scene.addGeometry(sw, box, {}, Transform::fromTranslation({5, 0, 0})));
  scene.update();
  EXPECT_EQ(scene.activeChild(sw), 0u);
  EXPECT_EQ(scene.worldBox(sw).max.x, 6);  // bounds all children
  ASSERT_TRUE(scene.setActiveChild(sw, 1).isOk());
  EXPECT_EQ(scene.arrays().active_child[scene.slotOf(sw)], 1u);
  EXPECT_EQ(scene.update().bounds_recomputed, 0u);
  EXPECT_FALSE(scene.setActiveChild(sw, 2).isOk());
  EXPECT_TRUE(scene.setActiveChild(sw, kNoSlot).isOk());
  EXPECT_FALSE(scene.setActiveChild(scene.root(), 0).isOk());
}

TEST(SceneLod, SelectionByDistanceWithHysteresis) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  // Centre at world (100, 0, 0): the node is translated by 90, centre 10 in model space.
  LodParams p{{10, 0, 0}, {{0, 10}, {10, 50}, {50, 200}}, 2};
  NodeId lod = *scene.addLod(scene.root(), p, Transform::fromTranslation({90, 0, 0}));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(scene.addGeometry(lod, box, {}));
  scene.update();
  EXPECT_EQ(scene.activeChild(lod), kNoSlot);  // until the first selection
  auto at = [&](float d) {
    scene.selectLod({100 + d, 0, 0});
    return scene.activeChild(lod);
  };
  EXPECT_EQ(at(5), 0u);
  EXPECT_EQ(at(11), 0u);     // inside the band above 10: kept
  EXPECT_EQ(at(12.5f), 1u);  // beyond it: next level
  EXPECT_EQ(at(9), 1u);      // back within the band below 10: kept
  EXPECT_EQ(at(7.5f), 0u);
  EXPECT_EQ(at(51), 2u);  // far jump: the range holding it
  EXPECT_EQ(at(49), 2u);  // band: kept
  EXPECT_EQ(at(47), 1u);
  EXPECT_EQ(at(500), kNoSlot);  // no range holds it
  EXPECT_EQ(at(30), 1u);
  EXPECT_FALSE(scene.addLod(scene.root(), LodParams{{}, {{5, 1}}, 0}).hasValue());
  EXPECT_FALSE(scene.addLod(scene.root(), LodParams{{}, {}, -1}).hasValue());
}

TEST(SceneBillboard, ScreenAlignedFacesTheViewerWhateverTheParent) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, 0}, {1, 1, 0.01f}));
  std::mt19937 rng(31);
  NodeId g = *scene.addGroup(scene.root(), randomTransform(rng));
  NodeId bb = *scene.addBillboard(g, BillboardParams{}, randomTransform(rng));
  NodeId leaf = *scene.addGeometry(bb, box, {});
  scene.update();
  Vec3f view = normalize(Vec3f{1, -2, -3}),
        up = normalize(cross(cross(view, Vec3f{0, 1, 0}), view));
  scene.updateBillboards({0, 0, 0}, up, view);
  const Mat3f& r = scene.world(bb).rotation;
  EXPECT_TRUE(near(r.column(2), -view, 1e-4f));
  EXPECT_TRUE(near(r.column(1), up, 1e-4f));
  // Bounds follow the turned subtree.
  Aabb leaf_box = scene.worldBox(leaf);
  EXPECT_TRUE(scene.worldBox(scene.root()).contains(leaf_box.min));
  EXPECT_TRUE(scene.worldBox(scene.root()).contains(leaf_box.max));
}

TEST(SceneBillboard, AxisAlignedTurnsOnlyAboutItsAxisTowardsTheEye) {
  Scene scene;
  NodeId g = *scene.addGroup(scene.root(), Transform::fromTranslation({5, 0, 5}));
  NodeId bb = *scene.addBillboard(g, BillboardParams{BillboardMode::kAxisAligned, {0, 1, 0}});
  scene.update();
  Vec3f eye{12, 3, -2};
  scene.updateBillboards(eye, {0, 1, 0}, {0, 0, 1});
  const Transform& w = scene.world(bb);
  EXPECT_TRUE(near(w.rotation.column(1), Vec3f{0, 1, 0}, 1e-5f));  // axis unchanged
  Vec3f to_eye = eye - w.translation;
  to_eye.y = 0;
  EXPECT_TRUE(near(w.rotation.column(2), normalize(to_eye), 1e-5f));
}

TEST(SceneCamera, FrameComesFromTheWorldTransform) {
  Scene scene;
  NodeId g = *scene.addGroup(scene.root(), Transform::fromTranslation({1, 2, 3}));
  NodeId cam =
      *scene.addCamera(g, CameraNodeParams{},
                       Transform::fromRotation(Quat<float>::fromAxisAngle({0, 1, 0}, 1.5707963f)));
  scene.update();
  CameraNodeFrame f = *scene.cameraFrame(cam);
  EXPECT_TRUE(near(f.eye, {1, 2, 3}, 1e-6f));
  EXPECT_TRUE(near(f.direction, {-1, 0, 0}, 1e-6f));
  EXPECT_TRUE(near(f.up, {0, 1, 0}, 1e-6f));
  EXPECT_FALSE(scene.cameraFrame(g).hasValue());
  EXPECT_FALSE(scene.addCamera(g, CameraNodeParams{1, 1, 0, 1}).hasValue());
}

// ---- Controllers ----

TEST(SceneController, RotationControllerSpinsTheNodeOverTime) {
  Scene scene;
  MeshHandle box = scene.addMesh(boxMesh({-1, -1, -1}, {1, 1, 1}));
  NodeId spin = *scene.addGroup(scene.root());
  NodeId leaf = *scene.addGeometry(spin, box, {}, Transform::fromTranslation({2, 0, 0}));
  Transform base = Transform::fromTranslation({0, 0, 1});
  ControllerId c =
      *scene.addController(spin, std::make_unique<RotationController>(Vec3f{0, 0, 1}, 1.f, base));
  const float kPi = 3.14159265f;
  UpdateStats s = scene.update(kPi / 2);
  EXPECT_EQ(s.controllers_run, 1u);
  EXPECT_TRUE(near(scene.world(leaf).translation, {0, 2, 1}, 1e-5f));
  scene.update(kPi);
  EXPECT_TRUE(near(scene.world(leaf).translation, {-2, 0, 1}, 1e-5f));
  EXPECT_TRUE(near(scene.worldSphere(leaf).center, {-2, 0, 1}, 1e-5f));
  EXPECT_EQ(scene.controllersOf(spin).size(), 1u);
  ASSERT_TRUE(scene.removeController(c).isOk());
  EXPECT_FALSE(scene.removeController(c).isOk());
  EXPECT_EQ(scene.update(0).controllers_run, 0u);
  EXPECT_FALSE(scene
                   .addController(NodeId{77}, std::make_unique<RotationController>(
                                                  Vec3f{0, 0, 1}, 1.f, Transform{}))
                   .hasValue());
  // A controller on a removed node goes with it.
  ASSERT_TRUE(scene.addController(
      leaf, std::make_unique<RotationController>(Vec3f{1, 0, 0}, 1.f, Transform{})));
  ASSERT_TRUE(scene.remove(spin).isOk());
  EXPECT_EQ(scene.controllerCount(), 0u);
  EXPECT_EQ(scene.update(1).controllers_run, 0u);
}

}  // namespace
}  // namespace tessera

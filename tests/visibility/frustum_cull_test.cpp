// Hierarchical frustum culling against a brute-force per-leaf test — seed 002 §2/§4, seed 000
// "Hierarchical View Frustum Culling". Trees are built by hand into SceneArrays (no Scene).
#include "tessera/visibility/frustum_cull.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "tessera/scene/camera.h"

namespace tessera {
namespace {

// Pre-order arrays built by hand, plus what the brute force needs (index among siblings).
struct HandTree {
  std::vector<NodeId> id;
  std::vector<uint32_t> parent, size, active, child_index;
  std::vector<NodeKind> kind;
  std::vector<Transform> world;
  std::vector<Sphere> sphere;
  std::vector<Aabb> box;

  uint32_t add(uint32_t parent_slot, NodeKind k, Sphere s, uint32_t index_among_siblings) {
    uint32_t slot = static_cast<uint32_t>(id.size());
    id.push_back({slot * 7 + 3});  // ids differ from slots
    parent.push_back(parent_slot);
    size.push_back(1);
    active.push_back(kNoSlot);
    child_index.push_back(index_among_siblings);
    kind.push_back(k);
    world.push_back(Transform::identity());
    sphere.push_back(s);
    box.push_back(boxOf(s));
    return slot;
  }
  static Aabb boxOf(const Sphere& s) {
    Aabb b;
    if (s.isEmpty()) return b;
    Vec3f r{s.radius, s.radius, s.radius};
    b.extend(s.center - r);
    b.extend(s.center + r);
    return b;
  }
  SceneArrays arrays() const { return {id, parent, size, kind, active, world, sphere, box}; }
};

// Random tree in pre-order: interior nodes are groups, switches or LODs with 0–5 children;
// leaves are geometry (mostly) or lights (empty bound). Interior bounds = merge of the
// children's, inflated a little so that float rounding never breaks containment.
uint32_t generate(HandTree& t, std::mt19937& rng, uint32_t parent, uint32_t index, int depth,
                  Vec3f centre, float spread) {
  std::uniform_real_distribution<float> u(-1, 1), u01(0, 1);
  bool leaf = depth >= 6 || (depth > 1 && u01(rng) < 0.35f);
  if (leaf) {
    bool light = u01(rng) < 0.08f;
    Sphere s{centre + Vec3f{u(rng), u(rng), u(rng)} * spread, 0.2f + spread * 0.3f * u01(rng)};
    return t.add(parent, light ? NodeKind::kLight : NodeKind::kGeometry, light ? Sphere{} : s,
                 index);
  }
  float pick = u01(rng);
  NodeKind k = pick < 0.8f ? NodeKind::kGroup : (pick < 0.9f ? NodeKind::kSwitch : NodeKind::kLod);
  uint32_t slot = t.add(parent, k, Sphere{}, index);
  int children = static_cast<int>(u01(rng) * 6);
  Sphere s;
  Aabb b;
  for (int c = 0; c < children; ++c) {
    uint32_t child = generate(t, rng, slot, static_cast<uint32_t>(c), depth + 1,
                              centre + Vec3f{u(rng), u(rng), u(rng)} * spread, spread * 0.5f);
    s = Sphere::merge(s, t.sphere[child]);
    b.extend(t.box[child]);
  }
  t.size[slot] = static_cast<uint32_t>(t.id.size()) - slot;
  if (!s.isEmpty()) s.radius = s.radius * 1.0001f + 1e-4f;
  if (!b.isEmpty()) {
    b.min = b.min - Vec3f{1e-3f, 1e-3f, 1e-3f};
    b.max = b.max + Vec3f{1e-3f, 1e-3f, 1e-3f};
  }
  t.sphere[slot] = s;
  t.box[slot] = b;
  if (k != NodeKind::kGroup) {
    // Active child in [0, children]; `children` (one past the last) or kNoSlot means none.
    uint32_t a = static_cast<uint32_t>(u01(rng) * static_cast<float>(children + 1));
    t.active[slot] = u01(rng) < 0.1f ? kNoSlot : a;
  }
  return slot;
}

// A root group with random subtrees added until the tree has at least `min_nodes` slots.
HandTree randomTree(uint32_t seed, size_t min_nodes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  HandTree t;
  t.add(kNoSlot, NodeKind::kGroup, Sphere{}, 0);
  Sphere s;
  for (uint32_t c = 0; t.id.size() < min_nodes; ++c) {
    float spread = t.id.size() > 1000 ? 80.0f : 40.0f;
    uint32_t child =
        generate(t, rng, 0, c, 1, Vec3f{u(rng), u(rng), u(rng)} * spread * 0.5f, spread);
    s = Sphere::merge(s, t.sphere[child]);
    t.box[0].extend(t.box[child]);
  }
  if (!s.isEmpty()) s.radius = s.radius * 1.0001f + 1e-4f;
  t.sphere[0] = s;
  t.size[0] = static_cast<uint32_t>(t.id.size());
  return t;
}

struct Expected {
  std::vector<uint32_t> slots;
  std::vector<uint8_t> masks;
};

// Per-leaf reference: a geometry leaf on an active path whose own bound is outside no plane;
// its mask is the set of planes it straddles.
template <typename Volume>
Expected bruteForce(const HandTree& t, const std::vector<Volume>& bound, const Frustum& fr) {
  Expected e;
  for (uint32_t s = 0; s < t.id.size(); ++s) {
    if (t.kind[s] != NodeKind::kGeometry) continue;
    bool reachable = true;
    for (uint32_t c = s, p = t.parent[s]; p != kNoSlot; c = p, p = t.parent[p]) {
      if ((t.kind[p] == NodeKind::kSwitch || t.kind[p] == NodeKind::kLod) &&
          t.child_index[c] != t.active[p])
        reachable = false;
    }
    if (!reachable) continue;
    if constexpr (std::is_same_v<Volume, Sphere>) {
      if (bound[s].isEmpty()) continue;
    } else {
      if (bound[s].isEmpty()) continue;
    }
    uint32_t straddled = 0;
    if (fr.classify(bound[s], fr.allPlanesMask(), &straddled) == PlaneSide::kOutside) continue;
    e.slots.push_back(s);
    e.masks.push_back(static_cast<uint8_t>(straddled));
  }
  return e;
}

Frustum randomFrustum(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1), fov(0.3f, 1.6f);
  Camera c = Camera::perspective(fov(rng), 1.0f + 0.5f * u(rng), 1.0f + u(rng) * 0.5f,
                                 40.0f + 60.0f * (u(rng) + 1));
  Vec3f eye = Vec3f{u(rng), u(rng), u(rng)} * 90.0f;
  Vec3f target = Vec3f{u(rng), u(rng), u(rng)} * 20.0f;
  c.lookAt(eye, target, {0, 1, 0});
  return c.frustum();
}

TEST(FrustumCull, HandExampleSkipsRejectedSubtreesAndSwitchesAndCountsExactly) {
  // slot: 0 root ─┬─ 1 A (x = 30, outside x ≤ 10) ── 2, 3
  //               ├─ 4 B (inside both) ─┬─ 5 leaf
  //               │                     └─ 6 switch (active 1) ── 7, 8*, 9
  //               └─ 10 leaf (straddles x ≤ 10)
  HandTree t;
  t.add(kNoSlot, NodeKind::kGroup, {{5, 0, 0}, 100}, 0);
  t.add(0, NodeKind::kGroup, {{30, 0, 0}, 2}, 0);
  t.add(1, NodeKind::kGeometry, {{30, 0, 0}, 1}, 0);
  t.add(1, NodeKind::kGeometry, {{31, 0, 0}, 1}, 1);
  t.add(0, NodeKind::kGroup, {{5, 0, 0}, 3}, 1);
  t.add(4, NodeKind::kGeometry, {{4, 0, 0}, 1}, 0);
  t.add(4, NodeKind::kSwitch, {{5, 0, 0}, 3}, 1);
  t.add(6, NodeKind::kGeometry, {{4, 0, 0}, 1}, 0);
  t.add(6, NodeKind::kGeometry, {{6, 0, 0}, 1}, 1);
  t.add(6, NodeKind::kGeometry, {{7, 0, 0}, 1}, 2);
  t.add(0, NodeKind::kGeometry, {{9.5f, 0, 0}, 1}, 2);
  t.size = {11, 3, 1, 1, 6, 1, 4, 1, 1, 1, 1};
  t.active[6] = 1;
  Frustum fr;
  fr.count = 2;
  fr.planes[0] = {{1, 0, 0}, 0};     // x ≥ 0
  fr.planes[1] = {{-1, 0, 0}, -10};  // x ≤ 10

  VisibleSet vs;
  CullCoherence coh;
  cullFrustum(t.arrays(), fr, vs, &coh);
  EXPECT_EQ(vs.slots, (std::vector<uint32_t>{5, 8, 10}));
  EXPECT_EQ(vs.ids, (std::vector<NodeId>{{38}, {59}, {73}}));
  EXPECT_EQ(vs.plane_masks, (std::vector<uint8_t>{0, 0, 0b10}));
  EXPECT_EQ(vs.stats.nodes_visited, 7u);  // 0, 1, 4, 5, 6, 8, 10
  EXPECT_EQ(vs.stats.planes_tested, 8u);  // root 2, A 2, B 2, leaf 10 2
  EXPECT_EQ(vs.stats.nodes_rejected, 1u);
  EXPECT_EQ(vs.stats.accepted_inside, 1u);
  EXPECT_EQ(vs.stats.leaves_visible, 3u);
  EXPECT_EQ(coh.lastRejectingPlane(1), 1u);
  // Next frame: A is tested against plane 1 first and rejected after one test.
  cullFrustum(t.arrays(), fr, vs, &coh);
  EXPECT_EQ(vs.stats.planes_tested, 7u);
  EXPECT_EQ(vs.slots, (std::vector<uint32_t>{5, 8, 10}));
  // Without masks B's leaves are tested too: 5, 6, 8 test both planes.
  CullOptions no_masks;
  no_masks.plane_masks = false;
  cullFrustum(t.arrays(), fr, vs, nullptr, no_masks);
  EXPECT_EQ(vs.stats.planes_tested, 14u);
  EXPECT_EQ(vs.plane_masks, (std::vector<uint8_t>{0b11, 0b11, 0b11}));
  EXPECT_EQ(vs.slots, (std::vector<uint32_t>{5, 8, 10}));
  // A switch with no active child shows nothing below it.
  t.active[6] = kNoSlot;
  cullFrustum(t.arrays(), fr, vs);
  EXPECT_EQ(vs.slots, (std::vector<uint32_t>{5, 10}));
}

TEST(FrustumCull, EqualsBruteForcePerLeafTestOnRandomTrees) {
  std::mt19937 rng(12111);
  size_t total_visible = 0, total_leaves = 0;
  for (uint32_t tree = 0; tree < 20; ++tree) {
    HandTree t = randomTree(1000 + tree, 300);
    for (int f = 0; f < 10; ++f) {
      Frustum fr = randomFrustum(rng);
      for (CullBound bound : {CullBound::kSphere, CullBound::kBox}) {
        for (bool masks : {true, false}) {
          CullOptions opt;
          opt.bound = bound;
          opt.plane_masks = masks;
          VisibleSet vs;
          CullCoherence coh;
          cullFrustum(t.arrays(), fr, vs, &coh, opt);
          Expected e =
              bound == CullBound::kSphere ? bruteForce(t, t.sphere, fr) : bruteForce(t, t.box, fr);
          ASSERT_EQ(vs.slots, e.slots) << "tree " << tree << " frustum " << f;
          if (masks) {
            ASSERT_EQ(vs.plane_masks, e.masks);
          } else {
            for (uint8_t m : vs.plane_masks) ASSERT_EQ(m, 0x3f);
          }
          for (size_t i = 0; i < vs.slots.size(); ++i) ASSERT_EQ(vs.ids[i], t.id[vs.slots[i]]);
          // A second frame with the coherence hints gives the same set.
          VisibleSet again;
          cullFrustum(t.arrays(), fr, again, &coh, opt);
          ASSERT_EQ(again.slots, e.slots);
          ASSERT_LE(again.stats.planes_tested, vs.stats.planes_tested);
          total_visible += e.slots.size();
        }
      }
      total_leaves += t.id.size();
    }
  }
  EXPECT_GT(total_visible, 0u);
}

TEST(FrustumCull, PlaneMasksAndCoherenceReducePlaneTests) {
  HandTree t = randomTree(77, 20000);
  std::mt19937 rng(5);
  uint64_t no_mask = 0, mask = 0, cold = 0, warm = 0;
  for (int f = 0; f < 20; ++f) {
    Camera cam = Camera::perspective(1.0f, 1.3f, 1.0f, 120.0f);
    std::uniform_real_distribution<float> u(-1, 1);
    Vec3f eye = Vec3f{u(rng), u(rng), u(rng)} * 60.0f;
    Vec3f target = Vec3f{u(rng), u(rng), u(rng)} * 10.0f;
    cam.lookAt(eye, target, {0, 1, 0});
    Frustum frame1 = cam.frustum();
    // The camera moves slowly: a small step along L and a small turn.
    cam.lookAt(eye + cam.left() * 0.3f, target + cam.up() * 0.2f, {0, 1, 0});
    Frustum frame2 = cam.frustum();

    CullOptions plain;
    plain.plane_masks = false;
    VisibleSet a, b, c, d;
    cullFrustum(t.arrays(), frame2, a, nullptr, plain);
    cullFrustum(t.arrays(), frame2, b, nullptr);  // masks, no coherence
    CullCoherence coh;
    cullFrustum(t.arrays(), frame1, c, &coh);  // frame 1 fills the hints
    cullFrustum(t.arrays(), frame2, d, &coh);  // frame 2 uses them
    ASSERT_EQ(a.slots, b.slots);
    ASSERT_EQ(b.slots, d.slots);
    no_mask += a.stats.planes_tested;
    mask += b.stats.planes_tested;
    cold += b.stats.planes_tested;
    warm += d.stats.planes_tested;
    EXPECT_LE(b.stats.planes_tested, a.stats.planes_tested);
    EXPECT_LE(d.stats.planes_tested, b.stats.planes_tested);
  }
  // Masks save the planes of subtrees inside; coherence saves the planes tested before the
  // rejecting one.
  EXPECT_LT(mask * 10, no_mask * 9) << mask << " vs " << no_mask;
  EXPECT_LT(warm * 20, cold * 19) << warm << " vs " << cold;
  RecordProperty("planes_no_mask", static_cast<int>(no_mask));
  RecordProperty("planes_mask", static_cast<int>(mask));
  RecordProperty("planes_mask_coherence", static_cast<int>(warm));
  std::printf("planes tested: no masks %llu, masks %llu, masks + coherence %llu\n",
              static_cast<unsigned long long>(no_mask), static_cast<unsigned long long>(mask),
              static_cast<unsigned long long>(warm));
}

TEST(FrustumCull, CoherenceIsResizedWhenTheSceneChanges) {
  HandTree small = randomTree(3, 50), big = randomTree(4, 400);
  Frustum fr;
  fr.count = 1;
  fr.planes[0] = {{1, 0, 0}, 0};
  CullCoherence coh;
  VisibleSet vs;
  cullFrustum(small.arrays(), fr, vs, &coh);
  EXPECT_EQ(coh.size(), small.id.size());
  cullFrustum(big.arrays(), fr, vs, &coh);
  EXPECT_EQ(coh.size(), big.id.size());
  EXPECT_EQ(vs.slots, bruteForce(big, big.sphere, fr).slots);
}

TEST(FrustumCull, EmptySceneAndNoPlanes) {
  HandTree t;
  VisibleSet vs;
  Frustum fr;
  cullFrustum(t.arrays(), fr, vs);
  EXPECT_EQ(vs.size(), 0u);
  HandTree r = randomTree(9, 100);
  cullFrustum(r.arrays(), fr, vs);  // no planes: every reachable non-empty leaf
  EXPECT_EQ(vs.slots, bruteForce(r, r.sphere, fr).slots);
  EXPECT_EQ(vs.stats.planes_tested, 0u);
}

}  // namespace
}  // namespace tessera

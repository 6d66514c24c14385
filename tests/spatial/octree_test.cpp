// Octree (src/tessera/spatial/octree.cpp) and the pieces the spatial structures share: box
// queries, closest and any hit equal the brute force over every item (exact equality of the
// triangle, t, u and v) on thousands of random boxes and rays — random soups, generated meshes,
// a lattice whose vertices lie on the split planes, and degenerate inputs (empty, coincident
// items, zero-area and duplicated triangles, NaN and infinite coordinates, one triangle over
// everything; axis-parallel rays, rays starting inside cells and on the surface) — and the
// tree's invariants: every leaf item overlaps its cell, every item overlapping a leaf's cell is
// in it, depth and reference budgets hold, builds are deterministic.
#include "tessera/spatial/octree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/triangulate.h"

namespace tessera {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// ---- Scenes -------------------------------------------------------------------------------------

TriangleMesh randomSoup(int n, uint32_t seed, float size = 0.15f) {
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

// A height field on the lattice x, y = −1 + i/8: every vertex lies on planes the octree and the
// median kd-trees split at, and axis-parallel rays through vertices and edges are exact.
TriangleMesh lattice() {
  TriangleMesh m;
  const int n = 16;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.positions.push_back({-1 + float(i) / 8, -1 + float(j) / 8, float((i * 7 + j * 3) % 5) / 8});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      m.addTriangle(a, b, d);
      m.addTriangle(a, d, c);
    }
  return m;
}

// n triangles with every vertex at one point.
TriangleMesh coincident(int n) {
  TriangleMesh m;
  m.positions.push_back({0.25f, -0.5f, 0.125f});
  for (int t = 0; t < n; ++t) m.addTriangle(0, 0, 0);
  return m;
}

// Zero-area triangles: collinear vertices and repeated vertices, among a few proper ones.
TriangleMesh slivers(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  TriangleMesh m = randomSoup(50, seed + 1);
  for (int t = 0; t < 300; ++t) {
    const Vec3f a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
    const uint32_t base = uint32_t(m.positions.size());
    m.positions.push_back(a);
    m.positions.push_back(b);
    m.positions.push_back(t % 3 == 0 ? a : (a + b) * 0.5f);
    m.addTriangle(base, base + 1, base + 2);
  }
  return m;
}

// The same triangle many times: every hit ties, the smallest id must win.
TriangleMesh duplicated(int n) {
  TriangleMesh m;
  m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0.25f}};
  for (int t = 0; t < n; ++t) m.addTriangle(0, 1, 2);
  return m;
}

// A soup with NaN and infinite coordinates in some triangles.
TriangleMesh withNonFinite(uint32_t seed) {
  TriangleMesh m = randomSoup(400, seed);
  for (size_t v = 0; v < m.positions.size(); v += 17) m.positions[v].y = kNan;
  for (size_t v = 5; v < m.positions.size(); v += 41) m.positions[v].x = kInf;
  for (size_t v = 9; v < m.positions.size(); v += 53) m.positions[v].z = -kInf;
  return m;
}

// One triangle across the whole scene among small ones: it straddles every split.
TriangleMesh bigAndSmall(uint32_t seed) {
  TriangleMesh m = randomSoup(600, seed, 0.05f);
  const uint32_t base = uint32_t(m.positions.size());
  m.positions.push_back({-1.2f, -1.2f, -1.2f});
  m.positions.push_back({1.2f, -1.2f, 1.2f});
  m.positions.push_back({0, 1.2f, 0});
  m.addTriangle(base, base + 1, base + 2);
  return m;
}

std::vector<std::pair<std::string, TriangleMesh>> scenes() {
  std::vector<std::pair<std::string, TriangleMesh>> s;
  s.emplace_back("soup1", randomSoup(1, 1));
  s.emplace_back("soup7", randomSoup(7, 2));
  s.emplace_back("soup300", randomSoup(300, 3));
  s.emplace_back("soup3000", randomSoup(3000, 4, 0.08f));
  s.emplace_back("sphere", *sphere(1, 32, 16));
  s.emplace_back("torus", *torus(1, 0.35f, 40, 16));
  s.emplace_back("geodesic", *geodesicSphere(0.75f, 3));
  s.emplace_back("box", triangulate(*box({-1, -0.5f, -0.25f}, {1, 0.5f, 0.25f})));
  s.emplace_back("lattice", lattice());
  s.emplace_back("coincident", coincident(200));
  s.emplace_back("slivers", slivers(5));
  s.emplace_back("duplicated", duplicated(300));
  s.emplace_back("nonfinite", withNonFinite(6));
  s.emplace_back("big", bigAndSmall(7));
  return s;
}

// ---- Random queries ---------------------------------------------------------------------------

Aabb sceneBox(const MeshItems& items) {
  Aabb b;
  for (const Aabb& x : items.boxes)
    if (isStorable(x)) b.extend(x);
  if (b.isEmpty()) b = {{-1, -1, -1}, {1, 1, 1}};
  return b;
}

Vec3f pointOn(const Triangle3& t, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0, 1);
  switch (rng() % 4) {
    case 0:
      return t.v[rng() % 3];  // a vertex (shared by neighbours: ties)
    case 1:
      return (t.v[rng() % 3] + t.v[(rng() % 2) + 1]) * 0.5f;  // on an edge, or a vertex
    default: {
      float a = u(rng), b = u(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      return t.at(a, b);
    }
  }
}

// Rays of six kinds: random; aimed at a point of a triangle; axis-parallel through such a
// point (exact in the two other coordinates); starting inside the scene box; with one zero
// direction component through a triangle point; starting on a triangle.
Ray randomRay(std::mt19937& rng, const MeshItems& items, const Aabb& scene) {
  std::uniform_real_distribution<float> u(-1, 1), len(0.25f, 2);
  const Vec3f c = scene.center(), h = scene.extent() * 0.5f + Vec3f{0.1f, 0.1f, 0.1f};
  const int kind = int(rng() % 6);
  Vec3f o = c + Vec3f{u(rng), u(rng), u(rng)} * h * 2.0f;
  Vec3f d{u(rng), u(rng), u(rng)};
  if (kind == 3) o = c + Vec3f{u(rng), u(rng), u(rng)} * h;
  if (kind == 0 && rng() % 4 == 0) {
    d = {0, 0, 0};
    d[int(rng() % 3)] = rng() % 2 ? 1.0f : -1.0f;
  }
  if (kind == 1 || kind == 2 || kind == 4 || kind == 5) {
    const Vec3f target = pointOn(items.triangles[rng() % items.triangles.size()], rng);
    if (kind == 1) d = target - o;
    if (kind == 2) {
      d = {0, 0, 0};
      d[int(rng() % 3)] = rng() % 2 ? 1.0f : -1.0f;
      o = target - d * len(rng);
    }
    if (kind == 4) {
      const int a = int(rng() % 3);
      o[a] = target[a];
      d = target - o;
      d[a] = 0;
    }
    if (kind == 5) o = target;
  }
  return {o, d};
}

float randomTMax(std::mt19937& rng) {
  switch (rng() % 6) {
    case 0:
      return 0;
    case 1:
    case 2:
      return std::uniform_real_distribution<float>(0, 3)(rng);
    default:
      return kInf;
  }
}

// Boxes: random sizes from tiny to larger than the scene, points, flat boxes on lattice
// planes, an item's own box and boxes touching it, everything, empty and NaN boxes.
Aabb randomBox(std::mt19937& rng, const MeshItems& items, const Aabb& scene) {
  std::uniform_real_distribution<float> u(-1, 1), e(-3, 0.3f);
  const Vec3f c = scene.center(), h = scene.extent() * 0.5f + Vec3f{0.1f, 0.1f, 0.1f};
  const Vec3f p = c + Vec3f{u(rng), u(rng), u(rng)} * h * 1.2f;
  const Aabb& item = items.boxes[rng() % items.boxes.size()];
  switch (rng() % 10) {
    case 0:
      return {p, p};
    case 1:
      return item;
    case 2: {  // touching the item from above on one axis
      Aabb b = item;
      const int a = int(rng() % 3);
      b.min[a] = item.max[a];
      b.max[a] = item.max[a] + 0.1f;
      return b;
    }
    case 3: {  // flat, on a lattice plane
      Aabb b{p - h * 0.3f, p + h * 0.3f};
      const int a = int(rng() % 3);
      b.min[a] = b.max[a] = std::round(p[a] * 8) / 8;
      return b;
    }
    case 4:
      return {{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}};
    case 5: {
      if (rng() % 2) return Aabb{};
      return {{kNan, p.y, p.z}, p + h};
    }
    default: {
      const Vec3f r =
          Vec3f{std::pow(10.0f, e(rng)), std::pow(10.0f, e(rng)), std::pow(10.0f, e(rng))} *
          maxComponent(h);
      return {p - r, p + r};
    }
  }
}

std::string describe(const Ray& r, float t_max) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g) t_max=%.9g", r.origin.x,
                r.origin.y, r.origin.z, r.direction.x, r.direction.y, r.direction.z, t_max);
  return buf;
}

// Closest and any hit of `tree` against the brute force; returns the number of hits.
template <typename Tree>
int expectRaysMatch(const Tree& tree, const MeshItems& items, const std::string& name,
                    uint32_t seed, int rays) {
  std::mt19937 rng(seed);
  const Aabb scene = sceneBox(items);
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    const Ray ray = randomRay(rng, items, scene);
    const float t_max = randomTMax(rng);
    const std::optional<MeshHit> a = tree.closestHit(ray, t_max);
    const std::optional<MeshHit> b = closestHitBruteForce(items.triangles, ray, t_max);
    EXPECT_EQ(a.has_value(), b.has_value()) << name << " ray " << i << " " << describe(ray, t_max);
    if (a && b) {
      EXPECT_EQ(a->triangle, b->triangle) << name << " ray " << i << " " << describe(ray, t_max);
      EXPECT_EQ(a->t, b->t) << name << " ray " << i;
      EXPECT_EQ(*a, *b) << name << " ray " << i;
    }
    EXPECT_EQ(tree.anyHit(ray, t_max), b.has_value()) << name << " ray " << i;
    if (::testing::Test::HasFailure()) return hits;
    hits += b.has_value();
  }
  return hits;
}

template <typename Tree>
void expectBoxesMatch(const Tree& tree, std::span<const Aabb> boxes, const MeshItems& items,
                      const std::string& name, uint32_t seed, int queries) {
  std::mt19937 rng(seed);
  const Aabb scene = sceneBox(items);
  std::vector<uint32_t> got;
  for (int i = 0; i < queries; ++i) {
    const Aabb q = randomBox(rng, items, scene);
    tree.overlapping(q, got);
    ASSERT_EQ(got, overlappingBruteForce(boxes, q)) << name << " box " << i;
  }
}

MeshItems itemsOf(const TriangleMesh& m) {
  return meshItems(m, "test").value();
}

// Every leaf item overlaps the leaf's cell, and every stored item overlapping it is there.
void expectLeavesExact(const Octree& tree, std::span<const Aabb> boxes) {
  if (tree.nodes().empty()) return;
  struct Entry {
    uint32_t node;
    Aabb cell;
  };
  std::vector<Entry> stack{{0, tree.bounds()}};
  while (!stack.empty()) {
    const Entry e = stack.back();
    stack.pop_back();
    const Octree::Node& n = tree.nodes()[e.node];
    if (!n.isLeaf()) {
      for (uint32_t oct = 0; oct < 8; ++oct)
        stack.push_back({n.child + oct, Octree::childCell(e.cell, oct)});
      continue;
    }
    std::set<uint32_t> in(tree.items().begin() + n.first, tree.items().begin() + n.first + n.count);
    ASSERT_EQ(in.size(), n.count);  // no item twice in a leaf
    for (uint32_t id : in) ASSERT_TRUE(boxes[id].overlaps(e.cell));
    for (size_t id = 0; id < boxes.size(); ++id)
      if (isStorable(boxes[id]) && boxes[id].overlaps(e.cell)) {
        ASSERT_TRUE(in.count(uint32_t(id))) << id;
      }
  }
}

// ---- Tests ------------------------------------------------------------------------------------

TEST(Octree, HandBuiltTreeSplitsStoresStraddlersTwiceAndKeepsTheBudget) {
  // Three boxes in the cube [0, 4]³ (centre 2): item 0 in the corner octant 0, item 1 in the
  // opposite octant 7, item 2 straddling x = 2 in the lower y and z halves (octants 0 and 1).
  // Octant 0 then holds {0, 2} > max_items, but splitting it would put item 0 (touching all
  // three centre planes x = y = z = 1) into all 8 grandchildren and item 2 into 4: 4 − 2 + 12
  // = 14 references > 4 · 3, so octant 0 stays a leaf.
  const std::vector<Aabb> boxes{
      {{0, 0, 0}, {1, 1, 1}}, {{3, 3, 3}, {4, 4, 4}}, {{1.5f, 0, 0}, {2.5f, 1, 1}}};
  const Octree tree = Octree::build(boxes, {1, 10, 4}).value();
  EXPECT_EQ(tree.bounds(), (Aabb{{0, 0, 0}, {4, 4, 4}}));
  ASSERT_EQ(tree.nodes().size(), 9u);
  EXPECT_EQ(tree.nodes()[0].child, 1u);
  const std::vector<std::pair<uint32_t, uint32_t>> leaves{{0, 2}, {2, 1}, {3, 0}, {3, 0},
                                                          {3, 0}, {3, 0}, {3, 0}, {3, 1}};
  for (uint32_t k = 0; k < 8; ++k) {
    EXPECT_TRUE(tree.nodes()[1 + k].isLeaf());
    EXPECT_EQ(tree.nodes()[1 + k].first, leaves[k].first) << k;
    EXPECT_EQ(tree.nodes()[1 + k].count, leaves[k].second) << k;
  }
  EXPECT_EQ(std::vector<uint32_t>(tree.items().begin(), tree.items().end()),
            (std::vector<uint32_t>{0, 2, 2, 1}));
  EXPECT_EQ(tree.depth(), 1u);
  // A larger budget lets octant 0 split.
  const Octree deeper = Octree::build(boxes, {1, 10, 8}).value();
  EXPECT_GT(deeper.depth(), 1u);
  expectLeavesExact(deeper, boxes);
  EXPECT_EQ(deeper.overlapping({{1.75f, 0.5f, 0.5f}, {1.8f, 0.6f, 0.6f}}),
            (std::vector<uint32_t>{2}));
  EXPECT_EQ(deeper.overlapping({{1, 1, 1}, {1.5f, 1, 1}}), (std::vector<uint32_t>{0, 2}));
}

TEST(Octree, LeavesHoldExactlyTheItemsOverlappingThemWithinDepthAndBudget) {
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o :
         {OctreeOptions{}, OctreeOptions{1, 6, 2}, OctreeOptions{4, kOctreeMaxDepth, 8}}) {
      const Octree tree = Octree::build(mesh, o).value();
      SCOPED_TRACE(name + " max_items " + std::to_string(o.max_items));
      size_t stored = 0;
      for (const Aabb& b : items.boxes) stored += isStorable(b);
      EXPECT_EQ(tree.skippedCount(), items.boxes.size() - stored);
      EXPECT_LE(tree.depth(), o.max_depth);
      EXPECT_LE(double(tree.items().size()), double(o.max_duplication) * double(stored) + 0.5);
      expectLeavesExact(tree, items.boxes);
      // The root cube holds every stored item.
      for (const Aabb& b : items.boxes)
        if (isStorable(b)) {
          ASSERT_TRUE(tree.bounds().contains(b.min));
          ASSERT_TRUE(tree.bounds().contains(b.max));
        }
    }
  }
}

TEST(Octree, BuildIsDeterministic) {
  const TriangleMesh m = randomSoup(2000, 11);
  const Octree a = Octree::build(m).value(), b = Octree::build(m).value();
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  for (size_t i = 0; i < a.nodes().size(); ++i) {
    EXPECT_EQ(a.nodes()[i].child, b.nodes()[i].child);
    EXPECT_EQ(a.nodes()[i].first, b.nodes()[i].first);
    EXPECT_EQ(a.nodes()[i].count, b.nodes()[i].count);
  }
  EXPECT_TRUE(std::equal(a.items().begin(), a.items().end(), b.items().begin(), b.items().end()));
}

TEST(Octree, BoxQueriesEqualBruteForce) {
  uint32_t seed = 100;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o : {OctreeOptions{}, OctreeOptions{1, 8, 3}}) {
      const Octree tree = Octree::build(mesh, o).value();
      expectBoxesMatch(tree, items.boxes, items, name, ++seed, 3000);
    }
  }
}

TEST(Octree, ClosestAndAnyHitEqualBruteForce) {
  uint32_t seed = 200;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o : {OctreeOptions{}, OctreeOptions{1, 12, 4}}) {
      const Octree tree = Octree::build(mesh, o).value();
      const int hits = expectRaysMatch(tree, items, name, ++seed, 4000);
      if (name != "coincident" && name != "nonfinite") {
        EXPECT_GT(hits, 400) << name;
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(Octree, FarOriginsStayExact) {
  // Rays from 10⁴ scene sizes away aimed at vertices, edges and interiors: the watertight
  // test's rounding grows with the origin's distance, and so does the traversal's pad.
  std::mt19937 rng(91);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const char* name : {"lattice", "torus"}) {
    const TriangleMesh mesh = std::string(name) == "lattice" ? lattice() : *torus(1, 0.35f, 40, 16);
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o : {OctreeOptions{}, OctreeOptions{1, 12, 4}}) {
      const Octree tree = Octree::build(mesh, o).value();
      int hits = 0;
      for (int i = 0; i < 1500; ++i) {
        const Vec3f target = pointOn(items.triangles[rng() % items.triangles.size()], rng);
        Vec3f d{u(rng), u(rng), u(rng)};
        if (i % 3 == 0) d = {0, 0, u(rng) < 0 ? -1.0f : 1.0f};
        const Ray ray{target - normalize(d) * 2e4f, d};
        const std::optional<MeshHit> b = closestHitBruteForce(items.triangles, ray);
        ASSERT_EQ(tree.closestHit(ray), b) << name << " " << i << " " << describe(ray, kInf);
        ASSERT_EQ(tree.anyHit(ray), b.has_value()) << name << " " << i;
        hits += b.has_value();
      }
      EXPECT_GT(hits, 1000) << name;
    }
  }
}

TEST(Octree, HugeCoordinatesKeepTheBuildFiniteAndTheAnswersExact) {
  // Two triangles near ±3·10³⁸ (extents beyond the largest float) among a small soup.
  TriangleMesh m = randomSoup(300, 93);
  const uint32_t b = uint32_t(m.positions.size());
  m.positions.push_back({-3e38f, -3e38f, 0});
  m.positions.push_back({3e38f, -3e38f, 1});
  m.positions.push_back({0, 3e38f, -1});
  m.positions.push_back({3e38f, 3e38f, 3e38f});
  m.positions.push_back({3e38f, 3e38f - 1e32f, 3e38f});
  m.positions.push_back({3e38f - 1e32f, 3e38f, 3e38f});
  m.addTriangle(b, b + 1, b + 2);
  m.addTriangle(b + 3, b + 4, b + 5);
  const MeshItems items = itemsOf(m);
  const Octree s = Octree::build(m).value();
  expectBoxesMatch(s, items.boxes, items, "huge", 94, 1000);
  expectRaysMatch(s, items, "huge", 95, 1000);
}

TEST(Octree, BoxesOfAnyKindEqualBruteForce) {
  // Generic boxes: random sizes, points, flat boxes, with empty and non-finite ones mixed in.
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> u(-1, 1), s(0, 0.2f);
  std::vector<Aabb> boxes;
  for (int i = 0; i < 3000; ++i) {
    const Vec3f c{u(rng), u(rng), u(rng)};
    Vec3f h{s(rng), s(rng), s(rng)};
    if (i % 7 == 0) h = {0, 0, 0};
    if (i % 11 == 0) h.y = 0;
    boxes.push_back({c - h, c + h});
    if (i % 97 == 0) boxes.back() = Aabb{};
    if (i % 89 == 0) boxes.back().min.z = kNan;
    if (i % 83 == 0) boxes.back().max.x = kInf;
  }
  const Octree tree = Octree::build(boxes).value();
  EXPECT_FALSE(tree.hasTriangles());
  EXPECT_GT(tree.skippedCount(), 90u);
  expectLeavesExact(tree, boxes);
  MeshItems items;  // randomBox draws item boxes from here
  items.boxes = boxes;
  expectBoxesMatch(tree, boxes, items, "generic", 32, 5000);
}

TEST(Octree, EmptyInputAnswersNothing) {
  const Ray ray{{0, 0, -5}, {0, 0, 1}};
  const Aabb all{{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}};
  const Octree empty = Octree::build(TriangleMesh{}).value();
  EXPECT_TRUE(empty.nodes().empty());
  EXPECT_FALSE(empty.closestHit(ray));
  EXPECT_FALSE(empty.anyHit(ray));
  EXPECT_TRUE(empty.overlapping(all).empty());
  const Octree none = Octree::build(std::span<const Aabb>{}).value();
  EXPECT_TRUE(none.overlapping(all).empty());
  // Only non-finite triangles: all skipped.
  TriangleMesh nan;
  nan.positions = {{kNan, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  nan.addTriangle(0, 1, 2);
  const Octree skipped = Octree::build(nan).value();
  EXPECT_EQ(skipped.skippedCount(), 1u);
  EXPECT_TRUE(skipped.nodes().empty());
  EXPECT_FALSE(skipped.closestHit(ray));
}

TEST(Octree, CoincidentItemsStayInOneLeafAndClustersStopAtMaxDepth) {
  // All at one point: the root cube has no interior, so it is one leaf.
  const Octree one = Octree::build(coincident(5000)).value();
  EXPECT_EQ(one.nodes().size(), 1u);
  EXPECT_EQ(one.items().size(), 5000u);
  // 1000 coincident boxes in a corner plus one far away: the corner is split down to
  // max_depth (each split puts the cluster into one octant), never deeper.
  std::vector<Aabb> boxes(1000, Aabb{{0, 0, 0}, {0, 0, 0}});
  boxes.push_back({{1, 1, 1}, {1, 1, 1}});
  for (uint32_t depth : {0u, 1u, 7u, kOctreeMaxDepth}) {
    const Octree tree = Octree::build(boxes, {8, depth, 4}).value();
    EXPECT_EQ(tree.depth(), depth);
    EXPECT_LE(tree.nodes().size(), 1 + 8 * size_t(depth));
    EXPECT_EQ(tree.overlapping({{0, 0, 0}, {0, 0, 0}}).size(), 1000u);
  }
}

TEST(Octree, DuplicatedTrianglesHitTheSmallestId) {
  const TriangleMesh m = duplicated(50);
  const Octree tree = Octree::build(m, {1, 10, 4}).value();
  const std::optional<MeshHit> h = tree.closestHit({{0, 0, -1}, {0, 0, 1}});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->triangle, 0u);
  EXPECT_EQ(*h, *closestHitBruteForce(itemsOf(m).triangles, {{0, 0, -1}, {0, 0, 1}}));
}

TEST(Octree, DegenerateRaysAndQueriesAnswerNothing) {
  const TriangleMesh m = *sphere(1, 16, 8);
  const Octree tree = Octree::build(m).value();
  const Vec3f o{0, 0, -3};
  EXPECT_TRUE(tree.closestHit({o, {0, 0, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 0}}));  // zero direction
  EXPECT_FALSE(tree.closestHit({{kNan, 0, -3}, {0, 0, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, kNan, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, -1));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, kNan));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, 1.9f));  // stops before the sphere
  EXPECT_FALSE(tree.anyHit({o, {0, 0, 1}}, 1.9f));
  EXPECT_TRUE(tree.anyHit({o, {0, 0, 1}}, 2.1f));
  EXPECT_FALSE(tree.anyHit({{kInf, 0, 0}, {0, 0, 1}}));
  EXPECT_TRUE(tree.overlapping(Aabb{}).empty());
  EXPECT_TRUE(tree.overlapping({{kNan, 0, 0}, {1, 1, 1}}).empty());
}

TEST(Octree, BadMeshesAndOptionsGiveErrors) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.addTriangle(0, 1, 2);
  m.addTriangle(0, 2, 7);
  EXPECT_EQ(Octree::build(m).error(), "octree: triangle 1 uses vertex 7, the mesh has 3 vertices");
  m.indices.resize(4);
  EXPECT_EQ(Octree::build(m).error(), "octree: index count 4 is not a multiple of 3");
  const std::vector<Aabb> boxes{{{0, 0, 0}, {1, 1, 1}}};
  EXPECT_EQ(Octree::build(boxes, {0, 10, 4}).error(), "octree: max_items must be ≥ 1, got 0");
  EXPECT_EQ(Octree::build(boxes, {8, 21, 4}).error(), "octree: max_depth 21 is above the limit 20");
  EXPECT_EQ(Octree::build(boxes, {8, 10, 0.5f}).error(),
            "octree: max_duplication must be ≥ 1, got 0.5");
  EXPECT_FALSE(Octree::build(boxes, {8, 10, kNan}));
}

TEST(Octree, PaddedClipHoldsTheExactEntry) {
  // A ray grazing a box face: the padded clip keeps it, the exact slab test would too; a ray
  // a few pads away is rejected.
  detail::PaddedRay r;
  ASSERT_TRUE(detail::padRay({{-2, 1, 0.5f}, {1, 0, 0}}, kInf, 1, r));
  float t0 = 0, t1 = 0;
  EXPECT_TRUE(detail::clipPadded(r, {0, 0, 0}, {1, 1, 1}, t0, t1));
  EXPECT_LE(t0, 2.0f);
  EXPECT_GE(t1, 3.0f);
  ASSERT_TRUE(detail::padRay({{-2, 1.001f, 0.5f}, {1, 0, 0}}, kInf, 1, r));
  EXPECT_FALSE(detail::clipPadded(r, {0, 0, 0}, {1, 1, 1}, t0, t1));
  EXPECT_GT(r.pad, 0.0f);
  EXPECT_LT(r.pad, 1e-4f);
}

}  // namespace
}  // namespace tessera

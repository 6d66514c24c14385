// Scenes and random queries shared by the spatial structures' tests (octree_test.cpp,
// kdtree_test.cpp, uniform_grid_test.cpp): random soups, generated meshes, a lattice whose
// vertices lie on split planes, degenerate inputs; random rays (at vertices, edges, interiors,
// axis-parallel, from inside) and boxes; and the checks that a structure's answers equal the
// brute force over every item (tessera/spatial/octree.h).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/spatial/octree.h"

namespace tessera::spatial_test {

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// ---- Scenes -------------------------------------------------------------------------------------

inline TriangleMesh randomSoup(int n, uint32_t seed, float size = 0.15f) {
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
inline TriangleMesh lattice() {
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
inline TriangleMesh coincident(int n) {
  TriangleMesh m;
  m.positions.push_back({0.25f, -0.5f, 0.125f});
  for (int t = 0; t < n; ++t) m.addTriangle(0, 0, 0);
  return m;
}

// Zero-area triangles: collinear vertices and repeated vertices, among a few proper ones.
inline TriangleMesh slivers(uint32_t seed) {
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
inline TriangleMesh duplicated(int n) {
  TriangleMesh m;
  m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0.25f}};
  for (int t = 0; t < n; ++t) m.addTriangle(0, 1, 2);
  return m;
}

// A soup with NaN and infinite coordinates in some triangles.
inline TriangleMesh withNonFinite(uint32_t seed) {
  TriangleMesh m = randomSoup(400, seed);
  for (size_t v = 0; v < m.positions.size(); v += 17) m.positions[v].y = kNan;
  for (size_t v = 5; v < m.positions.size(); v += 41) m.positions[v].x = kInf;
  for (size_t v = 9; v < m.positions.size(); v += 53) m.positions[v].z = -kInf;
  return m;
}

// One triangle across the whole scene among small ones: it straddles every split.
inline TriangleMesh bigAndSmall(uint32_t seed) {
  TriangleMesh m = randomSoup(600, seed, 0.05f);
  const uint32_t base = uint32_t(m.positions.size());
  m.positions.push_back({-1.2f, -1.2f, -1.2f});
  m.positions.push_back({1.2f, -1.2f, 1.2f});
  m.positions.push_back({0, 1.2f, 0});
  m.addTriangle(base, base + 1, base + 2);
  return m;
}

inline std::vector<std::pair<std::string, TriangleMesh>> scenes() {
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

inline Aabb sceneBox(const MeshItems& items) {
  Aabb b;
  for (const Aabb& x : items.boxes)
    if (isStorable(x)) b.extend(x);
  if (b.isEmpty()) b = {{-1, -1, -1}, {1, 1, 1}};
  return b;
}

inline Vec3f pointOn(const Triangle3& t, std::mt19937& rng) {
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
inline Ray randomRay(std::mt19937& rng, const MeshItems& items, const Aabb& scene) {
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

inline float randomTMax(std::mt19937& rng) {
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
inline Aabb randomBox(std::mt19937& rng, const MeshItems& items, const Aabb& scene) {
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

inline std::string describe(const Ray& r, float t_max) {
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
inline void expectBoxesMatch(const Tree& tree, std::span<const Aabb> boxes, const MeshItems& items,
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

inline MeshItems itemsOf(const TriangleMesh& m) {
  return meshItems(m, "test").value();
}

}  // namespace tessera::spatial_test

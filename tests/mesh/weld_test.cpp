// Tests for welding — seed 000 "File formats" (face set → shared vertex): an STL-style cube
// welds back into a closed sphere, tolerance and chaining rules, the lowest index wins and keeps
// its attributes, collapsed faces are dropped or shrunk, and random point sets match an O(n²)
// brute force in any input order.
#include "tessera/mesh/weld.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include "tessera/mesh/topology.h"

namespace tessera {
namespace {

// The unit cube as a face set: 12 triangles, each with its own three positions.
PolygonMesh stlCube() {
  const Vec3f c[8] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                      {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  PolygonMesh m;
  for (const auto& q : quads) {
    const uint32_t tris[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& t : tris) {
      uint32_t base = uint32_t(m.positions.size());
      for (uint32_t k : t) m.positions.push_back(c[k]);
      m.addFace({base, base + 1, base + 2});
    }
  }
  return m;
}

TEST(Weld, StlCubeBecomesAClosedSphere) {
  PolygonMesh soup = stlCube();
  ASSERT_EQ(soup.vertexCount(), 36u);
  EXPECT_EQ(analyzeTopology(soup).components, 12u);
  WeldStats s;
  PolygonMesh m = weld(soup, 1e-5f, &s);
  EXPECT_EQ(s.vertices_before, 36u);
  EXPECT_EQ(s.vertices_after, 8u);
  EXPECT_EQ(s.faces_removed, 0u);
  EXPECT_EQ(m.vertexCount(), 8u);
  EXPECT_EQ(m.faceCount(), 12u);
  TopologyReport r = analyzeTopology(m);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.genus, 0);
}

//   a        b   c        d
//   |<-0.9e->|<-0.9e->|   |     a, b, c chain within eps of each other: one vertex (a's);
//   0       0.9e     1.8e  3.0e  d is 1.2 eps from c: stays.
TEST(Weld, ClassesAreTheTransitiveClosureAndTheLowestIndexWins) {
  const float e = 0.01f;
  std::vector<Vec3f> p = {{1.8f * e, 0, 0}, {0.9f * e, 0, 0}, {0, 0, 0}, {3.0f * e, 0, 0}};
  std::vector<uint32_t> remap(p.size());
  EXPECT_EQ(weldRemap(p, e, remap), 2u);
  EXPECT_EQ(remap, (std::vector<uint32_t>{0, 0, 0, 1}));
}

TEST(Weld, ToleranceIsInclusiveAndEuclidean) {
  const float e = 0.5f;
  // Within eps per axis but not in distance: (0.4, 0.4, 0) is 0.566 from the origin.
  std::vector<Vec3f> p = {{0, 0, 0}, {0.4f, 0.4f, 0}, {10, 0, 0}, {10.5f, 0, 0}};
  std::vector<uint32_t> remap(p.size());
  EXPECT_EQ(weldRemap(p, e, remap), 3u);
  EXPECT_EQ(remap, (std::vector<uint32_t>{0, 1, 2, 2}));
}

TEST(Weld, PointsAcrossACellBoundaryMerge) {
  const float e = 0.25f;
  // 1.0 is a cell boundary for cell size 0.25: one point just below, one just above.
  std::vector<Vec3f> p = {{0.9999f, 2.0f, -3.0f}, {1.0001f, 2.0f, -3.0f}};
  std::vector<uint32_t> remap(p.size());
  EXPECT_EQ(weldRemap(p, e, remap), 1u);
  // Across a cell corner: the diagonal neighbour cell is probed too.
  std::vector<Vec3f> q = {{0.99f, 1.99f, -1.01f}, {1.01f, 2.01f, -0.99f}, {1.2f, 2.2f, -0.8f}};
  remap.resize(q.size());
  EXPECT_EQ(weldRemap(q, e, remap), 2u);
  EXPECT_EQ(remap, (std::vector<uint32_t>{0, 0, 1}));
}

TEST(Weld, ZeroToleranceMergesExactDuplicatesOnly) {
  const float nan = std::nanf("");
  std::vector<Vec3f> p = {{0, 0, 0},   {-0.0f, 0, 0}, {1e-30f, 0, 0}, {nan, 0, 0},
                          {nan, 0, 0}, {1, 2, 3},     {1, 2, 3}};
  std::vector<uint32_t> remap(p.size());
  EXPECT_EQ(weldRemap(p, 0.0f, remap), 5u);
  EXPECT_EQ(remap, (std::vector<uint32_t>{0, 0, 1, 2, 3, 4, 4}));
}

TEST(Weld, NonFinitePositionsNeverMerge) {
  const float inf = INFINITY;
  std::vector<Vec3f> p = {{inf, 0, 0}, {inf, 0, 0}, {0, 0, 0}};
  std::vector<uint32_t> remap(p.size());
  EXPECT_EQ(weldRemap(p, 1.0f, remap), 3u);
}

TEST(Weld, SurvivorKeepsItsAttributes) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, -1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}, {5, 5}, {6, 6}, {7, 7}};
  m.colors.assign(6, {1, 1, 1, 1});
  m.colors[3] = {1, 0, 0, 1};
  m.addFace({0, 1, 2});
  m.addFace({3, 5, 4});
  m.face_colors = {{1, 0, 0, 1}, {0, 1, 0, 1}};
  PolygonMesh w = weld(m, 1e-6f);
  ASSERT_EQ(w.vertexCount(), 4u);
  EXPECT_EQ(w.normals[0], (Vec3f{0, 0, 1}));  // from vertex 0, not 3
  EXPECT_EQ(w.uvs[1], (Vec2f{1, 0}));
  EXPECT_EQ(w.colors[0], (Vec4f{1, 1, 1, 1}));
  EXPECT_EQ(w.uvs[3], (Vec2f{7, 7}));  // vertex 5 survives alone, renumbered 3
  EXPECT_EQ(w.indices, (std::vector<uint32_t>{0, 1, 2, 0, 3, 1}));
  EXPECT_EQ(w.face_colors, m.face_colors);
}

//   3-------2          quad (0 1 2 3) with 2 and 3 welded (a zero-length top edge) becomes
//    \     /           the triangle (0 1 2): one corner removed, its corner uv dropped.
//     \   /            The triangle (4 5 6) with all three corners at one point is removed.
//      0-1
TEST(Weld, CollapsedFacesShrinkOrDisappear) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, 1, 0}, {7, 7, 7}, {7, 7, 7}, {7, 7, 7}};
  m.addFace({0, 1, 2, 3});
  m.addFace({4, 5, 6});
  m.corner_uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {9, 9}, {9, 9}, {9, 9}};
  WeldStats s;
  PolygonMesh w = weld(m, 1e-4f, &s);
  EXPECT_EQ(s.faces_removed, 1u);
  EXPECT_EQ(s.corners_removed, 1u);
  ASSERT_EQ(w.faceCount(), 1u);
  EXPECT_EQ(std::vector<uint32_t>(w.face(0).begin(), w.face(0).end()),
            (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(w.corner_uvs, (std::vector<Vec2f>{{0, 0}, {1, 0}, {1, 1}}));

  // A quad whose opposite corners meet (0 1 0' 2) is not a polygon any more: removed.
  PolygonMesh pinched;
  pinched.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}};
  pinched.addFace({0, 1, 2, 3});
  EXPECT_EQ(weld(pinched, 1e-4f, &s).faceCount(), 0u);
  EXPECT_EQ(s.faces_removed, 1u);
}

// O(n²) reference: union-find over all pairs within eps.
std::vector<uint32_t> bruteRemap(const std::vector<Vec3f>& p, float eps) {
  std::vector<uint32_t> parent(p.size());
  std::iota(parent.begin(), parent.end(), 0u);
  std::function<uint32_t(uint32_t)> find = [&](uint32_t x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  for (uint32_t i = 0; i < p.size(); ++i)
    for (uint32_t j = 0; j < i; ++j) {
      Vec3d d = vecCast<double>(p[i]) - vecCast<double>(p[j]);
      if (dot(d, d) <= double(eps) * double(eps)) {
        uint32_t a = find(i), b = find(j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  std::vector<uint32_t> remap(p.size());
  uint32_t kept = 0;
  for (uint32_t i = 0; i < p.size(); ++i) {
    uint32_t r = find(i);
    remap[i] = r == i ? kept++ : remap[r];
  }
  return remap;
}

TEST(Weld, RandomPointsMatchBruteForceInAnyOrder) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 40; ++trial) {
    const float eps = 0.02f + 0.05f * float(rng() % 4);
    std::uniform_real_distribution<float> coord(-1, 1), jitter(-eps, eps);
    std::vector<Vec3f> p;
    const int n = 50 + int(rng() % 300);
    for (int i = 0; i < n; ++i) {
      if (!p.empty() && rng() % 3 == 0) {  // a near duplicate of an earlier point
        Vec3f q = p[rng() % p.size()];
        p.push_back(q + Vec3f{jitter(rng), jitter(rng), jitter(rng)} * 0.5f);
      } else {
        p.push_back({coord(rng), coord(rng), coord(rng)});
      }
    }
    std::vector<uint32_t> got(p.size());
    size_t kept = weldRemap(p, eps, got);
    std::vector<uint32_t> want = bruteRemap(p, eps);
    EXPECT_EQ(got, want) << "trial " << trial;
    EXPECT_EQ(kept, size_t(*std::max_element(want.begin(), want.end()) + 1));

    // Shuffled input: the same classes (as sets of points), each named by its lowest index.
    std::vector<uint32_t> perm(p.size());
    std::iota(perm.begin(), perm.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Vec3f> q(p.size());
    for (size_t i = 0; i < p.size(); ++i) q[i] = p[perm[i]];
    std::vector<uint32_t> shuffled(q.size());
    EXPECT_EQ(weldRemap(q, eps, shuffled), kept);
    for (size_t i = 0; i < q.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        ASSERT_EQ(shuffled[i] == shuffled[j], got[perm[i]] == got[perm[j]]);
  }
}

}  // namespace
}  // namespace tessera

// Tests for the dual mesh — seed 000 "Dual Meshes" and "Platonic Solids" (cube {4,3} ↔
// octahedron {3,4}): exact counts, orientation, the dual of the dual, open and non-manifold
// input.
#include "tessera/mesh/dual.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tessera/mesh/topology.h"

namespace tessera {
namespace {

//      6-------7
//     /|      /|     the unit cube, quads counter-clockwise seen from outside
//    4-------5 |
//    | 2-----|-3
//    |/      |/
//    0-------1
PolygonMesh cube() {
  PolygonMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
  m.addFace({0, 2, 3, 1});
  m.addFace({4, 5, 7, 6});
  m.addFace({0, 1, 5, 4});
  m.addFace({2, 6, 7, 3});
  m.addFace({0, 4, 6, 2});
  m.addFace({1, 3, 7, 5});
  return m;
}

// Signed volume by the divergence theorem (fan-triangulated faces): > 0 for outward faces.
double signedVolume(const PolygonMesh& m) {
  double v = 0;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    auto face = m.face(f);
    Vec3d a = vecCast<double>(m.positions[face[0]]);
    for (size_t i = 1; i + 1 < face.size(); ++i)
      v += dot(a, cross(vecCast<double>(m.positions[face[i]]),
                        vecCast<double>(m.positions[face[i + 1]])));
  }
  return v / 6;
}

TEST(Dual, CubeDualIsAnOutwardOctahedron) {
  PolygonMesh c = cube();
  std::vector<uint32_t> face_vertex;
  PolygonMesh o = dualMesh(c, &face_vertex);
  EXPECT_EQ(o.vertexCount(), 6u);
  ASSERT_EQ(o.faceCount(), 8u);
  for (size_t f = 0; f < 8; ++f) EXPECT_EQ(o.faceSize(f), 3u);
  // Dual vertices at the face centres.
  EXPECT_EQ(o.positions[0], (Vec3f{0.5f, 0.5f, 0}));
  EXPECT_EQ(o.positions[5], (Vec3f{1, 0.5f, 0.5f}));
  TopologyReport r = analyzeTopology(o);
  EXPECT_EQ(r.edges, 12u);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.genus, 0);
  EXPECT_GT(signedVolume(c), 0);
  EXPECT_GT(signedVolume(o), 0) << "dual faces are ordered counter-clockwise like the cube's";
  // Dual face k stands for cube vertex face_vertex[k], and lists the three faces around it.
  ASSERT_EQ(face_vertex.size(), 8u);
  for (size_t k = 0; k < 8; ++k)
    for (uint32_t f : o.face(k)) {
      auto q = c.face(f);
      EXPECT_NE(std::find(q.begin(), q.end(), face_vertex[k]), q.end());
    }
}

// The dual of the dual has the input's combinatorics: its face j is input face j (through dual
// vertex j), and its vertices, read back through the first dual's face → vertex map, are that
// face's vertices in the same cyclic order.
TEST(Dual, DualOfDualHasTheOriginalCombinatorics) {
  PolygonMesh c = cube();
  std::vector<uint32_t> first, second;
  PolygonMesh d = dualMesh(c, &first);
  PolygonMesh dd = dualMesh(d, &second);
  ASSERT_EQ(dd.vertexCount(), c.vertexCount());
  ASSERT_EQ(dd.faceCount(), c.faceCount());
  for (size_t j = 0; j < dd.faceCount(); ++j) {
    uint32_t f = second[j];  // dual vertex = input face
    std::vector<uint32_t> got;
    for (uint32_t k : dd.face(j)) got.push_back(first[k]);
    std::vector<uint32_t> want(c.face(f).begin(), c.face(f).end());
    ASSERT_EQ(got.size(), want.size());
    std::rotate(got.begin(), std::find(got.begin(), got.end(), want[0]), got.end());
    EXPECT_EQ(got, want) << "face " << f;
  }
  EXPECT_GT(signedVolume(dd), 0);
}

TEST(Dual, TetrahedronIsSelfDual) {
  PolygonMesh t;
  t.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  t.addFace({0, 1, 2});
  t.addFace({0, 3, 1});
  t.addFace({0, 2, 3});
  t.addFace({1, 3, 2});
  ASSERT_GT(signedVolume(t), 0);
  PolygonMesh d = dualMesh(t);
  EXPECT_EQ(d.vertexCount(), 4u);
  EXPECT_EQ(d.faceCount(), 4u);
  EXPECT_TRUE(analyzeTopology(d).closed);
  EXPECT_GT(signedVolume(d), 0);
}

//   12--13--14--15
//   |   |   |   |     3 × 3 quads: only the 4 interior vertices (5, 6, 9, 10) get dual
//   8---9--10--11     faces, each a quad of the faces around it; the dual has 9 vertices,
//   |   |   |   |     the 4 quads form a 2 × 2 patch with one boundary loop.
//   4---5---6---7
//   |   |   |   |
//   0---1---2---3
TEST(Dual, OpenGridDualisesInteriorVerticesOnly) {
  PolygonMesh g;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) g.positions.push_back({float(x), float(y), 0});
  for (uint32_t y = 0; y < 3; ++y)
    for (uint32_t x = 0; x < 3; ++x) {
      uint32_t a = 4 * y + x;
      g.addFace({a, a + 1, a + 5, a + 4});
    }
  std::vector<uint32_t> face_vertex;
  PolygonMesh d = dualMesh(g, &face_vertex);
  EXPECT_EQ(d.vertexCount(), 9u);
  ASSERT_EQ(d.faceCount(), 4u);
  EXPECT_EQ(face_vertex, (std::vector<uint32_t>{5, 6, 9, 10}));
  for (size_t f = 0; f < 4; ++f) EXPECT_EQ(d.faceSize(f), 4u);
  // Around vertex 5 counter-clockwise: faces 0 (below left), 1, 4, 3.
  std::vector<uint32_t> ring(d.face(0).begin(), d.face(0).end());
  std::rotate(ring.begin(), std::find(ring.begin(), ring.end(), 0u), ring.end());
  EXPECT_EQ(ring, (std::vector<uint32_t>{0, 1, 4, 3}));
  TopologyReport r = analyzeTopology(d);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.genus, 0);
}

TEST(Dual, NonManifoldVertexGetsNoDualFace) {
  // Two tetrahedra sharing vertex 0.
  PolygonMesh m;
  m.positions.resize(7);
  for (auto f : {std::vector<uint32_t>{0, 2, 1},
                 {0, 1, 3},
                 {1, 2, 3},
                 {2, 0, 3},
                 {0, 5, 4},
                 {0, 4, 6},
                 {4, 5, 6},
                 {5, 0, 6}})
    m.addFace(f);
  std::vector<uint32_t> face_vertex;
  PolygonMesh d = dualMesh(m, &face_vertex);
  EXPECT_EQ(d.vertexCount(), 8u);
  EXPECT_EQ(d.faceCount(), 6u);
  EXPECT_EQ(std::count(face_vertex.begin(), face_vertex.end(), 0u), 0);
}

}  // namespace
}  // namespace tessera

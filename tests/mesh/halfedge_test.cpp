// Tests for the halfedge mesh and its circulators — seed 000 "Mesh Data Structures" and
// "One-Ring Neighborhood": tiny hand-drawn fixtures with exact answers, the non-manifold cases
// (book, bowtie, inconsistent orientation, degenerate faces), and random triangle soups checked
// against brute force.
#include "tessera/mesh/halfedge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <vector>

namespace tessera {
namespace {

PolygonMesh meshOf(size_t vertices, std::initializer_list<std::vector<uint32_t>> faces) {
  PolygonMesh m;
  m.positions.resize(vertices);
  for (const auto& f : faces) m.addFace(std::span<const uint32_t>(f));
  return m;
}

template <typename Range>
std::vector<uint32_t> collect(const Range& r) {
  return std::vector<uint32_t>(r.begin(), r.end());
}

void expectValid(const HalfedgeMesh& h) {
  Status s = h.validate();
  EXPECT_TRUE(s.isOk()) << s.message();
}

// The unit square cut along its diagonal; faces counter-clockwise.
//
//   3-------2
//   | \  B  |      A = (0, 1, 3)
//   |  \    |      B = (1, 2, 3)
//   | A  \  |
//   0-------1
const PolygonMesh kSquare = meshOf(4, {{0, 1, 3}, {1, 2, 3}});

TEST(Halfedge, SquareHasFiveEdgesAndOneBoundaryLoop) {
  HalfedgeMesh h = HalfedgeMesh::build(kSquare);
  expectValid(h);
  EXPECT_EQ(h.vertexCount(), 4u);
  EXPECT_EQ(h.faceCount(), 2u);
  EXPECT_EQ(h.edgeCount(), 5u);
  EXPECT_EQ(h.halfedgeCount(), 10u);
  ASSERT_EQ(h.boundaryLoops().size(), 1u);
  // The loop runs against the faces: 0 -> 3 -> 2 -> 1 -> 0.
  std::vector<uint32_t> loop;
  uint32_t b = h.boundaryLoops()[0];
  for (uint32_t x = b;; x = h.next(x)) {
    EXPECT_TRUE(h.isBoundary(x));
    loop.push_back(h.source(x));
    if (h.next(x) == b) break;
  }
  std::rotate(loop.begin(), std::find(loop.begin(), loop.end(), 0u), loop.end());
  EXPECT_EQ(loop, (std::vector<uint32_t>{0, 3, 2, 1}));
  for (uint32_t v = 0; v < 4; ++v) EXPECT_TRUE(h.isBoundaryVertex(v));
}

TEST(Halfedge, VertexRingIsCounterClockwiseStartingAtTheBoundary) {
  HalfedgeMesh h = HalfedgeMesh::build(kSquare);
  // Around vertex 1: the boundary halfedge 1->0 first, then 1->2 (in B), 1->3 (in A).
  EXPECT_EQ(collect(h.vertexVertices(1)), (std::vector<uint32_t>{0, 2, 3}));
  EXPECT_EQ(collect(h.vertexFaces(1)), (std::vector<uint32_t>{1, 0}));
  EXPECT_EQ(collect(h.vertexVertices(3)), (std::vector<uint32_t>{2, 0, 1}));
  EXPECT_EQ(collect(h.vertexFaces(3)), (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(h.valence(0), 2u);
  EXPECT_EQ(h.valence(1), 3u);
  for (uint32_t e : h.outgoingHalfedges(3)) EXPECT_EQ(h.source(e), 3u);
}

TEST(Halfedge, FaceCirculatorsFollowTheInputOrder) {
  HalfedgeMesh h = HalfedgeMesh::build(kSquare);
  EXPECT_EQ(collect(h.faceVertices(0)), (std::vector<uint32_t>{0, 1, 3}));
  EXPECT_EQ(collect(h.faceVertices(1)), (std::vector<uint32_t>{1, 2, 3}));
  EXPECT_EQ(collect(h.faceFaces(0)), (std::vector<uint32_t>{1}));
  EXPECT_EQ(collect(h.faceFaces(1)), (std::vector<uint32_t>{0}));
  EXPECT_EQ(h.faceSize(0), 3u);
  EXPECT_EQ(h.faceHalfedges(1).size(), 3u);
  EXPECT_EQ(h.source(h.faceHalfedge(1)), 1u);
  EXPECT_EQ(h.target(h.faceHalfedge(1)), 2u);
}

//        3
//       /|\        Tetrahedron, outward counter-clockwise faces:
//      / | \       (0 2 1) (0 1 3) (1 2 3) (2 0 3)
//     0--|--2
//      \ | /
//       \|/
//        1
TEST(Halfedge, TetrahedronIsClosedWithValenceThree) {
  HalfedgeMesh h = HalfedgeMesh::build(meshOf(4, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}}));
  expectValid(h);
  EXPECT_EQ(h.edgeCount(), 6u);
  EXPECT_TRUE(h.boundaryLoops().empty());
  for (uint32_t v = 0; v < 4; ++v) {
    EXPECT_FALSE(h.isBoundaryVertex(v));
    EXPECT_EQ(h.valence(v), 3u);
    EXPECT_EQ(h.vertexFaces(v).size(), 3u);
    std::vector<uint32_t> n = collect(h.vertexVertices(v));
    std::sort(n.begin(), n.end());
    std::vector<uint32_t> expected;
    for (uint32_t w = 0; w < 4; ++w)
      if (w != v) expected.push_back(w);
    EXPECT_EQ(n, expected);
  }
  for (uint32_t f = 0; f < 4; ++f) EXPECT_EQ(h.faceFaces(f).size(), 3u);
  const HalfedgeBuildStats& s = h.stats();
  EXPECT_EQ(s.nonmanifold_edges + s.nonmanifold_vertices + s.inconsistent_edges, 0u);
}

TEST(Halfedge, QuadFacesAndPolygons) {
  // Cube: 8 vertices, 6 quads, 12 edges, closed.
  HalfedgeMesh h = HalfedgeMesh::build(meshOf(
      8, {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}));
  expectValid(h);
  EXPECT_EQ(h.edgeCount(), 12u);
  EXPECT_TRUE(h.boundaryLoops().empty());
  for (uint32_t f = 0; f < 6; ++f) {
    EXPECT_EQ(h.faceSize(f), 4u);
    EXPECT_EQ(h.faceFaces(f).size(), 4u);
  }
  EXPECT_EQ(collect(h.faceVertices(3)), (std::vector<uint32_t>{1, 2, 6, 5}));
}

// A "book": three triangles on the spine 0-1.
//
//        2               faces (0 1 2), (1 0 3), (0 1 4)
//       / \              face 2 cannot pair with either: it gets its own copy of the spine,
//      0---1   + 4 above, and vertices 0 and 1 get one copy each for face 2's fan.
//       \ /
//        3
TEST(Halfedge, NonManifoldEdgeIsReported) {
  HalfedgeMesh h = HalfedgeMesh::build(meshOf(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  expectValid(h);
  EXPECT_EQ(h.stats().nonmanifold_edges, 1u);
  EXPECT_EQ(h.stats().nonmanifold_vertices, 2u);
  EXPECT_EQ(h.stats().split_vertex_copies, 2u);
  EXPECT_EQ(h.stats().inconsistent_edges, 0u);
  EXPECT_EQ(h.vertexCount(), 7u);
  EXPECT_EQ(h.edgeCount(), 8u);  // the spine twice, six others
  // Faces 0 and 1 form one disk, face 2 another.
  EXPECT_EQ(h.boundaryLoops().size(), 2u);
  EXPECT_EQ(collect(h.faceFaces(0)), (std::vector<uint32_t>{1}));
  EXPECT_TRUE(h.faceFaces(2).empty());
  // The copies map back to 0 and 1, and stand for face 2's corners.
  EXPECT_EQ(h.inputVertex(5) + h.inputVertex(6), 1u);
  std::vector<uint32_t> face2;
  for (uint32_t v : h.faceVertices(2)) face2.push_back(h.inputVertex(v));
  EXPECT_EQ(face2, (std::vector<uint32_t>{0, 1, 4}));
  for (uint32_t v = 0; v < h.vertexCount(); ++v) EXPECT_TRUE(h.isBoundaryVertex(v));
}

// Two tetrahedra touching at vertex 0 (a bowtie in 3D): vertex 0 has two closed fans.
TEST(Halfedge, NonManifoldVertexIsSplitPerFan) {
  HalfedgeMesh h = HalfedgeMesh::build(meshOf(
      7, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 5, 4}, {0, 4, 6}, {4, 5, 6}, {5, 0, 6}}));
  expectValid(h);
  EXPECT_EQ(h.stats().nonmanifold_vertices, 1u);
  EXPECT_EQ(h.stats().nonmanifold_edges, 0u);
  ASSERT_EQ(h.vertexCount(), 8u);
  EXPECT_EQ(h.inputVertex(7), 0u);
  EXPECT_TRUE(h.boundaryLoops().empty());
  EXPECT_EQ(h.vertexFaces(0).size(), 3u);
  EXPECT_EQ(h.vertexFaces(7).size(), 3u);
  std::vector<uint32_t> first = collect(h.vertexFaces(0)), second = collect(h.vertexFaces(7));
  std::sort(first.begin(), first.end());
  std::sort(second.begin(), second.end());
  EXPECT_EQ(first, (std::vector<uint32_t>{0, 1, 3}));  // the fan with vertex 0's lowest corner
  EXPECT_EQ(second, (std::vector<uint32_t>{4, 5, 7}));
}

//   3-------2
//   | \  B  |   A = (0 1 3) runs 1 -> 3 along the diagonal;
//   |  \    |   B = (1 3 2) runs 1 -> 3 as well (B is clockwise seen from the front),
//   | A  \  |   so the two faces disagree about orientation: the halfedge structure cannot
//   0-------1   pair them and cuts the diagonal apart.
TEST(Halfedge, InconsistentOrientationIsCutApart) {
  HalfedgeMesh h = HalfedgeMesh::build(meshOf(4, {{0, 1, 3}, {1, 3, 2}}));
  expectValid(h);
  EXPECT_EQ(h.stats().inconsistent_edges, 1u);
  EXPECT_EQ(h.stats().nonmanifold_edges, 0u);
  EXPECT_EQ(h.stats().nonmanifold_vertices, 2u);  // 1 and 3 each have two one-face fans
  EXPECT_EQ(h.edgeCount(), 6u);
  EXPECT_EQ(h.boundaryLoops().size(), 2u);
  EXPECT_TRUE(h.faceFaces(0).empty());
}

TEST(Halfedge, DegenerateAndInvalidFacesAreSkippedAndCounted) {
  // (0 0 1) repeats a vertex, (0 1 2 1) too, (0 1 9) names a vertex that does not exist.
  HalfedgeMesh h =
      HalfedgeMesh::build(meshOf(4, {{0, 0, 1}, {0, 1, 2}, {0, 1, 2, 1}, {0, 1, 9}, {0, 2, 3}}));
  expectValid(h);
  EXPECT_EQ(h.stats().degenerate_faces, 2u);
  EXPECT_EQ(h.stats().invalid_faces, 1u);
  ASSERT_EQ(h.faceCount(), 2u);
  EXPECT_EQ(h.inputFace(0), 1u);
  EXPECT_EQ(h.inputFace(1), 4u);
  EXPECT_EQ(h.edgeCount(), 5u);
}

TEST(Halfedge, UnreferencedVertexIsIsolated) {
  HalfedgeMesh h = HalfedgeMesh::build(meshOf(5, {{0, 1, 2, 3}}));
  expectValid(h);
  EXPECT_TRUE(h.isIsolated(4));
  EXPECT_FALSE(h.isBoundaryVertex(4));
  EXPECT_TRUE(h.vertexVertices(4).empty());
  EXPECT_TRUE(h.vertexFaces(4).empty());
  EXPECT_EQ(h.valence(4), 0u);
}

TEST(Halfedge, EmptyMeshBuilds) {
  HalfedgeMesh h = HalfedgeMesh::build(PolygonMesh{});
  expectValid(h);
  EXPECT_EQ(h.vertexCount(), 0u);
  EXPECT_EQ(h.halfedgeCount(), 0u);
}

// Random triangle soups over few vertices, so that books, bowties, flipped faces and degenerate
// faces all occur, checked against brute force over the input faces.
TEST(Halfedge, RandomSoupCirculatorsMatchBruteForce) {
  std::mt19937 rng(12111);
  for (int trial = 0; trial < 300; ++trial) {
    const uint32_t n = 4 + rng() % 12;
    const uint32_t faces = 1 + rng() % 40;
    PolygonMesh m;
    m.positions.resize(n);
    for (uint32_t f = 0; f < faces; ++f) {
      uint32_t k = (rng() % 5 == 0) ? 4 : 3;
      std::vector<uint32_t> face(k);
      for (auto& v : face) v = rng() % n;
      m.addFace(face);
    }
    HalfedgeMesh h = HalfedgeMesh::build(m);
    Status s = h.validate();
    ASSERT_TRUE(s.isOk()) << "trial " << trial << ": " << s.message();

    // Brute force: valid faces, faces per vertex, corners per undirected edge.
    std::vector<uint32_t> valid;
    std::vector<std::multiset<uint32_t>> faces_of(n);
    std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<uint32_t, uint32_t>>> edges;
    uint32_t degenerate = 0;
    for (uint32_t f = 0; f < m.faceCount(); ++f) {
      auto face = m.face(f);
      std::set<uint32_t> distinct(face.begin(), face.end());
      if (distinct.size() != face.size()) {
        ++degenerate;
        continue;
      }
      valid.push_back(f);
      for (size_t i = 0; i < face.size(); ++i) {
        uint32_t a = face[i], b = face[(i + 1) % face.size()];
        faces_of[a].insert(f);
        edges[{std::min(a, b), std::max(a, b)}].push_back({a, b});
      }
    }
    EXPECT_EQ(h.stats().degenerate_faces, degenerate);
    ASSERT_EQ(h.faceCount(), valid.size());
    uint32_t nonmanifold = 0, inconsistent = 0;
    size_t structure_edges = 0;
    for (const auto& [key, runs] : edges) {
      nonmanifold += runs.size() > 2;
      bool paired = false;
      for (size_t j = 1; j < runs.size() && !paired; ++j) paired = runs[j].first == runs[0].second;
      inconsistent += runs.size() == 2 && !paired;
      structure_edges += runs.size() - (paired ? 1 : 0);
    }
    EXPECT_EQ(h.stats().nonmanifold_edges, nonmanifold);
    EXPECT_EQ(h.stats().inconsistent_edges, inconsistent);
    EXPECT_EQ(h.edgeCount(), structure_edges);

    // Vertex-face circulators over all copies of an input vertex visit exactly its faces, once.
    std::vector<std::multiset<uint32_t>> seen(n);
    for (uint32_t v = 0; v < h.vertexCount(); ++v)
      for (uint32_t f : h.vertexFaces(v)) seen[h.inputVertex(v)].insert(h.inputFace(f));
    for (uint32_t v = 0; v < n; ++v) EXPECT_EQ(seen[v], faces_of[v]) << "trial " << trial;
    // Face circulators give back the input faces, and face-face neighbours share an edge.
    for (uint32_t f = 0; f < h.faceCount(); ++f) {
      std::vector<uint32_t> got;
      for (uint32_t v : h.faceVertices(f)) got.push_back(h.inputVertex(v));
      auto in = m.face(h.inputFace(f));
      EXPECT_EQ(got, std::vector<uint32_t>(in.begin(), in.end()));
      for (uint32_t g : h.faceFaces(f)) {
        auto other = m.face(h.inputFace(g));
        size_t shared = 0;
        for (uint32_t v : in) shared += std::count(other.begin(), other.end(), v);
        EXPECT_GE(shared, 2u);
      }
    }
    // Vertex-vertex circulators visit neighbours of the input vertex only.
    for (uint32_t v = 0; v < h.vertexCount(); ++v)
      for (uint32_t w : h.vertexVertices(v)) {
        uint32_t a = h.inputVertex(v), b = h.inputVertex(w);
        EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)}));
      }
  }
}

// On a closed manifold (a subdivided torus grid) every vertex is interior, its ring holds all
// its neighbours exactly once, and the halfedge ids of each ring are ccw-consistent:
// rotateCw undoes rotateCcw.
TEST(Halfedge, TorusRingsAreCompleteAndInvertible) {
  const uint32_t nu = 7, nv = 5;
  PolygonMesh m;
  m.positions.resize(nu * nv);
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
               d = i * nv + (j + 1) % nv;
      m.addFace({a, b, c});
      m.addFace({a, c, d});
    }
  HalfedgeMesh h = HalfedgeMesh::build(m);
  expectValid(h);
  EXPECT_TRUE(h.boundaryLoops().empty());
  EXPECT_EQ(h.edgeCount(), 3u * nu * nv);
  for (uint32_t v = 0; v < h.vertexCount(); ++v) {
    EXPECT_EQ(h.valence(v), 6u);
    std::vector<uint32_t> n = collect(h.vertexVertices(v));
    EXPECT_EQ(std::set<uint32_t>(n.begin(), n.end()).size(), 6u);
    for (uint32_t e : h.outgoingHalfedges(v)) EXPECT_EQ(h.rotateCw(h.rotateCcw(e)), e);
  }
}

}  // namespace
}  // namespace tessera

// Tests for topology analysis — seed 000 "Polygonal Meshes": manifold rules, closedness,
// orientability (the Möbius strip), Euler V − E + F + H = 2(1 − g). Hand-drawn fixtures with
// exact counts, the non-manifold cases, random soups against brute force, and random
// subdivisions of closed meshes that must keep χ and the genus.
#include "tessera/mesh/topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "tessera/mesh/halfedge.h"

namespace tessera {
namespace {

PolygonMesh meshOf(size_t vertices, std::initializer_list<std::vector<uint32_t>> faces) {
  PolygonMesh m;
  m.positions.resize(vertices);
  for (const auto& f : faces) m.addFace(std::span<const uint32_t>(f));
  return m;
}

// A strip of n quads around a circle; with `twist` the last quad is glued back turned over.
//
//   t0---t1---t2-- … --t(n-1)---t0        twist:  … --t(n-1)---b0
//   |    |    |          |      |                      |       |
//   b0---b1---b2-- … --b(n-1)---b0                 … --b(n-1)---t0
PolygonMesh makeStrip(uint32_t n, bool twist) {
  PolygonMesh m;
  m.positions.resize(2 * n);
  for (uint32_t i = 0; i < n; ++i) {
    float a = 6.2831853f * float(i) / float(n), half = 0.5f * a;
    // Top and bottom of a band whose cross-section turns by π (twist) or not at all.
    float w = twist ? std::cos(half) : 0.0f, h = twist ? std::sin(half) : 1.0f;
    for (int side = 0; side < 2; ++side) {
      float s = side == 0 ? 0.3f : -0.3f;
      float r = 1 + s * w;
      m.positions[2 * i + side] = {r * std::cos(a), r * std::sin(a), s * h};
    }
  }
  auto t = [](uint32_t i) { return 2 * i; };
  auto b = [](uint32_t i) { return 2 * i + 1; };
  for (uint32_t i = 0; i + 1 < n; ++i) m.addFace({t(i), b(i), b(i + 1), t(i + 1)});
  if (twist)
    m.addFace({t(n - 1), b(n - 1), t(0), b(0)});
  else
    m.addFace({t(n - 1), b(n - 1), b(0), t(0)});
  return m;
}

// u × v grid on a torus, two triangles per cell, counter-clockwise.
PolygonMesh makeTorus(uint32_t nu, uint32_t nv, uint32_t first_vertex = 0) {
  PolygonMesh m;
  m.positions.resize(first_vertex + nu * nv);
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
               d = i * nv + (j + 1) % nv;
      a += first_vertex, b += first_vertex, c += first_vertex, d += first_vertex;
      m.addFace({a, b, c});
      m.addFace({a, c, d});
    }
  return m;
}

const PolygonMesh kTetrahedron = meshOf(4, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}});

TEST(Topology, TetrahedronIsAClosedSphere) {
  TopologyReport r = analyzeTopology(kTetrahedron);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.edges, 6u);
  EXPECT_EQ(r.faces, 4u);
  EXPECT_EQ(r.triangles, 4u);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.orientable);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.euler, 2);
  EXPECT_EQ(r.genus, 0);
}

//   3-------2     one quad (0 1 2 3) and a vertex 4 no face uses:
//   |       |     V = 5 (4 referenced), E = 4, F = 1, one hole, χ = 1, genus 0,
//   |       |  4  triangles = 2 (a quad counts as two)
//   0-------1
TEST(Topology, OpenQuadWithUnreferencedVertex) {
  TopologyReport r = analyzeTopology(meshOf(5, {{0, 1, 2, 3}}));
  EXPECT_EQ(r.vertices, 5u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.edges, 4u);
  EXPECT_EQ(r.triangles, 2u);
  EXPECT_EQ(r.boundary_edges, 4u);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_TRUE(r.manifold);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.euler, 1);
  EXPECT_EQ(r.genus, 0);
}

// Torus grid: χ = 0, genus 1; two disjoint tori: two components, genus 2.
TEST(Topology, TorusHasGenusOne) {
  TopologyReport r = analyzeTopology(makeTorus(6, 4));
  EXPECT_EQ(r.edges, 3u * 24);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.euler, 0);
  EXPECT_EQ(r.genus, 1);

  PolygonMesh two = makeTorus(6, 4);
  PolygonMesh second = makeTorus(5, 3, uint32_t(two.vertexCount()));
  two.positions.resize(second.vertexCount());
  for (size_t f = 0; f < second.faceCount(); ++f) two.addFace(second.face(f));
  r = analyzeTopology(two);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.euler, 0);
  EXPECT_EQ(r.genus, 2);
}

// A torus with one face removed, and a cylinder (two loops): genus stays put as holes open.
TEST(Topology, HolesAreCountedAndKeepTheGenus) {
  PolygonMesh punctured;
  PolygonMesh torus = makeTorus(6, 4);
  punctured.positions = torus.positions;
  for (size_t f = 1; f < torus.faceCount(); ++f) punctured.addFace(torus.face(f));
  TopologyReport r = analyzeTopology(punctured);
  EXPECT_EQ(r.boundary_edges, 3u);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_EQ(r.euler, -1);
  EXPECT_EQ(r.genus, 1);

  r = analyzeTopology(makeStrip(8, false));
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_EQ(r.boundary_edges, 16u);
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.euler, 0);
  EXPECT_EQ(r.genus, 0);
}

TEST(Topology, MoebiusStripIsNotOrientable) {
  for (uint32_t n : {3u, 5u, 8u, 40u}) {
    PolygonMesh strip = makeStrip(n, true);
    TopologyReport r = analyzeTopology(strip);
    EXPECT_EQ(r.vertices, 2u * n);
    EXPECT_EQ(r.edges, 3u * n);
    EXPECT_EQ(r.faces, n);
    EXPECT_EQ(r.boundary_edges, 2u * n);
    EXPECT_EQ(r.boundary_loops, 1u) << "the strip's single edge runs twice around";
    EXPECT_TRUE(r.manifold);
    EXPECT_FALSE(r.orientable);
    EXPECT_FALSE(r.oriented);
    EXPECT_EQ(r.euler, 0);
    EXPECT_EQ(r.genus, -1);
    // The halfedge structure still builds: it cuts the one twisted edge.
    HalfedgeMesh h = HalfedgeMesh::build(strip);
    EXPECT_TRUE(h.validate().isOk());
    EXPECT_EQ(h.stats().inconsistent_edges, 1u);
  }
}

// Book: three triangles on the spine 0-1 (see halfedge_test.cpp). Cut at the spine, each page
// is its own triangle with its own loop.
TEST(Topology, BookIsNonManifoldAndHasNoGenus) {
  TopologyReport r = analyzeTopology(meshOf(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  EXPECT_EQ(r.edges, 7u);
  EXPECT_EQ(r.boundary_edges, 6u);
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  EXPECT_EQ(r.nonmanifold_vertices, 2u);
  EXPECT_EQ(r.boundary_loops, 3u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.euler, 1);
  EXPECT_EQ(r.genus, -1);
}

// Two tetrahedra sharing vertex 0: closed surfaces, but vertex 0 is non-manifold.
TEST(Topology, BowtieVertexIsNonManifold) {
  TopologyReport r = analyzeTopology(meshOf(
      7, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 5, 4}, {0, 4, 6}, {4, 5, 6}, {5, 0, 6}}));
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.euler, 3);  // 7 − 12 + 8
  EXPECT_EQ(r.genus, -1);

  //   2         4
  //   | \     / |     two triangles touching at 0: one vertex, two holes on the cut surface
  //   |  0 ---  |     (0 1 2) and (0 3 4)
  //   | /     \ |
  //   1         3
  r = analyzeTopology(meshOf(5, {{0, 1, 2}, {0, 3, 4}}));
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_EQ(r.components, 1u);
}

//   3-------2
//   | \  B  |   A = (0 1 3), B = (1 3 2): both run 1 -> 3. The surface is a manifold disk and
//   |  \    |   orientable (flip B), but not oriented as given.
//   | A  \  |
//   0-------1
TEST(Topology, FlippedNeighbourIsOrientableButNotOriented) {
  TopologyReport r = analyzeTopology(meshOf(4, {{0, 1, 3}, {1, 3, 2}}));
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.orientable);
  EXPECT_FALSE(r.oriented);
  EXPECT_EQ(r.inconsistent_edges, 1u);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);
  EXPECT_EQ(r.genus, 0);

  // A tetrahedron with one face flipped is still a sphere.
  r = analyzeTopology(meshOf(4, {{0, 2, 1}, {0, 1, 3}, {1, 3, 2}, {2, 0, 3}}));
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.orientable);
  EXPECT_EQ(r.inconsistent_edges, 3u);
  EXPECT_EQ(r.genus, 0);
}

TEST(Topology, DegenerateFacesAreSkippedButCounted) {
  // (0 0 1) and (2 1 2) repeat a vertex; (0 1 7) names a missing vertex.
  TopologyReport r = analyzeTopology(meshOf(4, {{0, 1, 2}, {0, 0, 1}, {2, 1, 2}, {0, 1, 7}}));
  EXPECT_EQ(r.faces, 4u);
  EXPECT_EQ(r.triangles, 4u);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_EQ(r.invalid_faces, 1u);
  EXPECT_EQ(r.edges, 3u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.euler, 1);
  EXPECT_EQ(r.boundary_loops, 1u);
}

TEST(Topology, EmptyMesh) {
  TopologyReport r = analyzeTopology(PolygonMesh{});
  EXPECT_EQ(r.vertices, 0u);
  EXPECT_EQ(r.components, 0u);
  EXPECT_EQ(r.euler, 0);
  EXPECT_EQ(r.genus, 0);
}

// Brute-force reference: maps and breadth-first searches over the valid faces.
struct Reference {
  uint64_t edges = 0, boundary_edges = 0, nonmanifold_edges = 0, nonmanifold_vertices = 0;
  uint64_t components = 0, referenced = 0, inconsistent = 0;
  bool orientable = true;
};

Reference bruteForce(const PolygonMesh& m) {
  Reference ref;
  const size_t n = m.vertexCount();
  std::vector<std::vector<uint32_t>> faces;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    auto face = m.face(f);
    std::set<uint32_t> distinct(face.begin(), face.end());
    bool in_range = std::all_of(face.begin(), face.end(), [&](uint32_t v) { return v < n; });
    if (face.size() >= 3 && in_range && distinct.size() == face.size())
      faces.emplace_back(face.begin(), face.end());
  }
  // edge -> (face, runs from min to max)
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<uint32_t, bool>>> edges;
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (size_t i = 0; i < faces[f].size(); ++i) {
      uint32_t a = faces[f][i], b = faces[f][(i + 1) % faces[f].size()];
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, a < b});
    }
  ref.edges = edges.size();
  std::set<uint32_t> on_bad_edge;
  for (const auto& [e, fs] : edges) {
    ref.boundary_edges += fs.size() == 1;
    if (fs.size() > 2) {
      ++ref.nonmanifold_edges;
      on_bad_edge.insert(e.first);
      on_bad_edge.insert(e.second);
    }
    ref.inconsistent += fs.size() == 2 && fs[0].second == fs[1].second;
  }
  // Components over vertices by depth-first search.
  std::vector<std::vector<uint32_t>> vertex_faces(n);
  for (uint32_t f = 0; f < faces.size(); ++f)
    for (uint32_t v : faces[f]) vertex_faces[v].push_back(f);
  std::vector<int> seen(n, 0);
  for (uint32_t s = 0; s < n; ++s) {
    if (vertex_faces[s].empty() || seen[s]) continue;
    ++ref.components;
    std::vector<uint32_t> stack{s};
    seen[s] = 1;
    while (!stack.empty()) {
      uint32_t v = stack.back();
      stack.pop_back();
      for (uint32_t f : vertex_faces[v])
        for (uint32_t w : faces[f])
          if (!seen[w]) seen[w] = 1, stack.push_back(w);
    }
  }
  for (uint32_t v = 0; v < n; ++v) ref.referenced += !vertex_faces[v].empty();
  // Fans: faces at v joined through edges (v, w) with exactly two faces.
  for (uint32_t v = 0; v < n; ++v) {
    if (vertex_faces[v].empty()) continue;
    std::map<uint32_t, int> fan;
    int fans = 0;
    for (uint32_t f0 : vertex_faces[v]) {
      if (fan.count(f0)) continue;
      ++fans;
      std::vector<uint32_t> stack{f0};
      fan[f0] = fans;
      while (!stack.empty()) {
        uint32_t f = stack.back();
        stack.pop_back();
        const auto& face = faces[f];
        size_t i = std::find(face.begin(), face.end(), v) - face.begin(), k = face.size();
        for (uint32_t w : {face[(i + 1) % k], face[(i + k - 1) % k]}) {  // v's neighbours in f
          auto it = edges.find({std::min(v, w), std::max(v, w)});
          if (it->second.size() != 2) continue;
          for (auto [g, dir] : it->second)
            if (!fan.count(g)) fan[g] = fans, stack.push_back(g);
        }
      }
    }
    ref.nonmanifold_vertices += fans > 1 || on_bad_edge.count(v);
  }
  // Two-colouring of faces across two-face edges: "flip" labels must be consistent.
  std::vector<int> flip(faces.size(), -1);
  for (uint32_t s = 0; s < faces.size(); ++s) {
    if (flip[s] >= 0) continue;
    flip[s] = 0;
    std::vector<uint32_t> stack{s};
    while (!stack.empty()) {
      uint32_t f = stack.back();
      stack.pop_back();
      for (size_t i = 0; i < faces[f].size(); ++i) {
        uint32_t a = faces[f][i], b = faces[f][(i + 1) % faces[f].size()];
        const auto& fs = edges[{std::min(a, b), std::max(a, b)}];
        if (fs.size() != 2) continue;
        auto [g, gdir] = fs[0].first == f ? fs[1] : fs[0];
        bool fdir = a < b;
        int want = flip[f] ^ (fdir == gdir ? 1 : 0);
        if (flip[g] < 0)
          flip[g] = want, stack.push_back(g);
        else if (flip[g] != want)
          ref.orientable = false;
      }
    }
  }
  return ref;
}

TEST(Topology, RandomSoupsMatchBruteForce) {
  std::mt19937 rng(4242);
  for (int trial = 0; trial < 400; ++trial) {
    const uint32_t n = 3 + rng() % 14;
    PolygonMesh m;
    m.positions.resize(n);
    const uint32_t faces = rng() % 30;
    for (uint32_t f = 0; f < faces; ++f) {
      std::vector<uint32_t> face(3 + (rng() % 6 == 0));
      for (auto& v : face) v = rng() % n;
      m.addFace(face);
    }
    TopologyReport r = analyzeTopology(m);
    Reference ref = bruteForce(m);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    EXPECT_EQ(r.edges, ref.edges);
    EXPECT_EQ(r.boundary_edges, ref.boundary_edges);
    EXPECT_EQ(r.nonmanifold_edges, ref.nonmanifold_edges);
    EXPECT_EQ(r.nonmanifold_vertices, ref.nonmanifold_vertices);
    EXPECT_EQ(r.components, ref.components);
    EXPECT_EQ(r.unreferenced_vertices, n - ref.referenced);
    EXPECT_EQ(r.inconsistent_edges, ref.inconsistent);
    EXPECT_EQ(r.orientable, ref.orientable);
    EXPECT_EQ(r.euler, int64_t(ref.referenced) - int64_t(ref.edges) +
                           int64_t(m.faceCount() - r.degenerate_faces - r.invalid_faces));
    // Where the mesh is a manifold oriented as given, the halfedge structure is the surface
    // itself: its boundary loops are the holes.
    HalfedgeMesh h = HalfedgeMesh::build(m);
    if (r.manifold && r.oriented) {
      EXPECT_EQ(r.boundary_loops, h.boundaryLoops().size());
      EXPECT_EQ(r.genus, (2 * int64_t(r.components) - r.euler - int64_t(r.boundary_loops)) / 2);
    }
    if (!r.manifold || !r.orientable) {
      EXPECT_EQ(r.genus, -1);
    }
  }
}

// Random 1→3 face splits and edge splits (2 faces → 4) keep a closed surface's χ and genus.
TEST(Topology, EulerCharacteristicSurvivesRandomSubdivision) {
  std::mt19937 rng(777);
  struct Case {
    PolygonMesh mesh;
    int64_t genus;
  };
  std::vector<Case> cases = {{kTetrahedron, 0}, {makeTorus(5, 4), 1}};
  for (Case& c : cases) {
    std::vector<std::array<uint32_t, 3>> tris;
    for (size_t f = 0; f < c.mesh.faceCount(); ++f)
      tris.push_back({c.mesh.face(f)[0], c.mesh.face(f)[1], c.mesh.face(f)[2]});
    uint32_t vertices = uint32_t(c.mesh.vertexCount());
    for (int step = 0; step < 300; ++step) {
      size_t t = rng() % tris.size();
      auto [a, b, cc] = tris[t];
      uint32_t m = vertices++;
      if (rng() % 2) {  // split the face at an inner point
        tris[t] = {a, b, m};
        tris.push_back({b, cc, m});
        tris.push_back({cc, a, m});
      } else {  // split edge a-b and both faces on it
        size_t u = 0;
        while (u < tris.size()) {
          const auto& x = tris[u];
          bool has = false;
          for (int i = 0; i < 3; ++i) has |= x[i] == b && x[(i + 1) % 3] == a;
          if (has) break;
          ++u;
        }
        ASSERT_LT(u, tris.size());
        auto y = tris[u];
        while (!(y[0] == b && y[1] == a)) y = {y[1], y[2], y[0]};
        tris[t] = {a, m, cc};
        tris.push_back({m, b, cc});
        tris[u] = {b, m, y[2]};
        tris.push_back({m, a, y[2]});
      }
      if (step % 50 == 49) {
        PolygonMesh mesh;
        mesh.positions.resize(vertices);
        for (const auto& x : tris) mesh.addFace({x[0], x[1], x[2]});
        TopologyReport r = analyzeTopology(mesh);
        EXPECT_EQ(r.euler, 2 - 2 * c.genus);
        EXPECT_EQ(r.genus, c.genus);
        EXPECT_TRUE(r.closed);
        EXPECT_TRUE(r.oriented);
        EXPECT_EQ(3 * r.faces, 2 * r.edges);  // closed triangle mesh: 3F = 2E
        HalfedgeMesh h = HalfedgeMesh::build(mesh);
        EXPECT_TRUE(h.validate().isOk());
        EXPECT_EQ(h.edgeCount(), r.edges);
        EXPECT_EQ(h.vertexCount(), r.vertices);
      }
    }
  }
}

}  // namespace
}  // namespace tessera

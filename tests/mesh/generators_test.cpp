// Tests for seed 000 "Platonic Solids" and "Basic Primitives" (tessera/mesh/generators.h).
//
// The topology checks are written here from scratch (std::set of undirected edges, a map of
// directed edges, a BFS orientation) so they do not share code with the library's own topology
// analysis.
#include "tessera/mesh/generators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <string>
#include <vector>

namespace tessera {
namespace {

using Faces = std::vector<std::vector<uint32_t>>;

Faces facesOf(const PolygonMesh& m) {
  Faces f;
  for (size_t i = 0; i < m.faceCount(); ++i) {
    auto s = m.face(i);
    f.emplace_back(s.begin(), s.end());
  }
  return f;
}
Faces facesOf(const TriangleMesh& m) {
  Faces f;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    f.push_back({m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]});
  return f;
}

struct Topology {
  size_t vertices = 0;  // referenced
  size_t edges = 0;
  size_t faces = 0;
  size_t boundary_edges = 0;
  size_t boundary_loops = 0;
  bool manifold_edges = true;  // every edge in one or two faces
  bool consistent = true;      // every interior edge used once in each direction
  bool orientable = true;      // some choice of face flips makes it consistent
  long euler() const { return long(vertices) - long(edges) + long(faces); }
};

// Independent reference: edges from a std::set, boundary loops by union-find over boundary
// edges, orientability by BFS assigning each face a sign.
Topology analyze(const Faces& faces) {
  Topology t;
  t.faces = faces.size();
  std::set<uint32_t> used;
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<size_t, bool>>> edge_faces;
  for (size_t f = 0; f < faces.size(); ++f) {
    for (size_t k = 0; k < faces[f].size(); ++k) {
      uint32_t a = faces[f][k], b = faces[f][(k + 1) % faces[f].size()];
      used.insert(a);
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back({f, a < b});
    }
  }
  t.vertices = used.size();
  t.edges = edge_faces.size();

  std::map<uint32_t, uint32_t> parent;
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<std::vector<std::pair<size_t, bool>>> adj(faces.size());  // (face, same dir)
  for (const auto& [e, fs] : edge_faces) {
    if (fs.size() == 1) {
      ++t.boundary_edges;
      for (uint32_t v : {e.first, e.second})
        if (!parent.count(v)) parent[v] = v;
      parent[find(e.first)] = find(e.second);
    }
    if (fs.size() > 2) t.manifold_edges = false;
    if (fs.size() == 2) {
      bool same = fs[0].second == fs[1].second;
      if (same) t.consistent = false;
      adj[fs[0].first].push_back({fs[1].first, same});
      adj[fs[1].first].push_back({fs[0].first, same});
    }
  }
  for (const auto& [v, p] : parent)
    if (find(v) == v) ++t.boundary_loops;

  std::vector<int> sign(faces.size(), 0);
  for (size_t s = 0; s < faces.size(); ++s) {
    if (sign[s]) continue;
    sign[s] = 1;
    std::queue<size_t> q;
    q.push(s);
    while (!q.empty()) {
      size_t f = q.front();
      q.pop();
      for (auto [g, same] : adj[f]) {
        int want = same ? -sign[f] : sign[f];  // same direction: one of them must flip
        if (!sign[g]) {
          sign[g] = want;
          q.push(g);
        } else if (sign[g] != want) {
          t.orientable = false;
        }
      }
    }
  }
  return t;
}

void expectClosedOrientedManifold(const Topology& t) {
  EXPECT_TRUE(t.manifold_edges);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_TRUE(t.consistent);
  EXPECT_TRUE(t.orientable);
}

Vec3d d(const Vec3f& v) {
  return vecCast<double>(v);
}

Vec3d newell(const std::vector<Vec3f>& pos, const std::vector<uint32_t>& face) {
  Vec3d n{};
  for (size_t k = 0; k < face.size(); ++k)
    n += cross(d(pos[face[k]]), d(pos[face[(k + 1) % face.size()]]));
  return n * 0.5;
}
Vec3d centroid(const std::vector<Vec3f>& pos, const std::vector<uint32_t>& face) {
  Vec3d c{};
  for (uint32_t v : face) c += d(pos[v]);
  return c / double(face.size());
}
// Signed volume by the divergence theorem: positive iff faces are oriented outward.
double signedVolume(const std::vector<Vec3f>& pos, const Faces& faces) {
  double vol = 0;
  for (const auto& f : faces) vol += dot(centroid(pos, f), newell(pos, f)) / 3;
  return vol;
}

struct Solid {
  int p, q;
  size_t v, e, f;
};
const Solid kSolids[] = {
    {3, 3, 4, 6, 4}, {3, 4, 6, 12, 8}, {4, 3, 8, 12, 6}, {3, 5, 12, 30, 20}, {5, 3, 20, 30, 12}};

TEST(PlatonicSolid, CountsMatchTheSchlafliSymbol) {
  for (const Solid& s : kSolids) {
    SCOPED_TRACE(testing::Message() << "{" << s.p << "," << s.q << "}");
    auto m = platonicSolid(s.p, s.q);
    ASSERT_TRUE(m) << m.error();
    Faces faces = facesOf(*m);
    Topology t = analyze(faces);
    EXPECT_EQ(t.vertices, s.v);
    EXPECT_EQ(m->vertexCount(), s.v);
    EXPECT_EQ(t.edges, s.e);
    EXPECT_EQ(t.faces, s.f);
    EXPECT_EQ(t.euler(), 2);
    expectClosedOrientedManifold(t);
    for (const auto& f : faces) EXPECT_EQ(f.size(), size_t(s.p));
    std::vector<int> valence(m->vertexCount(), 0);
    for (const auto& f : faces)
      for (uint32_t v : f) ++valence[v];
    for (int q : valence) EXPECT_EQ(q, s.q);
  }
}

TEST(PlatonicSolid, FacesAreRegularPlanarAndOutward) {
  for (const Solid& s : kSolids) {
    SCOPED_TRACE(testing::Message() << "{" << s.p << "," << s.q << "}");
    auto m = platonicSolid(s.p, s.q);
    ASSERT_TRUE(m);
    const auto& pos = m->positions;
    for (const Vec3f& p : pos) EXPECT_NEAR(length(d(p)), 1.0, 1e-6);
    double edge = distance(d(pos[m->face(0)[0]]), d(pos[m->face(0)[1]]));
    Faces faces = facesOf(*m);
    for (const auto& f : faces) {
      Vec3d n = normalize(newell(pos, f)), c = centroid(pos, f);
      EXPECT_GT(dot(n, c), 0.1) << "face points inward";
      for (size_t k = 0; k < f.size(); ++k) {
        Vec3d a = d(pos[f[k]]), b = d(pos[f[(k + 1) % f.size()]]);
        EXPECT_NEAR(distance(a, b), edge, 1e-6);                       // equal edges
        EXPECT_NEAR(dot(n, a - c), 0.0, 1e-6);                         // planar
        EXPECT_NEAR(distance(a, c), distance(d(pos[f[0]]), c), 1e-6);  // on one circle: regular
        // Convex corner turning counter-clockwise about the outward normal.
        Vec3d nb = d(pos[f[(k + 2) % f.size()]]);
        EXPECT_GT(dot(cross(b - a, nb - b), n), 0);
      }
    }
    EXPECT_GT(signedVolume(pos, faces), 0);
    for (size_t v = 0; v < pos.size(); ++v)
      EXPECT_NEAR(dot(d(m->normals[v]), d(pos[v])), 1.0, 1e-6);
  }
}

TEST(PlatonicSolid, RejectsSymbolsThatAreNotSolidsAndSaysWhy) {
  for (auto [p, q] : {std::pair{4, 4}, {6, 3}, {3, 6}, {2, 5}, {5, 2}, {4, 5}}) {
    auto m = platonicSolid(p, q);
    ASSERT_FALSE(m) << p << "," << q;
    EXPECT_NE(m.error().find("2/p + 2/q > 1"), std::string::npos) << m.error();
    EXPECT_NE(m.error().find("{" + std::to_string(p) + "," + std::to_string(q) + "}"),
              std::string::npos)
        << m.error();
  }
  EXPECT_NE(platonicSolid(4, 4).error().find("2/4 + 2/4 = 1"), std::string::npos);
  EXPECT_NE(platonicSolid(6, 3).error().find("= 1"), std::string::npos);
  EXPECT_NE(platonicSolid(4, 5).error().find("= 0.9"), std::string::npos);
  EXPECT_NE(platonicSolid(2, 5).error().find("p = 2 < 3"), std::string::npos);
  EXPECT_NE(platonicSolid(2, 5).error().find("= 1.4"), std::string::npos);
  EXPECT_FALSE(platonicDual(4, 4));
}

TEST(PlatonicDual, IsTheSolidWithTheSwappedSymbol) {
  for (const Solid& s : kSolids) {
    SCOPED_TRACE(testing::Message() << "dual of {" << s.p << "," << s.q << "}");
    auto primal = platonicSolid(s.p, s.q);
    auto dual = platonicDual(s.p, s.q);
    ASSERT_TRUE(dual) << dual.error();
    Faces faces = facesOf(*dual);
    Topology t = analyze(faces);
    EXPECT_EQ(t.vertices, s.f);
    EXPECT_EQ(t.edges, s.e);
    EXPECT_EQ(t.faces, s.v);
    expectClosedOrientedManifold(t);
    for (const auto& f : faces) EXPECT_EQ(f.size(), size_t(s.q));
    const auto& pos = dual->positions;
    for (const Vec3f& p : pos) EXPECT_NEAR(length(d(p)), 1.0, 1e-6);
    EXPECT_GT(signedVolume(pos, faces), 0);
    // Dual face v is the polar plane of primal vertex v: its normal is along v and every dual
    // vertex points to a primal face centre.
    for (size_t v = 0; v < faces.size(); ++v) {
      Vec3d n = normalize(newell(pos, faces[v]));
      EXPECT_NEAR(dot(n, d(primal->positions[v])), 1.0, 1e-6);
      double edge = distance(d(pos[faces[v][0]]), d(pos[faces[v][1]]));
      for (size_t k = 0; k < faces[v].size(); ++k)
        EXPECT_NEAR(distance(d(pos[faces[v][k]]), d(pos[faces[v][(k + 1) % faces[v].size()]])),
                    edge, 1e-6);
    }
    for (size_t f = 0; f < primal->faceCount(); ++f) {
      auto pf = facesOf(*primal)[f];
      EXPECT_NEAR(dot(normalize(centroid(primal->positions, pf)), d(pos[f])), 1.0, 1e-6);
    }
  }
}

TEST(PolarDual, TwiceGivesBackTheSolid) {
  for (const Solid& s : kSolids) {
    auto primal = platonicSolid(s.p, s.q);
    auto dual = polarDual(*primal);
    ASSERT_TRUE(dual);
    auto back = polarDual(*dual);
    ASSERT_TRUE(back);
    ASSERT_EQ(back->vertexCount(), primal->vertexCount());
    for (size_t v = 0; v < primal->vertexCount(); ++v)
      EXPECT_NEAR(distance(d(back->positions[v]), d(primal->positions[v])), 0.0, 1e-5);
  }
}

TEST(PolarDual, RejectsASolidNotAroundTheOrigin) {
  auto cube = box({4, -1, -1}, {6, 1, 1});
  ASSERT_TRUE(cube);
  auto dual = polarDual(*cube);
  ASSERT_FALSE(dual);
  EXPECT_NE(dual.error().find("origin"), std::string::npos) << dual.error();
  PolygonMesh open = *box({-1, -1, -1}, {1, 1, 1});
  open.offsets.pop_back();  // drop the last face
  open.indices.resize(open.offsets.back());
  auto dual2 = polarDual(open);
  ASSERT_FALSE(dual2);
  EXPECT_NE(dual2.error().find("open"), std::string::npos) << dual2.error();
}

// Checks common to convex closed primitives: outward faces and vertex normals as seen from an
// interior point, unit normals, one uv and (if any) one normal per corner.
void expectOutwardFromInteriorPoint(const TriangleMesh& m, Vec3d inside) {
  Faces faces = facesOf(m);
  for (const auto& f : faces) {
    Vec3d n = newell(m.positions, f);
    EXPECT_GT(dot(n, centroid(m.positions, f) - inside), 0) << "face points inward";
  }
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_NEAR(length(d(m.normals[v])), 1.0, 1e-6);
    EXPECT_GT(dot(d(m.normals[v]), d(m.positions[v]) - inside), 0) << "vertex " << v;
  }
  EXPECT_EQ(m.corner_uvs.size(), m.indices.size());
  if (!m.corner_normals.empty()) {
    EXPECT_EQ(m.corner_normals.size(), m.indices.size());
    for (size_t c = 0; c < m.indices.size(); ++c) {
      EXPECT_NEAR(length(d(m.corner_normals[c])), 1.0, 1e-6);
      // A corner normal points to the same side as its face.
      size_t t = c / 3;
      EXPECT_GT(dot(d(m.corner_normals[c]), newell(m.positions, faces[t])), 0);
    }
  }
  EXPECT_GT(signedVolume(m.positions, faces), 0);
}

TEST(Primitives, SphereIsAClosedGenusZeroSurfaceWithOnePolePerEnd) {
  auto m = sphere(2.0f, 16, 8);
  ASSERT_TRUE(m) << m.error();
  Topology t = analyze(facesOf(*m));
  EXPECT_EQ(t.vertices, 16u * 7 + 2);
  EXPECT_EQ(t.faces, 2u * 16 * 7);
  EXPECT_EQ(t.euler(), 2);
  expectClosedOrientedManifold(t);
  for (const Vec3f& p : m->positions) EXPECT_NEAR(length(d(p)), 2.0, 1e-5);
  expectOutwardFromInteriorPoint(*m, {0, 0, 0});
  for (size_t v = 0; v < m->positions.size(); ++v)
    EXPECT_NEAR(distance(d(m->normals[v]) * 2.0, d(m->positions[v])), 0.0, 1e-5);
  // The smallest sphere: two stacks make a bipyramid.
  auto b = sphere(1.0f, 3, 2);
  ASSERT_TRUE(b);
  EXPECT_EQ(analyze(facesOf(*b)).euler(), 2);
}

TEST(Primitives, SphereUvsRunOnceAroundWithoutWrapping) {
  auto m = sphere(1.0f, 8, 4);
  ASSERT_TRUE(m);
  for (size_t t = 0; t < m->triangleCount(); ++t) {
    float lo = 2, hi = -1;
    for (int k = 0; k < 3; ++k) {
      Vec2f uv = m->corner_uvs[3 * t + k];
      EXPECT_GE(uv.x, 0.0f);
      EXPECT_LE(uv.x, 1.0f);
      lo = std::min(lo, uv.x), hi = std::max(hi, uv.x);
    }
    EXPECT_LE(hi - lo, 1.0f / 8 + 1e-6f) << "triangle " << t << " spans the seam";
  }
}

TEST(Primitives, CylinderWithCapsIsClosedAndWithoutIsATube) {
  auto closed = cylinder(1.0f, -1.0f, 2.0f, 12, 3, true);
  ASSERT_TRUE(closed) << closed.error();
  Topology t = analyze(facesOf(*closed));
  EXPECT_EQ(t.vertices, 12u * 4 + 2);
  EXPECT_EQ(t.euler(), 2);
  expectClosedOrientedManifold(t);
  expectOutwardFromInteriorPoint(*closed, {0, 0, 0.5});

  auto tube = cylinder(1.0f, -1.0f, 2.0f, 12, 3, false);
  ASSERT_TRUE(tube);
  Topology u = analyze(facesOf(*tube));
  EXPECT_EQ(u.euler(), 0);
  EXPECT_EQ(u.boundary_loops, 2u);
  EXPECT_EQ(u.boundary_edges, 24u);
  EXPECT_TRUE(u.consistent);
}

TEST(Primitives, ConeAndFrustumAreClosedWithCaps) {
  auto c = cone(0.5f, 0.0f, 2.0f, 10, 2, true);
  ASSERT_TRUE(c) << c.error();
  Topology t = analyze(facesOf(*c));
  EXPECT_EQ(t.vertices, 1u + 10 * 2 + 1);
  EXPECT_EQ(t.euler(), 2);
  expectClosedOrientedManifold(t);
  expectOutwardFromInteriorPoint(*c, {0, 0, 1.5});
  // Points lie on the seed's cone x² + y² = tan²α z².
  for (const Vec3f& p : c->positions) {
    if (p.x == 0 && p.y == 0) continue;  // apex or cap centre
    EXPECT_NEAR(std::hypot(p.x, p.y), std::tan(0.5) * p.z, 1e-5);
  }

  auto f = cone(0.5f, 1.0f, 2.0f, 10, 1, true);
  ASSERT_TRUE(f);
  Topology tf = analyze(facesOf(*f));
  EXPECT_EQ(tf.euler(), 2);
  expectClosedOrientedManifold(tf);
  expectOutwardFromInteriorPoint(*f, {0, 0, 1.5});

  auto open = coneWithRadius(1.0f, 2.0f, 10, 1, false);
  ASSERT_TRUE(open);
  Topology to = analyze(facesOf(*open));
  EXPECT_EQ(to.euler(), 1);  // a disk
  EXPECT_EQ(to.boundary_loops, 1u);
  EXPECT_NEAR(std::hypot(open->positions[1].x, open->positions[1].y), 1.0, 1e-5);
}

TEST(Primitives, TorusHasGenusOne) {
  auto m = torus(3.0f, 1.0f, 24, 12);
  ASSERT_TRUE(m) << m.error();
  Faces faces = facesOf(*m);
  Topology t = analyze(faces);
  EXPECT_EQ(t.vertices, 24u * 12);
  EXPECT_EQ(t.edges, 3u * 24 * 12);
  EXPECT_EQ(t.euler(), 0);  // genus (2 − χ)/2 = 1
  expectClosedOrientedManifold(t);
  auto ringCentre = [](Vec3d p) {
    double r = std::hypot(p.x, p.y);
    return Vec3d{3 * p.x / r, 3 * p.y / r, 0};
  };
  for (size_t v = 0; v < m->positions.size(); ++v) {
    Vec3d p = d(m->positions[v]);
    EXPECT_NEAR(distance(p, ringCentre(p)), 1.0, 1e-5);
    EXPECT_NEAR(distance(d(m->normals[v]), p - ringCentre(p)), 0.0, 1e-5);
  }
  for (const auto& f : faces) {
    Vec3d c = centroid(m->positions, f);
    EXPECT_GT(dot(newell(m->positions, f), c - ringCentre(c)), 0);
  }
  EXPECT_GT(signedVolume(m->positions, faces), 0);
  EXPECT_EQ(m->corner_uvs.size(), m->indices.size());
}

TEST(Primitives, BoxAndParallelepipedAreOutwardHexahedra) {
  auto b = box({-1, -2, -3}, {1, 2, 3});
  ASSERT_TRUE(b) << b.error();
  Faces faces = facesOf(*b);
  Topology t = analyze(faces);
  EXPECT_EQ(t.vertices, 8u);
  EXPECT_EQ(t.edges, 12u);
  EXPECT_EQ(t.faces, 6u);
  expectClosedOrientedManifold(t);
  EXPECT_NEAR(signedVolume(b->positions, faces), 2.0 * 4 * 6, 1e-4);
  for (size_t f = 0; f < b->faceCount(); ++f)
    for (size_t k = 0; k < 4; ++k)
      EXPECT_NEAR(dot(d(b->corner_normals[4 * f + k]), normalize(newell(b->positions, faces[f]))),
                  1.0, 1e-6);

  // Left-handed edge vectors still give outward faces.
  auto skew = parallelepiped({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0.5f, 1, 0});
  ASSERT_TRUE(skew);
  Faces sf = facesOf(*skew);
  expectClosedOrientedManifold(analyze(sf));
  EXPECT_NEAR(signedVolume(skew->positions, sf), 1.0, 1e-5);

  auto flat = parallelepiped({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0});
  ASSERT_FALSE(flat);
  EXPECT_NE(flat.error().find("coplanar"), std::string::npos) << flat.error();
  auto inverted = box({1, 0, 0}, {0, 1, 1});
  ASSERT_FALSE(inverted);
  EXPECT_NE(inverted.error().find("min < max"), std::string::npos);
}

TEST(Primitives, SlabBoxCornersSatisfyTheSeedsInequalitiesWithEquality) {
  std::array<Vec3f, 3> n = {Vec3f{1, 0, 0}, Vec3f{1, 1, 0}, Vec3f{0, 0.5f, 2}};
  Vec3f a{0, -1, 1}, b{2, 1, 3};
  auto m = slabBox(n, a, b);
  ASSERT_TRUE(m) << m.error();
  Faces faces = facesOf(*m);
  expectClosedOrientedManifold(analyze(faces));
  for (const Vec3f& p : m->positions)
    for (int i = 0; i < 3; ++i) {
      double s = dot(d(n[i]), d(p));
      EXPECT_TRUE(std::abs(s - a[i]) < 1e-5 || std::abs(s - b[i]) < 1e-5) << s;
    }
  // Volume = Π (b_i − a_i) / |det N|.
  double det = dot(d(n[0]), cross(d(n[1]), d(n[2])));
  EXPECT_NEAR(signedVolume(m->positions, faces), 2.0 * 2 * 2 / std::abs(det), 1e-4);
  auto bad = slabBox({Vec3f{1, 0, 0}, Vec3f{0, 1, 0}, Vec3f{1, 1, 0}}, a, b);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("coplanar"), std::string::npos);
}

TEST(Primitives, GeodesicSphereSubdividesTheIcosahedron) {
  for (int n = 0; n <= 3; ++n) {
    auto m = geodesicSphere(1.5f, n);
    ASSERT_TRUE(m) << m.error();
    Topology t = analyze(facesOf(*m));
    size_t pow4 = size_t(1) << (2 * n);
    EXPECT_EQ(t.vertices, 10 * pow4 + 2);
    EXPECT_EQ(t.faces, 20 * pow4);
    EXPECT_EQ(t.euler(), 2);
    expectClosedOrientedManifold(t);
    for (const Vec3f& p : m->positions) EXPECT_NEAR(length(d(p)), 1.5, 1e-5);
    expectOutwardFromInteriorPoint(*m, {0, 0, 0});
  }
}

TEST(Primitives, MoebiusStripIsNonOrientableWithOneBoundaryLoop) {
  for (int width : {1, 3}) {
    auto m = moebiusStrip(2.0f, 0.5f, 20, width);
    ASSERT_TRUE(m) << m.error();
    Topology t = analyze(facesOf(*m));
    EXPECT_EQ(t.euler(), 0);
    EXPECT_TRUE(t.manifold_edges);
    EXPECT_EQ(t.boundary_loops, 1u);
    EXPECT_EQ(t.boundary_edges, 40u);
    EXPECT_FALSE(t.orientable);
    EXPECT_EQ(m->corner_normals.size(), m->indices.size());
    for (const Vec3f& n : m->normals) EXPECT_NEAR(length(d(n)), 1.0, 1e-6);
  }
  // The same grid glued without the twist is an orientable annulus (the check can tell).
  auto tube = cylinder(1.0f, 0.0f, 1.0f, 20, 1, false);
  EXPECT_TRUE(analyze(facesOf(*tube)).orientable);
}

TEST(Primitives, BadParametersNameTheParameterAndValue) {
  auto expectError = [](const auto& result, const std::string& text) {
    ASSERT_FALSE(result);
    EXPECT_NE(result.error().find(text), std::string::npos) << result.error();
  };
  expectError(sphere(1, 2, 8), "sphere: slices = 2, needs at least 3");
  expectError(sphere(1, 8, 1), "stacks = 1");
  expectError(sphere(-1, 8, 8), "radius = -1");
  expectError(sphere(std::nanf(""), 8, 8), "radius = nan");
  expectError(sphere(1, 1 << 20, 1 << 20), "limit");
  expectError(cylinder(1, 1, 1, 8, 1, true), "h0 < h1");
  expectError(cylinder(0, 0, 1, 8, 1, true), "radius = 0");
  expectError(cylinder(1, 0, 1, 8, 0, true), "stacks = 0");
  expectError(cone(2.0f, 0, 1, 8, 1, true), "half_angle = 2");
  expectError(cone(0.5f, -1, 1, 8, 1, true), "0 ≤ h0 < h1");
  expectError(torus(1, 2, 8, 8), "minor_radius = 2");
  expectError(torus(3, 1, 2, 8), "major_segments = 2");
  expectError(torus(3, 1, 8, 2), "minor_segments = 2");
  expectError(geodesicSphere(1, 11), "subdivisions = 11");
  expectError(geodesicSphere(INFINITY, 1), "radius = inf");
  expectError(moebiusStrip(1, 2, 10, 1), "half_width = 2");
  expectError(moebiusStrip(2, 1, 2, 1), "segments = 2");
  expectError(box({0, 0, std::nanf("")}, {1, 1, 1}), "min = (0, 0, nan)");
}

}  // namespace
}  // namespace tessera

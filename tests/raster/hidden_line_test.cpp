// Tests of Appel's visible-line algorithm (src/tessera/raster/hidden_line.cpp): hand-counted
// edges of a cube seen at a corner and of two overlapping quads, and the QI of points sampled
// along every drawn edge (solids, open surfaces, random interpenetrating solids, a ground grid
// cut by the view) against a brute-force reference that casts a ray in world space from the
// eye to the point and counts the occluding faces it passes through. APPEL_DEBUG=1 lists the
// samples that disagree.
#include "tessera/raster/hidden_line.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <random>

#include "hsr_scenes.h"

namespace tessera {
namespace {

using test::HsrTestScene;

HsrTestScene cubeScene(CullMode cull) {
  HsrTestScene s;
  s.name = "cube";
  test::addMesh(s, triangulate(box({-1, -1, -1}, {1, 1, 1}).value()), {}, {0.8f, 0.8f, 0.8f, 1},
                cull);
  test::defaultLights(s);
  // In the (+, +, +) octant but off the diagonal, so no two vertices project onto each other:
  // three front faces, a hexagonal silhouette.
  s.camera = test::hsrCamera({3.2f, 2.6f, 4.4f}, {0, 0, 0}, 160, 120);
  return s;
}

std::map<uint32_t, std::vector<HiddenLineSegment>> piecesByEdge(const HiddenLineResult& r) {
  std::map<uint32_t, std::vector<HiddenLineSegment>> m;
  for (const HiddenLineSegment& s : r.pieces) m[s.edge].push_back(s);
  return m;
}

// Möller–Trumbore in double: the segment o + t d, t ∈ (0, 1), crosses the triangle.
bool segmentHits(const Vec3d& o, const Vec3d& d, const Vec3f w[3], double t_max) {
  const Vec3d a{w[0].x, w[0].y, w[0].z}, b{w[1].x, w[1].y, w[1].z}, c{w[2].x, w[2].y, w[2].z};
  const Vec3d e1 = b - a, e2 = c - a, p = cross(d, e2);
  const double det = dot(e1, p);
  if (det == 0) return false;
  const double inv = 1 / det;
  const Vec3d s = o - a;
  const double u = dot(s, p) * inv;
  if (u <= 0 || u >= 1) return false;
  const Vec3d q = cross(s, e1);
  const double v = dot(d, q) * inv;
  if (v <= 0 || u + v >= 1) return false;
  const double t = dot(e2, q) * inv;
  return t > 1e-9 && t < t_max;
}

// The reference QI of the point at screen parameter s on edge e: front faces (any faces, two
// sided) other than the edge's own crossed by the segment from the eye to the point. The screen
// parameter maps to the world parameter through 1/z, which is linear on the screen.
int rayCastQi(const HsrScene& scene, const HiddenLineEdge& e, double s, bool two_sided = false) {
  const Vec3d eye{scene.eye.x, scene.eye.y, scene.eye.z};
  const Vec3d dir{scene.view_dir.x, scene.view_dir.y, scene.view_dir.z};
  const Vec3d a{e.world_a.x, e.world_a.y, e.world_a.z}, b{e.world_b.x, e.world_b.y, e.world_b.z};
  const double q0 = 1 / dot(a - eye, dir), q1 = 1 / dot(b - eye, dir);
  const double t3 = s * q1 / ((1 - s) * q0 + s * q1);
  const Vec3d p = a + (b - a) * t3;
  int qi = 0;
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    const HsrTriangle& tri = scene.triangles[t];
    if ((!two_sided && !tri.front_facing) || t == e.tri0 || t == e.tri1) continue;
    qi += segmentHits(eye, p - eye, tri.world, 1 - 1e-6);
  }
  return qi;
}

TEST(Appel, CubeSeenAtACornerShowsNineEdges) {
  // With back faces kept: 12 drawn edges (the 6 face diagonals are flat), the 6 of the
  // silhouette hexagon are contours; the 3 edges at the near corner and the hexagon are
  // visible, the 3 at the far corner go behind one front face each (QI 1).
  const HsrScene scene = cubeScene(CullMode::kNone).build();
  const HiddenLineResult r = appelHiddenLines(scene);
  EXPECT_EQ(r.stats.vertices, 8u);
  EXPECT_EQ(r.stats.edges, 18u);
  EXPECT_EQ(r.stats.drawn_edges, 12u);
  EXPECT_EQ(r.stats.contour_edges, 6u);
  EXPECT_EQ(r.stats.inconsistencies, 0u);
  EXPECT_EQ(r.stats.seeds, 1u);
  int visible = 0, hidden = 0;
  for (const auto& [edge, pieces] : piecesByEdge(r)) {
    ASSERT_EQ(pieces.size(), 1u) << edge;  // no QI change inside any edge
    if (pieces[0].qi == 0) ++visible;
    if (pieces[0].qi == 1) {
      ++hidden;
      EXPECT_FALSE(r.edges[edge].contour);
    }
  }
  EXPECT_EQ(visible, 9);
  EXPECT_EQ(hidden, 3);
  EXPECT_EQ(r.visible.size(), 9u);

  // Back faces culled, as the renderer draws a closed solid: the far corner's edges are gone
  // and the silhouette consists of unshared front-facing edges — the same nine lines.
  const HiddenLineResult c = appelHiddenLines(cubeScene(CullMode::kBack).build());
  EXPECT_EQ(c.stats.drawn_edges, 9u);
  EXPECT_EQ(c.stats.contour_edges, 6u);
  EXPECT_EQ(c.visible.size(), 9u);
  for (const HiddenLineSegment& s : c.pieces) EXPECT_EQ(s.qi, 0);
}

TEST(Appel, EdgeBehindAQuadIsCutAtItsContour) {
  // Orthographic view down −z. The back square [−2, 2]² (z = −1) has its top and bottom edges
  // pass behind the taller front quad [−1, 1] × [−3, 3] (z = 0): each is visible on
  // t ∈ [0, ¼] and [¾, 1], QI 1 between. 4 + 2 + 2·2 visible segments.
  HsrTestScene s;
  TriangleMesh back, front;
  back.positions = {{-2, -2, -1}, {2, -2, -1}, {2, 2, -1}, {-2, 2, -1}};
  back.indices = {0, 1, 2, 0, 2, 3};
  front.positions = {{-1, -3, 0}, {1, -3, 0}, {1, 3, 0}, {-1, 3, 0}};
  front.indices = {0, 1, 2, 0, 2, 3};
  test::addMesh(s, std::move(back), {}, {0.5f, 0.5f, 0.5f, 1}, CullMode::kNone);
  test::addMesh(s, std::move(front), {}, {0.9f, 0.5f, 0.5f, 1}, CullMode::kNone);
  test::defaultLights(s);
  s.camera = Camera::orthographic(-4, 4, -4, 4, 0.1f, 100);
  s.camera.lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  s.camera.setImageSize(100, 100);
  const HsrScene scene = s.build();
  const HiddenLineResult r = appelHiddenLines(scene);
  EXPECT_EQ(r.stats.drawn_edges, 8u);
  EXPECT_EQ(r.stats.contour_edges, 8u);
  EXPECT_EQ(r.stats.inconsistencies, 0u);
  // The back square's top and bottom edges, and its diagonal (not drawn, but QI travels along
  // it too), each pass behind the front quad's left and right edges.
  EXPECT_EQ(r.stats.crossings, 6u);
  EXPECT_EQ(r.visible.size(), 10u);
  int hidden = 0;
  for (const HiddenLineSegment& p : r.pieces) {
    if (p.qi == 0) continue;
    ++hidden;
    EXPECT_EQ(p.qi, 1);
    EXPECT_EQ(r.edges[p.edge].object, 0u);
    EXPECT_NEAR(p.t0, 0.25, 1e-5);
    EXPECT_NEAR(p.t1, 0.75, 1e-5);
    EXPECT_NEAR(std::abs(p.b.x - p.a.x), 25.0, 1e-3);  // 2 units of 8 over 100 pixels
  }
  EXPECT_EQ(hidden, 2);
}

struct Agreement {
  uint64_t samples = 0, hidden = 0, wrong_visibility = 0, wrong_qi = 0;
};

// Samples about one per pixel along every drawn edge inside the image (never at its ends),
// each compared with the ray-cast reference.
Agreement compareWithRayCasting(const HsrScene& scene, const HiddenLineResult& r, bool two_sided,
                                const char* name) {
  Agreement a;
  for (const auto& [edge, pieces] : piecesByEdge(r)) {
    const HiddenLineEdge& e = r.edges[edge];
    const double len = std::hypot(double(e.b.x - e.a.x), double(e.b.y - e.a.y));
    const int n = std::max(3, int(len));
    for (int k = 0; k < n; ++k) {
      const double s = (k + 0.5) / n;
      const double x = e.a.x + s * (e.b.x - e.a.x), y = e.a.y + s * (e.b.y - e.a.y);
      if (x < 0.5 || y < 0.5 || x > scene.width - 0.5 || y > scene.height - 0.5)
        continue;  // QI is computed on the image only
      int qi = -1;
      for (const HiddenLineSegment& p : pieces)
        if (s >= p.t0 && s <= p.t1) qi = p.qi;
      EXPECT_GE(qi, 0) << name << " edge " << edge << " s " << s;
      const int ref = rayCastQi(scene, e, s, two_sided);
      ++a.samples;
      a.hidden += ref > 0;
      a.wrong_visibility += (qi == 0) != (ref == 0);
      a.wrong_qi += qi != ref;
      if (qi != ref && std::getenv("APPEL_DEBUG"))
        std::printf("%s edge %u obj %u s %.3f qi %d ref %d contour %d\n", name, edge, e.object, s,
                    qi, ref, int(e.contour));
    }
  }
  std::printf(
      "[ appel ] %-12s %5llu drawn edges, %4llu contour, %6llu samples (%5llu hidden): "
      "%llu differ in visibility, %llu in QI; %.2f ms\n",
      name, (unsigned long long)r.stats.drawn_edges, (unsigned long long)r.stats.contour_edges,
      (unsigned long long)a.samples, (unsigned long long)a.hidden,
      (unsigned long long)a.wrong_visibility, (unsigned long long)a.wrong_qi, r.stats.ms);
  return a;
}

TEST(Appel, AgreesWithRayCastingAlongEveryEdgeOfTheSolids) {
  // The torus and the solids rest in the ground slab: their lower edges go behind its top face
  // by piercing it, the event besides contour crossings.
  const HsrScene scene = test::solidsScene().build();
  const HiddenLineResult r = appelHiddenLines(scene);
  EXPECT_EQ(r.stats.inconsistencies, 0u);
  const Agreement a = compareWithRayCasting(scene, r, false, "solids");
  EXPECT_GT(a.hidden, a.samples / 20);  // the scene does hide edges behind others
  // Samples lie half a pixel or more from the crossings, where the float screen positions and
  // the world-space ray could disagree; allow one in two hundred (none differ today).
  EXPECT_LE(a.wrong_visibility, a.samples / 200);
  EXPECT_LE(a.wrong_qi, a.samples / 200);
}

TEST(Appel, TwoSidedOpenSurfacesAgreeWithRayCasting) {
  // Single triangles and bars seen from either side: every face occludes, folds hide by 2.
  HiddenLineOptions o;
  o.two_sided = true;
  for (const HsrTestScene& ts : {test::intersectingScene(), test::cyclicScene()}) {
    const HsrScene scene = ts.build();
    const HiddenLineResult r = appelHiddenLines(scene, o);
    EXPECT_EQ(r.stats.inconsistencies, 0u) << ts.name;
    const Agreement a = compareWithRayCasting(scene, r, true, ts.name.c_str());
    EXPECT_GT(a.hidden, 0u) << ts.name;
    EXPECT_LE(a.wrong_qi, a.samples / 200) << ts.name;
  }
}

TEST(Appel, RandomInterpenetratingSolidsAgreeWithRayCasting) {
  std::mt19937 rng(12111);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f), r(0.4f, 0.9f);
  for (int trial = 0; trial < 4; ++trial) {
    HsrTestScene s;
    for (int k = 0; k < 6; ++k) {
      const Vec3f at{u(rng), u(rng), u(rng)};
      if (k % 2 == 0) {
        const float h = r(rng);
        test::addMesh(s, triangulate(box(at - Vec3f{h, h, h}, at + Vec3f{h, 0.7f * h, h}).value()),
                      {}, {0.7f, 0.7f, 0.7f, 1});
      } else {
        test::addMesh(s, sphere(r(rng), 12, 6).value(), test::placed(at), {0.7f, 0.7f, 0.7f, 1});
      }
    }
    test::defaultLights(s);
    s.camera = test::hsrCamera({u(rng) + 2, u(rng) + 3, 7}, {0, 0, 0}, 160, 120);
    const HsrScene scene = s.build();
    const HiddenLineResult res = appelHiddenLines(scene);
    const Agreement a = compareWithRayCasting(scene, res, false, "random");
    EXPECT_EQ(res.stats.inconsistencies, 0u) << trial;
    EXPECT_LE(a.wrong_qi, a.samples / 200) << trial;
  }
}

TEST(Appel, TrianglesOutsideTheViewDoNotMisleadPropagation) {
  // A ground grid reaching far outside the image (and behind the eye), with solids on and
  // through it: buildHsrScene drops the grid cells wholly outside the view and cuts those
  // crossing the near plane. Their neighbours' edges become contours of the scene that is
  // left; the on-screen lines must still be the ray caster's.
  HsrTestScene s;
  TriangleMesh grid;
  const int n = 24;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      grid.positions.push_back({-24.0f + 2.0f * float(i), 0, -24.0f + 2.0f * float(j)});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      grid.indices.insert(grid.indices.end(), {a, c, b, b, c, d});
    }
  test::addMesh(s, std::move(grid), {}, {0.8f, 0.8f, 0.8f, 1}, CullMode::kNone);
  test::addMesh(s, triangulate(box({-1.3f, -0.5f, -1.1f}, {0.9f, 1.2f, 0.7f}).value()), {},
                {0.7f, 0.4f, 0.4f, 1});
  test::addMesh(s, sphere(1.1f, 16, 8).value(), test::placed({2.4f, 0.6f, -1.5f}),
                {0.4f, 0.7f, 0.4f, 1});
  test::addMesh(s, triangulate(box({-5.1f, -1, -6.3f}, {-2.7f, 2.5f, -3.1f}).value()), {},
                {0.4f, 0.4f, 0.7f, 1});
  test::defaultLights(s);
  s.camera = test::hsrCamera({1.5f, 3.5f, 6}, {0, 0.5f, -1}, 160, 120);
  const HsrScene scene = s.build();
  ASSERT_LT(scene.triangles.size(), size_t(2 * n * n + 12 + 2 * 16 * 8 + 12));  // some dropped
  const HiddenLineResult r = appelHiddenLines(scene);
  EXPECT_EQ(r.stats.inconsistencies, 0u);
  const Agreement a = compareWithRayCasting(scene, r, false, "grid");
  EXPECT_GT(a.hidden, 0u);
  EXPECT_LE(a.wrong_qi, a.samples / 200);
}

TEST(Appel, BoxesRestingOnTheGroundShowAllTheirVisibleEdges) {
  // Boxes standing exactly on the top face y = 0 of a ground slab, turned about y so their
  // bottom corners stay at y = 0 exactly, seen from above-front, one partly behind another.
  // Their bottom corners lie in the ground's plane, where q_edge − q_ground is rounding noise
  // of either sign: the brute force at such a corner (within the tolerance: not behind the
  // ground) and the piercing test along an edge ending there must agree, or every edge QI is
  // propagated to from that corner is off by one (the default scene's tetrahedron and box lost
  // most of their visible edges that way).
  HsrTestScene s;
  test::addMesh(s, triangulate(box({-7, -0.4f, -5}, {7, 0, 4}).value()), {},
                {0.8f, 0.8f, 0.75f, 1});
  struct Spec {
    Vec3f at;
    float yaw_degrees;
    Vec3f half;  // half width, height, half depth
  };
  const Spec specs[] = {
      {{-4.2f, 0, 0.6f}, 0, {0.8f, 1.3f, 0.6f}},   {{-1.6f, 0, -0.8f}, 25, {0.7f, 0.9f, 0.9f}},
      {{-1.1f, 0, 1.6f}, 60, {0.4f, 0.5f, 0.4f}},  {{1.5f, 0, 0.2f}, 75, {1.0f, 0.7f, 0.5f}},
      {{4.1f, 0, -1.2f}, 110, {0.6f, 1.6f, 0.6f}}, {{3.6f, 0, 1.9f}, 145, {0.9f, 0.4f, 0.3f}}};
  for (const Spec& b : specs) {
    const float c = std::cos(b.yaw_degrees * std::numbers::pi_v<float> / 180);
    const float sn = std::sin(b.yaw_degrees * std::numbers::pi_v<float> / 180);
    const Transform t{Mat3f::fromRows({c, 0, sn}, {0, 1, 0}, {-sn, 0, c}), 1, b.at};
    const PolygonMesh solid =
        box({-b.half.x, 0, -b.half.z}, {b.half.x, b.half.y, b.half.z}).value();
    test::addMesh(s, triangulate(solid), t, {0.7f, 0.5f, 0.3f, 1});
  }
  test::defaultLights(s);
  s.camera = test::hsrCamera({1.2f, 5.5f, 9.5f}, {0, 0.4f, 0}, 320, 200);
  const HsrScene scene = s.build();
  const HiddenLineResult r = appelHiddenLines(scene);
  EXPECT_EQ(r.stats.inconsistencies, 0u);
  const Agreement a = compareWithRayCasting(scene, r, false, "resting");
  EXPECT_GT(a.hidden, 0u);
  EXPECT_EQ(a.wrong_visibility, 0u);
  EXPECT_EQ(a.wrong_qi, 0u);
  for (const HiddenLineSegment& p : r.pieces) EXPECT_GE(p.qi, 0) << p.edge;
}

TEST(Appel, HiddenPiecesHavePositiveQiAndVisibleOnesNone) {
  const HsrScene scene = test::solidsScene().build();
  const HiddenLineResult r = appelHiddenLines(scene);
  uint64_t hidden = 0;
  for (const HiddenLineSegment& p : r.pieces) {
    EXPECT_GE(p.qi, 0);
    if (p.t1 - p.t0 < 0.2f) continue;  // long pieces only: their middle is far from a crossing
    const int ref = rayCastQi(scene, r.edges[p.edge], 0.5 * (p.t0 + p.t1));
    if (ref > 0) {
      ++hidden;
      EXPECT_GE(p.qi, 1) << p.edge;
    } else {
      EXPECT_EQ(p.qi, 0) << p.edge;
    }
  }
  EXPECT_GT(hidden, 10u);
  for (const HiddenLineSegment& v : r.visible) EXPECT_EQ(v.qi, 0);
}

TEST(Appel, DrawsIntoAnImageAndAsSvg) {
  const HsrScene scene = cubeScene(CullMode::kNone).build();
  const HiddenLineResult r = appelHiddenLines(scene);
  const Image img = drawHiddenLines(r, scene.width, scene.height);
  ASSERT_EQ(img.width, scene.width);
  int black = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) black += img.at(x, y)[0] == 0;
  EXPECT_GT(black, 100);
  // The middle of a hidden edge is blank, and grey once hidden lines are shown.
  const HiddenLineSegment* hidden = nullptr;
  for (const HiddenLineSegment& p : r.pieces)
    if (p.qi > 0) hidden = &p;
  ASSERT_NE(hidden, nullptr);
  const int mx = int(std::floor(0.5f * (hidden->a.x + hidden->b.x)));
  const int my = int(std::floor(0.5f * (hidden->a.y + hidden->b.y)));
  EXPECT_EQ(img.at(mx, my)[0], 255);
  HiddenLineDrawOptions o;
  o.show_hidden = true;
  const Image with_hidden = drawHiddenLines(r, scene.width, scene.height, o);
  bool grey = false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) grey = grey || with_hidden.at(mx + dx, my + dy)[0] == 180;
  EXPECT_TRUE(grey);

  const std::string svg = hiddenLinesSvg(r, scene.width, scene.height);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), 'M'), 9);
  EXPECT_EQ(svg.find("stroke-dasharray"), std::string::npos);
  const std::string svg_hidden = hiddenLinesSvg(r, scene.width, scene.height, o);
  EXPECT_NE(svg_hidden.find("stroke-dasharray"), std::string::npos);
  EXPECT_EQ(std::count(svg_hidden.begin(), svg_hidden.end(), 'M'), 12);
}

TEST(Appel, EmptySceneHasNoLines) {
  HsrScene s;
  s.width = 4, s.height = 4;
  const HiddenLineResult r = appelHiddenLines(s);
  EXPECT_TRUE(r.edges.empty());
  EXPECT_TRUE(r.visible.empty());
  EXPECT_EQ(drawHiddenLines(r, 4, 4).at(1, 1)[0], 255);
}

}  // namespace
}  // namespace tessera

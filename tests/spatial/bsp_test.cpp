// Tests of the BSP tree (src/tessera/spatial/bsp.cpp; seed 004 slides 32–35, seed 000
// "Optimization structures"): the back-to-front order against an independent occlusion test on
// random polygon soups, area conservation, and hand-built cases (coplanar polygons, a plane
// through a vertex, slivers, degenerate and non-finite input).
//
// The order criterion. Fragment i drawn before fragment j is wrong exactly when i hides part of
// j: some ray from the eye meets i strictly before it meets j, over an area. `occludes(i, j, e)`
// decides that directly, independently of the tree: a ray from e can meet i before j only at a
// point x of j strictly on the far side of i's plane (a point on the eye's side, or on the plane,
// is reached before or at the plane); the ray e→x then crosses i's plane at
// x′ = e + (x − e)·f(e)/(f(e) − f(x)) (f the signed distance to i's plane), and i hides x iff
// x′ ∈ i. That part of j is convex, its central projection onto i's plane is convex, so i hides
// j iff the projection overlaps i — a 2D separating-axis test. Margins (1e-9 of the soup's
// size) ignore contact along shared edges and the tolerance of the sliver rule; the two plane
// tests (i wholly beyond j's plane, or j wholly on the eye's side of i's) are sufficient
// conditions used first to skip the projection.
#include "tessera/spatial/bsp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace tessera {
namespace {

constexpr double kTol = 1e-9;

// xorshift-style generator with a fixed seed, so every platform draws the same soups.
struct Rng {
  uint64_t s;
  explicit Rng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 1) {}
  uint64_t next() {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    return s;
  }
  double uniform(double a, double b) { return a + (b - a) * double(next() >> 11) * 0x1p-53; }
  Vec3d point(double r) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }
};

struct Soup {
  std::vector<Vec3d> vertices;
  std::vector<uint32_t> offsets{0};
  void add(std::initializer_list<Vec3d> poly) {
    vertices.insert(vertices.end(), poly.begin(), poly.end());
    offsets.push_back(uint32_t(vertices.size()));
  }
  size_t size() const { return offsets.size() - 1; }
};

double dyadic(double x) {
  return std::round(x * 64) / 64;
}

// Random triangles of many sizes, exactly planar parallelograms on a 1/64 grid, and a few
// families of exactly coplanar triangles (both facings) in axis planes.
Soup randomSoup(uint64_t seed, int count) {
  Rng rng(seed);
  Soup s;
  for (int k = 0; k < count; ++k) {
    const int kind = int(rng.next() % 4);
    const Vec3d c = rng.point(1.0);
    const double r = rng.uniform(0.05, 0.7);
    if (kind <= 1) {
      s.add({c + rng.point(r), c + rng.point(r), c + rng.point(r)});
    } else if (kind == 2) {
      const Vec3d a{dyadic(c.x), dyadic(c.y), dyadic(c.z)};
      const Vec3d u{dyadic(rng.uniform(-r, r)), dyadic(rng.uniform(-r, r)),
                    dyadic(rng.uniform(-r, r))};
      const Vec3d v{dyadic(rng.uniform(-r, r)), dyadic(rng.uniform(-r, r)),
                    dyadic(rng.uniform(-r, r))};
      if (lengthSquared(cross(u, v)) == 0) continue;
      s.add({a, a + u, a + u + v, a + v});
    } else {
      const double z = double(int(rng.next() % 5) - 2) * 0.25;
      const Vec3d a{c.x, c.y, z}, b{c.x + r, c.y, z}, d{c.x, c.y + r, z};
      if (rng.next() % 2) {
        s.add({a, b, d});
      } else {
        s.add({a, d, b});
      }
    }
  }
  return s;
}

struct Poly {
  std::vector<Vec3d> v;
  Vec3d n{0, 0, 0};  // unit (Newell)
  double d = 0;
};

Poly makePoly(std::span<const Vec3d> v) {
  Poly p;
  p.v.assign(v.begin(), v.end());
  for (size_t k = 0; k < v.size(); ++k) {
    const Vec3d& a = v[k];
    const Vec3d& b = v[(k + 1) % v.size()];
    p.n += Vec3d{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
  }
  p.n = normalize(p.n);
  for (const Vec3d& a : v) p.d += dot(p.n, a);
  p.d /= double(v.size());
  return p;
}

double polygonArea(std::span<const Vec3d> v) {
  Vec3d s{0, 0, 0};
  for (size_t k = 1; k + 1 < v.size(); ++k) s += cross(v[k] - v[0], v[k + 1] - v[0]);
  return 0.5 * length(s);
}

// Separating-axis test of two convex 2D polygons: true if they overlap by more than `margin`
// along every edge normal of both.
bool overlap2d(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b, double margin) {
  for (const std::vector<Vec2d>* p : {&a, &b}) {
    const std::vector<Vec2d>& q = *p;
    for (size_t k = 0; k < q.size(); ++k) {
      const Vec2d e = q[(k + 1) % q.size()] - q[k];
      const double len = length(e);
      if (len == 0) continue;
      const Vec2d axis{-e.y / len, e.x / len};
      double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
      for (const Vec2d& x : a) a0 = std::min(a0, dot(axis, x)), a1 = std::max(a1, dot(axis, x));
      for (const Vec2d& x : b) b0 = std::min(b0, dot(axis, x)), b1 = std::max(b1, dot(axis, x));
      if (a1 - b0 <= margin || b1 - a0 <= margin) return false;
    }
  }
  return true;
}

// i hides part of j from eye e (see the header comment).
bool occludes(const Poly& i, const Poly& j, const Vec3d& e) {
  double fe = dot(i.n, e) - i.d;
  if (std::fabs(fe) <= kTol) return false;  // the eye in i's plane: i has no area on screen
  const double sign = fe > 0 ? 1 : -1;
  fe *= sign;
  const auto f = [&](const Vec3d& x) { return sign * (dot(i.n, x) - i.d); };
  // Quick sufficient tests: j wholly on the eye's side of i's plane, or i wholly beyond j's.
  bool j_near = true;
  for (const Vec3d& x : j.v) j_near = j_near && f(x) >= -kTol;
  if (j_near) return false;
  const double fje = dot(j.n, e) - j.d;
  bool i_far = std::fabs(fje) > kTol;
  for (const Vec3d& x : i.v)
    i_far = i_far && (fje > 0 ? dot(j.n, x) - j.d <= kTol : dot(j.n, x) - j.d >= -kTol);
  if (i_far) return false;
  // The part of j strictly beyond i's plane (Sutherland–Hodgman against f ≤ −tol).
  std::vector<Vec3d> clipped;
  for (size_t k = 0; k < j.v.size(); ++k) {
    const Vec3d& a = j.v[k];
    const Vec3d& b = j.v[(k + 1) % j.v.size()];
    const double fa = f(a) + kTol, fb = f(b) + kTol;
    if (fa <= 0) clipped.push_back(a);
    if ((fa < 0) != (fb < 0) && fa != 0 && fb != 0)
      clipped.push_back(a + (b - a) * (fa / (fa - fb)));
  }
  if (clipped.size() < 3) return false;
  // Central projection onto i's plane, then 2D coordinates in it.
  const Vec3d u =
      normalize(std::fabs(i.n.x) < 0.6 ? cross(i.n, Vec3d{1, 0, 0}) : cross(i.n, Vec3d{0, 1, 0}));
  const Vec3d w = cross(i.n, u);
  std::vector<Vec2d> a2, b2;
  for (const Vec3d& x : i.v) a2.push_back({dot(u, x), dot(w, x)});
  for (const Vec3d& x : clipped) {
    const Vec3d xp = e + (x - e) * (fe / (fe - f(x)));
    b2.push_back({dot(u, xp), dot(w, xp)});
  }
  return overlap2d(a2, b2, kTol);
}

std::vector<Poly> fragmentPolys(const BspTree& t) {
  std::vector<Poly> p;
  for (const BspFragment& f : t.fragments) p.push_back(makePoly(t.fragmentVertices(f)));
  return p;
}

// Pairs (i before j) of the back-to-front order from e where i hides j.
uint64_t orderViolations(const BspTree& t, const std::vector<Poly>& polys, const Vec3d& e) {
  const std::vector<uint32_t> order = bspTraverse(t, BspViewer::at(e), BspOrder::kBackToFront);
  uint64_t bad = 0;
  for (size_t a = 0; a < order.size(); ++a)
    for (size_t b = a + 1; b < order.size(); ++b)
      bad += occludes(polys[order[a]], polys[order[b]], e);
  return bad;
}

BspTree build(const Soup& s, const BspOptions& o = {}) {
  Expected<BspTree> t = buildBsp(std::span<const Vec3d>(s.vertices), s.offsets, {}, o);
  EXPECT_TRUE(t.hasValue()) << t.error();
  return std::move(t).value();
}

TEST(Bsp, BackToFrontNeverPaintsOverANearerFragmentOnRandomSoups) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const Soup s = randomSoup(seed, 250);
    const BspTree t = build(s);
    ASSERT_GT(t.stats.splits, 0u);
    const std::vector<Poly> polys = fragmentPolys(t);
    Rng rng(seed + 100);
    for (int k = 0; k < 10; ++k) {
      // Eyes inside the soup and far outside it.
      const Vec3d e = k < 5 ? rng.point(1.2) : rng.point(1.0) * 6.0;
      EXPECT_EQ(orderViolations(t, polys, e), 0u) << "seed " << seed << " eye " << k;
    }
  }
}

TEST(Bsp, TheOcclusionCriterionSeesAWrongOrder) {
  // The independent test must catch a wrong order: two parallel squares seen along z.
  Soup s;
  s.add({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  s.add({{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}});
  const std::vector<Poly> p = {makePoly(std::span<const Vec3d>(s.vertices).subspan(0, 4)),
                               makePoly(std::span<const Vec3d>(s.vertices).subspan(4, 4))};
  const Vec3d eye{0.5, 0.5, 5};
  EXPECT_TRUE(occludes(p[1], p[0], eye));
  EXPECT_FALSE(occludes(p[0], p[1], eye));
  const BspTree t = build(s);
  const std::vector<uint32_t> order = bspTraverse(t, BspViewer::at(eye), BspOrder::kBackToFront);
  ASSERT_EQ(order.size(), 2u);
  EXPECT_EQ(t.fragments[order[0]].id, 0u);
  EXPECT_EQ(t.fragments[order[1]].id, 1u);
}

TEST(Bsp, TheCriterionFindsViolationsInTheWrongOrder) {
  // Front to back painted as if it were back to front must fail the criterion on a soup: the
  // test above is not vacuous.
  const Soup s = randomSoup(9, 120);
  const BspTree t = build(s);
  const std::vector<Poly> polys = fragmentPolys(t);
  const Vec3d e{0.3, -0.2, 4};
  const std::vector<uint32_t> ftb = bspTraverse(t, BspViewer::at(e), BspOrder::kFrontToBack);
  uint64_t bad = 0;
  for (size_t a = 0; a < ftb.size(); ++a)
    for (size_t b = a + 1; b < ftb.size(); ++b) bad += occludes(polys[ftb[a]], polys[ftb[b]], e);
  EXPECT_GT(bad, 20u);
}

TEST(Bsp, FragmentsKeepTheInputArea) {
  for (uint64_t seed : {4u, 5u, 6u, 7u}) {
    const Soup s = randomSoup(seed, 300);
    const BspTree t = build(s);
    std::vector<double> in(s.size()), out(s.size(), 0.0);
    for (size_t i = 0; i < s.size(); ++i)
      in[i] = polygonArea(std::span<const Vec3d>(s.vertices)
                              .subspan(s.offsets[i], s.offsets[i + 1] - s.offsets[i]));
    for (const BspFragment& f : t.fragments) {
      const double a = polygonArea(t.fragmentVertices(f));
      EXPECT_GT(a, 0.0);
      out[f.polygon] += a;
    }
    double total_in = 0, total_out = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      EXPECT_NEAR(out[i], in[i], 1e-12 + 1e-9 * in[i]) << "polygon " << i;
      total_in += in[i], total_out += out[i];
    }
    EXPECT_NEAR(total_out, total_in, 1e-9 * total_in);
    EXPECT_EQ(t.stats.fragments, s.size() - t.stats.degenerate_skipped + t.stats.splits);
    EXPECT_LE(t.stats.depth, t.stats.nodes);
  }
}

TEST(Bsp, EveryFragmentIsVisitedOnceInBothOrders) {
  const Soup s = randomSoup(8, 200);
  const BspTree t = build(s);
  for (const Vec3d& e : {Vec3d{0.1, 0.2, 0.3}, Vec3d{5, -4, 3}}) {
    const std::vector<uint32_t> btf = bspTraverse(t, BspViewer::at(e), BspOrder::kBackToFront);
    const std::vector<uint32_t> ftb = bspTraverse(t, BspViewer::at(e), BspOrder::kFrontToBack);
    ASSERT_EQ(btf.size(), t.fragments.size());
    ASSERT_EQ(ftb.size(), t.fragments.size());
    std::vector<int> seen(t.fragments.size(), 0);
    for (uint32_t f : btf) ++seen[f];
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
    // Front to back is back to front reversed, node by node (a node's own fragments are
    // coplanar, their order among themselves is free).
    std::vector<uint32_t> nb, nf;
    for (uint32_t f : btf)
      if (nb.empty() || nb.back() != t.fragments[f].node) nb.push_back(t.fragments[f].node);
    for (uint32_t f : ftb)
      if (nf.empty() || nf.back() != t.fragments[f].node) nf.push_back(t.fragments[f].node);
    std::reverse(nf.begin(), nf.end());
    EXPECT_EQ(nb, nf);
  }
}

TEST(Bsp, MoreCandidatesSplitLess) {
  uint64_t one = 0, five = 0;
  for (uint64_t seed = 10; seed < 16; ++seed) {
    const Soup s = randomSoup(seed, 200);
    BspOptions o1;
    o1.candidates = 1;
    one += build(s, o1).stats.splits;
    five += build(s).stats.splits;
  }
  EXPECT_LT(five, one);
}

TEST(Bsp, CoplanarPolygonsShareTheirNodeWhicheverWayTheyFace) {
  Soup s;
  s.add({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  s.add({{2, 0, 0}, {2, 1, 0}, {3, 0, 0}});  // facing down
  s.add({{-1, -1, 0}, {-0.5, -1, 0}, {-0.5, -0.5, 0}, {-1, -0.5, 0}});
  const BspTree t = build(s);
  EXPECT_EQ(t.stats.nodes, 1u);
  EXPECT_EQ(t.stats.fragments, 3u);
  EXPECT_EQ(t.stats.splits, 0u);
  ASSERT_EQ(t.nodes.size(), 1u);
  EXPECT_EQ(t.nodes[0].fragment_count, 3u);
  EXPECT_EQ(t.stats.depth, 1u);
}

TEST(Bsp, APlaneThroughAVertexCutsThereWithoutASliver) {
  // The splitter (first, candidates = 1) is the square in z = 0; the triangle in y = 0 has its
  // vertex (0, 0, 0) exactly on that plane and the others on either side:
  //
  //        z
  //        |  (1,0,1)
  //        | /|
  //  ------*--+------ z = 0      two triangles sharing (0,0,0) and the cut point (1,0,0)
  //        | \|
  //        |  (1,0,-1)
  Soup s;
  s.add({{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}});
  s.add({{0, 0, 0}, {1, 0, 1}, {1, 0, -1}});
  BspOptions o;
  o.candidates = 1;
  const BspTree t = build(s, o);
  EXPECT_EQ(t.stats.splits, 1u);
  EXPECT_EQ(t.stats.slivers_avoided, 0u);
  ASSERT_EQ(t.stats.fragments, 3u);
  int pieces = 0;
  for (const BspFragment& f : t.fragments) {
    if (f.polygon != 1) continue;
    ++pieces;
    const std::span<const Vec3d> v = t.fragmentVertices(f);
    ASSERT_EQ(v.size(), 3u);
    EXPECT_NE(std::find(v.begin(), v.end(), Vec3d{0, 0, 0}), v.end());
    EXPECT_NE(std::find(v.begin(), v.end(), Vec3d{1, 0, 0}), v.end());
    EXPECT_DOUBLE_EQ(polygonArea(v), 0.5);
    ASSERT_NE(f.cut, kBspNone);
    EXPECT_EQ(t.cuts[f.cut].node, t.root);
    EXPECT_EQ(t.cuts[f.cut].parent, kBspNone);
    // The side in the history is the subtree the fragment sits in.
    const BspNode& root = t.nodes[t.root];
    EXPECT_EQ(t.cuts[f.cut].side > 0 ? root.front : root.back, f.node);
  }
  EXPECT_EQ(pieces, 2);

  // A quad with two opposite vertices on the plane splits along its diagonal.
  Soup q;
  q.add({{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}});
  q.add({{0, 0, 0}, {1, 0, -1}, {2, 0, 0}, {1, 0, 1}});
  const BspTree tq = build(q, o);
  EXPECT_EQ(tq.stats.splits, 1u);
  for (const BspFragment& f : tq.fragments)
    if (f.polygon == 1) {
      EXPECT_EQ(f.vertex_count, 3u);
    }
}

TEST(Bsp, ASliverIsNotCutOff) {
  // The triangle's first vertex is 1e-30 above the splitter's plane: exactly it spans the
  // plane, but the front piece would have ~1e-30 of its area. It goes to the back whole.
  Soup s;
  s.add({{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}});
  s.add({{0, 0, 1e-30}, {1, 0, -1}, {1, 1, -1}});
  BspOptions o;
  o.candidates = 1;
  const BspTree t = build(s, o);
  EXPECT_EQ(t.stats.splits, 0u);
  EXPECT_EQ(t.stats.slivers_avoided, 1u);
  ASSERT_EQ(t.stats.fragments, 2u);
  const BspNode& root = t.nodes[t.root];
  ASSERT_NE(root.back, kBspNone);
  EXPECT_EQ(root.front, kBspNone);
  EXPECT_EQ(t.fragments[t.nodes[root.back].first_fragment].polygon, 1u);
}

TEST(Bsp, DegeneratePolygonsAreSkippedAndCounted) {
  Soup s;
  s.add({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});             // good
  s.add({{0, 0, 1}, {0, 0, 1}, {1, 1, 1}});             // repeated vertex
  s.add({{0, 0, 2}, {1, 1, 2}, {2, 2, 2}, {3, 3, 2}});  // collinear
  s.add({{0, 0, 3}, {1, 0, 3}});                        // two vertices
  s.add({{0, 0, 4}, {1, 0, 4}, {1, 1, 4}, {0, 1, 4}});  // good
  const std::vector<uint32_t> ids = {10, 11, 12, 13, 14};
  Expected<BspTree> t = buildBsp(std::span<const Vec3d>(s.vertices), s.offsets, ids);
  ASSERT_TRUE(t.hasValue()) << t.error();
  EXPECT_EQ(t->stats.input_polygons, 5u);
  EXPECT_EQ(t->stats.degenerate_skipped, 3u);
  ASSERT_EQ(t->fragments.size(), 2u);
  std::vector<uint32_t> got;
  for (const BspFragment& f : t->fragments) got.push_back(f.id);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<uint32_t>{10, 14}));
  // Nothing but degenerate polygons, or nothing at all: an empty tree.
  Soup d;
  d.add({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
  Expected<BspTree> e = buildBsp(std::span<const Vec3d>(d.vertices), d.offsets);
  ASSERT_TRUE(e.hasValue());
  EXPECT_EQ(e->root, kBspNone);
  EXPECT_TRUE(bspTraverse(*e, BspViewer::at({0, 0, 0}), BspOrder::kBackToFront).empty());
  EXPECT_TRUE(buildBsp(std::span<const Vec3d>{}, std::span<const uint32_t>{}).hasValue());
}

TEST(Bsp, BadInputIsAnError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Soup s;
  s.add({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  s.add({{0, 0, 1}, {1, 0, 1}, {nan, 1, 1}});
  Expected<BspTree> t = buildBsp(std::span<const Vec3d>(s.vertices), s.offsets);
  ASSERT_FALSE(t.hasValue());
  EXPECT_NE(t.error().find("polygon 1 vertex 2 is not finite"), std::string::npos) << t.error();

  std::vector<Vec3f> fv = {{0, 0, 0}, {1, 0, 0}, {0, std::numeric_limits<float>::infinity(), 0}};
  const std::vector<uint32_t> off = {0, 3};
  Expected<BspTree> ti = buildBsp(std::span<const Vec3f>(fv), off);
  ASSERT_FALSE(ti.hasValue());
  EXPECT_NE(ti.error().find("polygon 0 vertex 2 is not finite"), std::string::npos);

  std::vector<Vec3d> huge = {{0, 0, 0}, {1e300, 0, 0}, {0, 1, 0}};
  Expected<BspTree> th = buildBsp(std::span<const Vec3d>(huge), off);
  ASSERT_FALSE(th.hasValue());
  EXPECT_NE(th.error().find("outside the exact predicates' range"), std::string::npos);

  const std::vector<uint32_t> bad_off = {0, 3, 7};
  const std::vector<Vec3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  Expected<BspTree> to = buildBsp(std::span<const Vec3d>(three), bad_off);
  ASSERT_FALSE(to.hasValue());
  EXPECT_NE(to.error().find("polygon 1 ends at vertex 7 but there are 3 vertices"),
            std::string::npos)
      << to.error();
  const std::vector<uint32_t> down = {0, 3, 2};
  Expected<BspTree> tdown = buildBsp(std::span<const Vec3d>(three), down);
  ASSERT_FALSE(tdown.hasValue());
  EXPECT_NE(tdown.error().find("offsets[2] = 2 is below offsets[1] = 3"), std::string::npos);

  const std::vector<uint32_t> ids = {1, 2};
  Expected<BspTree> tid = buildBsp(std::span<const Vec3d>(s.vertices), off, ids);
  ASSERT_FALSE(tid.hasValue());
  EXPECT_NE(tid.error().find("2 ids for 1 polygons"), std::string::npos);
  BspOptions o;
  o.candidates = 0;
  EXPECT_FALSE(buildBsp(std::span<const Vec3d>(s.vertices), off, {}, o).hasValue());
}

TEST(Bsp, ParallelSquaresComeOutInDepthOrderFromEitherSide) {
  Soup s;
  for (int k = 0; k < 3; ++k) {
    const double z = k;
    s.add({{0, 0, z}, {1, 0, z}, {1, 1, z}, {0, 1, z}});
  }
  const BspTree t = build(s);
  const auto ids = [&](const BspViewer& v, BspOrder o) {
    std::vector<uint32_t> r;
    for (uint32_t f : bspTraverse(t, v, o)) r.push_back(t.fragments[f].id);
    return r;
  };
  const std::vector<uint32_t> up = {0, 1, 2}, down = {2, 1, 0};
  EXPECT_EQ(ids(BspViewer::at({0.5, 0.5, 10}), BspOrder::kBackToFront), up);
  EXPECT_EQ(ids(BspViewer::at({0.5, 0.5, 10}), BspOrder::kFrontToBack), down);
  EXPECT_EQ(ids(BspViewer::at({0.5, 0.5, -10}), BspOrder::kBackToFront), down);
  // Orthographic: the viewer at infinity looking down −z is above every square.
  EXPECT_EQ(ids(BspViewer::along({0, 0, -1}), BspOrder::kBackToFront), up);
  EXPECT_EQ(ids(BspViewer::along({0, 0, 1}), BspOrder::kBackToFront), down);
  // The eye between squares 1 and 2: square 1 hides square 0, so 0 comes first; square 2 is
  // on the other side and may come anywhere.
  const std::vector<uint32_t> mid = ids(BspViewer::at({0.5, 0.5, 1.5}), BspOrder::kBackToFront);
  ASSERT_EQ(mid.size(), 3u);
  EXPECT_LT(std::find(mid.begin(), mid.end(), 0u), std::find(mid.begin(), mid.end(), 1u));
}

}  // namespace
}  // namespace tessera

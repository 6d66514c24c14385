// Tests of the separating-axis queries (seed 002 §9–11) against an independent reference.
//
// Reference (3D): two convex polytopes P, Q meet iff P ∩ Q, a non-empty compact convex set when
// they meet, has a vertex; each vertex of P ∩ Q lies on three independent planes, so it is a
// vertex of P in Q, a vertex of Q in P, or where an edge of one crosses a face of the other. The
// reference tests exactly those features (no projections, no axes): point-in-half-spaces and
// segment-against-face clipping (the face's slab, then the side planes of its prism). It runs
// twice with a tolerance δ: "loose" grows every test by δ (slab |s| ≤ δ, sides ≤ δ), "strict"
// shrinks it (a crossing must go from s < −δ to s > δ, or lie exactly in the plane when all of
// its shape does; sides ≤ −δ; points ≤ −δ inside a solid, never a witness for a flat shape). loose
// false ⇒ the shapes are about δ apart ⇒ the SAT query must say false; strict true ⇒ they overlap
// by about δ ⇒ it must say true; otherwise the case is in the tolerance band and only counted.
// Reference (2D): Sutherland–Hodgman clipping of one polygon by the other's edge half-planes, grown
// or shrunk by δ; the result is non-empty iff they meet.
//
// Near-contact cases: B is placed on A (sharing a point) and pushed out along a random
// direction u; the contact parameter s* is found by bisection on the reference, then the query
// is checked at s*·(1 ∓ 1e−9). With δ = 1e−11 (coordinates of order 1–10) both are outside the
// band unless u is nearly tangent to the contact; band cases are counted and bounded.
#include "tessera/geometry/separating_axis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "tessera/geometry/distance.h"

namespace tessera {
namespace {

constexpr double kDelta = 1e-11;

// ---------------------------------------------------------------- 3D reference

struct Face {
  std::vector<Vec3d> loop;  // CCW seen from the side n points to
  Vec3d n;                  // unit
  double d = 0;             // n·x = d on the face
};

struct Shape {
  std::vector<Vec3d> verts;
  std::vector<std::pair<size_t, size_t>> edges;
  std::vector<Face> faces;
  bool solid = false;
};

Vec3d newellNormal(const std::vector<Vec3d>& loop) {
  Vec3d n{0, 0, 0};
  for (size_t i = 0; i < loop.size(); ++i) {
    const Vec3d& p = loop[i];
    const Vec3d& q = loop[(i + 1) % loop.size()];
    n.x += (p.y - q.y) * (p.z + q.z);
    n.y += (p.z - q.z) * (p.x + q.x);
    n.z += (p.x - q.x) * (p.y + q.y);
  }
  return n;
}

// Reverses loops whose normal points towards the centroid (so callers list faces in any cyclic
// order).
void orientOutward(const std::vector<Vec3d>& v, std::vector<std::vector<uint32_t>>& faces) {
  Vec3d c{0, 0, 0};
  for (const Vec3d& p : v) c = c + p;
  c = c / double(v.size());
  for (auto& f : faces) {
    std::vector<Vec3d> loop;
    Vec3d fc{0, 0, 0};
    for (uint32_t i : f) loop.push_back(v[i]), fc = fc + v[i];
    fc = fc / double(f.size());
    if (dot(newellNormal(loop), fc - c) < 0) std::reverse(f.begin(), f.end());
  }
}

Shape makeShape(const std::vector<Vec3d>& v, const std::vector<std::vector<uint32_t>>& faces,
                bool solid) {
  Shape s;
  s.verts = v;
  s.solid = solid;
  for (const auto& f : faces) {
    Face face;
    for (uint32_t i : f) face.loop.push_back(v[i]);
    const Vec3d n = newellNormal(face.loop);
    if (lengthSquared(n) > 0) {
      face.n = normalize(n);
      face.d = dot(face.n, face.loop[0]);
      s.faces.push_back(face);
    }
    for (size_t i = 0; i < f.size(); ++i) {
      size_t a = f[i], b = f[(i + 1) % f.size()];
      if (a > b) std::swap(a, b);
      if (a != b &&
          std::find(s.edges.begin(), s.edges.end(), std::make_pair(a, b)) == s.edges.end())
        s.edges.emplace_back(a, b);
    }
  }
  return s;
}

std::vector<std::vector<uint32_t>> boxFaces() {
  std::vector<std::vector<uint32_t>> f;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const uint32_t b = uint32_t(side << i);
      f.push_back({b, b | (1u << j), b | (1u << j) | (1u << k), b | (1u << k)});
    }
  }
  return f;
}

Shape shapeOf(const Obbd& o) {
  std::vector<Vec3d> v;
  for (int k = 0; k < 8; ++k) v.push_back(o.corner(k));
  auto f = boxFaces();
  orientOutward(v, f);
  return makeShape(v, f, true);
}

// A degenerate triangle keeps only its vertices and edges (a segment or a point).
Shape shapeOf(const Triangle3d& t) {
  return makeShape({t.v[0], t.v[1], t.v[2]}, {{0, 1, 2}}, false);
}

Shape shapeOf(const ConvexPolyhedrond& p) {
  return makeShape(p.vertices, p.faces, true);
}

// Is some x(t) = p0 + t(p1 − p0), t ∈ [0, 1], on the face (within slab of its plane, sides
// ≤ side)? strictCross: the segment must cross from < −slab to > slab, or lie exactly in the
// plane when inPlane says the whole shape does (exactly coplanar shapes; a single edge or vertex
// exactly on the plane of a shape that is not is a touching contact, not a strict witness).
bool segmentMeetsFace(const Vec3d& p0, const Vec3d& p1, const Face& f, double slab, double side,
                      bool strictCross, bool inPlane = false) {
  const double s0 = dot(f.n, p0) - f.d, s1 = dot(f.n, p1) - f.d;
  double lo = 0, hi = 1;
  if (strictCross) {
    if (inPlane && s0 == 0 && s1 == 0) {
      // in the plane: the whole segment
    } else if ((s0 < -slab && s1 > slab) || (s0 > slab && s1 < -slab)) {
      lo = hi = s0 / (s0 - s1);
    } else {
      return false;
    }
  } else if (s0 == s1) {
    if (std::abs(s0) > slab) return false;
  } else {
    double ta = (-slab - s0) / (s1 - s0), tb = (slab - s0) / (s1 - s0);
    if (ta > tb) std::swap(ta, tb);
    lo = std::max(lo, ta);
    hi = std::min(hi, tb);
    if (lo > hi) return false;
  }
  for (size_t k = 0; k < f.loop.size(); ++k) {
    const Vec3d& q0 = f.loop[k];
    const Vec3d& q1 = f.loop[(k + 1) % f.loop.size()];
    const Vec3d m = normalize(cross(q1 - q0, f.n));
    const double g0 = dot(m, p0 - q0) - side, g1 = dot(m, p1 - q0) - side;
    if (g0 <= 0 && g1 <= 0) continue;
    if (g0 > 0 && g1 > 0) return false;
    const double t = g0 / (g0 - g1);
    if (g0 > 0)
      lo = std::max(lo, t);
    else
      hi = std::min(hi, t);
    if (lo > hi) return false;
  }
  return true;
}

// A point in a flat shape is never a strict witness (if a vertex of coplanar P is strictly
// inside Q, so are parts of P's edges, which the edge test finds).
bool pointIn(const Vec3d& x, const Shape& q, double slab, double side, bool strict) {
  if (q.solid) {
    for (const Face& f : q.faces)
      if (dot(f.n, x) - f.d > side) return false;
    return true;
  }
  return !strict && !q.faces.empty() && segmentMeetsFace(x, x, q.faces[0], slab, side, false);
}

bool featuresMeet(const Shape& p, const Shape& q, double slab, double side, bool strict) {
  for (const Vec3d& x : p.verts)
    if (pointIn(x, q, slab, side, strict)) return true;
  for (const Face& f : q.faces) {
    bool inPlane = true;
    for (const Vec3d& x : p.verts) inPlane = inPlane && dot(f.n, x) - f.d == 0;
    for (const auto& [i, j] : p.edges)
      if (segmentMeetsFace(p.verts[i], p.verts[j], f, slab, side, strict, inPlane)) return true;
  }
  return false;
}

bool refIntersect(const Shape& p, const Shape& q, double slab, double side, bool strict) {
  return featuresMeet(p, q, slab, side, strict) || featuresMeet(q, p, slab, side, strict);
}

enum class Ref { kSeparated, kIntersecting, kBand };

Ref classify(const Shape& p, const Shape& q) {
  const bool loose = refIntersect(p, q, kDelta, kDelta, false);
  const bool strict = refIntersect(p, q, kDelta, -kDelta, true);
  if (strict && loose) return Ref::kIntersecting;
  if (!loose && !strict) return Ref::kSeparated;
  return Ref::kBand;
}

// Bisection to the contact parameter for "B moved by s·u": at s = 0 they share a point, at
// sMax they are apart; returns s* within 2^-60 relative.
template <typename At>
double contactParameter(At intersectsAt, double sMax) {
  double lo = 0, hi = sMax;
  for (int i = 0; i < 64; ++i) {
    const double mid = 0.5 * (lo + hi);
    (intersectsAt(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Counts of a randomized comparison; disagreements outside the band fail immediately.
struct Tally {
  int cases = 0, intersecting = 0, band = 0, bandDisagree = 0;
  void add(Ref ref, bool got, const char* what, int index) {
    ++cases;
    if (ref == Ref::kBand) {
      ++band;
      // No expectation in the band; count how often the query says "separated" there.
      bandDisagree += got ? 0 : 1;
      return;
    }
    const bool want = ref == Ref::kIntersecting;
    intersecting += want;
    if (got != want)
      ADD_FAILURE() << what << " case " << index << ": query " << got << ", ref " << want;
  }
  void print(const char* what) const {
    std::printf("[ %s ] %d cases, %d intersecting, %d in band (%d of them 'separated')\n", what,
                cases, intersecting, band, bandDisagree);
  }
};

// ---------------------------------------------------------------- generators

struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
  Vec3d point(double r) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }
  Vec3d unit() {
    std::normal_distribution<double> n;
    Vec3d v{n(g), n(g), n(g)};
    while (lengthSquared(v) < 1e-12) v = {n(g), n(g), n(g)};
    return normalize(v);
  }
  // Rotation rows from a random unit quaternion (uniform on SO(3)).
  void frame(Vec3d (&axis)[3]) {
    std::normal_distribution<double> n;
    double w = n(g), x = n(g), y = n(g), z = n(g);
    const double l = std::sqrt(w * w + x * x + y * y + z * z);
    w /= l, x /= l, y /= l, z /= l;
    axis[0] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
    axis[1] = {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
    axis[2] = cross(axis[0], axis[1]);
  }
  Obbd obb(double centerRange) {
    Obbd o;
    o.center = point(centerRange);
    frame(o.axis);
    o.extent = {uniform(0.05, 2), uniform(0.05, 2), uniform(0.05, 2)};
    return o;
  }
  Triangle3d triangle(const Vec3d& c, double r) {
    return {{c + point(r), c + point(r), c + point(r)}};
  }
};

ConvexPolyhedrond makePolyhedron(const std::vector<Vec3d>& v,
                                 std::vector<std::vector<uint32_t>> faces) {
  orientOutward(v, faces);
  ConvexPolyhedrond p;
  p.vertices = v;
  p.faces = std::move(faces);
  p.derive();
  return p;
}

ConvexPolyhedrond cube() {
  std::vector<Vec3d> v;
  for (int k = 0; k < 8; ++k)
    v.push_back({(k & 1) ? 1. : -1., (k & 2) ? 1. : -1., (k & 4) ? 1. : -1.});
  return makePolyhedron(v, boxFaces());
}
ConvexPolyhedrond tetrahedron() {
  return makePolyhedron({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}},
                        {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}});
}
ConvexPolyhedrond octahedron() {
  std::vector<std::vector<uint32_t>> f;
  for (uint32_t sx = 0; sx < 2; ++sx)
    for (uint32_t sy = 2; sy < 4; ++sy)
      for (uint32_t sz = 4; sz < 6; ++sz) f.push_back({sx, sy, sz});
  return makePolyhedron({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, f);
}

ConvexPolyhedrond translated(ConvexPolyhedrond p, const Vec3d& t) {
  for (Vec3d& v : p.vertices) v = v + t;
  p.derive();
  return p;
}

// A random affine image (positive determinant, so faces stay CCW from outside) of a Platonic
// solid or a cube.
ConvexPolyhedrond randomPolyhedron(Rng& rng, double centerRange) {
  const int kind = rng.integer(0, 2);
  ConvexPolyhedrond p = kind == 0 ? cube() : kind == 1 ? tetrahedron() : octahedron();
  Vec3d rows[3];
  rng.frame(rows);
  const Vec3d scale{rng.uniform(0.1, 1.5), rng.uniform(0.1, 1.5), rng.uniform(0.1, 1.5)};
  Vec3d shear = rng.point(0.3);
  const Vec3d c = rng.point(centerRange);
  for (Vec3d& v : p.vertices) {
    Vec3d s{v.x * scale.x + shear.x * v.y, v.y * scale.y + shear.y * v.z, v.z * scale.z};
    v = c + rows[0] * s.x + rows[1] * s.y + rows[2] * s.z;  // rotation (det +1) · upper triangular
  }
  p.derive();
  return p;
}

// ---------------------------------------------------------------- OBB–OBB

Obbd box(Vec3d c, Vec3d e) {
  Obbd o;
  o.center = c;
  o.extent = e;
  return o;
}

TEST(SeparatingAxis, ObbObbHandMadeCases) {
  const Obbd a = box({0, 0, 0}, {1, 1, 1});
  EXPECT_FALSE(testIntersection(a, box({2.5, 0, 0}, {1, 1, 1})));      // apart along x
  EXPECT_TRUE(testIntersection(a, box({1.5, 0.5, -0.5}, {1, 1, 1})));  // overlapping
  EXPECT_TRUE(testIntersection(a, box({2, 0, 0}, {1, 1, 1})));         // face contact
  EXPECT_TRUE(testIntersection(a, box({2, 2, 0}, {1, 1, 1})));         // edge contact
  EXPECT_TRUE(testIntersection(a, box({2, 2, 2}, {1, 1, 1})));         // corner contact
  EXPECT_FALSE(testIntersection(a, box({2, 2, 2.001}, {1, 1, 1})));
  EXPECT_TRUE(testIntersection(a, box({0.2, -0.1, 0.3}, {0.1, 0.2, 0.3})));  // inside
  EXPECT_TRUE(testIntersection(box({0.2, -0.1, 0.3}, {0.1, 0.2, 0.3}), a));
  EXPECT_FALSE(testIntersection(a, Obbd{}));  // empty box
  // Two thin rods, each turned 45° about its own long axis, crossing one above the other: no
  // face normal separates them (each involves the other's long axis); only A_x × B_y = z does.
  const double s = std::sqrt(0.5);
  Obbd rodA = box({0, 0, 0}, {10, 0.1, 0.1});
  rodA.axis[1] = {0, s, s};
  rodA.axis[2] = {0, -s, s};
  Obbd rodB = box({0, 0, 0.3}, {0.1, 10, 0.1});
  rodB.axis[0] = {s, 0, -s};
  rodB.axis[2] = {s, 0, s};
  EXPECT_FALSE(testIntersection(rodA, rodB));  // gap 0.3 − 0.2√2 ≈ 0.017 along z
  rodB.center.z = 0.28;
  EXPECT_TRUE(testIntersection(rodA, rodB));
  // Float instantiation.
  Obb fa, fb;
  fa.center = {0, 0, 0}, fa.extent = {1, 1, 1};
  fb.center = {2, 0, 0}, fb.extent = {1, 1, 1};
  EXPECT_TRUE(testIntersection(fa, fb));
  fb.center.x = 2.01f;
  EXPECT_FALSE(testIntersection(fa, fb));
}

// Axis-aligned boxes (frames that permute and flip the world axes, so R has exact 0 and ±1):
// every cross axis is parallel-edge noise; the answer must be exactly the interval test.
TEST(SeparatingAxis, ObbObbParallelEdgesAreNotSeparated) {
  Rng rng(777);
  const Vec3d basis[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int c = 0; c < 20000; ++c) {
    Obbd o[2];
    Vec3d lo[2], hi[2];
    for (int k = 0; k < 2; ++k) {
      const int p = rng.integer(0, 2), sgn = rng.integer(0, 1) ? 1 : -1;
      o[k].axis[0] = basis[p] * double(sgn);
      o[k].axis[1] = basis[(p + 1) % 3];
      o[k].axis[2] = cross(o[k].axis[0], o[k].axis[1]);
      o[k].center = {rng.integer(-8, 8) * 0.5, rng.integer(-8, 8) * 0.5, rng.integer(-8, 8) * 0.5};
      o[k].extent = {rng.integer(0, 6) * 0.5, rng.integer(0, 6) * 0.5, rng.integer(0, 6) * 0.5};
      Vec3d world{0, 0, 0};  // extent along the world axes
      for (int i = 0; i < 3; ++i)
        world = world + Vec3d{std::abs(o[k].axis[i].x), std::abs(o[k].axis[i].y),
                              std::abs(o[k].axis[i].z)} *
                            o[k].extent[i];
      lo[k] = o[k].center - world;
      hi[k] = o[k].center + world;
    }
    bool want = true;
    for (int i = 0; i < 3; ++i) want = want && lo[0][i] <= hi[1][i] && lo[1][i] <= hi[0][i];
    ASSERT_EQ(testIntersection(o[0], o[1]), want) << "case " << c;
  }
}

TEST(SeparatingAxis, ObbObbAgreesWithReferenceOnRandomPairs) {
  Rng rng(12111);
  Tally tally;
  for (int c = 0; c < 100000; ++c) {
    const Obbd a = rng.obb(3), b = rng.obb(3);
    tally.add(classify(shapeOf(a), shapeOf(b)), testIntersection(a, b), "obb", c);
  }
  tally.print("obb random");
  EXPECT_GT(tally.intersecting, 20000);
  EXPECT_LT(tally.intersecting, 80000);
  EXPECT_LE(tally.band, 10);
}

TEST(SeparatingAxis, ObbObbNearContactAgreesOutsideTheBand) {
  Rng rng(4242);
  Tally tally;
  int index = 0;
  for (int c = 0; c < 2500; ++c) {
    const Obbd a = rng.obb(1);
    Obbd b = rng.obb(0);
    const Vec3d u = rng.unit();
    // B's centre on a point well inside A: they overlap at s = 0.
    const Vec3d base =
        a.toWorld(Vec3d{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)} *
                  a.extent) -
        b.center;
    const Shape sa = shapeOf(a);
    auto at = [&](double s) {
      Obbd m = b;
      m.center = b.center + base + u * s;
      return m;
    };
    const double sStar = contactParameter(
        [&](double s) { return refIntersect(sa, shapeOf(at(s)), 0, 0, false); }, 20);
    for (double f : {1 - 1e-9, 1 + 1e-9}) {
      const Obbd m = at(sStar * f);
      tally.add(classify(sa, shapeOf(m)), testIntersection(a, m), "obb near", index++);
    }
  }
  tally.print("obb near contact");
  EXPECT_LE(tally.band, tally.cases / 20);
}

// ---------------------------------------------------------------- triangle–triangle

// On the triangle within tol (its slab and its edges' side planes, or for a degenerate one
// within tol of its longest edge).
bool onTriangle(const Vec3d& x, const Triangle3d& t, double tol) {
  const Shape s = shapeOf(t);
  if (!s.faces.empty()) return segmentMeetsFace(x, x, s.faces[0], tol, tol, false);
  for (const auto& [i, j] : s.edges) {
    const Vec3d d = s.verts[j] - s.verts[i];
    const double u = std::clamp(dot(x - s.verts[i], d) / dot(d, d), 0.0, 1.0);
    if (distance(x, s.verts[i] + d * u) <= tol) return true;
  }
  return distance(x, t.v[0]) <= tol;
}

// Checks find against test and the segment's ends against both triangles.
void checkFind(const Triangle3d& a, const Triangle3d& b, int index) {
  bool coplanar = true;
  const auto seg = findIntersection(a, b, &coplanar);
  const bool test = testIntersection(a, b);
  ASSERT_EQ(test, seg.has_value() || coplanar) << "case " << index;
  if (seg) {
    EXPECT_FALSE(coplanar);
    for (const Vec3d& p : {seg->p0, seg->p1}) {
      EXPECT_TRUE(onTriangle(p, a, 1e-9)) << "case " << index;
      EXPECT_TRUE(onTriangle(p, b, 1e-9)) << "case " << index;
    }
  }
}

Triangle3d tri(Vec3d a, Vec3d b, Vec3d c) {
  return {{a, b, c}};
}

TEST(SeparatingAxis, TriangleTriangleHandMadeCases) {
  const Triangle3d t = tri({0, 0, 0}, {4, 0, 0}, {0, 4, 0});
  // Parallel planes.
  EXPECT_FALSE(testIntersection(t, tri({0, 0, 1}, {4, 0, 1}, {0, 4, 1})));
  // Vertical triangle through the interior: segment x = 1, y ∈ [0.5, 2] on z = 0... exactly
  // the chord of the vertical triangle in z = 0 clipped to t.
  const Triangle3d v = tri({1, 0.5, -1}, {1, 0.5, 1}, {1, 4.5, -1});
  ASSERT_TRUE(testIntersection(t, v));
  bool coplanar = true;
  auto s = findIntersection(t, v, &coplanar);
  ASSERT_TRUE(s.has_value());
  EXPECT_FALSE(coplanar);
  // v ∩ {z = 0}: from (1, 0.5, 0) to (1, 2.5, 0); t cuts it at y = 3 (x + y ≤ 4): all inside.
  const double y0 = std::min(s->p0.y, s->p1.y), y1 = std::max(s->p0.y, s->p1.y);
  EXPECT_NEAR(s->p0.x, 1, 1e-12);
  EXPECT_NEAR(s->p1.x, 1, 1e-12);
  EXPECT_NEAR(y0, 0.5, 1e-12);
  EXPECT_NEAR(y1, 2.5, 1e-12);
  // Touching at one point: a vertex of u on t's interior.
  const Triangle3d u = tri({1, 1, 0}, {1, 1, 3}, {2, 1, 3});
  EXPECT_TRUE(testIntersection(t, u));
  s = findIntersection(t, u);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(distance(s->p0, Vec3d{1, 1, 0}), 0, 1e-12);
  EXPECT_NEAR(distance(s->p1, Vec3d{1, 1, 0}), 0, 1e-12);
  EXPECT_FALSE(testIntersection(t, tri({1, 1, 1e-9}, {1, 1, 3}, {2, 1, 3})));
  // Edge–edge contact of crossing edges, and a shared edge (neighbours in a mesh).
  EXPECT_TRUE(testIntersection(t, tri({1, -1, 1}, {1, 1, -1}, {1, -1, -1})));  // meets at (1,0,0)
  checkFind(t, tri({1, -1, 1}, {1, 1, -1}, {1, -1, -1}), -2);
  EXPECT_FALSE(testIntersection(t, tri({1, -1, 1}, {1, -1e-9, 0}, {1, -1, -1})));
  EXPECT_TRUE(testIntersection(t, tri({4, 0, 0}, {0, 4, 0}, {4, 4, 1})));
  checkFind(t, tri({4, 0, 0}, {0, 4, 0}, {4, 4, 1}), -1);
  // Coplanar: overlap (star of David, no vertex inside the other), inside, touching, apart.
  const Triangle3d up = tri({0, 0, 0}, {6, 0, 0}, {3, 6, 0});
  const Triangle3d down = tri({3, -2, 0}, {6, 4, 0}, {0, 4, 0});
  EXPECT_TRUE(testIntersection(up, down));
  s = findIntersection(up, down, &coplanar);
  EXPECT_FALSE(s.has_value());
  EXPECT_TRUE(coplanar);
  EXPECT_TRUE(testIntersection(t, tri({1, 1, 0}, {2, 1, 0}, {1, 2, 0})));       // inside
  EXPECT_TRUE(testIntersection(t, tri({4, 0, 0}, {6, 0, 0}, {5, 1, 0})));       // vertex contact
  EXPECT_TRUE(testIntersection(t, tri({2, 2, 0}, {5, 2, 0}, {2, 5, 0})));       // edge contact
  EXPECT_FALSE(testIntersection(t, tri({2.5, 2, 0}, {5, 2, 0}, {2.5, 5, 0})));  // apart
  s = findIntersection(t, tri({2.5, 2, 0}, {5, 2, 0}, {2.5, 5, 0}), &coplanar);
  EXPECT_FALSE(s.has_value());
  EXPECT_FALSE(coplanar);
  // Degenerate: a segment (repeated vertex) piercing t, one lying in t's plane, one missing.
  const Triangle3d pierce = tri({1, 1, -1}, {1, 1, 1}, {1, 1, -1});
  EXPECT_TRUE(testIntersection(t, pierce));
  EXPECT_TRUE(testIntersection(pierce, t));
  s = findIntersection(pierce, t);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->p0, (Vec3d{1, 1, 0}));
  const Triangle3d inPlane = tri({-1, 1, 0}, {5, 1, 0}, {-1, 1, 0});
  EXPECT_TRUE(testIntersection(t, inPlane));
  s = findIntersection(t, inPlane);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(std::min(s->p0.x, s->p1.x), 0, 1e-12);
  EXPECT_NEAR(std::max(s->p0.x, s->p1.x), 3, 1e-12);
  EXPECT_FALSE(testIntersection(t, tri({3, 3, 0}, {5, 1, 0.5}, {3, 3, 0})));
  EXPECT_FALSE(testIntersection(t, tri({3, 3, 0}, {5, 1, 0}, {3, 3, 0})));  // in plane, outside
  // Float instantiation.
  const Triangle3 tf{{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}};
  EXPECT_TRUE(testIntersection(tf, Triangle3{{{1, 1, -1}, {1, 1, 1}, {2, 1, 1}}}));
  EXPECT_FALSE(testIntersection(tf, Triangle3{{{1, 1, 0.5f}, {1, 1, 1}, {2, 1, 1}}}));
}

TEST(SeparatingAxis, TriangleTriangleAgreesWithReferenceOnRandomPairs) {
  Rng rng(9001);
  Tally general, coplanarTally, degenerate;
  for (int c = 0; c < 100000; ++c) {
    Triangle3d a, b;
    const int kind = c % 10;
    if (kind < 7) {  // general position
      a = rng.triangle({0, 0, 0}, 1);
      b = rng.triangle(rng.point(0.6), 1);
    } else if (kind < 9) {  // exactly coplanar (z = 0), half of them nearly coplanar
      a = rng.triangle({0, 0, 0}, 1);
      b = rng.triangle(rng.point(0.6), 1);
      for (int i = 0; i < 3; ++i) a.v[i].z = 0, b.v[i].z = kind == 8 ? 1e-7 * b.v[i].x : 0.0;
    } else {  // one degenerate: a segment (repeated vertex)
      a = rng.triangle({0, 0, 0}, 1);
      b = rng.triangle(rng.point(0.6), 1);
      b.v[2] = b.v[0];
      if (c % 20 == 9) std::swap(a, b);
    }
    Tally& t = kind < 7 ? general : kind < 9 ? coplanarTally : degenerate;
    t.add(classify(shapeOf(a), shapeOf(b)), testIntersection(a, b), "tri-tri", c);
    checkFind(a, b, c);
  }
  general.print("tri-tri general");
  coplanarTally.print("tri-tri (nearly) coplanar");
  degenerate.print("tri-tri degenerate");
  EXPECT_GT(general.intersecting, 10000);
  EXPECT_GT(coplanarTally.intersecting, 5000);
  EXPECT_GT(degenerate.intersecting, 500);
  EXPECT_LE(general.band + degenerate.band, 10);
  // Exactly coplanar triangles through the strict reference count as in the band only when
  // touching within δ in the plane.
  EXPECT_LE(coplanarTally.band, 20);
}

TEST(SeparatingAxis, TriangleTriangleNearContactAgreesOutsideTheBand) {
  Rng rng(31337);
  Tally tally;
  int index = 0;
  for (int c = 0; c < 2500; ++c) {
    const Triangle3d a = rng.triangle({0, 0, 0}, 1);
    const Triangle3d b0 = rng.triangle({0, 0, 0}, 1);
    // An interior point of b0 on an interior point of a: they cross at s = 0.
    const Vec3d base = a.at(rng.uniform(0.1, 0.4), rng.uniform(0.1, 0.4)) -
                       b0.at(rng.uniform(0.1, 0.4), rng.uniform(0.1, 0.4));
    const Vec3d u = rng.unit();
    const Shape sa = shapeOf(a);
    auto at = [&](double s) {
      Triangle3d m = b0;
      for (Vec3d& p : m.v) p = p + base + u * s;
      return m;
    };
    const double sStar = contactParameter(
        [&](double s) { return refIntersect(sa, shapeOf(at(s)), 0, 0, false); }, 10);
    for (double f : {1 - 1e-9, 1 + 1e-9}) {
      const Triangle3d m = at(sStar * f);
      tally.add(classify(sa, shapeOf(m)), testIntersection(a, m), "tri near", index++);
      checkFind(a, m, index);
    }
  }
  tally.print("tri-tri near contact");
  EXPECT_LE(tally.band, tally.cases / 20);
}

// ---------------------------------------------------------------- triangle–OBB

// A sliver (height 1e-9 of its length) crossing a sound triangle, in either argument order:
// the segment's ends lie on both triangles. Taken from the sliver's plane, whose normal is the
// cross product of nearly parallel edges, they could land far off the sound triangle.
TEST(SeparatingAxis, TriangleTriangleSegmentWithASliverLiesOnBoth) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1, 1);
  int found = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Triangle3d sound{{{u(rng), u(rng), -0.1}, {u(rng), u(rng), 0.1}, {u(rng), u(rng), 0}}};
    // A long thin sliver through the middle of the sound one, steeply across its plane.
    const Vec3d mid = sound.centroid();
    const Vec3d dir = normalize(Vec3d{u(rng), u(rng), 3 + u(rng)});
    const Vec3d side = normalize(cross(dir, Vec3d{u(rng), u(rng), u(rng)}));
    const Triangle3d sliver{{mid - dir, mid + dir, mid + dir * 0.3 + side * 1e-9}};
    for (int order = 0; order < 2; ++order) {
      const auto seg =
          order == 0 ? findIntersection(sound, sliver) : findIntersection(sliver, sound);
      if (!seg) continue;
      ++found;
      for (const Vec3d& e : {seg->p0, seg->p1}) {
        EXPECT_LT(distance(e, sound).distance, 1e-9) << "trial " << trial;
        EXPECT_LT(distance(e, sliver).distance, 1e-9) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(found, 1000);
}

TEST(SeparatingAxis, TriangleObbHandMadeCases) {
  const Obbd b = box({0, 0, 0}, {1, 1, 1});
  EXPECT_FALSE(testIntersection(tri({2, 0, 0}, {3, 0, 0}, {2, 1, 0}), b));
  EXPECT_TRUE(testIntersection(tri({0, 0, 0}, {3, 0, 0}, {2, 1, 0}), b));   // vertex inside
  EXPECT_TRUE(testIntersection(tri({1, 0, 0}, {3, 0, 0}, {2, 1, 0}), b));   // vertex on face
  EXPECT_TRUE(testIntersection(tri({1, -3, 1}, {1, 3, 1}, {4, 0, 4}), b));  // along an edge
  EXPECT_TRUE(testIntersection(tri({1, 1, 1}, {3, 1, 1}, {3, 3, 3}), b));   // at a corner
  EXPECT_TRUE(testIntersection(tri({-5, -5, 0.5}, {5, -5, 0.5}, {0, 5, 0.5}), b));  // slices
  EXPECT_TRUE(testIntersection(tri({-5, -5, 1}, {5, -5, 1}, {0, 5, 1}), b));        // face contact
  EXPECT_FALSE(testIntersection(tri({-5, -5, 1.001}, {5, -5, 1.001}, {0, 5, 1.001}), b));
  // Separated by the triangle's normal (1, 1, 0) only... and then by an edge cross only: the
  // edge on z = 0, x + y = 2.1 skims past the box's edge x = y = 1, the far vertex (3, 3, 5)
  // tilts the plane (normal ∝ (−5, −5, 3.9)) so that neither the normal nor a box axis
  // separates; (1, −1, 0) × z = −(1, 1, 0) does (box radius 2 < 2.1).
  EXPECT_FALSE(testIntersection(tri({2.1, 0, -5}, {0, 2.1, -5}, {1.05, 1.05, 5}), b));
  EXPECT_FALSE(testIntersection(tri({-2.9, 5, 0}, {7.1, -5, 0}, {3, 3, 5}), b));
  EXPECT_TRUE(testIntersection(tri({-3.1, 5, 0}, {6.9, -5, 0}, {3, 3, 5}), b));
  EXPECT_TRUE(testIntersection(tri({0, 0, 0}, {0.1, 0, 0}, {0, 0, 0}), b));  // degenerate inside
  EXPECT_FALSE(testIntersection(tri({0, 0, 0}, {0.1, 0, 0}, {0, 0, 0}), Obbd{}));
}

TEST(SeparatingAxis, TriangleObbAgreesWithReferenceOnRandomPairs) {
  Rng rng(2718);
  Tally tally;
  for (int c = 0; c < 100000; ++c) {
    const Obbd b = rng.obb(0);
    Triangle3d t = rng.triangle(rng.point(2.5), 1.5);
    if (c % 10 == 0) t.v[2] = t.v[1];  // some degenerate
    tally.add(classify(shapeOf(t), shapeOf(b)), testIntersection(t, b), "tri-obb", c);
  }
  tally.print("tri-obb random");
  EXPECT_GT(tally.intersecting, 20000);
  EXPECT_LT(tally.intersecting, 80000);
  EXPECT_LE(tally.band, 10);
}

TEST(SeparatingAxis, TriangleObbNearContactAgreesOutsideTheBand) {
  Rng rng(1618);
  Tally tally;
  int index = 0;
  for (int c = 0; c < 2500; ++c) {
    const Obbd b = rng.obb(0);
    const Triangle3d t0 = rng.triangle({0, 0, 0}, 1.5);
    const Vec3d base = b.center - t0.v[rng.integer(0, 2)];
    const Vec3d u = rng.unit();
    const Shape sb = shapeOf(b);
    auto at = [&](double s) {
      Triangle3d m = t0;
      for (Vec3d& p : m.v) p = p + base + u * s;
      return m;
    };
    const double sStar = contactParameter(
        [&](double s) { return refIntersect(shapeOf(at(s)), sb, 0, 0, false); }, 20);
    for (double f : {1 - 1e-9, 1 + 1e-9}) {
      const Triangle3d m = at(sStar * f);
      tally.add(classify(shapeOf(m), sb), testIntersection(m, b), "tri-obb near", index++);
    }
  }
  tally.print("tri-obb near contact");
  EXPECT_LE(tally.band, tally.cases / 20);
}

// ---------------------------------------------------------------- 2D polygons

using Polygon = std::vector<Vec2d>;

// Andrew's monotone chain: CCW hull without collinear points.
Polygon convexHull(Polygon p) {
  std::sort(p.begin(), p.end(),
            [](Vec2d a, Vec2d b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  Polygon h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

Polygon randomPolygon(Rng& rng, Vec2d c, double r, int maxPoints, bool integer) {
  for (;;) {
    Polygon p;
    const int n = rng.integer(3, maxPoints);
    for (int i = 0; i < n; ++i) {
      if (integer)
        p.push_back({c.x + rng.integer(-int(r), int(r)), c.y + rng.integer(-int(r), int(r))});
      else
        p.push_back({c.x + rng.uniform(-r, r), c.y + rng.uniform(-r, r)});
    }
    Polygon h = convexHull(p);
    if (h.size() >= 3) return h;
  }
}

// Sutherland–Hodgman: a clipped by b's edge half-planes, moved outward by `grow` (signed).
bool clipNonEmpty(const Polygon& a, const Polygon& b, double grow) {
  Polygon cur = a, next;
  for (size_t i = 0; i < b.size() && !cur.empty(); ++i) {
    const Vec2d q0 = b[i], q1 = b[(i + 1) % b.size()];
    const Vec2d e = q1 - q0;
    const double len = length(e);
    auto f = [&](Vec2d p) { return cross(e, p - q0) / len + grow; };  // ≥ 0 inside
    next.clear();
    for (size_t k = 0; k < cur.size(); ++k) {
      const Vec2d p = cur[k], q = cur[(k + 1) % cur.size()];
      const double fp = f(p), fq = f(q);
      if (fp >= 0) next.push_back(p);
      if ((fp >= 0) != (fq >= 0)) next.push_back(p + (q - p) * (fp / (fp - fq)));
    }
    std::swap(cur, next);
  }
  return !cur.empty();
}

Ref classify2d(const Polygon& a, const Polygon& b) {
  const bool loose = clipNonEmpty(a, b, kDelta), strict = clipNonEmpty(a, b, -kDelta);
  if (strict && loose) return Ref::kIntersecting;
  if (!strict && !loose) return Ref::kSeparated;
  return Ref::kBand;
}

Polygon moved(Polygon p, Vec2d t) {
  for (Vec2d& v : p) v = v + t;
  return p;
}

TEST(SeparatingAxis, PolygonHandMadeCases) {
  const Polygon sq{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Polygon tri{{0, 0}, {1, 0}, {0, 1}};
  struct Case {
    Polygon b;
    bool want;
  };
  const Case cases[] = {
      {moved(sq, {3, 0}), false},  // apart
      {moved(sq, {1, 1}), true},   // overlapping
      {moved(sq, {2, 0}), true},   // shared edge
      {moved(sq, {2, 2}), true},   // shared corner
      {moved(sq, {2, 2.5}), false},
      {moved(tri, {0.5, 0.5}), true},  // inside
      {moved(tri, {2, 2}), true},      // corner to corner
      {{{3, 0}, {4, 0}, {3, 1}}, false},
      {{{1, 3}, {3, 1}, {3, 3}}, true},       // touches the corner (2, 2) with its edge
      {{{1.5, 3}, {3, 1.5}, {3, 3}}, false},  // diagonal gap: only its own normal separates
      {{{2, 1}, {2, 1}, {2, 1}}, true},       // a point on the edge (degenerate polygon)
  };
  for (const Case& c : cases) {
    EXPECT_EQ(testIntersection(sq, c.b), c.want);
    EXPECT_EQ(testIntersection(c.b, sq), c.want);
    EXPECT_EQ(testIntersectionLog(sq, c.b), c.want);
    EXPECT_EQ(testIntersectionLog(c.b, sq), c.want);
  }
  EXPECT_FALSE(testIntersection(sq, Polygon{}));
  EXPECT_FALSE(testIntersectionLog(Polygon{}, sq));
}

TEST(SeparatingAxis, ExtremeIndexMatchesLinearScan) {
  Rng rng(5);
  for (int c = 0; c < 20000; ++c) {
    const bool integer = c % 2 == 0;
    const Polygon p = randomPolygon(rng, {0, 0}, integer ? 1000 : 1, 60, integer);
    Vec2d d = integer ? Vec2d{double(rng.integer(-5, 5)), double(rng.integer(-5, 5))}
                      : Vec2d{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    if (c % 7 == 0) d = p[1] - p[0], d = Vec2d{-d.y, d.x};  // ⟂ to an edge: a tie
    double best = dot(d, p[0]);
    for (const Vec2d& v : p) best = std::max(best, dot(d, v));
    const size_t k = extremeIndex(p, d);
    ASSERT_LT(k, p.size());
    if (integer)
      ASSERT_EQ(dot(d, p[k]), best) << "case " << c;  // exact arithmetic
    else
      ASSERT_GE(dot(d, p[k]), best - 1e-15) << "case " << c;
  }
  const Polygon sq{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_EQ(extremeIndex(sq, {1, 1}), 2u);
  EXPECT_EQ(extremeIndex(sq, {-1, 1}), 3u);
  EXPECT_EQ(extremeIndex(sq, {-1, -1}), 0u);
  EXPECT_EQ(extremeIndex(sq, {1, -1}), 1u);
  const size_t tie = extremeIndex(sq, {1, 0});
  EXPECT_TRUE(tie == 1 || tie == 2);
}

TEST(SeparatingAxis, PolygonAgreesWithClippingOnRandomPairs) {
  Rng rng(8086);
  Tally direct, log;
  for (int c = 0; c < 100000; ++c) {
    const bool integer = c % 2 == 0;
    const double r = integer ? 1000 : 1;
    const Polygon a = randomPolygon(rng, {0, 0}, r, 12, integer);
    const Vec2d off{integer ? rng.integer(-1500, 1500) : rng.uniform(-1.5, 1.5),
                    integer ? rng.integer(-1500, 1500) : rng.uniform(-1.5, 1.5)};
    const Polygon b = randomPolygon(rng, off, r, 12, integer);
    const bool gotDirect = testIntersection(a, b), gotLog = testIntersectionLog(a, b);
    if (integer) {
      ASSERT_EQ(gotDirect, gotLog) << "case " << c;  // exact: identical decisions
    }
    const Ref ref = classify2d(a, b);
    direct.add(ref, gotDirect, "polygon direct", c);
    log.add(ref, gotLog, "polygon log", c);
  }
  direct.print("polygon direct random");
  log.print("polygon log random");
  EXPECT_GT(direct.intersecting, 20000);
  EXPECT_LT(direct.intersecting, 80000);
  // Integer polygons touch exactly now and then; those are in the band.
  EXPECT_LE(direct.band, 500);
}

TEST(SeparatingAxis, PolygonNearContactAgreesOutsideTheBand) {
  Rng rng(6502);
  Tally direct, log;
  int index = 0;
  for (int c = 0; c < 5000; ++c) {
    const Polygon a = randomPolygon(rng, {0, 0}, 1, 16, false);
    const Polygon b0 = randomPolygon(rng, {0, 0}, 1, 16, false);
    Vec2d ca{0, 0}, cb{0, 0};  // centroids of the vertices: inside, so overlapping at s = 0
    for (const Vec2d& v : a) ca = ca + v / double(a.size());
    for (const Vec2d& v : b0) cb = cb + v / double(b0.size());
    const Vec2d base = ca - cb;
    const double ang = rng.uniform(0, 6.283185307179586);
    const Vec2d u{std::cos(ang), std::sin(ang)};
    const double sStar =
        contactParameter([&](double s) { return clipNonEmpty(a, moved(b0, base + u * s), 0); }, 10);
    for (double f : {1 - 1e-9, 1 + 1e-9}) {
      const Polygon b = moved(b0, base + u * (sStar * f));
      const Ref ref = classify2d(a, b);
      direct.add(ref, testIntersection(a, b), "polygon near direct", index);
      log.add(ref, testIntersectionLog(a, b), "polygon near log", index++);
    }
  }
  direct.print("polygon near contact direct");
  log.print("polygon near contact log");
  EXPECT_LE(direct.band, direct.cases / 20);
}

// ---------------------------------------------------------------- convex polyhedra

TEST(SeparatingAxis, PolyhedronHandMadeCases) {
  const ConvexPolyhedrond c = cube();
  for (const auto& p : {c, tetrahedron(), octahedron()})
    for (const PlaneT<double>& pl : p.planes)
      for (const Vec3d& v : p.vertices) ASSERT_LE(pl.signedDistance(v), 1e-12);  // outward
  EXPECT_TRUE(testIntersection(c, translated(c, {2, 0, 0})));                    // face contact
  EXPECT_TRUE(testIntersection(c, translated(c, {2, 2, 0})));                    // edge contact
  EXPECT_TRUE(testIntersection(c, translated(c, {2, 2, 2})));                    // corner contact
  EXPECT_FALSE(testIntersection(c, translated(c, {2, 2, 2.5})));
  EXPECT_TRUE(testIntersection(c, octahedron()));   // inside
  EXPECT_TRUE(testIntersection(c, tetrahedron()));  // tetrahedron's corners = cube's
  // Octahedron vertex on the cube's face centre; then just beyond.
  EXPECT_TRUE(testIntersection(c, translated(octahedron(), {2, 0, 0})));
  EXPECT_FALSE(testIntersection(c, translated(octahedron(), {2.001, 0, 0})));
  // Octahedron edge against the cube's edge: octahedron centred on (2, 2, 0) has vertices
  // (1, 2, 0) and (2, 1, 0) — the edge between them passes (1.5, 1.5, 0), beyond the cube's
  // edge at x = y = 1; only the edge–edge cross (1, 1, 0)·(…) axis separates.
  EXPECT_FALSE(testIntersection(c, translated(octahedron(), {2, 2, 0})));
  EXPECT_TRUE(testIntersection(c, translated(octahedron(), {1.4, 1.4, 0.3})));
  EXPECT_FALSE(testIntersection(c, ConvexPolyhedrond{}));
}

TEST(SeparatingAxis, PolyhedronAgreesWithReferenceOnRandomPairs) {
  Rng rng(1729);
  Tally tally;
  for (int c = 0; c < 100000; ++c) {
    const ConvexPolyhedrond a = randomPolyhedron(rng, 0), b = randomPolyhedron(rng, 2);
    tally.add(classify(shapeOf(a), shapeOf(b)), testIntersection(a, b), "polyhedron", c);
  }
  tally.print("polyhedron random");
  EXPECT_GT(tally.intersecting, 20000);
  EXPECT_LT(tally.intersecting, 80000);
  EXPECT_LE(tally.band, 10);
}

TEST(SeparatingAxis, PolyhedronNearContactAgreesOutsideTheBand) {
  Rng rng(6809);
  Tally tally;
  int index = 0;
  for (int c = 0; c < 1500; ++c) {
    const ConvexPolyhedrond a = randomPolyhedron(rng, 0), b0 = randomPolyhedron(rng, 0);
    Vec3d ca{0, 0, 0}, cb{0, 0, 0};
    for (const Vec3d& v : a.vertices) ca = ca + v / double(a.vertices.size());
    for (const Vec3d& v : b0.vertices) cb = cb + v / double(b0.vertices.size());
    const Vec3d base = ca - cb;
    const Vec3d u = rng.unit();
    const Shape sa = shapeOf(a);
    auto shapeAt = [&](double s) {
      std::vector<Vec3d> v = b0.vertices;
      for (Vec3d& p : v) p = p + base + u * s;
      return makeShape(v, b0.faces, true);
    };
    const double sStar =
        contactParameter([&](double s) { return refIntersect(sa, shapeAt(s), 0, 0, false); }, 10);
    for (double f : {1 - 1e-9, 1 + 1e-9}) {
      const ConvexPolyhedrond m = translated(b0, base + u * (sStar * f));
      tally.add(classify(sa, shapeOf(m)), testIntersection(a, m), "polyhedron near", index++);
    }
  }
  tally.print("polyhedron near contact");
  EXPECT_LE(tally.band, tally.cases / 20);
}

}  // namespace
}  // namespace tessera

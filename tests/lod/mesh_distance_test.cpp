// Tests for the mesh distance metrics — seed 002 §18–19 (the error of a level of detail):
// hand-computed cases (parallel and offset squares, a cube against a scaled cube, a tetrahedron
// against parts of itself: Hausdorff, mean and RMS derived below), the sampled metric against an
// exhaustive reference (a dense barycentric grid and brute-force closest points over every
// triangle with geometry/distance.h), the AABB-tree query against brute force, determinism for
// any thread count, and the error paths.
#include "tessera/lod/mesh_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "tessera/core/parallel.h"
#include "tessera/geometry/distance.h"
#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

// The unit square [0, 1]² × {z} shifted by dx along x, as two triangles.
TriangleMesh square(float z, float dx = 0) {
  TriangleMesh m;
  m.positions = {{dx, 0, z}, {1 + dx, 0, z}, {1 + dx, 1, z}, {dx, 1, z}};
  m.addTriangle(0, 1, 2);
  m.addTriangle(0, 2, 3);
  return m;
}

// The box [lo, hi]³, 12 triangles.
TriangleMesh cube(float lo, float hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo});
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.addTriangle(q[0], q[1], q[2]);
    m.addTriangle(q[0], q[2], q[3]);
  }
  return m;
}

// The corner tetrahedron O, X, Y, Z; `faces` selects which of its four faces to keep:
// bit 0: z = 0, bit 1: y = 0, bit 2: x = 0, bit 3: the slanted face x + y + z = 1.
TriangleMesh tetrahedron(int faces) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (faces & 1) m.addTriangle(0, 2, 1);
  if (faces & 2) m.addTriangle(0, 1, 3);
  if (faces & 4) m.addTriangle(0, 3, 2);
  if (faces & 8) m.addTriangle(1, 2, 3);
  return m;
}

MeshDistanceOptions density(double samples_per_area) {
  MeshDistanceOptions o;
  o.samples_per_area = samples_per_area;
  return o;
}

TEST(MeshDistance, ParallelSquaresAreTheirSeparationApart) {
  auto r = meshDistance(square(0), square(0.25f), density(400));
  ASSERT_TRUE(r) << r.error();
  EXPECT_NEAR(r->hausdorff, 0.25, 1e-12);
  EXPECT_NEAR(r->a_to_b.max, 0.25, 1e-12);
  EXPECT_NEAR(r->b_to_a.max, 0.25, 1e-12);
  EXPECT_NEAR(r->a_to_b.mean, 0.25, 1e-12);
  EXPECT_NEAR(r->a_to_b.rms, 0.25, 1e-12);
  EXPECT_NEAR(r->rms, 0.25, 1e-12);
  EXPECT_NEAR(r->a_to_b.area, 1.0, 1e-12);
  EXPECT_NEAR(r->diagonal, std::sqrt(2.0 + 0.0625), 1e-7);
  // 400 per unit area: each triangle (area 1/2) is cut k = ⌈√200⌉ = 15 times: 2·15² + 4 vertices.
  EXPECT_EQ(r->a_to_b.samples, 2u * 15 * 15 + 4);
}

// A = [0, 1]² at z = 0, B the same shifted by s along x and lifted by d. From A, the strip
// x < s sees B's edge x = s: distance √(d² + (s − x)²); the rest sees B's face: d. So
//   h = √(d² + s²) (along x = 0),  mean = ∫₀ˢ √(d² + u²) du + (1 − s)·d,  RMS² = d² + s³/3,
// with ∫₀ˢ √(d² + u²) du = s/2·√(d² + s²) + d²/2·ln((s + √(d² + s²)) / d).
TEST(MeshDistance, OffsetSquaresHandComputed) {
  const double d = 0.3, s = 0.4;
  auto r = meshDistance(square(0), square(float(d), float(s)), density(20000));
  ASSERT_TRUE(r) << r.error();
  const double h = std::sqrt(d * d + s * s);
  EXPECT_NEAR(r->a_to_b.max, h, 1e-7);
  EXPECT_NEAR(r->b_to_a.max, h, 1e-7);
  const double integral = s / 2 * h + d * d / 2 * std::log((s + h) / d);
  EXPECT_NEAR(r->a_to_b.mean, integral + (1 - s) * d, 2e-5);
  EXPECT_NEAR(r->a_to_b.rms, std::sqrt(d * d + s * s * s / 3), 2e-5);
  EXPECT_NEAR(r->rms, std::sqrt(d * d + s * s * s / 3), 2e-5);  // symmetric
  // The witness realises the maximum.
  EXPECT_NEAR(distance(r->a_to_b.max_point, r->a_to_b.max_closest), r->a_to_b.max, 1e-12);
  EXPECT_NEAR(r->a_to_b.max_point.x, 0.0, 1e-7);
}

// A = the unit cube, B = A scaled by 1.1 about its centre (half-size 0.55, centre at 0.5).
// A → B: a point of A's face is 0.05 from B's parallel face and farther from the others, so
// every point is exactly 0.05 away: h = mean = RMS = 0.05.
// B → A: a point of B's face x = 0.55 (centred coordinates) is outside A; its distance is
// √(0.05² + max(0, |y| − 0.5)² + max(0, |z| − 0.5)²), largest at B's corners: h = 0.05·√3. With
// y, z uniform on [−0.55, 0.55], E[max(0, |y| − 0.5)²] = (2/1.1)·0.05³/3, so
// RMS² = 0.05² + 2·(2/1.1)·0.05³/3.
TEST(MeshDistance, CubeAgainstScaledCube) {
  auto r = meshDistance(cube(0, 1), cube(-0.05f, 1.05f), density(40000));
  ASSERT_TRUE(r) << r.error();
  EXPECT_NEAR(r->a_to_b.max, 0.05, 1e-6);
  EXPECT_NEAR(r->a_to_b.mean, 0.05, 1e-6);
  EXPECT_NEAR(r->a_to_b.rms, 0.05, 1e-6);
  EXPECT_NEAR(r->b_to_a.max, 0.05 * std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(r->hausdorff, 0.05 * std::sqrt(3.0), 1e-6);
  const double rms_ba = std::sqrt(0.0025 + 2 * (2 / 1.1) * 0.05 * 0.05 * 0.05 / 3);
  EXPECT_NEAR(r->b_to_a.rms, rms_ba, 1e-5);
}

// B ⊂ A: h(B, A) = 0. A → B: the distance to one convex triangle is a convex function, so on
// each face of A it peaks at a vertex: the origin, 1/√3 from the slanted face.
TEST(MeshDistance, TetrahedronAgainstOneOfItsFaces) {
  auto r = meshDistance(tetrahedron(15), tetrahedron(8), density(2000));
  ASSERT_TRUE(r) << r.error();
  EXPECT_NEAR(r->a_to_b.max, 1 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(r->a_to_b.max_point, (Vec3d{0, 0, 0}));
  EXPECT_LT(r->b_to_a.max, 1e-12);
  EXPECT_NEAR(r->hausdorff, 1 / std::sqrt(3.0), 1e-12);
}

// B = the three right-angled faces. A point (x, y, z) of the slanted face (x + y + z = 1) is
// min(x, y, z) from B (its projection onto each coordinate plane lies in that face), so
// h(A, B) = 1/3 at the face's centroid — not a vertex: the sample maximum is below it by at most
// the error bound. With (x, y, z) uniform on the face (Dirichlet(1, 1, 1)), P(min > t) =
// (1 − 3t)², so E[min] = 1/9 and E[min²] = 1/54; the right-angled faces (area 3/2) add zeros to
// the slanted one's (area √3/2).
TEST(MeshDistance, TetrahedronAgainstThreeOfItsFaces) {
  auto r = meshDistance(tetrahedron(15), tetrahedron(7), density(20000));
  ASSERT_TRUE(r) << r.error();
  const OneSidedDistance& ab = r->a_to_b;
  EXPECT_LE(ab.max, 1.0 / 3 + 1e-12);
  EXPECT_GE(ab.max + ab.error_bound, 1.0 / 3 - 1e-12);
  EXPECT_GT(ab.max, 1.0 / 3 - 0.01);
  const double s3 = std::sqrt(3.0);
  EXPECT_NEAR(ab.mean, s3 / (9 * (3 + s3)), 2e-5);
  EXPECT_NEAR(ab.rms, std::sqrt(s3 / (54 * (3 + s3))), 2e-5);
  EXPECT_LT(r->b_to_a.max, 1e-12);
  EXPECT_NEAR(ab.area, 1.5 + s3 / 2, 1e-12);
}

TEST(MeshDistance, SamplesFollowTheDensityOptions) {
  MeshDistanceOptions o;
  o.total_samples = 10000;
  o.sample_vertices = false;
  auto r = meshDistance(cube(0, 1), cube(0, 2), o);
  ASSERT_TRUE(r) << r.error();
  // 10000 over an area of 6 + 24: k = ⌈√(0.5·333.3)⌉ = 13 and ⌈√(2·333.3)⌉ = 26 a triangle.
  EXPECT_EQ(r->a_to_b.samples, 12u * 13 * 13);
  EXPECT_EQ(r->b_to_a.samples, 12u * 26 * 26);
  // Default: spacing s = 0.002·D, density 4 / (√3 s²).
  auto d = meshDistance(square(0), square(0.25f));
  ASSERT_TRUE(d) << d.error();
  const double s = 0.002 * d->diagonal, rho = 4 / (std::sqrt(3.0) * s * s);
  const uint64_t k = uint64_t(std::ceil(std::sqrt(0.5 * rho)));
  EXPECT_EQ(d->a_to_b.samples, 2 * k * k + 4);
  EXPECT_LE(d->a_to_b.error_bound, std::sqrt(2.0) / double(k) + 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Against an exhaustive reference.

// A jittered sphere, so that no two triangles are alike and no distance is special.
TriangleMesh bumpySphere(int slices, int stacks, float radius, float jitter, uint32_t seed) {
  TriangleMesh m = *sphere(radius, slices, stacks);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-jitter, jitter);
  for (Vec3f& p : m.positions) p += Vec3f{u(rng), u(rng), u(rng)};
  return m;
}

std::vector<Triangle3d> trianglesOf(const TriangleMesh& m) {
  std::vector<Triangle3d> t(m.triangleCount());
  for (size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) t[i].v[k] = vecCast<double>(m.positions[m.indices[3 * i + k]]);
  return t;
}

double bruteForceDistance(const Vec3d& p, const std::vector<Triangle3d>& tris) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle3d& t : tris) best = std::min(best, distance(p, t).squared);
  return std::sqrt(best);
}

// The exhaustive one-sided reference: every point of an n-fold barycentric grid of each
// triangle (vertices, edges and interior), each measured against every triangle of `to`. The
// true h lies in [max, max + bound], bound = the largest grid cell (longest edge / n). The RMS
// by the centroid rule on the n² cells.
struct Reference {
  double max = 0, bound = 0, rms = 0;
};
Reference exhaustive(const TriangleMesh& from, const TriangleMesh& to, int n) {
  const auto tf = trianglesOf(from), tt = trianglesOf(to);
  Reference ref;
  double sum2 = 0, area = 0;
  for (const Triangle3d& t : tf) {
    auto at = [&](double i, double j) { return t.at(i / n, j / n); };
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        ref.max = std::max(ref.max, bruteForceDistance(at(i, j), tt));
    const double cell = t.area() / (n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const double up = bruteForceDistance(at(i + 1.0 / 3, j + 1.0 / 3), tt);
        sum2 += cell * up * up;
        if (i + j + 1 < n) {
          const double down = bruteForceDistance(at(i + 2.0 / 3, j + 2.0 / 3), tt);
          sum2 += cell * down * down;
        }
      }
    area += t.area();
    const double longest =
        std::max({distance(t.v[0], t.v[1]), distance(t.v[1], t.v[2]), distance(t.v[2], t.v[0])});
    ref.bound = std::max(ref.bound, longest / n);
  }
  ref.rms = std::sqrt(sum2 / area);
  return ref;
}

TEST(MeshDistance, SampledMetricAgreesWithExhaustiveReference) {
  const TriangleMesh a = bumpySphere(10, 6, 1.0f, 0.08f, 1);
  const TriangleMesh b = bumpySphere(7, 5, 1.05f, 0.1f, 2);
  auto r = meshDistance(a, b, density(3000));
  ASSERT_TRUE(r) << r.error();
  const Reference ab = exhaustive(a, b, 10), ba = exhaustive(b, a, 10);
  const OneSidedDistance* sides[2] = {&r->a_to_b, &r->b_to_a};
  const Reference* refs[2] = {&ab, &ba};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "a to b" : "b to a");
    const OneSidedDistance& s = *sides[k];
    const Reference& ref = *refs[k];
    // Both are lower bounds of the same h, each within its own bound of it.
    EXPECT_LE(ref.max, s.max + s.error_bound + 1e-12);
    EXPECT_LE(s.max, ref.max + ref.bound + 1e-12);
    EXPECT_NEAR(s.max, ref.max, 0.02 * ref.max);
    EXPECT_NEAR(s.rms, ref.rms, 0.01 * ref.rms);
    // The reported maximum is the witness's exact distance.
    EXPECT_NEAR(bruteForceDistance(s.max_point, trianglesOf(k == 0 ? b : a)), s.max, 1e-12);
  }
}

TEST(MeshDistance, TreeQueryEqualsBruteForce) {
  TriangleMesh m = bumpySphere(16, 9, 1.0f, 0.05f, 3);
  // A few triangles the Voronoi-region kernel leaves to the general query: zero area, a
  // needle, a sliver, and two coplanar neighbours.
  const uint32_t base = uint32_t(m.positions.size());
  m.positions.insert(m.positions.end(), {{2, 0, 0},
                                         {2, 0, 0},
                                         {2.5f, 0.2f, 0},
                                         {0, 2, 0},
                                         {0, 2.5f, 0},
                                         {0, 3, 1e-7f},
                                         {0, 0, 2},
                                         {0.5f, 0, 2},
                                         {1, 0, 2.0000001f},
                                         {0.5f, 0.5f, 2}});
  m.addTriangle(base, base + 1, base + 2);      // two equal points
  m.addTriangle(base + 3, base + 4, base + 5);  // needle
  m.addTriangle(base + 6, base + 7, base + 8);  // sliver
  m.addTriangle(base + 6, base + 8, base + 9);
  const auto tris = trianglesOf(m);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-3, 3), t(0, 1);
  std::normal_distribution<double> g(0, 0.02);
  std::vector<Vec3d> points;
  for (int i = 0; i < 1500; ++i) points.push_back({u(rng), u(rng), u(rng)});
  for (const Triangle3d& tri : tris) {  // near the surface, where answers are close calls
    double a = t(rng), b = t(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    points.push_back(tri.at(a, b) + Vec3d{g(rng), g(rng), g(rng)});
    points.push_back(tri.v[0]);
  }
  auto d = distancesToMesh(points, m);
  ASSERT_TRUE(d) << d.error();
  ASSERT_EQ(d->size(), points.size());
  for (size_t i = 0; i < points.size(); ++i)
    ASSERT_NEAR((*d)[i], bruteForceDistance(points[i], tris), 1e-12) << "point " << i;
}

TEST(MeshDistance, SameNumbersForAnyThreadCount) {
  const TriangleMesh a = bumpySphere(40, 20, 1.0f, 0.01f, 4);  // 1520 triangles: many chunks
  const TriangleMesh b = bumpySphere(15, 8, 1.0f, 0.02f, 5);
  MeshDistance results[3];
  const int threads[3] = {1, 2, 3};
  for (int i = 0; i < 3; ++i) {
    const ThreadLimit limit(threads[i]);
    auto r = meshDistance(a, b, density(2000));
    ASSERT_TRUE(r) << r.error();
    results[i] = *r;
  }
  for (int i = 1; i < 3; ++i) {
    EXPECT_EQ(results[i].hausdorff, results[0].hausdorff);
    EXPECT_EQ(results[i].rms, results[0].rms);
    EXPECT_EQ(results[i].a_to_b.mean, results[0].a_to_b.mean);
    EXPECT_EQ(results[i].b_to_a.rms, results[0].b_to_a.rms);
    EXPECT_EQ(results[i].a_to_b.max_point, results[0].a_to_b.max_point);
    EXPECT_EQ(results[i].b_to_a.max_closest, results[0].b_to_a.max_closest);
    EXPECT_EQ(results[i].a_to_b.samples, results[0].a_to_b.samples);
  }
  auto one = oneSidedDistance(a, b, density(2000));
  ASSERT_TRUE(one) << one.error();
  EXPECT_EQ(one->max, results[0].a_to_b.max);
  EXPECT_EQ(one->rms, results[0].a_to_b.rms);
  // A different seed moves the samples, not the answer.
  MeshDistanceOptions other = density(2000);
  other.seed = 12345;
  auto r2 = meshDistance(a, b, other);
  ASSERT_TRUE(r2);
  EXPECT_NE(r2->rms, results[0].rms);
  EXPECT_NEAR(r2->rms, results[0].rms, 0.01 * results[0].rms);
}

// Vertices only: the maximum is exactly the largest vertex distance both ways (brute force over
// distancesToMesh), never above the sampled one's, and the bound is the longest edge.
TEST(MeshDistance, VerticesOnlyIsTheLargestVertexDistance) {
  TriangleMesh a = bumpySphere(24, 12, 1.0f, 0.05f, 3), b = bumpySphere(10, 6, 1.0f, 0.0f, 4);
  MeshDistanceOptions o;
  o.sample_triangles = false;
  auto v = meshDistance(a, b, o);
  auto full = meshDistance(a, b);
  ASSERT_TRUE(v && full);
  double expect = 0;
  for (auto [from, to] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
    std::vector<Vec3d> points;
    for (const Vec3f& p : from->positions) points.push_back(vecCast<double>(p));
    auto d = distancesToMesh(points, *to);
    ASSERT_TRUE(d);
    for (double x : *d) expect = std::max(expect, x);
  }
  EXPECT_DOUBLE_EQ(v->hausdorff, expect);
  EXPECT_LE(v->hausdorff, full->hausdorff);
  EXPECT_GT(v->a_to_b.error_bound, 0);
  o.sample_vertices = false;
  EXPECT_FALSE(meshDistance(a, b, o));
}

TEST(MeshDistance, BadInputIsAnError) {
  const TriangleMesh good = square(0);
  auto expectError = [](const Expected<MeshDistance>& r, const std::string& message) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), message);
  };
  expectError(meshDistance(TriangleMesh{}, good), "mesh a has no triangles");
  TriangleMesh odd = good;
  odd.indices.push_back(0);
  expectError(meshDistance(good, odd), "mesh b: 7 indices is not a whole number of triangles");
  TriangleMesh out_of_range = good;
  out_of_range.indices[4] = 9;
  expectError(meshDistance(good, out_of_range),
              "mesh b: triangle 1 has vertex index 9 but the mesh has 4 vertices");
  TriangleMesh nan = good;
  nan.positions[2].x = std::numeric_limits<float>::quiet_NaN();
  expectError(meshDistance(nan, good), "mesh a: vertex 2 is not finite (nan, 1, 0)");
  TriangleMesh unused_nan = good;  // a vertex no triangle uses may be anything
  unused_nan.positions.push_back({std::numeric_limits<float>::infinity(), 0, 0});
  EXPECT_TRUE(meshDistance(unused_nan, good));

  MeshDistanceOptions o;
  o.relative_spacing = std::numeric_limits<double>::quiet_NaN();
  expectError(meshDistance(good, good, o),
              "mesh distance: relative_spacing nan is not a finite number ≥ 0");
  o.relative_spacing = 0;
  expectError(meshDistance(good, good, o),
              "mesh distance: no sampling density (samples_per_area, total_samples and "
              "relative_spacing are all 0)");
  o = density(1e6);
  o.max_samples = 1000;
  auto many = meshDistance(good, good, o);
  ASSERT_FALSE(many);
  EXPECT_NE(many.error().find("is more than max_samples = 1000"), std::string::npos)
      << many.error();

  const std::vector<Vec3d> points = {{0, 0, 0}, {std::nan(""), 0, 0}};
  auto d = distancesToMesh(points, good);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error(), "point 1 is not finite (nan, 0, 0)");
  auto e = distancesToMesh(points, TriangleMesh{});
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error(), "mesh has no triangles");
}

}  // namespace
}  // namespace tessera

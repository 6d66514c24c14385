// Tests for face and vertex normals — seed 000 "Polygonal Meshes": Newell normals of polygons,
// area and angle weighting, degenerate faces and NaN positions, and a brute-force comparison on
// random meshes.
#include "tessera/mesh/normals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace tessera {
namespace {

constexpr double kPi = 3.14159265358979323846;

void expectNear(const Vec3f& a, const Vec3f& b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

PolygonMesh cube() {
  PolygonMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
  // Outward, counter-clockwise seen from outside.
  m.addFace({0, 2, 3, 1});  // z = 0
  m.addFace({4, 5, 7, 6});  // z = 1
  m.addFace({0, 1, 5, 4});  // y = 0
  m.addFace({2, 6, 7, 3});  // y = 1
  m.addFace({0, 4, 6, 2});  // x = 0
  m.addFace({1, 3, 7, 5});  // x = 1
  return m;
}

// L-shaped hexagon in the z = 0 plane, counter-clockwise, area 3:
//
//   5---4
//   |   |
//   |   3-------2
//   |           |
//   0-----------1      0 (0,0) 1 (2,0) 2 (2,1) 3 (1,1) 4 (1,2) 5 (0,2); 3 is reflex (3π/2)
const std::vector<Vec3f> kL = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};

TEST(Normals, NewellVectorIsAreaTimesNormal) {
  const uint32_t face[] = {0, 1, 2, 3, 4, 5};
  Vec3d n = newellVector(kL, face);
  EXPECT_DOUBLE_EQ(n.x, 0);
  EXPECT_DOUBLE_EQ(n.y, 0);
  EXPECT_DOUBLE_EQ(n.z, 3);
  const uint32_t reversed[] = {5, 4, 3, 2, 1, 0};
  EXPECT_DOUBLE_EQ(newellVector(kL, reversed).z, -3);
  // Far from the origin the result is the same (points are taken relative to the first).
  std::vector<Vec3f> far = kL;
  for (Vec3f& p : far) p += Vec3f{1000, -2000, 500};
  EXPECT_NEAR(newellVector(far, face).z, 3, 1e-9);
}

TEST(Normals, NonPlanarQuadGetsTheAverageDirection) {
  // A quad folded along its diagonal 0-2: the Newell normal is the sum of both halves' areas.
  std::vector<Vec3f> p = {{0, 0, 0}, {1, 0, 0.2f}, {1, 1, 0}, {0, 1, 0.2f}};
  const uint32_t face[] = {0, 1, 2, 3};
  Vec3d n = newellVector(p, face);
  EXPECT_NEAR(n.x, 0, 1e-7);
  EXPECT_NEAR(n.y, 0, 1e-7);
  EXPECT_GT(n.z, 0.9);
}

TEST(Normals, CubeFaceNormalsPointOutward) {
  std::vector<Vec3f> n = faceNormals(cube());
  ASSERT_EQ(n.size(), 6u);
  expectNear(n[0], {0, 0, -1});
  expectNear(n[1], {0, 0, 1});
  expectNear(n[2], {0, -1, 0});
  expectNear(n[3], {0, 1, 0});
  expectNear(n[4], {-1, 0, 0});
  expectNear(n[5], {1, 0, 0});
}

TEST(Normals, CubeCornerNormalsAreDiagonal) {
  for (NormalWeighting w : {NormalWeighting::kArea, NormalWeighting::kAngle}) {
    std::vector<Vec3f> n = vertexNormals(cube(), w);
    const float k = 1 / std::sqrt(3.0f);
    expectNear(n[0], {-k, -k, -k});
    expectNear(n[7], {k, k, k});
    expectNear(n[5], {k, -k, k});
  }
}

// Vertex 0 at the origin with two right-angled triangles: a big one in the z = 0 plane
// (normal +z, area 8) and a small one in the y = 0 plane (normal −y, area 0.5).
//
//   y                z
//   4                1
//   |\               |\           area weighting: 16·(+z) + 1·(−y), leaning to +z
//   | \              | \          angle weighting: π/2 each, exactly halfway
//   0--4 x           0--1 x
TEST(Normals, AreaAndAngleWeightingDiffer) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {1, 0, 0}, {0, 0, 1}};
  m.addFace({0, 1, 2});
  m.addFace({0, 3, 4});
  std::vector<Vec3f> area = vertexNormals(m, NormalWeighting::kArea);
  std::vector<Vec3f> angle = vertexNormals(m, NormalWeighting::kAngle);
  float len = std::sqrt(16.0f * 16.0f + 1.0f);
  expectNear(area[0], {0, -1 / len, 16 / len});
  const float h = 1 / std::sqrt(2.0f);
  expectNear(angle[0], {0, -h, h});
}

// At the reflex corner 3 of the L the interior angle is 3π/2, not π/2. Add the triangle
// (3 4 6) with 6 = (1, 1, 1): it lies in the x = 1 plane (normal +x) with a right angle at 3.
// The angle-weighted normal at 3 is (π/2·(+x) + 3π/2·(+z)) normalized = (1, 0, 3)/√10.
TEST(Normals, ReflexCornerUsesTheInteriorAngle) {
  PolygonMesh m;
  m.positions = kL;
  m.positions.push_back({1, 1, 1});
  m.addFace({0, 1, 2, 3, 4, 5});
  m.addFace({3, 4, 6});
  std::vector<Vec3f> f = faceNormals(m);
  expectNear(f[1], {1, 0, 0});
  std::vector<Vec3f> n = vertexNormals(m, NormalWeighting::kAngle);
  const float s = 1 / std::sqrt(10.0f);
  expectNear(n[3], {s, 0, 3 * s});
}

// A pyramid with apex 4 over the square 0 1 2 3, and the same with the side (0 1 4) split at
// the midpoint 5 of its base edge into (0 5 4) and (5 1 4): the apex's corner angle is split
// in two, and the angle-weighted normal there does not change.
TEST(Normals, AngleWeightingIgnoresHowAFaceIsTriangulated) {
  std::vector<Vec3f> p = {{0, 0, 0}, {2, 0, 0},          {2, 2, 0},
                          {0, 2, 0}, {0.7f, 0.4f, 1.3f}, {1, 0, 0}};
  PolygonMesh a, b;
  a.positions = b.positions = p;
  a.addFace({0, 1, 4});
  b.addFace({0, 5, 4});
  b.addFace({5, 1, 4});
  for (PolygonMesh* m : {&a, &b}) {
    m->addFace({1, 2, 4});
    m->addFace({2, 3, 4});
    m->addFace({3, 0, 4});
  }
  expectNear(vertexNormals(a, NormalWeighting::kAngle)[4],
             vertexNormals(b, NormalWeighting::kAngle)[4]);
}

TEST(Normals, DegenerateFacesContributeNothing) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}, {2, 0, 0}};
  m.addFace({0, 1, 2});
  m.addFace({3, 3, 1});  // repeated vertex: zero area
  m.addFace({0, 1, 4});  // collinear: zero area
  std::vector<Vec3f> f = faceNormals(m);
  expectNear(f[0], {0, 0, 1});
  EXPECT_EQ(f[1], (Vec3f{0, 0, 0}));
  EXPECT_EQ(f[2], (Vec3f{0, 0, 0}));
  for (NormalWeighting w : {NormalWeighting::kArea, NormalWeighting::kAngle}) {
    std::vector<Vec3f> n = vertexNormals(m, w);
    expectNear(n[1], {0, 0, 1});
    EXPECT_EQ(n[3], (Vec3f{0, 0, 0})) << "only in a degenerate face: no normal";
    EXPECT_EQ(n[4], (Vec3f{0, 0, 0}));
  }
}

TEST(Normals, NanPositionGivesNoNanNormal) {
  PolygonMesh m;
  const float nan = std::nanf("");
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {nan, 0, 0}, {1, 1, 0}};
  m.addFace({0, 1, 2});
  m.addFace({1, 3, 2});  // touches the NaN vertex: skipped
  m.addFace({1, 4, 2});
  for (NormalWeighting w : {NormalWeighting::kArea, NormalWeighting::kAngle}) {
    std::vector<Vec3f> n = vertexNormals(m, w);
    for (const Vec3f& v : n) EXPECT_TRUE(isFinite(v));
    expectNear(n[1], {0, 0, 1});
    EXPECT_EQ(n[3], (Vec3f{0, 0, 0}));
  }
  std::vector<Vec3f> f = faceNormals(m);
  EXPECT_EQ(f[1], (Vec3f{0, 0, 0}));
}

TEST(Normals, IsolatedVertexAndTwoSidedSheetGetZero) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {9, 9, 9}};
  m.addFace({0, 1, 2});
  m.addFace({0, 2, 1});  // the same triangle facing the other way
  std::vector<Vec3f> n = vertexNormals(m, NormalWeighting::kArea);
  for (const Vec3f& v : n) EXPECT_EQ(v, (Vec3f{0, 0, 0}));
}

TEST(Normals, TriangleMeshOverloadMatchesPolygonMesh) {
  TriangleMesh t;
  t.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  t.addTriangle(0, 2, 1);
  t.addTriangle(0, 1, 3);
  t.addTriangle(1, 2, 3);
  t.addTriangle(2, 0, 3);
  for (NormalWeighting w : {NormalWeighting::kArea, NormalWeighting::kAngle})
    EXPECT_EQ(vertexNormals(t, w), vertexNormals(toPolygonMesh(t), w));
}

// Brute force: for each vertex, loop over all faces and add the contribution of every corner
// at that vertex, computing angles with acos of normalized edges.
std::vector<Vec3f> naiveNormals(const PolygonMesh& m, NormalWeighting w) {
  std::vector<Vec3f> out(m.vertexCount());
  for (size_t v = 0; v < m.vertexCount(); ++v) {
    Vec3d sum{};
    for (size_t f = 0; f < m.faceCount(); ++f) {
      auto face = m.face(f);
      Vec3d area{};
      for (size_t i = 1; i + 1 < face.size(); ++i)
        area += cross(vecCast<double>(m.positions[face[i]] - m.positions[face[0]]),
                      vecCast<double>(m.positions[face[i + 1]] - m.positions[face[0]]));
      area *= 0.5;
      if (length(area) == 0) continue;
      for (size_t i = 0; i < face.size(); ++i) {
        if (face[i] != v) continue;
        if (w == NormalWeighting::kArea) {
          sum += area;
        } else {
          Vec3d p = vecCast<double>(m.positions[face[i]]);
          Vec3d a = normalize(
              vecCast<double>(m.positions[face[(i + face.size() - 1) % face.size()]]) - p);
          Vec3d b = normalize(vecCast<double>(m.positions[face[(i + 1) % face.size()]]) - p);
          sum += normalize(area) * std::acos(std::clamp(dot(a, b), -1.0, 1.0));
        }
      }
    }
    out[v] = length(sum) > 0 ? vecCast<float>(normalize(sum)) : Vec3f{};
  }
  return out;
}

TEST(Normals, RandomMeshesMatchBruteForce) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> coord(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    PolygonMesh m;
    const uint32_t n = 5 + rng() % 20;
    for (uint32_t i = 0; i < n; ++i) m.positions.push_back({coord(rng), coord(rng), coord(rng)});
    for (int f = 0; f < 30; ++f) {
      uint32_t a = rng() % n, b = rng() % n, c = rng() % n;
      if (a == b || b == c || a == c) continue;
      m.addFace({a, b, c});
    }
    for (NormalWeighting w : {NormalWeighting::kArea, NormalWeighting::kAngle}) {
      std::vector<Vec3f> got = vertexNormals(m, w), want = naiveNormals(m, w);
      for (size_t v = 0; v < n; ++v) {
        if (lengthSquared(want[v]) == 0) continue;
        expectNear(got[v], want[v], 1e-4f);
      }
    }
  }
}

TEST(Normals, SphereVertexNormalsAreRadial) {
  // A UV sphere: every vertex normal is close to its position (unit radius).
  PolygonMesh m;
  const int rings = 12, segments = 24;
  m.positions.push_back({0, 0, 1});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      double t = kPi * r / rings, p = 2 * kPi * s / segments;
      m.positions.push_back(
          vecCast<float>(Vec3d{std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)}));
    }
  m.positions.push_back({0, 0, -1});
  auto at = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  const uint32_t south = uint32_t(m.positions.size() - 1);
  for (int s = 0; s < segments; ++s) {
    m.addFace({0, at(1, s), at(1, s + 1)});
    for (int r = 1; r + 1 < rings; ++r)
      m.addFace({at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s + 1)});
    m.addFace({south, at(rings - 1, s + 1), at(rings - 1, s)});
  }
  for (NormalWeighting w : {NormalWeighting::kArea, NormalWeighting::kAngle}) {
    std::vector<Vec3f> n = vertexNormals(m, w);
    for (size_t v = 0; v < n.size(); ++v) EXPECT_GT(dot(n[v], m.positions[v]), 0.995f) << v;
  }
}

}  // namespace
}  // namespace tessera

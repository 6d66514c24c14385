// Edge-collapse decimation (tessera/lod/decimate.h) and the continuous-LOD runtime
// (tessera/lod/clod_mesh.h), against independent references: the collapse sequence replayed
// step by step (folds), the topology analysis of tessera/mesh (genus, boundary loops,
// manifoldness), hand-computed fixtures, and a brute-force minimum for the heap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>
#include <string>

#include "tessera/core/parallel.h"
#include "tessera/lod/clod_mesh.h"
#include "tessera/lod/decimate.h"
#include "tessera/lod/detail/edge_heap.h"
#include "tessera/lod/mesh_distance.h"
#include "tessera/mesh/generators.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/topology.h"
#include "tessera/mesh/triangulate.h"

namespace tessera {
namespace {

TriangleMesh torusMesh() {
  return *torus(2.0f, 0.7f, 48, 24);
}

// A torus with every vertex pushed along a random direction: a curved surface with noise, so
// collapses are refused by the look-ahead now and then.
TriangleMesh noisyTorus(uint32_t seed) {
  TriangleMesh m = torusMesh();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.03f, 0.03f);
  for (Vec3f& p : m.positions) p += Vec3f{u(rng), u(rng), u(rng)};
  return m;
}

// An n × n grid of unit squares in the plane z = 0, two triangles each: a disc with one
// boundary loop.
TriangleMesh grid(int n) {
  TriangleMesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.push_back({float(x), float(y), 0});
  auto id = [n](int x, int y) { return uint32_t(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      m.addTriangle(id(x, y), id(x + 1, y), id(x + 1, y + 1));
      m.addTriangle(id(x, y), id(x + 1, y + 1), id(x, y + 1));
    }
  return m;
}

std::string meshDir() {
  const char* dir = std::getenv("TESSERA_MESHES");
  return dir && *dir ? dir : "";
}

TriangleMesh loadOrSkip(const std::string& name, bool& ok) {
  ok = false;
  if (meshDir().empty()) return {};
  auto doc = io::readMesh(meshDir() + "/" + name);
  if (!doc) return {};
  ok = true;
  return triangulate(doc->mesh);
}

Vec3d normalOf(std::span<const Vec3f> p, const uint32_t* v) {
  Vec3d a = vecCast<double>(p[v[0]]), b = vecCast<double>(p[v[1]]), c = vecCast<double>(p[v[2]]);
  return cross(b - a, c - a);
}

// Replays the recorded collapses one by one on a copy of the full-detail arrays and checks
// every triangle that a collapse changes (the ones around VKeep afterwards): its normal turns by
// at most max_angle from the one it had just before, and it does not vanish.
void expectNoFolds(const CollapseSequence& seq, double max_angle) {
  std::vector<uint32_t> idx = seq.indices;
  std::vector<Vec3f> pos = seq.positions;
  double cos_max = std::cos(max_angle * M_PI / 180) - 1e-6;
  std::vector<std::vector<uint32_t>> around(pos.size());  // vertex → triangles (a superset)
  for (size_t t = 0; t < idx.size() / 3; ++t)
    for (int k = 0; k < 3; ++k) around[idx[3 * t + k]].push_back(uint32_t(t));
  size_t live = idx.size() / 3;
  for (size_t c = 0; c < seq.records.size(); ++c) {
    const CollapseRecord& r = seq.records[c];
    // Before: normals of every live triangle that has keep or thrown.
    std::vector<std::pair<size_t, Vec3d>> before;
    for (uint32_t v : {r.keep, r.thrown})
      for (uint32_t t : around[v]) {
        const uint32_t* tv = &idx[3 * t];
        if (t >= live || (tv[0] != v && tv[1] != v && tv[2] != v)) continue;
        bool seen = false;
        for (auto& b : before) seen |= b.first == t;
        if (!seen) before.push_back({t, normalOf(pos, tv)});
      }
    for (uint32_t i = 0; i < r.slot_count; ++i) {
      uint32_t s = seq.index_slots[r.slot_begin + i];
      ASSERT_EQ(idx[s], r.thrown) << "collapse " << c;
      idx[s] = r.keep;
      around[r.keep].push_back(s / 3);
    }
    pos[r.keep] = r.keep_after;
    live = r.triangle_count;
    for (auto& [t, n0] : before) {
      if (t >= live) continue;  // deleted by this collapse
      const uint32_t* v = &idx[3 * t];
      for (int k = 0; k < 3; ++k)
        ASSERT_NE(v[k], r.thrown) << "collapse " << c << " triangle " << t;
      Vec3d n1 = normalOf(pos, v);
      double l0 = length(n0), l1 = length(n1);
      if (l0 == 0) continue;  // degenerate before: no normal to keep
      ASSERT_GT(l1, 0) << "collapse " << c << " made triangle " << t << " degenerate";
      ASSERT_GE(dot(n0, n1) / (l0 * l1), cos_max)
          << "collapse " << c << " turned triangle " << t << " by more than " << max_angle;
    }
    // The deleted triangles are exactly the ones past the new count, and none of the live ones
    // still has the thrown vertex.
    for (uint32_t t : around[r.thrown]) {
      const uint32_t* v = &idx[3 * t];
      if (t < live) {
        ASSERT_TRUE(v[0] != r.thrown && v[1] != r.thrown && v[2] != r.thrown);
      }
    }
  }
}

TopologyReport topology(const TriangleMesh& m) {
  return analyzeTopology(toPolygonMesh(m));
}

TEST(Decimate, ReachesTheTriangleTarget) {
  TriangleMesh m = torusMesh();
  for (size_t target : {size_t(2000), size_t(500), size_t(100)}) {
    DecimateOptions o;
    o.target_triangles = target;
    auto r = decimate(m, o);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_LE(r->mesh.triangleCount(), target);
    EXPECT_GE(r->mesh.triangleCount() + 2, target);  // a collapse removes two triangles
    EXPECT_EQ(r->stats.triangles_out, r->mesh.triangleCount());
  }
}

TEST(Decimate, NeverFoldsATriangle) {
  for (double angle : {30.0, 75.0}) {
    for (uint32_t seed : {1u, 2u, 3u}) {
      DecimateOptions o;
      o.target_triangles = 60;
      o.max_normal_angle = angle;
      o.record_collapses = true;
      auto r = decimate(noisyTorus(seed), o);
      ASSERT_TRUE(r) << r.status().message();
      EXPECT_GT(r->stats.rejected_fold, 0u) << "the look-ahead was never exercised";
      expectNoFolds(r->sequence, angle);
    }
  }
}

TEST(Decimate, NeverFoldsOnRealMeshes) {
  for (const char* name : {"fandisk.off", "elephant-with-holes.off", "bunny00.off"}) {
    bool ok = false;
    TriangleMesh m = loadOrSkip(name, ok);
    if (!ok) GTEST_SKIP() << "TESSERA_MESHES is not set";
    DecimateOptions o;
    o.target_triangles = m.triangleCount() / 100;
    o.record_collapses = true;
    auto r = decimate(m, o);
    ASSERT_TRUE(r) << r.status().message();
    expectNoFolds(r->sequence, o.max_normal_angle);
  }
}

TEST(Decimate, KeepsGenusBoundaryLoopsAndManifoldness) {
  struct Input {
    std::string name;
    TriangleMesh mesh;
  };
  std::vector<Input> inputs = {{"torus", noisyTorus(7)}, {"grid", grid(12)}};
  for (const char* name : {"double-torus-example.off", "elephant-with-holes.off", "3torus.off",
                           "mesh_with_border.off"}) {
    bool ok = false;
    TriangleMesh m = loadOrSkip(name, ok);
    if (ok) inputs.push_back({name, std::move(m)});
  }
  for (const Input& in : inputs) {
    TopologyReport before = topology(in.mesh);
    for (bool lock : {false, true}) {
      DecimateOptions o;
      o.target_triangles = 4;  // as far as the topology lets it go
      o.lock_boundary = lock;
      auto r = decimate(in.mesh, o);
      ASSERT_TRUE(r) << r.status().message();
      TopologyReport after = topology(r->mesh);
      SCOPED_TRACE(in.name + (lock ? " locked boundary" : ""));
      // (3torus.off is a minimal triangulation of genus 3: no collapse keeps its topology.)
      if (in.name != "3torus.off") {
        EXPECT_LT(r->mesh.triangleCount(), in.mesh.triangleCount());
      }
      EXPECT_EQ(after.genus, before.genus);
      EXPECT_EQ(after.boundary_loops, before.boundary_loops);
      EXPECT_EQ(after.components, before.components);
      EXPECT_EQ(after.manifold, before.manifold);
      EXPECT_EQ(after.nonmanifold_vertices, 0u);
      EXPECT_EQ(after.degenerate_faces, 0u);
      if (lock) {
        EXPECT_EQ(after.boundary_edges, before.boundary_edges);
      }
    }
  }
}

// A flat 12 × 12 grid keeps its shape exactly: every collapse has zero error, the four corners
// cannot move (boundary quadrics of two directions meet there), and the area stays 144.
TEST(Decimate, FlatGridKeepsItsCornersAndArea) {
  DecimateOptions o;
  o.target_triangles = 2;
  auto r = decimate(grid(12), o);
  ASSERT_TRUE(r) << r.status().message();
  const TriangleMesh& m = r->mesh;
  double area = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    area += 0.5 * length(normalOf(m.positions, &m.indices[3 * t]));
  EXPECT_NEAR(area, 144.0, 1e-3);
  EXPECT_LE(r->stats.max_error, 1e-4);
  std::set<std::pair<float, float>> corners;
  for (const Vec3f& p : m.positions) {
    EXPECT_FLOAT_EQ(p.z, 0);
    if ((p.x == 0 || p.x == 12) && (p.y == 0 || p.y == 12)) corners.insert({p.x, p.y});
  }
  EXPECT_EQ(corners.size(), 4u);
  EXPECT_LE(m.triangleCount(), 8u);
}

TEST(Decimate, LockedBoundaryKeepsEveryBoundaryVertex) {
  TriangleMesh in = grid(10);
  for (Vec3f& p : in.positions) p.z = 0.05f * std::sin(p.x) * std::cos(p.y);  // not flat
  DecimateOptions o;
  o.target_triangles = 10;
  o.lock_boundary = true;
  auto r = decimate(in, o);
  ASSERT_TRUE(r) << r.status().message();
  std::set<std::pair<float, float>> kept;
  for (const Vec3f& p : r->mesh.positions) kept.insert({p.x, p.y});
  for (const Vec3f& p : in.positions)
    if (p.x == 0 || p.y == 0 || p.x == 10 || p.y == 10) {
      EXPECT_TRUE(kept.count({p.x, p.y})) << "boundary vertex " << p.x << "," << p.y << " lost";
    }
}

TEST(Decimate, EndpointPlacementNeverMovesAVertex) {
  TriangleMesh in = noisyTorus(3);
  DecimateOptions o;
  o.target_triangles = 300;
  o.placement = Placement::kEndpoint;
  auto r = decimate(in, o);
  ASSERT_TRUE(r) << r.status().message();
  std::set<std::tuple<float, float, float>> input;
  for (const Vec3f& p : in.positions) input.insert({p.x, p.y, p.z});
  for (const Vec3f& p : r->mesh.positions) EXPECT_TRUE(input.count({p.x, p.y, p.z}));
}

TEST(Decimate, ErrorBoundStopsEarly) {
  TriangleMesh in = noisyTorus(5);
  DecimateOptions loose, tight;
  loose.max_error = 0.2;
  tight.max_error = 0.01;
  auto a = decimate(in, loose), b = decimate(in, tight);
  ASSERT_TRUE(a && b);
  EXPECT_LE(a->stats.max_error, 0.2);
  EXPECT_LE(b->stats.max_error, 0.01);
  EXPECT_LT(a->mesh.triangleCount(), b->mesh.triangleCount());
  EXPECT_LT(b->mesh.triangleCount(), in.triangleCount());
}

// The bound is on the measured Hausdorff distance: checked here with a different sampling seed
// at four times the density, allowing the default density's own resolution.
TEST(Decimate, HonoursTheErrorBoundAsHausdorffDistance) {
  struct Input {
    std::string name;
    TriangleMesh mesh;
    double bound;
  };
  std::vector<Input> inputs = {{"noisy torus", noisyTorus(4), 0.08}};
  bool ok = false;
  TriangleMesh fandisk = loadOrSkip("fandisk.off", ok);
  if (ok) inputs.push_back({"fandisk", fandisk, 0.004});
  for (const Input& in : inputs) {
    DecimateOptions o;
    o.max_error = in.bound;
    auto r = decimate(in.mesh, o);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_LT(r->mesh.triangleCount(), in.mesh.triangleCount() / 4) << in.name;
    MeshDistanceOptions dense;
    dense.relative_spacing = 0.001;
    dense.seed = 99;
    auto d = meshDistance(in.mesh, r->mesh, dense);
    auto coarse = meshDistance(in.mesh, r->mesh);
    ASSERT_TRUE(d && coarse);
    double resolution = std::max(coarse->a_to_b.error_bound, coarse->b_to_a.error_bound);
    EXPECT_LE(coarse->hausdorff, in.bound) << in.name;
    EXPECT_LE(d->hausdorff, in.bound + resolution) << in.name;
    // Without the Hausdorff bound the quadric error alone stops later, and strays farther.
    o.hausdorff_bound = false;
    auto q = decimate(in.mesh, o);
    ASSERT_TRUE(q);
    EXPECT_LE(q->mesh.triangleCount(), r->mesh.triangleCount()) << in.name;
  }
}

TEST(Decimate, SameOutputEveryRunAndThreadCount) {
  TriangleMesh in = *geodesicSphere(1.0f, 6);  // 81 920 triangles: several parallel chunks
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-0.002f, 0.002f);
  for (Vec3f& p : in.positions) p += Vec3f{u(rng), u(rng), u(rng)};
  DecimateOptions o;
  o.target_triangles = 2000;
  auto a = decimate(in, o), b = decimate(in, o);
  Expected<DecimateResult> c = Status::error("not run");
  {
    ThreadLimit one(1);
    c = decimate(in, o);
  }
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->mesh.indices, b->mesh.indices);
  EXPECT_EQ(a->mesh.positions, b->mesh.positions);
  EXPECT_EQ(a->mesh.indices, c->mesh.indices);
  EXPECT_EQ(a->mesh.positions, c->mesh.positions);
}

TEST(Decimate, BadInputIsAnErrorThatNamesThePlace) {
  TriangleMesh m = grid(2);
  m.positions[4].y = std::nanf("");
  auto r = decimate(m, {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("vertex 4"), std::string::npos) << r.status().message();

  TriangleMesh bad_index = grid(2);
  bad_index.indices[5] = 99;
  auto r2 = decimate(bad_index, {});
  ASSERT_FALSE(r2);
  EXPECT_NE(r2.status().message().find("triangle 1"), std::string::npos) << r2.status().message();

  DecimateOptions angle;
  angle.max_normal_angle = -3;
  EXPECT_FALSE(decimate(grid(2), angle));
}

TEST(Decimate, DegenerateAndEmptyInputs) {
  TriangleMesh empty;
  auto r = decimate(empty, {});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->mesh.triangleCount(), 0u);
  // A repeated index is dropped; a lone triangle is never erased.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.addTriangle(0, 1, 2);
  m.addTriangle(0, 0, 1);
  DecimateOptions o;
  o.target_triangles = 0;
  auto r2 = decimate(m, o);
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->mesh.triangleCount(), 1u);
}

// Three triangles on one edge: the edge and its endpoints are kept.
TEST(Decimate, NonManifoldEdgeIsKept) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}};
  m.addTriangle(0, 1, 2);
  m.addTriangle(1, 0, 3);
  m.addTriangle(0, 1, 4);
  DecimateOptions o;
  o.target_triangles = 0;
  auto r = decimate(m, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->mesh.triangleCount(), 3u);
}

TEST(EdgeHeap, MatchesBruteForceMinimum) {
  std::mt19937 rng(12111);
  std::uniform_real_distribution<float> u(0, 100);
  const uint32_t n = 500;
  std::vector<float> key(n);
  for (float& k : key) k = std::floor(u(rng));  // ties on purpose
  detail::EdgeHeap heap;
  heap.build(key);
  std::vector<bool> in(n, true);
  for (int step = 0; step < 3000 && !heap.empty(); ++step) {
    // The brute-force minimum (ties by id) must be the top.
    uint32_t best = ~0u;
    for (uint32_t i = 0; i < n; ++i)
      if (in[i] && (best == ~0u || key[i] < key[best])) best = i;
    ASSERT_EQ(heap.top(), best);
    ASSERT_EQ(heap.topKey(), key[best]);
    uint32_t id = uint32_t(rng() % n);
    if (!in[id]) continue;
    if (rng() % 3 == 0) {
      heap.remove(id);
      in[id] = false;
    } else {
      key[id] = std::floor(u(rng));
      heap.update(id, key[id]);
    }
  }
}

CollapseSequence sequenceOf(const TriangleMesh& m, size_t target = 0) {
  DecimateOptions o;
  o.target_triangles = target;
  o.record_collapses = true;
  return decimate(m, o)->sequence;
}

TEST(ClodMesh, SameLevelFromAboveAndBelow) {
  auto seq = std::make_shared<const CollapseSequence>(sequenceOf(noisyTorus(21)));
  ClodMesh down(seq), up(seq);
  up.setCollapses(up.maxCollapses());
  std::mt19937 rng(5);
  for (int i = 0; i < 40; ++i) {
    size_t k = rng() % (seq->records.size() + 1);
    ClodMesh fresh(seq);
    fresh.setCollapses(k);  // from full detail, downwards
    up.setCollapses(k);     // from wherever it was, often upwards
    down.setCollapses(k);
    ASSERT_EQ(fresh.triangleCount(), up.triangleCount());
    ASSERT_TRUE(std::equal(fresh.indices().begin(), fresh.indices().end(), up.indices().begin()));
    ASSERT_TRUE(
        std::equal(fresh.positions().begin(), fresh.positions().end(), up.positions().begin()));
    ASSERT_TRUE(std::equal(fresh.indices().begin(), fresh.indices().end(), down.indices().begin()));
  }
  // Back to full detail gives the input arrays exactly.
  up.setCollapses(0);
  EXPECT_TRUE(std::equal(seq->indices.begin(), seq->indices.end(), up.indices().begin()));
  EXPECT_TRUE(std::equal(seq->positions.begin(), seq->positions.end(), up.positions().begin()));
}

// Level k of the sequence is the mesh decimate() returns for the same triangle count: the same
// triangles over the same points (compared as sets of corner positions).
TEST(ClodMesh, LevelEqualsDirectDecimation) {
  TriangleMesh in = noisyTorus(8);
  auto seq = std::make_shared<const CollapseSequence>(sequenceOf(in, 200));
  ClodMesh lod(seq);
  lod.setCollapses(lod.maxCollapses());
  DecimateOptions o;
  o.target_triangles = 200;
  auto direct = decimate(in, o);
  ASSERT_TRUE(direct);
  auto triangles = [](std::span<const uint32_t> idx, std::span<const Vec3f> pos) {
    std::multiset<std::vector<float>> out;
    for (size_t t = 0; t < idx.size() / 3; ++t) {
      std::vector<float> key;
      for (int k = 0; k < 3; ++k)
        key.insert(key.end(),
                   {pos[idx[3 * t + k]].x, pos[idx[3 * t + k]].y, pos[idx[3 * t + k]].z});
      out.insert(key);
    }
    return out;
  };
  TriangleMesh level = lod.toMesh();
  EXPECT_EQ(level.triangleCount(), direct->mesh.triangleCount());
  EXPECT_EQ(triangles(level.indices, level.positions),
            triangles(direct->mesh.indices, direct->mesh.positions));
  // Every live index is below the vertex count: the prefix of the vertex array suffices.
  for (uint32_t v : lod.indices()) EXPECT_LT(v, lod.vertexCount());
}

// After measureClodErrors a level's error is at least its measured Hausdorff distance (up to
// the coarser sampling it was measured with), so a screen-space choice keeps its promise.
TEST(ClodMesh, MeasuredErrorsBoundTheLevels) {
  TriangleMesh in = noisyTorus(12);
  CollapseSequence seq = sequenceOf(in, 30);
  std::vector<float> quadric;
  for (const CollapseRecord& r : seq.records) quadric.push_back(r.error);
  ASSERT_TRUE(measureClodErrors(in, seq));
  auto shared = std::make_shared<const CollapseSequence>(seq);
  ClodMesh lod(shared);
  for (size_t c = 1; c < seq.records.size(); ++c)
    ASSERT_GE(seq.records[c].error, seq.records[c - 1].error);
  for (size_t k : {size_t(10), seq.records.size() / 3, seq.records.size() / 2,
                   seq.records.size() - 5, seq.records.size()}) {
    lod.setCollapses(k);
    auto d = meshDistance(in, lod.toMesh());
    ASSERT_TRUE(d);
    double resolution = std::max(d->a_to_b.error_bound, d->b_to_a.error_bound);
    EXPECT_GE(seq.records[k - 1].error + resolution, d->hausdorff) << "level " << k;
    EXPECT_GE(seq.records[k - 1].error, quadric[k - 1]);
  }
}

TEST(ClodMesh, ChoosesTheLevelByError) {
  auto seq = std::make_shared<const CollapseSequence>(sequenceOf(noisyTorus(9)));
  ClodMesh lod(seq);
  EXPECT_EQ(lod.collapsesForError(-1), 0u);
  EXPECT_EQ(lod.collapsesForError(1e30), lod.maxCollapses());
  double e = seq->records[seq->records.size() / 2].error;
  size_t k = lod.collapsesForError(e);
  ASSERT_GT(k, 0u);
  EXPECT_LE(seq->records[k - 1].error, e);
  if (k < seq->records.size()) {
    EXPECT_GT(seq->records[k].error, e);
  }
  // Farther away, coarser.
  size_t near_k = lod.collapsesForScreenError(1.0, 5, 0.7, 720);
  size_t far_k = lod.collapsesForScreenError(1.0, 500, 0.7, 720);
  EXPECT_LE(near_k, far_k);
  EXPECT_GT(far_k, near_k);
}

}  // namespace
}  // namespace tessera

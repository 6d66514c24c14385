// View-dependent terrain refinement on the CPU — seed 001 §5.1 (LOD selection, the fragment
// pass: every node tested on its own, in parallel), §5.2 (triangulation, the vertex pass) and §6
// (the "tree traversing on CPU" baseline, beside it). src/tessera/lod/pquadtree.h.
//
// Terrain: makeTerrain (diamond-square, seed 1), 513² (87,381 nodes, the seed's size) and 1025²
// (349,525 nodes), 1 unit per cell, heights up to 0.15 · (size − 1). Camera: 1280 × 720, fovy
// 60°, pixel error 1 or 2 (arg px), looking across the terrain from above as the CLI's default
// view: eye c + (0, 0.35 W, 0.75 W) for a terrain of width W and bounding-box centre c (so
// `tessera lod terrain --fovy 60 --pixel-error 1` reproduces the counts). Measured:
//   TerrainSelect             selectNodes (one byte per node), 1 and 2 threads
//   TerrainTriangulate        LodTriangulator::triangulate of that selection
//   TerrainSelectTriangulate  both — the goal is ≤ 1 ms on 2 threads for 513² — with normal-cone
//                             culling off and on
//   TerrainRecursiveSelect    selectNodesRecursive (single-threaded baseline; the same cut)
//   TerrainRecursiveSelectTriangulate   the baseline + triangulate
//   TerrainBuild              PQuadtree::build (preprocessing)
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

#include "tessera/core/parallel.h"
#include "tessera/lod/pquadtree.h"

namespace {

using namespace tessera;

const PQuadtree& tree(int size) {
  static std::map<int, std::unique_ptr<PQuadtree>> trees;
  auto& t = trees[size];
  if (!t) {
    TerrainOptions o;
    o.size = size;
    o.seed = 1;
    auto image = makeTerrain(o);
    auto built = PQuadtree::build(std::move(*image));
    t = std::make_unique<PQuadtree>(std::move(*built));
  }
  return *t;
}

LodView view(int size, int pixel_error, bool cone_cull) {
  const PQuadtree& t = tree(size);
  Aabb box;
  for (size_t s = 0; s < t.sampleCount(); ++s) box.extend(t.position(uint32_t(s)));
  const Vec3f c = box.center();
  const double w = std::max(box.extent().x, box.extent().z);
  const Vec3d eye{c.x, c.y + float(0.35 * w), c.z + float(0.75 * w)};
  return *makeLodView(eye, 60 * std::numbers::pi / 180, 720, pixel_error, cone_cull);
}

void counters(benchmark::State& state, const PQuadtree& t, const std::vector<uint8_t>& s,
              size_t triangles) {
  size_t selected = 0;
  for (uint8_t b : s) selected += b == kNodeSelected;
  state.counters["nodes_total"] = double(t.nodeCount());
  state.counters["nodes_selected"] = double(selected);
  if (triangles) state.counters["triangles"] = double(triangles);
}

// Args: size, pixel error, cone cull, threads.
void TerrainSelect(benchmark::State& state) {
  const PQuadtree& t = tree(int(state.range(0)));
  const LodView v = view(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  ThreadLimit limit(int(state.range(3)));
  std::vector<uint8_t> s(t.nodeCount());
  for (auto _ : state) {
    selectNodes(t, v, s);
    benchmark::DoNotOptimize(s.data());
  }
  counters(state, t, s, 0);
}

void TerrainTriangulate(benchmark::State& state) {
  const PQuadtree& t = tree(int(state.range(0)));
  const LodView v = view(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  ThreadLimit limit(int(state.range(3)));
  std::vector<uint8_t> s(t.nodeCount());
  selectNodes(t, v, s);
  LodTriangulator tri;
  TriangleMesh mesh;
  size_t triangles = 0;
  for (auto _ : state) {
    triangles = tri.triangulate(t, s, mesh).triangles;
    benchmark::DoNotOptimize(mesh.indices.data());
  }
  counters(state, t, s, triangles);
}

// Selection (parallel or the recursive baseline) then triangulation, per iteration.
template <typename Select>
void selectAndTriangulate(benchmark::State& state, Select select) {
  const PQuadtree& t = tree(int(state.range(0)));
  const LodView v = view(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  ThreadLimit limit(int(state.range(3)));
  std::vector<uint8_t> s(t.nodeCount());
  LodTriangulator tri;
  TriangleMesh mesh;
  size_t triangles = 0;
  for (auto _ : state) {
    select(t, v, s);
    triangles = tri.triangulate(t, s, mesh).triangles;
    benchmark::DoNotOptimize(mesh.indices.data());
  }
  counters(state, t, s, triangles);
}

void TerrainSelectTriangulate(benchmark::State& state) {
  selectAndTriangulate(state, [](const PQuadtree& t, const LodView& v, std::vector<uint8_t>& s) {
    selectNodes(t, v, s);
  });
}

void TerrainRecursiveSelect(benchmark::State& state) {
  const PQuadtree& t = tree(int(state.range(0)));
  const LodView v = view(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  std::vector<uint8_t> s(t.nodeCount());
  for (auto _ : state) {
    selectNodesRecursive(t, v, s);
    benchmark::DoNotOptimize(s.data());
  }
  counters(state, t, s, 0);
}

void TerrainRecursiveSelectTriangulate(benchmark::State& state) {
  selectAndTriangulate(state, [](const PQuadtree& t, const LodView& v, std::vector<uint8_t>& s) {
    selectNodesRecursive(t, v, s);
  });
}

void TerrainBuild(benchmark::State& state) {
  TerrainOptions o;
  o.size = int(state.range(0));
  auto image = makeTerrain(o);
  for (auto _ : state) {
    auto t = PQuadtree::build(*image);
    benchmark::DoNotOptimize(t->errors().data());
  }
}

void args(benchmark::internal::Benchmark* b, bool cone_both, bool threads_both) {
  b->ArgNames({"size", "px", "cone", "threads"});
  for (int size : {513, 1025})
    for (int px : {1, 2})
      for (int cone = 0; cone <= (cone_both ? 1 : 0); ++cone)
        for (int threads = 1; threads <= (threads_both ? 2 : 1); ++threads)
          b->Args({size, px, cone, threads});
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(TerrainSelect)->Apply([](auto* b) { args(b, false, true); });
BENCHMARK(TerrainTriangulate)->Apply([](auto* b) { args(b, false, true); });
BENCHMARK(TerrainSelectTriangulate)->Apply([](auto* b) { args(b, true, true); });
BENCHMARK(TerrainRecursiveSelect)->Apply([](auto* b) { args(b, true, false); });
BENCHMARK(TerrainRecursiveSelectTriangulate)->Apply([](auto* b) { args(b, false, true); });
BENCHMARK(TerrainBuild)->Arg(513)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();

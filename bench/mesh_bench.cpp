// Halfedge build and topology analysis on a generated ~1M-triangle torus — seed 000 "Mesh Data
// Structures" (construct the neighbourhood relation; time-critical operations).
//
// The torus is a u×v grid wrapped in both directions, two triangles per cell, with vertices
// numbered row by row (the friendly order) or shuffled (the order of a scanned or welded mesh,
// where every edge lookup misses the cache).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numeric>
#include <random>

#include "tessera/mesh/halfedge.h"
#include "tessera/mesh/topology.h"
#include "tessera/mesh/weld.h"

namespace {

using tessera::PolygonMesh;

PolygonMesh makeTorus(uint32_t nu, uint32_t nv, bool shuffled) {
  PolygonMesh m;
  m.positions.resize(size_t(nu) * nv);
  std::vector<uint32_t> id(m.positions.size());
  std::iota(id.begin(), id.end(), 0u);
  if (shuffled) std::shuffle(id.begin(), id.end(), std::mt19937(7));
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      float a = 6.2831853f * float(i) / float(nu), b = 6.2831853f * float(j) / float(nv);
      m.positions[id[i * nv + j]] = {std::cos(a) * (2 + std::cos(b)),
                                     std::sin(a) * (2 + std::cos(b)), std::sin(b)};
    }
  m.indices.reserve(size_t(nu) * nv * 6);
  m.offsets.reserve(size_t(nu) * nv * 2 + 1);
  for (uint32_t i = 0; i < nu; ++i)
    for (uint32_t j = 0; j < nv; ++j) {
      uint32_t a = id[i * nv + j], b = id[((i + 1) % nu) * nv + j];
      uint32_t c = id[((i + 1) % nu) * nv + (j + 1) % nv], d = id[i * nv + (j + 1) % nv];
      m.addFace({a, b, c});
      m.addFace({a, c, d});
    }
  return m;
}

const PolygonMesh& torus(bool shuffled) {
  static const PolygonMesh plain = makeTorus(708, 708, false);  // 1,002,528 triangles
  static const PolygonMesh mixed = makeTorus(708, 708, true);
  return shuffled ? mixed : plain;
}

void BM_HalfedgeBuild(benchmark::State& state) {
  const PolygonMesh& m = torus(state.range(0) != 0);
  for (auto _ : state) {
    auto h = tessera::HalfedgeMesh::build(m);
    benchmark::DoNotOptimize(h.halfedgeCount());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.faceCount()));
}
BENCHMARK(BM_HalfedgeBuild)->Arg(0)->Arg(1)->ArgName("shuffled")->Unit(benchmark::kMillisecond);

void BM_AnalyzeTopology(benchmark::State& state) {
  const PolygonMesh& m = torus(state.range(0) != 0);
  for (auto _ : state) {
    auto r = tessera::analyzeTopology(m);
    benchmark::DoNotOptimize(r.genus);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.faceCount()));
}
BENCHMARK(BM_AnalyzeTopology)->Arg(0)->Arg(1)->ArgName("shuffled")->Unit(benchmark::kMillisecond);

// Welding the torus as an STL face set: 3 positions per triangle, ~3M points into ~0.5M.
void BM_WeldFaceSet(benchmark::State& state) {
  static const PolygonMesh soup = [] {
    const PolygonMesh& m = torus(false);
    PolygonMesh s;
    s.positions.reserve(m.indices.size());
    for (size_t f = 0; f < m.faceCount(); ++f) {
      uint32_t base = uint32_t(s.positions.size());
      for (uint32_t v : m.face(f)) s.positions.push_back(m.positions[v]);
      s.addFace({base, base + 1, base + 2});
    }
    return s;
  }();
  for (auto _ : state) {
    tessera::WeldStats stats;
    auto w = tessera::weld(soup, 1e-5f, &stats);
    benchmark::DoNotOptimize(stats.vertices_after);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(soup.vertexCount()));
}
BENCHMARK(BM_WeldFaceSet)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

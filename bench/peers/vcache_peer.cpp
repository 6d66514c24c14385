// Peer benchmark: Tessera's vertex cache optimizer (Forsyth 2006) and stripifier (seed 000
// "Triangle Strips", seed 004 "Triangle stripping") against meshoptimizer's
// meshopt_optimizeVertexCache and meshopt_stripify on the same index buffers.
//
//   build-bench/peer_vcache_peer --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Meshes: a generated ~1M-triangle UV sphere and a ~1M-triangle grid with shuffled triangle
// order (fixed seed), and, when present, /work/data/meshes/armadillo.off and bunny00.off in file
// order (TESSERA_MESHES overrides the folder), read with tessera::io::readMesh. Counters: ACMR from
// our FIFO simulator at cache sizes 16 and 32, and meshopt_analyzeVertexCache's ACMR/ATVR as an
// independent check; for strips, vertices sent per triangle (restart markers excluded and
// included). After the runs a table of medians and time ratios (ours / meshoptimizer) is printed.
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/strips.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/mesh/vertex_cache.h"

namespace {

using namespace tessera;

struct BenchMesh {
  std::string name;
  std::vector<uint32_t> indices;
  size_t vertex_count = 0;
};

// A real mesh through the project's reader, polygons triangulated.
bool readOffFile(const std::string& path, BenchMesh& mesh) {
  auto doc = io::readMesh(path);
  if (!doc) return false;
  TriangleMesh tri = triangulate(doc->mesh);
  mesh.indices = std::move(tri.indices);
  mesh.vertex_count = tri.positions.size();
  return true;
}

std::vector<uint32_t> shuffleTriangles(std::vector<uint32_t> idx, uint32_t seed) {
  std::mt19937 rng(seed);
  size_t nt = idx.size() / 3;
  std::vector<uint32_t> order(nt);
  for (size_t t = 0; t < nt; ++t) order[t] = uint32_t(t);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<uint32_t> out(idx.size());
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) out[3 * t + k] = idx[3 * order[t] + k];
  return out;
}

std::vector<BenchMesh> loadMeshes() {
  std::vector<BenchMesh> meshes;
  {
    auto s = sphere(1.0f, 1024, 512);
    meshes.push_back({"sphere1M_shuffled", shuffleTriangles(s->indices, 1), s->vertexCount()});
  }
  {
    const uint32_t w = 708;  // 2·708² ≈ 1.0M triangles
    BenchMesh g{"grid1M_shuffled", {}, size_t(w + 1) * (w + 1)};
    for (uint32_t y = 0; y < w; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        uint32_t a = y * (w + 1) + x, b = a + 1, c = a + w + 2, d = a + w + 1;
        g.indices.insert(g.indices.end(), {a, b, c, a, c, d});
      }
    g.indices = shuffleTriangles(g.indices, 2);
    meshes.push_back(std::move(g));
  }
  const char* dir = std::getenv("TESSERA_MESHES");
  std::string folder = dir ? dir : "/work/data/meshes";
  for (const char* name : {"armadillo", "bunny00"}) {
    BenchMesh m{name, {}, 0};
    if (readOffFile(folder + "/" + name + ".off", m))
      meshes.push_back(std::move(m));
    else
      std::fprintf(stderr, "note: %s/%s.off not found or not parsed; skipped\n", folder.c_str(),
                   name);
  }
  return meshes;
}

std::vector<BenchMesh>& meshes() {
  static std::vector<BenchMesh> m = loadMeshes();
  return m;
}

void cacheCounters(benchmark::State& state, const std::vector<uint32_t>& out, size_t nv) {
  state.counters["acmr16"] = simulateVertexCache(out, nv, 16).acmr;
  state.counters["acmr32"] = simulateVertexCache(out, nv, 32).acmr;
  auto mo16 = meshopt_analyzeVertexCache(out.data(), out.size(), nv, 16, 0, 0);
  auto mo32 = meshopt_analyzeVertexCache(out.data(), out.size(), nv, 32, 0, 0);
  state.counters["mo_acmr16"] = mo16.acmr;
  state.counters["mo_atvr16"] = mo16.atvr;
  state.counters["mo_acmr32"] = mo32.acmr;
  state.counters["mo_atvr32"] = mo32.atvr;
  state.counters["tris"] = double(out.size() / 3);
}

void stripCounters(benchmark::State& state, const std::vector<uint32_t>& strip, uint32_t restart,
                   size_t nv) {
  PrimitiveStats st = stripStats(strip, restart);
  state.counters["vpt"] = st.vertices_per_triangle;  // restart markers excluded
  state.counters["ipt"] = st.indices_per_triangle;   // restart markers included
  state.counters["strips"] = double(st.primitives);
  auto tris = decodeStrip(strip, restart);
  state.counters["strip_acmr16"] = simulateVertexCache(tris, nv, 16).acmr;
}

void bmTesseraVcache(benchmark::State& state, const BenchMesh* m) {
  std::vector<uint32_t> out(m->indices.size());
  for (auto _ : state) {
    optimizeVertexCacheInto(out, m->indices, m->vertex_count);
    benchmark::DoNotOptimize(out.data());
  }
  cacheCounters(state, out, m->vertex_count);
}

void bmMeshoptVcache(benchmark::State& state, const BenchMesh* m) {
  std::vector<uint32_t> out(m->indices.size());
  for (auto _ : state) {
    meshopt_optimizeVertexCache(out.data(), m->indices.data(), m->indices.size(), m->vertex_count);
    benchmark::DoNotOptimize(out.data());
  }
  cacheCounters(state, out, m->vertex_count);
}

void bmInputOrder(benchmark::State& state, const BenchMesh* m) {
  for (auto _ : state) benchmark::DoNotOptimize(m->indices.data());
  cacheCounters(state, m->indices, m->vertex_count);
}

// Strip input: the mesh as given, or first ordered by meshopt_optimizeVertexCacheStrip (the
// order meshopt_stripify's documentation asks for).
const std::vector<uint32_t>& stripInput(const BenchMesh* m, bool preordered) {
  static std::map<const BenchMesh*, std::vector<uint32_t>> cache;
  if (!preordered) return m->indices;
  auto& v = cache[m];
  if (v.empty()) {
    v.resize(m->indices.size());
    meshopt_optimizeVertexCacheStrip(v.data(), m->indices.data(), m->indices.size(),
                                     m->vertex_count);
  }
  return v;
}

void bmTesseraStrip(benchmark::State& state, const BenchMesh* m, bool preordered) {
  const auto& in = stripInput(m, preordered);
  std::vector<uint32_t> out(stripifyBound(in.size()));
  size_t n = 0;
  for (auto _ : state) {
    n = stripifyInto(out, in, m->vertex_count, kPrimitiveRestart);
    benchmark::DoNotOptimize(out.data());
  }
  out.resize(n);
  stripCounters(state, out, kPrimitiveRestart, m->vertex_count);
}

void bmMeshoptStrip(benchmark::State& state, const BenchMesh* m, bool preordered) {
  const auto& in = stripInput(m, preordered);
  std::vector<uint32_t> out(meshopt_stripifyBound(in.size()));
  size_t n = 0;
  for (auto _ : state) {
    n = meshopt_stripify(out.data(), in.data(), in.size(), m->vertex_count, ~0u);
    benchmark::DoNotOptimize(out.data());
  }
  out.resize(n);
  stripCounters(state, out, ~0u, m->vertex_count);
}

// Collects the median rows to print ours-versus-meshoptimizer ratios after the run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  struct Row {
    double ms = 0;   // real time
    double cpu = 0;  // CPU time: what to compare when other processes share the cores
    std::map<std::string, double> counters;
  };
  std::map<std::string, Row> rows;

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      std::string name = r.run_name.function_name;
      Row row;
      row.ms = r.GetAdjustedRealTime();
      row.cpu = r.GetAdjustedCPUTime();
      for (const auto& [k, c] : r.counters) row.counters[k] = c.value;
      rows[name] = row;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void printTable() const {
    std::printf("\nmedians: CPU ms (real ms); ratio = tessera / meshoptimizer CPU time\n");
    std::printf("%-24s %17s %17s %6s | %7s %7s %7s %7s | %7s %7s %7s %7s\n", "vertex cache", "ours",
                "meshopt", "ratio", "acmr16", "mo16", "atvr16", "acmr32", "acmr16", "mo16",
                "atvr16", "acmr32");
    for (const auto& m : meshes()) {
      auto a = rows.find("vcache/tessera/" + m.name), b = rows.find("vcache/meshopt/" + m.name);
      if (a == rows.end() || b == rows.end()) continue;
      const auto &ca = a->second.counters, &cb = b->second.counters;
      std::printf(
          "%-24s %7.2f (%7.2f) %7.2f (%7.2f) %6.2f | %7.4f %7.4f %7.4f %7.4f | %7.4f %7.4f "
          "%7.4f %7.4f\n",
          m.name.c_str(), a->second.cpu, a->second.ms, b->second.cpu, b->second.ms,
          a->second.cpu / b->second.cpu, ca.at("acmr16"), ca.at("mo_acmr16"), ca.at("mo_atvr16"),
          ca.at("acmr32"), cb.at("acmr16"), cb.at("mo_acmr16"), cb.at("mo_atvr16"),
          cb.at("acmr32"));
    }
    std::printf("%-24s %17s %17s %6s | %7s %7s %7s | %7s %7s %7s\n", "stripify", "ours", "meshopt",
                "ratio", "vpt", "ipt", "acmr16", "vpt", "ipt", "acmr16");
    for (const auto& m : meshes())
      for (const char* in : {"", "+vcs"}) {
        std::string key = m.name + in;
        auto a = rows.find("strip/tessera/" + key), b = rows.find("strip/meshopt/" + key);
        if (a == rows.end() || b == rows.end()) continue;
        const auto &ca = a->second.counters, &cb = b->second.counters;
        std::printf(
            "%-24s %7.2f (%7.2f) %7.2f (%7.2f) %6.2f | %7.4f %7.4f %7.4f | %7.4f %7.4f %7.4f\n",
            key.c_str(), a->second.cpu, a->second.ms, b->second.cpu, b->second.ms,
            a->second.cpu / b->second.cpu, ca.at("vpt"), ca.at("ipt"), ca.at("strip_acmr16"),
            cb.at("vpt"), cb.at("ipt"), cb.at("strip_acmr16"));
      }
  }
};

}  // namespace

int main(int argc, char** argv) {
  for (const BenchMesh& m : meshes()) {
    const BenchMesh* p = &m;
    benchmark::RegisterBenchmark(("vcache/input/" + m.name).c_str(), bmInputOrder, p)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("vcache/tessera/" + m.name).c_str(), bmTesseraVcache, p)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("vcache/meshopt/" + m.name).c_str(), bmMeshoptVcache, p)
        ->Unit(benchmark::kMillisecond);
    for (bool pre : {false, true}) {
      std::string key = m.name + (pre ? "+vcs" : "");
      benchmark::RegisterBenchmark(("strip/tessera/" + key).c_str(), bmTesseraStrip, p, pre)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("strip/meshopt/" + key).c_str(), bmMeshoptStrip, p, pre)
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.printTable();
  benchmark::Shutdown();
  return 0;
}

// Mesh file reading speed (issue 2: 1M-triangle binary PLY and STL ≥ 2 GB/s). A 708 × 708
// height-field grid (502 681 vertices, 1 002 528 triangles) is written to memory with our own
// writers, then readMeshFromMemory is timed per format; bytes_per_second is of the file.
//
//   ./build/io_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <vector>

#include "tessera/mesh/io/mesh_io.h"

namespace {

using tessera::PolygonMesh;
using tessera::io::Format;

const PolygonMesh& grid() {
  static const PolygonMesh mesh = [] {
    constexpr uint32_t n = 708;
    PolygonMesh m;
    m.positions.reserve((n + 1) * (n + 1));
    for (uint32_t j = 0; j <= n; ++j) {
      for (uint32_t i = 0; i <= n; ++i) {
        const float x = float(i) / n, y = float(j) / n;
        m.positions.push_back({x, y, 0.1f * std::sin(12.0f * x) * std::cos(9.0f * y)});
      }
    }
    m.indices.reserve(6 * n * n);
    m.offsets.reserve(2 * n * n + 1);
    for (uint32_t j = 0; j < n; ++j) {
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
        m.addFace({a, b, d});
        m.addFace({a, d, c});
      }
    }
    return m;
  }();
  return mesh;
}

const std::vector<uint8_t>& file(Format format) {
  static std::map<Format, std::vector<uint8_t>> files;
  auto it = files.find(format);
  if (it == files.end()) {
    auto bytes = tessera::io::writeMeshToMemory(grid(), format);
    if (!bytes) {
      std::fprintf(stderr, "io_bench: %s\n", bytes.error().c_str());
      std::abort();
    }
    it = files.emplace(format, std::move(*bytes)).first;
  }
  return it->second;
}

void readBench(benchmark::State& state, Format format) {
  const std::vector<uint8_t>& data = file(format);
  for (auto _ : state) {
    auto doc = tessera::io::readMeshFromMemory(data, "bench", format);
    if (!doc) {
      state.SkipWithError(doc.error().c_str());
      break;
    }
    benchmark::DoNotOptimize(doc->mesh.positions.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(data.size()));
  state.counters["triangles"] = double(grid().triangleCount());
  state.counters["file_MB"] = double(data.size()) / 1e6;
}

void BM_ReadPlyBinary(benchmark::State& s) {
  readBench(s, Format::kPlyBinaryLittleEndian);
}
void BM_ReadPlyBinaryBigEndian(benchmark::State& s) {
  readBench(s, Format::kPlyBinaryBigEndian);
}
void BM_ReadStlBinary(benchmark::State& s) {
  readBench(s, Format::kStlBinary);
}
void BM_ReadOffAscii(benchmark::State& s) {
  readBench(s, Format::kOff);
}
void BM_ReadPlyAscii(benchmark::State& s) {
  readBench(s, Format::kPlyAscii);
}
void BM_ReadStlAscii(benchmark::State& s) {
  readBench(s, Format::kStlAscii);
}

BENCHMARK(BM_ReadPlyBinary)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyBinaryBigEndian)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadStlBinary)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadOffAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadStlAscii)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

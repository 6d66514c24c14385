// OBJ read speed: tessera::io::readObj against tinyobjloader on the same bytes (issue 2:
// "OBJ ≥ 300 MB/s; measure against tinyobjloader on the same file and report both").
//
// The file is generated: a 708 × 708 height-field grid (501 264 vertices, 999 698 triangles)
// written with fmt the way exporters write it ("v %.6f ..."), in two flavours: positions only
// ("f a b c") and full ("v", "vt", "vn", "f a/a/a ..."). Both readers parse from memory:
// tinyobjloader through an std::istream over the same buffer (no copy), ours over a span.
// Bytes processed = file size, so the reported rate is MB/s of OBJ text.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdio>
#include <istream>
#include <streambuf>
#include <string>

#include "tessera/mesh/io/mesh_io.h"

namespace {

constexpr int kGrid = 708;  // vertices per side: 2 · 707² = 999 698 triangles

std::string makeObj(bool full) {
  std::string s;
  s.reserve(full ? 80u << 20 : 48u << 20);
  auto out = std::back_inserter(s);
  fmt::format_to(out, "# {}x{} grid, {} triangles\n", kGrid, kGrid, 2 * (kGrid - 1) * (kGrid - 1));
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      double x = double(i) / (kGrid - 1), y = double(j) / (kGrid - 1);
      double z = 0.1 * std::sin(12.0 * x) * std::cos(9.0 * y);
      fmt::format_to(out, "v {:.6f} {:.6f} {:.6f}\n", x, y, z);
    }
  }
  if (full) {
    for (int j = 0; j < kGrid; ++j)
      for (int i = 0; i < kGrid; ++i)
        fmt::format_to(out, "vt {:.6f} {:.6f}\n", double(i) / (kGrid - 1), double(j) / (kGrid - 1));
    for (int j = 0; j < kGrid; ++j) {
      for (int i = 0; i < kGrid; ++i) {
        double x = double(i) / (kGrid - 1), y = double(j) / (kGrid - 1);
        double dx = 1.2 * std::cos(12.0 * x) * std::cos(9.0 * y);
        double dy = -0.9 * std::sin(12.0 * x) * std::sin(9.0 * y);
        double len = std::sqrt(dx * dx + dy * dy + 1.0);
        fmt::format_to(out, "vn {:.6f} {:.6f} {:.6f}\n", -dx / len, -dy / len, 1.0 / len);
      }
    }
  }
  for (int j = 0; j + 1 < kGrid; ++j) {
    for (int i = 0; i + 1 < kGrid; ++i) {
      int a = j * kGrid + i + 1, b = a + 1, c = a + kGrid, d = c + 1;
      if (full) {
        fmt::format_to(out, "f {0}/{0}/{0} {1}/{1}/{1} {2}/{2}/{2}\n", a, b, d);
        fmt::format_to(out, "f {0}/{0}/{0} {1}/{1}/{1} {2}/{2}/{2}\n", a, d, c);
      } else {
        fmt::format_to(out, "f {} {} {}\n", a, b, d);
        fmt::format_to(out, "f {} {} {}\n", a, d, c);
      }
    }
  }
  return s;
}

const std::string& objText(bool full) {
  static const std::string positions = makeObj(false);
  static const std::string everything = makeObj(true);
  return full ? everything : positions;
}

// An istream over existing memory, so tinyobjloader reads the very bytes readObj reads.
struct MemoryBuf : std::streambuf {
  MemoryBuf(const char* b, size_t n) {
    char* p = const_cast<char*>(b);
    setg(p, p, p + n);
  }
};

void BM_Tessera_ReadObj(benchmark::State& state) {
  const std::string& text = objText(state.range(0) != 0);
  std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  size_t faces = 0;
  for (auto _ : state) {
    auto doc = tessera::io::readObj(bytes, "grid.obj");
    if (!doc) {
      state.SkipWithError(doc.error().c_str());
      return;
    }
    faces = doc->mesh.faceCount();
    benchmark::DoNotOptimize(doc->mesh.indices.data());
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(text.size()));
  state.counters["faces"] = double(faces);
  state.counters["MB"] = double(text.size()) / 1e6;
}

void BM_TinyObjLoader_LoadObj(benchmark::State& state) {
  const std::string& text = objText(state.range(0) != 0);
  size_t faces = 0;
  for (auto _ : state) {
    MemoryBuf buf(text.data(), text.size());
    std::istream in(&buf);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr,
                               /*triangulate=*/false);
    if (!ok) {
      state.SkipWithError(err.c_str());
      return;
    }
    faces = 0;
    for (const auto& s : shapes) faces += s.mesh.num_face_vertices.size();
    benchmark::DoNotOptimize(attrib.vertices.data());
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(text.size()));
  state.counters["faces"] = double(faces);
  state.counters["MB"] = double(text.size()) / 1e6;
}

}  // namespace

// Arg 0: positions only; arg 1: v/vt/vn.
BENCHMARK(BM_Tessera_ReadObj)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TinyObjLoader_LoadObj)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

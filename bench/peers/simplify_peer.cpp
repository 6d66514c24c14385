// Peer benchmark: Tessera's edge-collapse decimation (tessera/lod/decimate.h) against
// meshoptimizer 0.18 (meshopt_simplify) and OpenMesh 9 (Decimater + ModQuadric) — issue 6
// "Speed": time, and the same Hausdorff / RMS metric for all three at the same triangle count.
//
//   TESSERA_MESHES=/work/data/meshes build-bench/peer_simplify_peer --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
//
// Meshes: armadillo, bunny00, ChineseDragon-10kv, elephant and fandisk (.off, from
// TESSERA_MESHES, default /work/data/meshes), and for scale armadillo split 1→4 twice (832k
// triangles; its flat subdivision makes the 50% and 10% levels lossless, so there only time and
// the 1% row mean much). Targets 50%, 10% and 1% of the triangles.
//
// The triangle count: meshopt_simplify is asked for the target with target_error = FLT_MAX (no
// error limit) and may stop short (or, asked again for the count it reached, go further); its
// runs and its quality row always use the percentage's count, and Tessera and OpenMesh are asked
// for exactly the count meshopt reached from it, so all three are judged at the same count.
//   tessera    decimate() with its defaults (optimal placement, boundary quadrics, 75° fold
//              look-ahead, link condition), from the TriangleMesh to the output TriangleMesh
//   meshopt    meshopt_simplify(indices → indices), options 0
//   openmesh   DecimaterT + ModQuadricT (no error limit) from a built TriMesh: initialize()
//              and decimate_to_faces(); building the TriMesh is not timed (it must be rebuilt
//              for every run); OpenMesh is not run on the 832k mesh (tens of seconds a run)
// Single thread; wall-clock medians. After the runs, outside any timing, each result is
// measured against its input by meshDistance() (tessera/lod/mesh_distance.h: symmetric
// Hausdorff and area-weighted RMS from dense samples on both meshes, in percent of the input's
// bounding-box diagonal), and a table of times, ratios and errors printed.
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "median_reporter.h"
#include "subdivide.h"
#include "tessera/lod/decimate.h"
#include "tessera/lod/mesh_distance.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/triangulate.h"

#ifdef TESSERA_HAVE_OPENMESH
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#endif

namespace {

using namespace tessera;

struct Case {
  std::string mesh;
  int percent = 0;
  size_t asked = 0;   // the percentage's triangle count, what meshopt is asked for
  size_t target = 0;  // the count meshopt reached
  const TriangleMesh* input = nullptr;
};

std::map<std::string, TriangleMesh>& meshes() {
  static std::map<std::string, TriangleMesh> m;
  return m;
}

bool loadMeshes() {
  const char* dir = std::getenv("TESSERA_MESHES");
  std::string root = dir ? dir : "/work/data/meshes";
  for (const char* name : {"armadillo", "bunny00", "ChineseDragon-10kv", "elephant", "fandisk"}) {
    auto doc = io::readMesh(root + "/" + name + ".off");
    if (!doc) {
      std::fprintf(stderr, "%s\n", doc.status().message().c_str());
      return false;
    }
    meshes()[name] = triangulate(doc->mesh);
  }
  meshes()["armadillo832k"] = bench::subdivide(bench::subdivide(meshes()["armadillo"]));
  return true;
}

size_t meshoptSimplify(const TriangleMesh& m, size_t target_triangles, std::vector<uint32_t>& out) {
  out.resize(m.indices.size());
  size_t n = meshopt_simplify(out.data(), m.indices.data(), m.indices.size(), &m.positions[0].x,
                              m.positions.size(), sizeof(Vec3f), 3 * target_triangles, FLT_MAX);
  out.resize(n);
  return n / 3;
}

TriangleMesh meshoptResult(const TriangleMesh& m, size_t target) {
  TriangleMesh r;
  r.positions = m.positions;
  meshoptSimplify(m, target, r.indices);
  return r;
}

TriangleMesh tesseraResult(const TriangleMesh& m, size_t target) {
  DecimateOptions o;
  o.target_triangles = target;
  auto r = decimate(m, o);
  return r ? std::move(r->mesh) : TriangleMesh{};
}

#ifdef TESSERA_HAVE_OPENMESH
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

void toOpenMesh(const TriangleMesh& m, OmMesh& om) {
  std::vector<OmMesh::VertexHandle> vh;
  vh.reserve(m.positions.size());
  for (const Vec3f& p : m.positions) vh.push_back(om.add_vertex(OmMesh::Point(p.x, p.y, p.z)));
  for (size_t t = 0; t < m.triangleCount(); ++t)
    om.add_face(vh[m.indices[3 * t]], vh[m.indices[3 * t + 1]], vh[m.indices[3 * t + 2]]);
}

void openMeshDecimate(OmMesh& om, size_t target) {
  OpenMesh::Decimater::DecimaterT<OmMesh> dec(om);
  OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle hq;
  dec.add(hq);
  dec.module(hq).unset_max_err();
  dec.initialize();
  dec.decimate_to_faces(0, target);
  om.garbage_collection();
}

TriangleMesh openMeshResult(const TriangleMesh& m, size_t target) {
  OmMesh om;
  toOpenMesh(m, om);
  openMeshDecimate(om, target);
  TriangleMesh r;
  for (auto v : om.vertices()) {
    auto p = om.point(v);
    r.positions.push_back({float(p[0]), float(p[1]), float(p[2])});
  }
  for (auto f : om.faces()) {
    uint32_t idx[3], k = 0;
    for (auto v : om.fv_range(f)) idx[k++ % 3] = uint32_t(v.idx());
    r.addTriangle(idx[0], idx[1], idx[2]);
  }
  return r;
}
#endif

std::vector<Case>& cases() {
  static std::vector<Case> c;
  return c;
}

class Reporter : public bench::MedianReporter {};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!loadMeshes()) return 1;
  for (const char* name :
       {"armadillo", "bunny00", "ChineseDragon-10kv", "elephant", "fandisk", "armadillo832k"}) {
    const TriangleMesh& m = meshes()[name];
    for (int percent : {50, 10, 1}) {
      std::vector<uint32_t> out;
      size_t want = std::max<size_t>(1, m.triangleCount() * size_t(percent) / 100);
      Case c{name, percent, want, meshoptSimplify(m, want, out), &m};
      cases().push_back(c);
    }
  }
  auto reg = [](const std::string& name, auto fn) {
    return benchmark::RegisterBenchmark(name.c_str(), fn)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  };
  for (const Case& c : cases()) {
    std::string base = "simplify/" + c.mesh + "/" + std::to_string(c.percent) + "%/";
    reg(base + "tessera", [c](benchmark::State& s) {
      DecimateOptions o;
      o.target_triangles = c.target;
      for (auto _ : s) {
        auto r = decimate(*c.input, o);
        benchmark::DoNotOptimize(r);
      }
    });
    reg(base + "meshopt", [c](benchmark::State& s) {
      std::vector<uint32_t> out;
      for (auto _ : s) benchmark::DoNotOptimize(meshoptSimplify(*c.input, c.asked, out));
    });
#ifdef TESSERA_HAVE_OPENMESH
    if (c.mesh != "armadillo832k")
      reg(base + "openmesh", [c](benchmark::State& s) {
        for (auto _ : s) {
          s.PauseTiming();
          OmMesh om;
          toOpenMesh(*c.input, om);
          s.ResumeTiming();
          openMeshDecimate(om, c.target);
        }
      });
#endif
  }
  Reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  // Quality at the same count, outside any timing.
  std::printf("\n%-20s %4s %7s | %9s %9s %9s | %7s | %-22s | %-22s | %-22s\n", "mesh", "%", "tris",
              "tessera", "meshopt", "openmesh", "ratio", "tessera H / RMS %", "meshopt H / RMS %",
              "openmesh H / RMS %");
  for (const Case& c : cases()) {
    std::string base = "simplify/" + c.mesh + "/" + std::to_string(c.percent) + "%/";
    auto ms = [&](const char* who) {
      const auto* row = reporter.find(base + who);
      return row ? row->real : NAN;
    };
    Aabb box = boundingBox(c.input->positions);
    double diag = length(box.max - box.min);
    auto quality = [&](const TriangleMesh& r) {
      auto d = meshDistance(*c.input, r, MeshDistanceOptions{});
      if (!d) return std::string("-");
      char buf[64];
      std::snprintf(buf, sizeof buf, "%7.4f / %7.4f (%zu)", 100 * d->hausdorff / diag,
                    100 * d->rms / diag, r.triangleCount());
      return std::string(buf);
    };
    std::string qt = quality(tesseraResult(*c.input, c.target));
    std::string qm = quality(meshoptResult(*c.input, c.asked));
    std::string qo = "-";
#ifdef TESSERA_HAVE_OPENMESH
    if (c.mesh != "armadillo832k") qo = quality(openMeshResult(*c.input, c.target));
#endif
    std::printf("%-20s %4d %7zu | %9.2f %9.2f %9.2f | %7.3f | %-22s | %-22s | %-22s\n",
                c.mesh.c_str(), c.percent, c.target, ms("tessera"), ms("meshopt"), ms("openmesh"),
                ms("tessera") / ms("meshopt"), qt.c_str(), qm.c_str(), qo.c_str());
  }
  return 0;
}

// Peer benchmark: Tessera's software rasterizer (tessera/raster/pipeline.h) against Mesa's
// llvmpipe through OSMesa (bench/peers/osmesa/osmesa_ref.h), in one run of one binary — issue
// "Speed": 1920×1080, Gouraud, back-face culling on, 2 threads each; goal Tessera ≤ 0.1× the
// llvmpipe frame time on every scene.
//
//   TESSERA_MESHES=/work/data/meshes build-h2/peer_raster_peer --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
//
// Scenes (armadillo.off from TESSERA_MESHES, default /work/data/meshes; `bash
// shared/scripts/get-meshes.sh DIR` fetches it), smooth vertex normals (normals.h, angle
// weights) on every mesh:
//   armadillo   the mesh once (52k triangles)
//   grid20      a 5×4 grid of instances in the xy plane, spaced 1.1× the mesh's largest extent
//               (20 draw calls of one mesh, 1.04M triangles)
//   subdiv5     the mesh subdivided twice 1-to-4 at edge midpoints (832k triangles), five
//               instances in a row spaced the same way (5 draw calls, 4.16M triangles)
// Camera: perspective, 40° vertical field of view, left-handed (unmirrored) frame, looking at the
// centre of the scene's bounding sphere from the front, 15° up and 15° to the side, at the
// distance where the sphere just fits the image height; near/far = distance ∓ 1.05 radius.
// Lighting on both sides: ambient + one directional light, diffuse + Blinn-Phong specular
// (shininess 32) per vertex — Tessera's Gouraud path, llvmpipe's GLSL vertex shader with the
// same formula.
//
// Meshes: triangles in vertex-cache order (Forsyth) and vertices in first-use order, the same
// for both renderers.
//
// Fairness. Both get the same camera, image size, lights and draw order, meshes uploaded once
// (llvmpipe: VBO + IBO; Tessera: the TriangleMesh), buffers kept across frames, three warm-up
// frames (llvmpipe compiles its shader variants on the first), and 2 threads: tessera::
// ThreadLimit(2) for Tessera, LP_NUM_THREADS=2 for llvmpipe (its rasterizer threads; its vertex
// and set-up stages run on the calling thread). A frame is render() for Tessera and
// glClear + draws + glFinish for llvmpipe (glFinish includes OSMesa's copy into its colour
// buffer, as Tessera's frame includes writing the Image). Wall-clock time. glibc trimming is
// off (M_TRIM_THRESHOLD, M_MMAP_THRESHOLD), or llvmpipe re-faults its buffers every frame.
// Before timing, one frame of each is read back and their coverage masks compared (printed;
// TESSERA_PEER_IMAGES=DIR also writes both frames there as PNG).
//
// Counters: Mtri/s (triangles submitted per second), Mpix/s (output pixels, 1920·1080 per
// frame, per second), Mfrag/s (fragments passing the depth test per second: RasterStats::
// pixels_shaded, and a GL_SAMPLES_PASSED query in an untimed frame), and Tessera's stage times
// from RasterStats (vertex, set-up, raster with the tile clears; ms per frame, averaged).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "median_reporter.h"
#include "subdivide.h"
#include "tessera/core/parallel.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/normals.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/mesh/vertex_cache.h"
#include "tessera/raster/pipeline.h"
#include "tessera/scene/camera.h"

#ifdef TESSERA_HAVE_OSMESA
#include "osmesa/osmesa_ref.h"
#endif

namespace {

using namespace tessera;

constexpr int kWidth = 1920, kHeight = 1080;
constexpr int kThreads = 2;
constexpr int kWarmupFrames = 3;
constexpr float kFovYDegrees = 40;
constexpr float kSpacing = 1.1f;  // instance spacing, in units of the mesh's largest extent

struct Instance {
  const TriangleMesh* mesh;
  Transform world;
};

struct BenchScene {
  std::string name;
  std::vector<Instance> instances;
  Camera camera;
  uint64_t triangles = 0;
};

struct Meshes {
  bool ok = false;
  std::string error;
  TriangleMesh armadillo, armadillo_subdivided;
};

const Meshes& meshes() {
  static const Meshes m = [] {
    Meshes m;
    const char* dir = std::getenv("TESSERA_MESHES");
    std::string path = std::string(dir && *dir ? dir : "/work/data/meshes") + "/armadillo.off";
    Expected<io::MeshDocument> doc = io::readMesh(path);
    if (!doc) {
      m.error = doc.error() +
                " (set TESSERA_MESHES to a folder holding armadillo.off: bash "
                "shared/scripts/get-meshes.sh DIR gives DIR/meshes)";
      return m;
    }
    m.armadillo = triangulate(doc->mesh);
    m.armadillo.normals = vertexNormals(m.armadillo);
    m.armadillo_subdivided = bench::subdivide(bench::subdivide(m.armadillo));
    // Both renderers get the meshes in post-transform-cache order with vertices in first-use
    // order (what `tessera render` does to a mesh file, and what any engine does to a static
    // mesh); the file's own order is far from it (median index jump ≈ 4,000 on armadillo).
    for (TriangleMesh* mesh : {&m.armadillo, &m.armadillo_subdivided}) {
      optimizeVertexCache(*mesh);
      optimizeVertexFetch(*mesh);
    }
    m.ok = true;
    return m;
  }();
  return m;
}

// The camera framing the bounding sphere (bounding-box centre, farthest vertex) of the scene.
Camera frame(const std::vector<Instance>& instances) {
  Vec3f lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (const Instance& in : instances)
    for (const Vec3f& p : in.mesh->positions) {
      Vec3f q = in.world.applyPoint(p);
      lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
      hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
    }
  const Vec3f c = (lo + hi) * 0.5f;
  float r = 0;
  for (const Instance& in : instances)
    for (const Vec3f& p : in.mesh->positions) r = std::max(r, length(in.world.applyPoint(p) - c));
  const float fov = kFovYDegrees * 3.14159265f / 180;
  const float d = r / std::sin(fov / 2);
  // The armadillo faces −z; look at it from the front, a little from above and the side.
  const float a = 15 * 3.14159265f / 180;
  const Vec3f toward_eye{std::sin(a) * std::cos(a), std::sin(a), -std::cos(a) * std::cos(a)};
  Camera cam =
      Camera::perspective(fov, float(kWidth) / float(kHeight), d - 1.05f * r, d + 1.05f * r);
  cam.setImageSize(kWidth, kHeight);
  cam.lookAt(c + normalize(toward_eye) * d, c, {0, 1, 0}, FrameHandedness::kLeftHanded);
  return cam;
}

float largestExtent(const TriangleMesh& m) {
  Aabb b = boundingBox(m.positions);
  Vec3f e = b.max - b.min;
  return std::max({e.x, e.y, e.z});
}

const std::vector<BenchScene>& scenes() {
  static const std::vector<BenchScene> s = [] {
    std::vector<BenchScene> s;
    const Meshes& m = meshes();
    if (!m.ok) return s;
    const float step = kSpacing * largestExtent(m.armadillo);
    auto add = [&](std::string name, std::vector<Instance> instances) {
      BenchScene b{std::move(name), std::move(instances), {}, 0};
      for (const Instance& in : b.instances) b.triangles += in.mesh->triangleCount();
      b.camera = frame(b.instances);
      s.push_back(std::move(b));
    };
    add("armadillo", {{&m.armadillo, Transform::identity()}});
    std::vector<Instance> grid;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i)
        grid.push_back({&m.armadillo, Transform::fromTranslation(
                                          {(float(i) - 2) * step, (float(j) - 1.5f) * step, 0})});
    add("grid20", grid);
    std::vector<Instance> row;
    for (int i = 0; i < 5; ++i)
      row.push_back(
          {&m.armadillo_subdivided, Transform::fromTranslation({(float(i) - 2) * step, 0, 0})});
    add("subdiv5", row);
    return s;
  }();
  return s;
}

RasterMaterial material() {
  RasterMaterial mat;
  mat.base_color = {0.8f, 0.7f, 0.6f, 1};
  mat.specular = {0.25f, 0.25f, 0.25f};
  mat.shininess = 32;
  return mat;
}

std::vector<RasterLight> lights() {
  RasterLight key;
  key.direction = normalize(Vec3f{-0.3f, -0.6f, 0.75f});  // from the upper front
  key.color = {0.9f, 0.9f, 0.9f};
  return {key};
}

std::vector<DrawCall> tesseraCalls(const BenchScene& s) {
  std::vector<DrawCall> calls;
  for (const Instance& in : s.instances) {
    DrawCall d;
    d.mesh = in.mesh;
    d.world = in.world;
    d.material = material();
    d.shading = Shading::kGouraud;
    d.cull = CullMode::kBack;
    calls.push_back(d);
  }
  return calls;
}

void rateCounters(benchmark::State& state, const BenchScene& s, double fragments) {
  using benchmark::Counter;
  state.counters["Mtri/s"] =
      Counter(double(s.triangles) * 1e-6, Counter::kIsIterationInvariantRate);
  state.counters["Mpix/s"] =
      Counter(double(kWidth) * kHeight * 1e-6, Counter::kIsIterationInvariantRate);
  state.counters["Mfrag/s"] = Counter(fragments * 1e-6, Counter::kIsIterationInvariantRate);
  state.counters["Mtris"] = double(s.triangles) * 1e-6;
}

void bmTessera(benchmark::State& state, size_t scene) {
  if (!meshes().ok) {
    state.SkipWithError(meshes().error.c_str());
    return;
  }
  const BenchScene& s = scenes()[scene];
  const std::vector<DrawCall> calls = tesseraCalls(s);
  const std::vector<RasterLight> l = lights();
  const RasterOptions options;
  Rasterizer r;
  Image image;
  RasterStats st;
  for (int i = 0; i < kWarmupFrames; ++i) {
    Status ok = r.render(s.camera, calls, l, options, image, &st);
    if (!ok) {
      state.SkipWithError(ok.message().c_str());
      return;
    }
  }
  double vertex = 0, setup = 0, raster = 0;
  for (auto _ : state) {
    (void)r.render(s.camera, calls, l, options, image, &st);
    benchmark::DoNotOptimize(image.pixels.data());
    vertex += st.vertex_ms, setup += st.setup_ms, raster += st.raster_ms;
  }
  rateCounters(state, s, double(st.pixels_shaded));
  using benchmark::Counter;
  state.counters["vertex_ms"] = Counter(vertex, Counter::kAvgIterations);
  state.counters["setup_ms"] = Counter(setup, Counter::kAvgIterations);
  state.counters["raster_ms"] = Counter(raster, Counter::kAvgIterations);
  state.counters["culled"] = double(st.triangles_culled);
  state.counters["rasterized"] = double(st.triangles_rasterized);
}

#ifdef TESSERA_HAVE_OSMESA

peers::OsmesaRenderer* llvmpipe() {
  static Expected<peers::OsmesaRenderer> r =
      peers::OsmesaRenderer::create(kWidth, kHeight, kThreads);
  return r ? &*r : nullptr;
}

// Each mesh is uploaded once; the scenes refer to them by id.
uint32_t meshId(const TriangleMesh* mesh) {
  static std::map<const TriangleMesh*, uint32_t> ids;
  auto it = ids.find(mesh);
  if (it != ids.end()) return it->second;
  Expected<uint32_t> id = llvmpipe()->upload(*mesh);
  if (!id) {
    std::fprintf(stderr, "llvmpipe upload: %s\n", id.error().c_str());
    std::exit(1);
  }
  return ids[mesh] = *id;
}

std::vector<peers::OsmesaDraw> osmesaDraws(const BenchScene& s) {
  std::vector<peers::OsmesaDraw> draws;
  for (const Instance& in : s.instances) {
    peers::OsmesaDraw d;
    d.mesh = meshId(in.mesh);
    d.world = in.world;
    d.material = material();
    d.cull = CullMode::kBack;
    draws.push_back(d);
  }
  return draws;
}

void bmLlvmpipe(benchmark::State& state, size_t scene) {
  if (!meshes().ok) {
    state.SkipWithError(meshes().error.c_str());
    return;
  }
  peers::OsmesaRenderer* gl = llvmpipe();
  if (!gl) {
    state.SkipWithError("no OSMesa context");
    return;
  }
  const BenchScene& s = scenes()[scene];
  const std::vector<peers::OsmesaDraw> draws = osmesaDraws(s);
  const std::vector<RasterLight> l = lights();
  const peers::OsmesaOptions options;
  for (int i = 0; i < kWarmupFrames; ++i) {
    Status ok = gl->draw(s.camera, draws, l, options);
    if (!ok) {
      state.SkipWithError(ok.message().c_str());
      return;
    }
  }
  for (auto _ : state) (void)gl->draw(s.camera, draws, l, options);
  // One more frame, untimed, counting the fragments.
  peers::OsmesaOptions counting;
  counting.count_samples = true;
  peers::OsmesaFrameStats fs;
  (void)gl->draw(s.camera, draws, l, counting, &fs);
  rateCounters(state, s, double(fs.samples_passed));
}

// One frame of each, read back: the fraction of pixels whose coverage agrees, so the table
// shows that both drew the same picture.
struct Agreement {
  double fraction = -1;
  size_t tessera = 0, osmesa = 0;
};

Agreement compareFrames(const BenchScene& s) {
  Agreement a;
  Rasterizer r;
  Image ours, theirs;
  std::vector<uint8_t> covered;
  if (!r.render(s.camera, tesseraCalls(s), lights(), RasterOptions{}, ours)) return a;
  peers::OsmesaRenderer* gl = llvmpipe();
  if (!gl || !gl->draw(s.camera, osmesaDraws(s), lights(), {}) ||
      !gl->readBack(theirs, nullptr, &covered))
    return a;
  const std::vector<float>& depth = r.depth();
  size_t differ = 0;
  for (size_t i = 0; i < covered.size(); ++i) {
    bool mine = depth[i] < 1.0f;
    a.tessera += mine;
    a.osmesa += covered[i];
    differ += mine != bool(covered[i]);
  }
  a.fraction = 1.0 - double(differ) / double(covered.size());
  if (const char* dir = std::getenv("TESSERA_PEER_IMAGES"); dir && *dir) {
    (void)writePng(std::string(dir) + "/" + s.name + "_tessera.png", ours);
    (void)writePng(std::string(dir) + "/" + s.name + "_llvmpipe.png", theirs);
  }
  return a;
}

#endif  // TESSERA_HAVE_OSMESA

class RatioReporter : public tessera::bench::MedianReporter {
 public:
  void printTable(const std::map<std::string, std::string>& agreement) const {
    std::printf(
        "\nmedians, wall-clock ms per 1920x1080 frame (Gouraud, back-face culling, %d threads)\n",
        kThreads);
    std::printf("%-10s %7s %9s %9s %8s %12s %12s %12s %12s  %s\n", "scene", "Mtri", "tessera",
                "llvmpipe", "ratio", "Mtri/s T|L", "Mpix/s T|L", "Mfrag/s T|L", "T stages v/s/r ms",
                "coverage agreement");
    for (const BenchScene& s : scenes()) {
      const Row* t = find("raster/" + s.name + "/tessera");
      const Row* l = find("raster/" + s.name + "/llvmpipe");
      auto c = [](const Row* r, const char* k) {
        if (!r) return 0.0;
        auto it = r->counters.find(k);
        return it == r->counters.end() ? 0.0 : it->second;
      };
      double tm = t ? t->real : 0, lm = l ? l->real : 0;
      auto agree = agreement.find(s.name);
      std::printf(
          "%-10s %7.2f %9.2f %9.2f %8.3f %6.0f|%-5.0f %6.0f|%-5.0f %6.0f|%-5.0f "
          "%5.2f/%5.2f/%5.2f  %s\n",
          s.name.c_str(), double(s.triangles) * 1e-6, tm, lm, lm > 0 ? tm / lm : 0, c(t, "Mtri/s"),
          c(l, "Mtri/s"), c(t, "Mpix/s"), c(l, "Mpix/s"), c(t, "Mfrag/s"), c(l, "Mfrag/s"),
          c(t, "vertex_ms"), c(t, "setup_ms"), c(t, "raster_ms"),
          agree == agreement.end() ? "-" : agree->second.c_str());
    }
    std::printf("ratio = tessera / llvmpipe frame time; goal <= 0.1 on every scene\n");
  }
};

}  // namespace

int main(int argc, char** argv) {
  // glibc trimming off (the set-up): otherwise memory freed at the end of a frame
  // goes back to the kernel and faults in again in the next one, which llvmpipe's per-frame
  // buffers do. 32 MiB is the largest mmap threshold glibc accepts on 64-bit.
  if (!mallopt(M_TRIM_THRESHOLD, 1 << 30) || !mallopt(M_MMAP_THRESHOLD, 32 << 20))
    std::fprintf(stderr, "note: mallopt failed; glibc trimming stays on\n");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ThreadLimit limit(kThreads);

  if (!meshes().ok) std::fprintf(stderr, "note: %s\n", meshes().error.c_str());
  std::map<std::string, std::string> agreement;
#ifdef TESSERA_HAVE_OSMESA
  if (peers::OsmesaRenderer* gl = llvmpipe()) {
    std::printf("peer: %s, LP_NUM_THREADS=%s\n", gl->description().c_str(),
                std::getenv("LP_NUM_THREADS"));
  } else {
    std::fprintf(stderr, "note: %s\n",
                 peers::OsmesaRenderer::create(kWidth, kHeight, kThreads).error().c_str());
  }
  for (const BenchScene& s : scenes()) {
    Agreement a = compareFrames(s);
    char text[128];
    std::snprintf(text, sizeof text, "%.4f%% (covered %zu | %zu)", 100 * a.fraction, a.tessera,
                  a.osmesa);
    agreement[s.name] = a.fraction < 0 ? "failed to render" : text;
  }
#else
  std::fprintf(stderr,
               "note: built without OSMesa (libosmesa6-dev, TESSERA_HAVE_OSMESA); llvmpipe rows "
               "skipped\n");
#endif
  const char* names[] = {"armadillo", "grid20", "subdiv5"};
  for (size_t i = 0; i < 3; ++i) {
    std::string base = std::string("raster/") + names[i];
    benchmark::RegisterBenchmark((base + "/tessera").c_str(),
                                 [i](benchmark::State& s) { bmTessera(s, i); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
#ifdef TESSERA_HAVE_OSMESA
    benchmark::RegisterBenchmark((base + "/llvmpipe").c_str(),
                                 [i](benchmark::State& s) { bmLlvmpipe(s, i); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
#endif
  }
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.printTable(agreement);
  benchmark::Shutdown();
  return 0;
}

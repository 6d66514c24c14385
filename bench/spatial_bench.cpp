// Build time and ray queries per second of the seed's optimization structures on one mesh —
// seed 000 "Optimization structures" → "Comparison" (octree: easy and fast subdivision, no
// balancing, slow traversal; kd-tree: better balancing, fast traversal, more complex
// construction): the octree, the kd-tree in its three build modes (spatial median, object
// median, SAH) and the uniform grid (3D-DDA), with the module's BVH (spatial/bvh.h: binned SAH,
// 8-wide nodes) as the peer beside them and the brute force as the floor. One thread.
//
// Mesh: a torus of 400 × 125 × 2 = 100,000 triangles. Rays: 4096 from a sphere of radius 4
// around it, aimed at random points of its bounding box (about 70% hit). Every structure
// answers exactly as the brute force (checked here once on the first 256 rays before timing).
// After the runs a table gives each structure's rays per second relative to the BVH and to the
// brute force, and its build time relative to the BVH's.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "tessera/mesh/generators.h"
#include "tessera/spatial/bvh.h"
#include "tessera/spatial/kdtree.h"
#include "tessera/spatial/octree.h"
#include "tessera/spatial/uniform_grid.h"

namespace {

using namespace tessera;

const TriangleMesh& benchMesh() {
  static const TriangleMesh mesh = torus(1, 0.3f, 400, 125).value();
  return mesh;
}

const std::vector<Triangle3>& benchTriangles() {
  static const std::vector<Triangle3> triangles = meshItems(benchMesh(), "bench")->triangles;
  return triangles;
}

const std::vector<Ray>& benchRays() {
  static const std::vector<Ray> rays = [] {
    std::mt19937 rng(2024);
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<Ray> r;
    for (int i = 0; i < 4096; ++i) {
      const Vec3f o = normalize(Vec3f{u(rng), u(rng), u(rng)}) * 4.0f;
      const Vec3f target{u(rng) * 1.3f, u(rng) * 1.3f, u(rng) * 0.3f};
      r.push_back({o, target - o});
    }
    return r;
  }();
  return rays;
}

KdTreeOptions kdOptions(KdSplit split) {
  KdTreeOptions o;
  o.split = split;
  return o;
}

BvhOptions bvhOptions() {
  BvhOptions o;
  o.parallel = false;  // one thread, like the others
  return o;
}

Octree buildOctree() {
  return Octree::build(benchMesh()).value();
}
KdTree buildKd(KdSplit split) {
  return KdTree::build(benchMesh(), kdOptions(split)).value();
}
UniformGrid buildGrid() {
  return UniformGrid::build(benchMesh()).value();
}
TriangleBvh buildBvh() {
  return TriangleBvh::build(benchMesh(), bvhOptions()).value();
}

const Octree& octree() {
  static const Octree s = buildOctree();
  return s;
}
const KdTree& kdSpatial() {
  static const KdTree s = buildKd(KdSplit::kSpatialMedian);
  return s;
}
const KdTree& kdObject() {
  static const KdTree s = buildKd(KdSplit::kObjectMedian);
  return s;
}
const KdTree& kdSah() {
  static const KdTree s = buildKd(KdSplit::kSah);
  return s;
}
const UniformGrid& grid() {
  static const UniformGrid s = buildGrid();
  return s;
}
const TriangleBvh& bvh() {
  static const TriangleBvh s = buildBvh();
  return s;
}

// ---- Build ------------------------------------------------------------------------------------

template <typename F>
void Build(benchmark::State& state, F build) {
  for (auto _ : state) {
    auto s = build();
    benchmark::DoNotOptimize(s);
  }
  state.counters["triangles"] = double(benchMesh().triangleCount());
}
BENCHMARK_CAPTURE(Build, Octree, buildOctree)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Build, KdSpatialMedian, [] {
  return buildKd(KdSplit::kSpatialMedian);
})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Build, KdObjectMedian, [] {
  return buildKd(KdSplit::kObjectMedian);
})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Build, KdSah, [] {
  return buildKd(KdSplit::kSah);
})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Build, UniformGrid, buildGrid)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Build, BvhPeer, buildBvh)->Unit(benchmark::kMillisecond);

// ---- Rays -------------------------------------------------------------------------------------

// One ray per iteration, cycling through the set; items = rays.
template <typename F>
void Rays(benchmark::State& state, F query) {
  const std::vector<Ray>& rays = benchRays();
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    const bool hit = query(rays[i]);
    hits += hit;
    benchmark::DoNotOptimize(hit);
    i = i + 1 == rays.size() ? 0 : i + 1;
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.counters["hit_rate"] = double(hits) / double(state.iterations());
}

template <typename S>
auto closest(const S& (*s)()) {
  return [s](const Ray& r) { return s().closestHit(r).has_value(); };
}
template <typename S>
auto any(const S& (*s)()) {
  return [s](const Ray& r) { return s().anyHit(r); };
}

BENCHMARK_CAPTURE(Rays, Closest_Octree, closest(octree));
BENCHMARK_CAPTURE(Rays, Closest_KdSpatialMedian, closest(kdSpatial));
BENCHMARK_CAPTURE(Rays, Closest_KdObjectMedian, closest(kdObject));
BENCHMARK_CAPTURE(Rays, Closest_KdSah, closest(kdSah));
BENCHMARK_CAPTURE(Rays, Closest_UniformGrid, closest(grid));
BENCHMARK_CAPTURE(Rays, Closest_BvhPeer, [](const Ray& r) { return bvh().intersect(r).hit(); });
BENCHMARK_CAPTURE(Rays, Closest_BruteForce, [](const Ray& r) {
  return closestHitBruteForce(benchTriangles(), r).has_value();
})->Iterations(100);

BENCHMARK_CAPTURE(Rays, Any_Octree, any(octree));
BENCHMARK_CAPTURE(Rays, Any_KdSpatialMedian, any(kdSpatial));
BENCHMARK_CAPTURE(Rays, Any_KdObjectMedian, any(kdObject));
BENCHMARK_CAPTURE(Rays, Any_KdSah, any(kdSah));
BENCHMARK_CAPTURE(Rays, Any_UniformGrid, any(grid));
BENCHMARK_CAPTURE(Rays, Any_BvhPeer, [](const Ray& r) { return bvh().occluded(r); });

// ---- Agreement and the ratio table ------------------------------------------------------------

// Every structure's closest hit on the first rays equals the brute force's (triangle and t).
bool agrees() {
  const std::vector<Ray>& rays = benchRays();
  bool ok = true;
  for (size_t i = 0; i < 256; ++i) {
    const std::optional<MeshHit> b = closestHitBruteForce(benchTriangles(), rays[i]);
    const std::optional<MeshHit> got[] = {
        octree().closestHit(rays[i]), kdSpatial().closestHit(rays[i]),
        kdObject().closestHit(rays[i]), kdSah().closestHit(rays[i]), grid().closestHit(rays[i])};
    for (const std::optional<MeshHit>& g : got) ok = ok && g == b;
  }
  return ok;
}

// Console output as usual, plus each run's CPU time per iteration kept for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration) continue;
      std::string name = r.benchmark_name();
      name = name.substr(0, name.find("/iterations:"));
      seconds_[name] =
          r.GetAdjustedCPUTime() * (r.time_unit == benchmark::kMillisecond ? 1e-3 : 1e-9);
    }
  }

  void printRatios() const {
    const auto get = [&](const std::string& name) {
      const auto it = seconds_.find(name);
      return it == seconds_.end() ? 0.0 : it->second;
    };
    std::printf("\n%-18s %12s %10s %10s %12s %10s\n", "structure", "closest/s", "vs BVH",
                "vs brute", "build ms", "vs BVH");
    const double bvh_ray = get("Rays/Closest_BvhPeer"), brute = get("Rays/Closest_BruteForce");
    const double bvh_build = get("Build/BvhPeer");
    for (const char* s :
         {"Octree", "KdSpatialMedian", "KdObjectMedian", "KdSah", "UniformGrid", "BvhPeer"}) {
      const double ray = get(std::string("Rays/Closest_") + s),
                   build = get(std::string("Build/") + s);
      if (ray <= 0 || build <= 0) continue;
      std::printf("%-18s %12.0f %9.2fx %9.0fx %12.1f %9.2fx\n", s, 1 / ray,
                  bvh_ray > 0 ? bvh_ray / ray : 0.0, brute > 0 ? brute / ray : 0.0, build * 1e3,
                  bvh_build > 0 ? bvh_build / build : 0.0);
    }
    std::printf(
        "(\"vs\": how many times faster than the BVH peer or the brute force; < 1 is slower)\n");
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("closest hits agree with the brute force on 256 rays: %s\n", agrees() ? "yes" : "NO");
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.printRatios();
  benchmark::Shutdown();
  return 0;
}

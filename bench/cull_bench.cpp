// Hierarchical frustum culling (plane masks, coherence) beside a flat loop over the leaves'
// spheres — seed 002 §2/§4 "Hierarchical culling", seed 000 "Hierarchical View Frustum
// Culling"; issue 3 "Speed" (3): a cull whose frustum holds ~25% of 100,000 leaves, goal within
// 1.5× of the flat loop.
//
// Scene (hand-built SceneArrays, no Scene): root → 100 groups → 10 transforms → 100 leaves. Group
// (i, j) of a 10×10 grid covers [100i, 100i+100) × [100j, 100j+100) in x, z; its transform k the
// strip x ∈ [100i + 10k, +10); the leaves a 10×10 lattice in the strip, radius 0.5 spheres at
// y = 0. Interior spheres are merges of their children's. The camera looks straight down on a
// 500×500 square offset from the group grid (so that groups straddle its sides): ~25% visible.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <vector>

#include "tessera/scene/camera.h"
#include "tessera/visibility/frustum_cull.h"

namespace {

using namespace tessera;

struct BenchScene {
  std::vector<NodeId> id;
  std::vector<uint32_t> parent, size, active;
  std::vector<NodeKind> kind;
  std::vector<Transform> world;
  std::vector<Sphere> sphere;
  std::vector<Aabb> box;
  std::vector<Sphere> leaf_spheres;  // the flat loop's input, contiguous

  uint32_t add(uint32_t p, NodeKind k, Sphere s) {
    uint32_t slot = static_cast<uint32_t>(id.size());
    id.push_back({slot});
    parent.push_back(p);
    size.push_back(1);
    active.push_back(kNoSlot);
    kind.push_back(k);
    world.push_back(Transform::fromTranslation(s.center));
    sphere.push_back(s);
    Aabb b;
    if (!s.isEmpty()) {
      b.extend(s.center - Vec3f{s.radius, s.radius, s.radius});
      b.extend(s.center + Vec3f{s.radius, s.radius, s.radius});
    }
    box.push_back(b);
    return slot;
  }
  SceneArrays arrays() const { return {id, parent, size, kind, active, world, sphere, box}; }
};

const BenchScene& benchScene() {
  static const BenchScene scene = [] {
    BenchScene s;
    s.add(kNoSlot, NodeKind::kGroup, {});
    for (int gi = 0; gi < 10; ++gi)
      for (int gj = 0; gj < 10; ++gj) {
        uint32_t g = s.add(0, NodeKind::kGroup, {});
        Sphere gs;
        for (int k = 0; k < 10; ++k) {
          uint32_t t = s.add(g, NodeKind::kGroup, {});
          Sphere ts;
          for (int a = 0; a < 10; ++a)
            for (int b = 0; b < 10; ++b) {
              Sphere leaf{{100.0f * gi + 10.0f * k + a + 0.5f, 0, 100.0f * gj + 10.0f * b + 5},
                          0.5f};
              s.add(t, NodeKind::kGeometry, leaf);
              s.leaf_spheres.push_back(leaf);
              ts = Sphere::merge(ts, leaf);
            }
          s.size[t] = static_cast<uint32_t>(s.id.size()) - t;
          s.sphere[t] = ts;
          for (uint32_t i = t + 1; i < t + s.size[t]; ++i) s.box[t].extend(s.box[i]);
          gs = Sphere::merge(gs, ts);
        }
        s.size[g] = static_cast<uint32_t>(s.id.size()) - g;
        s.sphere[g] = gs;
        for (uint32_t i = g + 1; i < g + s.size[g]; ++i) s.box[g].extend(s.box[i]);
        s.box[0].extend(s.box[g]);
        s.sphere[0] = Sphere::merge(s.sphere[0], gs);
      }
    s.size[0] = static_cast<uint32_t>(s.id.size());
    return s;
  }();
  return scene;
}

Camera benchCamera(float shift) {
  // Square frustum of half-width 250 at y = 0 from height 250 (90° field of view).
  Camera c = Camera::perspective(3.14159265f / 2, 1.0f, 1.0f, 1000.0f);
  Vec3f eye{287.0f + shift, 250.0f, 263.0f};
  c.lookAt(eye, eye - Vec3f{0, 1, 0}, {0, 0, 1});
  return c;
}

// The flat loop: every leaf sphere against the six planes with early-out.
size_t flatCull(const std::vector<Sphere>& spheres, const Frustum& fr, std::vector<uint32_t>& out) {
  out.clear();
  const uint32_t n = static_cast<uint32_t>(spheres.size());
  for (uint32_t i = 0; i < n; ++i) {
    const Sphere& s = spheres[i];
    bool inside = true;
    for (uint32_t p = 0; p < 6; ++p) {
      if (dot(fr.planes[p].normal, s.center) - fr.planes[p].d < -s.radius) {
        inside = false;
        break;
      }
    }
    if (inside) out.push_back(i);
  }
  return out.size();
}

void BM_CullFlatLoop(benchmark::State& state) {
  const BenchScene& s = benchScene();
  Frustum fr = benchCamera(0).frustum();
  std::vector<uint32_t> out;
  out.reserve(s.leaf_spheres.size());
  for (auto _ : state) benchmark::DoNotOptimize(flatCull(s.leaf_spheres, fr, out));
  state.counters["visible"] = static_cast<double>(out.size());
}
BENCHMARK(BM_CullFlatLoop)->Unit(benchmark::kMicrosecond);

// Hierarchical, one frustum every iteration; `coherence` keeps hints from the previous one.
void cullBench(benchmark::State& state, CullOptions opt, bool coherence, bool moving) {
  const BenchScene& s = benchScene();
  SceneArrays arrays = s.arrays();
  Frustum frames[2] = {benchCamera(0).frustum(), benchCamera(0.5f).frustum()};
  VisibleSet vs;
  CullCoherence coh;
  size_t frame = 0;
  uint64_t planes = 0, iterations = 0;
  for (auto _ : state) {
    const Frustum& fr = frames[moving ? (frame++ & 1) : 0];
    cullFrustum(arrays, fr, vs, coherence ? &coh : nullptr, opt);
    benchmark::DoNotOptimize(vs.slots.data());
    planes += vs.stats.planes_tested;
    ++iterations;
  }
  state.counters["visible"] = static_cast<double>(vs.size());
  state.counters["visited"] = static_cast<double>(vs.stats.nodes_visited);
  state.counters["planes"] = static_cast<double>(planes) / static_cast<double>(iterations);
  state.counters["inside"] = static_cast<double>(vs.stats.accepted_inside);
}

void BM_CullHierarchical(benchmark::State& state) {
  cullBench(state, {}, true, true);
}
BENCHMARK(BM_CullHierarchical)->Unit(benchmark::kMicrosecond);
void BM_CullHierarchicalNoCoherence(benchmark::State& state) {
  cullBench(state, {}, false, true);
}
BENCHMARK(BM_CullHierarchicalNoCoherence)->Unit(benchmark::kMicrosecond);
void BM_CullHierarchicalNoMasks(benchmark::State& state) {
  CullOptions opt;
  opt.plane_masks = false;
  cullBench(state, opt, false, true);
}
BENCHMARK(BM_CullHierarchicalNoMasks)->Unit(benchmark::kMicrosecond);
void BM_CullHierarchicalBoxes(benchmark::State& state) {
  CullOptions opt;
  opt.bound = CullBound::kBox;
  cullBench(state, opt, true, true);
}
BENCHMARK(BM_CullHierarchicalBoxes)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

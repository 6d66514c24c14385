// The geometric update (UpdateGS) of the scene hierarchy — seed 002 §2–4 "Scene graph
// management" (transforms down, bounds up, minimal set of update roots), seed 000 "Scene graphs".
//
// Scene of issue 3 (src/tessera/scene/bench_scene.h): root → 100 groups → 10 transforms → 100
// leaves, 100,000 geometry leaves sharing one 12-triangle box. Measured:
//   SceneFirstUpdate        the first update() of a freshly built scene (everything dirty)
//   SceneFullUpdate         update() with the root marked dirty (every slot recomputed)
//   SceneDirtyUpdate        update() after setLocal on a random 10% of the leaves (the setLocal
//                           calls outside the timed region)
//   SceneDirtyUpdateWithSetLocal   the same with the setLocal calls timed too
//   FlatSphereLoop          the reference: 100k spheres transformed by 100k transforms into an
//                           output array (the goal is SceneDirtyUpdate ≤ 1.5 × this)
#include <benchmark/benchmark.h>

#include <vector>

#include "tessera/scene/bench_scene.h"
#include "tessera/scene/scene.h"

namespace {

using namespace tessera;

constexpr size_t kLeaves = 100000;

const BenchmarkSceneData& data() {
  static const BenchmarkSceneData d =
      makeBenchmarkSceneData(benchmarkShape(kLeaves), kBenchmarkSceneSeed);
  return d;
}

void SceneFirstUpdate(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto bench = std::make_unique<BenchmarkScene>(makeBenchmarkScene(data()));
    state.ResumeTiming();
    benchmark::DoNotOptimize(bench->scene.update(0).transforms_recomputed);
    state.PauseTiming();
    bench.reset();
    state.ResumeTiming();
  }
}
BENCHMARK(SceneFirstUpdate)->Unit(benchmark::kMillisecond)->Iterations(20);

void SceneFullUpdate(benchmark::State& state) {
  BenchmarkScene bench = makeBenchmarkScene(data());
  bench.scene.update(0);
  for (auto _ : state) {
    (void)bench.scene.setLocal(bench.scene.root(), Transform{});
    benchmark::DoNotOptimize(bench.scene.update(0).transforms_recomputed);
  }
}
BENCHMARK(SceneFullUpdate)->Unit(benchmark::kMillisecond);

void dirtyUpdate(benchmark::State& state, bool time_set_local) {
  BenchmarkScene bench = makeBenchmarkScene(data());
  bench.scene.update(0);
  const std::vector<LeafEdit> edits = makeLeafEdits(data(), 0.1, kBenchmarkEditSeed);
  const LeafEditBatch batch = makeLeafEditBatch(bench, data(), edits);
  bool restore = false;
  uint32_t bounds = 0;
  for (auto _ : state) {
    if (!time_set_local) state.PauseTiming();
    applyLeafEdits(bench, batch, restore);
    restore = !restore;
    if (!time_set_local) state.ResumeTiming();
    const UpdateStats& s = bench.scene.update(0);
    bounds = s.bounds_recomputed;
    benchmark::DoNotOptimize(bench.scene.arrays().world_sphere.data());
  }
  state.counters["edits"] = double(edits.size());
  state.counters["bounds_recomputed"] = bounds;
}
void SceneDirtyUpdate(benchmark::State& state) {
  dirtyUpdate(state, false);
}
void SceneDirtyUpdateWithSetLocal(benchmark::State& state) {
  dirtyUpdate(state, true);
}
BENCHMARK(SceneDirtyUpdate)->Unit(benchmark::kMillisecond);
BENCHMARK(SceneDirtyUpdateWithSetLocal)->Unit(benchmark::kMillisecond);

void FlatSphereLoop(benchmark::State& state) {
  const std::vector<Transform> xf = leafWorldTransforms(data());
  const Sphere model = data().box_sphere;
  std::vector<Sphere> out(xf.size());
  for (auto _ : state) {
    for (size_t i = 0; i < xf.size(); ++i)
      out[i] = Sphere{xf[i].applyPoint(model.center), model.radius * xf[i].scale};
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(FlatSphereLoop)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();

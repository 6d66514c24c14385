// tessera bench scene-graph — the scene-graph benchmark of issue 3 ("CLI", "Speed"): builds the
// benchmark scene of tessera/scene/bench_scene.h (the one bench/peers/scene_peer.cpp measures
// beside OpenSceneGraph), then times, over several repetitions, seed 002 §2–4's three passes:
//   build_ms   makeBenchmarkScene + the first full Scene::update() (a new scene, ready to cull)
//   update_ms  setLocal on a random --dirty fraction of the leaves + Scene::update()
//   cull_ms    cullFrustum over scene.arrays() with a frustum holding the --visible fraction
// and prints the medians; visible_leaves is what the cull returned. With --json exactly the
// object {"build_ms", "update_ms", "cull_ms", "visible_leaves"} on one line.
//
// --leaves is rounded to the benchmark shape (root → 100 groups → 10 transforms → L leaves, with
// L = round(leaves / 1000); see benchmarkShape for fewer than 1,000); the text output says which.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "command.h"
#include "tessera/scene/bench_scene.h"
#include "tessera/visibility/frustum_cull.h"

namespace tessera::cli {
namespace {

constexpr size_t kMaxLeaves = 10'000'000;  // ~1.5 GB of scene arrays; more is a usage error

struct SceneGraphOptions {
  size_t leaves = 100000;
  double dirty = 0.1;
  double visible = 0.25;
  int repetitions = 5;
  uint32_t seed = kBenchmarkSceneSeed;
  bool json = false;
};

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

int runSceneGraph(const SceneGraphOptions& o) {
  using Clock = std::chrono::steady_clock;
  BenchmarkSceneData data = makeBenchmarkSceneData(benchmarkShape(o.leaves), o.seed);
  std::vector<LeafEdit> edits = makeLeafEdits(data, o.dirty, o.seed + 1);
  Frustum frustum = viewFrustum(benchmarkViewHolding(data, o.visible));

  std::vector<double> build, update, cull;
  size_t visible = 0;
  VisibleSet set;
  for (int r = 0; r < o.repetitions; ++r) {
    auto t0 = Clock::now();
    auto bench = std::make_unique<BenchmarkScene>(makeBenchmarkScene(data));
    bench->scene.update(0);
    build.push_back(msSince(t0));

    // The edits alternate with the build-time transforms, so every repetition changes them.
    const LeafEditBatch batch = makeLeafEditBatch(*bench, data, edits);
    t0 = Clock::now();
    applyLeafEdits(*bench, batch, /*restore=*/false);
    bench->scene.update(0);
    update.push_back(msSince(t0));

    SceneArrays arrays = bench->scene.arrays();
    cullFrustum(arrays, frustum, set);  // warm: the visible set grows to its size once
    t0 = Clock::now();
    cullFrustum(arrays, frustum, set);
    cull.push_back(msSince(t0));
    visible = set.size();
  }

  double b = median(build), u = median(update), c = median(cull);
  if (o.json) {
    nlohmann::ordered_json j;
    j["build_ms"] = b;
    j["update_ms"] = u;
    j["cull_ms"] = c;
    j["visible_leaves"] = visible;
    fmt::print("{}\n", j.dump());
  } else {
    const BenchmarkShape& s = data.shape;
    fmt::print(
        "scene graph benchmark: {} groups x {} transforms x {} leaves = {} leaves, {} nodes\n",
        s.groups, s.transforms_per_group, s.leaves_per_transform, s.leaves(), s.nodes());
    fmt::print("medians of {} repetitions, seed {}\n", o.repetitions, o.seed);
    fmt::print("  build + first update  {:9.3f} ms\n", b);
    fmt::print("  update ({} dirty)  {:9.3f} ms\n", edits.size(), u);
    fmt::print("  cull                  {:9.3f} ms  ({} of {} leaves visible)\n", c, visible,
               s.leaves());
  }
  return kExitOk;
}

}  // namespace

Action addBench(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("bench", "Run built-in benchmarks");
  sub->require_subcommand(1);
  auto o = std::make_shared<SceneGraphOptions>();
  CLI::App* sg = sub->add_subcommand(
      "scene-graph",
      "Time build, dirty update and frustum cull of the scene-graph benchmark scene");
  sg->add_option("--leaves", o->leaves, "Leaf count, rounded to 100 x 10 x N (default 100000)")
      ->check(CLI::Range(size_t(1), kMaxLeaves));
  sg->add_option("--dirty", o->dirty, "Fraction of leaves whose transform changes (default 0.1)")
      ->check(CLI::Range(0.0, 1.0));
  sg->add_option("--visible", o->visible, "Fraction of leaves the frustum holds (default 0.25)")
      ->check(CLI::Range(0.0, 1.0));
  sg->add_option("--repetitions", o->repetitions, "Repetitions; medians are printed (default 5)")
      ->check(CLI::Range(1, 1000));
  sg->add_option("--seed", o->seed, "Random seed of the scene (default 20020)");
  sg->add_flag("--json", o->json,
               R"(One JSON object: {"build_ms","update_ms","cull_ms","visible_leaves"})");
  return [o, sg] {
    if (sg->parsed()) return runSceneGraph(*o);
    return kExitUsage;
  };
}

}  // namespace tessera::cli

// Peer benchmark: Tessera's scene graph (seed 002 §2–4: hierarchical transforms and bounds, the
// geometric update with the minimal set of update roots, hierarchical frustum culling with plane
// masks) against OpenSceneGraph 3.6 on the same scene, and against flat loops that give the
// floor for the work — issue 3 "Speed".
//
//   build-bench/peer_scene_peer --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Scene (tessera/scene/bench_scene.h, shared with `tessera bench scene-graph`): root → 100 groups
// → 10 transforms → 100 leaves, each leaf a geometry node on one shared 12-triangle box; 100,000
// leaves, fixed seed. OSG builds the same graph from the same numbers: Group / MatrixTransform /
// MatrixTransform with the one osg::Geometry as its child (a Drawable is a Node since OSG 3.4,
// which is OSG's leanest layout).
//   (0) build            Tessera: Scene in one batch      OSG: new the nodes, addChild
//   (1) full update      Scene::update() on a new scene   root->getBound() on a new graph
//   (2) dirty update     setLocal on a random 10% of the leaves, update()
//                                                         setMatrix (dirtyBound propagates up),
//                                                         root->getBound()
//   (3) cull             cullFrustum(scene.arrays())       osgUtil::CullVisitor with a RenderStage
//                                                         and StateGraph, no GL context; the
//                                                         accepted leaves are the StateGraph's
//                                                         render leaves
// The frustum (bench_scene.h benchmarkViewHolding) looks down on the scene and holds ~25% of
// the leaves; OSG gets it as lookAt/perspective matrices, culls with VIEW_FRUSTUM_CULLING (six
// planes, no small-feature culling) and DO_NOT_COMPUTE_NEAR_FAR, which is what Tessera does.
// (2) alternates between the new transforms and the original ones so that every iteration
// changes the same 10% of leaves, identically in both libraries.
// Flat loops: (2) 100k spheres transformed by 100k transforms, (3) 100k spheres against 6
// planes writing the indices of the visible ones. After the runs a table of medians and ratios.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tessera/scene/bench_scene.h"
#include "tessera/visibility/frustum_cull.h"

#ifdef TESSERA_HAVE_OSG
#include <osg/Geometry>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/Viewport>
#include <osgUtil/CullVisitor>
#include <osgUtil/RenderStage>
#include <osgUtil/StateGraph>
#endif

namespace {

using namespace tessera;

constexpr uint32_t kSceneSeed = kBenchmarkSceneSeed;
constexpr uint32_t kEditSeed = kBenchmarkEditSeed;
constexpr size_t kLeaves = 100000;
constexpr double kDirty = 0.1;
constexpr double kVisible = 0.25;

struct Setup {
  BenchmarkSceneData data;
  std::vector<LeafEdit> edits;
  BenchmarkView view;
  Frustum frustum;
  size_t brute_force_visible = 0;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    s.data = makeBenchmarkSceneData(benchmarkShape(kLeaves), kSceneSeed);
    s.edits = makeLeafEdits(s.data, kDirty, kEditSeed);
    s.view = benchmarkViewHolding(s.data, kVisible);
    s.frustum = viewFrustum(s.view);
    s.brute_force_visible = countLeavesInside(s.data, s.frustum);
    return s;
  }();
  return s;
}

// ---------------------------------------------------------------------------------------------
// Tessera

void bmTesseraBuild(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) {
    BenchmarkScene b = makeBenchmarkScene(s.data);
    benchmark::DoNotOptimize(b.leaves.data());
    state.PauseTiming();  // the destructor is not part of the build
    { BenchmarkScene gone = std::move(b); }
    state.ResumeTiming();
  }
  state.counters["nodes"] = double(s.data.shape.nodes());
}

void bmTesseraFullUpdate(benchmark::State& state) {
  const Setup& s = setup();
  uint32_t transforms = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto b = std::make_unique<BenchmarkScene>(makeBenchmarkScene(s.data));
    state.ResumeTiming();
    transforms = b->scene.update(0).transforms_recomputed;
    benchmark::DoNotOptimize(b->scene.arrays().world_sphere.data());
    state.PauseTiming();
    b.reset();
    state.ResumeTiming();
  }
  state.counters["transforms"] = double(transforms);
}

void bmTesseraDirtyUpdate(benchmark::State& state) {
  const Setup& s = setup();
  BenchmarkScene b = makeBenchmarkScene(s.data);
  b.scene.update(0);
  const LeafEditBatch batch = makeLeafEditBatch(b, s.data, s.edits);
  bool restore = false;
  UpdateStats st;
  for (auto _ : state) {
    applyLeafEdits(b, batch, restore);
    st = b.scene.update(0);
    benchmark::DoNotOptimize(b.scene.arrays().world_sphere.data());
    restore = !restore;
  }
  state.counters["edits"] = double(s.edits.size());
  state.counters["transforms"] = double(st.transforms_recomputed);
  state.counters["bounds"] = double(st.bounds_recomputed);
}

void bmTesseraCull(benchmark::State& state, bool coherence) {
  const Setup& s = setup();
  BenchmarkScene b = makeBenchmarkScene(s.data);
  b.scene.update(0);
  SceneArrays arrays = b.scene.arrays();
  VisibleSet visible;
  CullCoherence memory;
  cullFrustum(arrays, s.frustum, visible, coherence ? &memory : nullptr);  // warm
  for (auto _ : state) {
    cullFrustum(arrays, s.frustum, visible, coherence ? &memory : nullptr);
    benchmark::DoNotOptimize(visible.slots.data());
  }
  state.counters["visible"] = double(visible.stats.leaves_visible);
  state.counters["brute_force"] = double(s.brute_force_visible);
  state.counters["visited"] = double(visible.stats.nodes_visited);
  state.counters["planes"] = double(visible.stats.planes_tested);
}

// ---------------------------------------------------------------------------------------------
// Flat loops: the floor for (2) and (3).

struct FlatSpheres {
  std::vector<Vec3f> center;
  std::vector<float> radius;
};

void bmFlatTransform(benchmark::State& state) {
  const Setup& s = setup();
  std::vector<Transform> world = leafWorldTransforms(s.data);
  size_t n = world.size();
  FlatSpheres model{std::vector<Vec3f>(n, s.data.box_sphere.center),
                    std::vector<float>(n, s.data.box_sphere.radius)};
  std::vector<Sphere> out(n);
  for (auto _ : state) {
    for (size_t i = 0; i < n; ++i)
      out[i] = {world[i].applyPoint(model.center[i]), world[i].scale * model.radius[i]};
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["spheres"] = double(n);
}

// Structure-of-arrays so that the six plane tests vectorize; the visible indices are written by
// branch-free compaction (a cull has to say what is visible, not only how much).
void bmFlatCull(benchmark::State& state) {
  const Setup& s = setup();
  std::vector<Transform> world = leafWorldTransforms(s.data);
  size_t n = world.size();
  std::vector<float> x(n), y(n), z(n), r(n);
  for (size_t i = 0; i < n; ++i) {
    Vec3f c = world[i].applyPoint(s.data.box_sphere.center);
    x[i] = c.x, y[i] = c.y, z[i] = c.z, r[i] = world[i].scale * s.data.box_sphere.radius;
  }
  std::vector<uint8_t> in(n);
  std::vector<uint32_t> visible(n);
  const auto& p = s.frustum.planes;
  size_t count = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < n; ++i) {
      bool inside = true;
      for (int k = 0; k < 6; ++k)
        inside &=
            p[k].normal.x * x[i] + p[k].normal.y * y[i] + p[k].normal.z * z[i] - p[k].d >= -r[i];
      in[i] = inside;
    }
    count = 0;
    for (size_t i = 0; i < n; ++i) {
      visible[count] = uint32_t(i);
      count += in[i];
    }
    benchmark::DoNotOptimize(visible.data());
    benchmark::ClobberMemory();
  }
  state.counters["visible"] = double(count);
}

// ---------------------------------------------------------------------------------------------
// OpenSceneGraph

#ifdef TESSERA_HAVE_OSG

// ⟨sR∣T⟩ (column vectors, x' = sRx + T) as OSG's row-vector matrix (x' = x M): the transpose.
osg::Matrixd toOsg(const Transform& t) {
  const Mat3<float>& r = t.rotation;
  double s = t.scale;
  return osg::Matrixd(s * r[0][0], s * r[1][0], s * r[2][0], 0,  //
                      s * r[0][1], s * r[1][1], s * r[2][1], 0,  //
                      s * r[0][2], s * r[1][2], s * r[2][2], 0,  //
                      t.translation.x, t.translation.y, t.translation.z, 1);
}

struct OsgScene {
  osg::ref_ptr<osg::Group> root;
  std::vector<osg::MatrixTransform*> leaves;  // owned by the graph
};

osg::ref_ptr<osg::Geometry> osgBox(const TriangleMesh& mesh) {
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  for (const Vec3f& p : mesh.positions) v->push_back({p.x, p.y, p.z});
  osg::ref_ptr<osg::DrawElementsUInt> tris =
      new osg::DrawElementsUInt(osg::PrimitiveSet::TRIANGLES);
  for (uint32_t i : mesh.indices) tris->push_back(i);
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setVertexArray(v);
  g->addPrimitiveSet(tris);
  return g;
}

OsgScene buildOsg(const BenchmarkSceneData& d, osg::Geometry* box) {
  OsgScene o;
  o.root = new osg::Group;
  o.leaves.reserve(d.leaf_local.size());
  const BenchmarkShape& sh = d.shape;
  size_t t = 0, l = 0;
  for (uint32_t g = 0; g < sh.groups; ++g) {
    osg::ref_ptr<osg::Group> group = new osg::Group;
    o.root->addChild(group);
    for (uint32_t i = 0; i < sh.transforms_per_group; ++i, ++t) {
      osg::ref_ptr<osg::MatrixTransform> xf = new osg::MatrixTransform(toOsg(d.transform_local[t]));
      group->addChild(xf);
      for (uint32_t j = 0; j < sh.leaves_per_transform; ++j, ++l) {
        osg::ref_ptr<osg::MatrixTransform> leaf = new osg::MatrixTransform(toOsg(d.leaf_local[l]));
        leaf->addChild(box);
        xf->addChild(leaf);
        o.leaves.push_back(leaf.get());
      }
    }
  }
  return o;
}

osg::Geometry* sharedOsgBox() {
  static osg::ref_ptr<osg::Geometry> box = [] {
    osg::ref_ptr<osg::Geometry> b = osgBox(setup().data.box);
    b->getBoundingBox();  // computed once, as Tessera computes the mesh bound in addMesh
    return b;
  }();
  return box.get();
}

// OSG graphs are never destroyed here: every leaf is a parent of the one shared box, and
// Node::removeParent is a linear search of that 100,000-entry parent list, so tearing a graph
// down costs O(leaves²) (seconds). The few graphs the benchmarks build (~50 MB each) are kept
// until exit, which skips their destructors.
OsgScene& keep(OsgScene o) {
  static auto* graphs = new std::vector<std::unique_ptr<OsgScene>>;  // never freed, see above
  graphs->push_back(std::make_unique<OsgScene>(std::move(o)));
  return *graphs->back();
}

void bmOsgBuild(benchmark::State& state) {
  const Setup& s = setup();
  osg::Geometry* box = sharedOsgBox();
  for (auto _ : state) {
    OsgScene o = buildOsg(s.data, box);
    benchmark::DoNotOptimize(o.root.get());
    state.PauseTiming();
    keep(std::move(o));
    state.ResumeTiming();
  }
}

// The first full update again and again on one graph: dirtyBound() on every leaf (not timed)
// propagates to every ancestor, so getBound() recomputes every node's bound, as after building.
void bmOsgFullUpdate(benchmark::State& state) {
  const Setup& s = setup();
  OsgScene& o = keep(buildOsg(s.data, sharedOsgBox()));
  for (auto _ : state) {
    state.PauseTiming();
    for (osg::MatrixTransform* leaf : o.leaves) leaf->dirtyBound();
    state.ResumeTiming();
    benchmark::DoNotOptimize(o.root->getBound().radius());
  }
}

void bmOsgDirtyUpdate(benchmark::State& state) {
  const Setup& s = setup();
  OsgScene& o = keep(buildOsg(s.data, sharedOsgBox()));
  o.root->getBound();
  // The matrices to set, converted outside the timing (Tessera's edits are ready-made too).
  std::vector<osg::Matrixd> changed, original;
  for (const LeafEdit& e : s.edits) {
    changed.push_back(toOsg(e.local));
    original.push_back(toOsg(s.data.leaf_local[e.leaf]));
  }
  bool restore = false;
  for (auto _ : state) {
    const std::vector<osg::Matrixd>& m = restore ? original : changed;
    for (size_t i = 0; i < s.edits.size(); ++i) o.leaves[s.edits[i].leaf]->setMatrix(m[i]);
    benchmark::DoNotOptimize(o.root->getBound().radius());
    restore = !restore;
  }
  state.counters["edits"] = double(s.edits.size());
}

void bmOsgCull(benchmark::State& state) {
  const Setup& s = setup();
  OsgScene& o = keep(buildOsg(s.data, sharedOsgBox()));
  o.root->getBound();
  const BenchmarkView& v = s.view;
  osg::ref_ptr<osg::RefMatrix> projection = new osg::RefMatrix(osg::Matrixd::perspective(
      osg::RadiansToDegrees(double(v.fov_y)), v.aspect, v.near_distance, v.far_distance));
  auto vec = [](const Vec3f& p) { return osg::Vec3d(p.x, p.y, p.z); };
  osg::ref_ptr<osg::RefMatrix> modelview =
      new osg::RefMatrix(osg::Matrixd::lookAt(vec(v.eye), vec(v.target), vec(v.up)));
  osg::ref_ptr<osg::Viewport> viewport = new osg::Viewport(0, 0, 1024, 1024);
  osg::ref_ptr<osgUtil::CullVisitor> cv = new osgUtil::CullVisitor;
  osg::ref_ptr<osgUtil::StateGraph> graph = new osgUtil::StateGraph;
  osg::ref_ptr<osgUtil::RenderStage> stage = new osgUtil::RenderStage;
  stage->setViewport(viewport);
  cv->setCullingMode(osg::CullSettings::VIEW_FRUSTUM_CULLING);
  cv->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
  size_t accepted = 0;
  auto cull = [&] {
    // One frame of osgUtil::SceneView::cullStage, minus the GL state and the bin sort.
    cv->reset();
    stage->reset();
    graph->clean();
    cv->setStateGraph(graph);
    cv->setRenderStage(stage);
    cv->pushViewport(viewport);
    cv->pushProjectionMatrix(projection);
    cv->pushModelViewMatrix(modelview, osg::Transform::ABSOLUTE_RF);
    o.root->accept(*cv);
    cv->popModelViewMatrix();
    cv->popProjectionMatrix();
    cv->popViewport();
    return graph->_leaves.size();  // no state sets: every accepted drawable lands here
  };
  cull();  // warm
  for (auto _ : state) {
    accepted = cull();
    benchmark::DoNotOptimize(accepted);
  }
  state.counters["visible"] = double(accepted);
  state.counters["brute_force"] = double(s.brute_force_visible);
  graph->clean();
  stage->reset();
}

#endif  // TESSERA_HAVE_OSG

// ---------------------------------------------------------------------------------------------

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  struct Row {
    double real = 0, cpu = 0;  // ms
    std::map<std::string, double> counters;
  };
  std::map<std::string, Row> rows;

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      Row row{r.GetAdjustedRealTime(), r.GetAdjustedCPUTime(), {}};
      for (const auto& [k, c] : r.counters) row.counters[k] = c.value;
      rows[r.run_name.function_name] = row;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  double cpu(const std::string& name) const {
    auto it = rows.find(name);
    return it == rows.end() ? 0 : it->second.cpu;
  }

  void printTable() const {
    std::printf("\nmedians, CPU ms; ratios of CPU time (flat = the flat-loop floor)\n");
    std::printf("%-22s %9s %9s %9s %11s %11s\n", "", "tessera", "osg", "flat", "osg/tessera",
                "tessera/flat");
    auto line = [&](const char* label, const std::string& t, const std::string& o,
                    const std::string& f) {
      double a = cpu(t), b = cpu(o), c = f.empty() ? 0 : cpu(f);
      std::printf("%-22s %9.3f %9.3f %9.3f %11.1f %11.2f\n", label, a, b, c, a > 0 ? b / a : 0,
                  c > 0 ? a / c : 0);
    };
    line("(0) build", "build/tessera", "build/osg", "");
    line("(1) full update", "full_update/tessera", "full_update/osg", "flat/transform_spheres");
    line("(2) dirty update 10%", "dirty_update/tessera", "dirty_update/osg",
         "flat/transform_spheres");
    line("(3) cull 25%", "cull/tessera", "cull/osg", "flat/cull_spheres");
    line("(3) cull, coherence", "cull/tessera_coherence", "cull/osg", "flat/cull_spheres");
    auto visible = [&](const std::string& n) {
      auto it = rows.find(n);
      return it == rows.end() || !it->second.counters.count("visible")
                 ? -1.0
                 : it->second.counters.at("visible");
    };
    std::printf("visible leaves: tessera %.0f, osg %.0f, flat %.0f, brute force %zu of %zu\n",
                visible("cull/tessera"), visible("cull/osg"), visible("flat/cull_spheres"),
                setup().brute_force_visible, setup().data.leaf_local.size());
  }
};

}  // namespace

int main(int argc, char** argv) {
  auto reg = [](const char* name, auto fn) {
    return benchmark::RegisterBenchmark(name, fn)->Unit(benchmark::kMillisecond);
  };
  // Builds are slow and (for OSG) kept until exit: a fixed, small number of iterations.
  reg("build/tessera", bmTesseraBuild)->Iterations(4);
  reg("full_update/tessera", bmTesseraFullUpdate)->Iterations(10);
  reg("dirty_update/tessera", bmTesseraDirtyUpdate);
  reg("cull/tessera", [](benchmark::State& s) { bmTesseraCull(s, false); });
  reg("cull/tessera_coherence", [](benchmark::State& s) { bmTesseraCull(s, true); });
  reg("flat/transform_spheres", bmFlatTransform);
  reg("flat/cull_spheres", bmFlatCull);
#ifdef TESSERA_HAVE_OSG
  reg("build/osg", bmOsgBuild)->Iterations(1);
  reg("full_update/osg", bmOsgFullUpdate);
  reg("dirty_update/osg", bmOsgDirtyUpdate);
  reg("cull/osg", bmOsgCull);
#else
  std::fprintf(stderr, "note: built without OpenSceneGraph (TESSERA_HAVE_OSG); OSG rows skipped\n");
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.printTable();
  benchmark::Shutdown();
  return 0;
}

// The scene-graph benchmark scene of issue 3 ("Speed"), in one place so that `tessera bench
// scene-graph` and bench/peers/scene_peer.cpp (Tessera beside OpenSceneGraph) build the same
// scene from the same random numbers and cannot drift — seed 002 §2–4 (hierarchical transforms
// and bounds, the geometric update, hierarchical culling).
//
// Shape: root → G groups → T transforms each → L leaves each; every leaf is a geometry node with
// its own local transform, all sharing one 12-triangle box (instancing: many nodes, one mesh).
// For 100,000 leaves G = 100, T = 10, L = 100 (101,101 nodes). `benchmarkShape(n)` gives the
// shape for other counts: G = 100, T = 10, L = max(1, round(n / 1000)); below 1,000 leaves
// G = max(1, round(n / 10)), T = 10, L = 1.
//
// Layout: the groups carry the identity (an OSG Group has no transform). Transform t of group g
// sits in cell g of a ⌈√G⌉-wide grid in the xy plane (cell 40 units), jittered ±12 in x and y
// and ±4 in z, with a random rotation about z; leaves sit within ±8 of their transform with a
// random rotation and a uniform scale in [0.5, 1.5]. The box is [−0.5, 0.5]³.
//
// Random numbers: std::mt19937 with our own mapping to floats (the <random> distributions are
// not the same across standard libraries), so a seed gives the same scene everywhere.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/core/transform.h"
#include "tessera/geometry/frustum.h"
#include "tessera/geometry/sphere.h"
#include "tessera/mesh/polygon_mesh.h"
#include "tessera/scene/scene.h"

namespace tessera {

// The seeds both programs use by default (seed 002).
inline constexpr uint32_t kBenchmarkSceneSeed = 20020;
inline constexpr uint32_t kBenchmarkEditSeed = 20021;

struct BenchmarkShape {
  uint32_t groups = 100;
  uint32_t transforms_per_group = 10;
  uint32_t leaves_per_transform = 100;

  size_t transforms() const { return size_t(groups) * transforms_per_group; }
  size_t leaves() const { return transforms() * leaves_per_transform; }
  size_t nodes() const { return 1 + groups + transforms() + leaves(); }
};

// The shape closest to `leaves` leaves (rule above). `leaves` ≥ 1.
BenchmarkShape benchmarkShape(size_t leaves);

// The random data of the benchmark scene, independent of any scene graph: local transforms in
// group-major order (transform i belongs to group i / T; leaf j to transform j / L).
struct BenchmarkSceneData {
  BenchmarkShape shape;
  std::vector<Transform> transform_local;  // shape.transforms() entries
  std::vector<Transform> leaf_local;       // shape.leaves() entries
  TriangleMesh box;                        // 8 vertices, 12 triangles, shared by every leaf
  Sphere box_sphere;                       // the box's bounding sphere in model space
};

BenchmarkSceneData makeBenchmarkSceneData(const BenchmarkShape& shape, uint32_t seed);

// One leaf edit of the dirty-update benchmark: leaf index and its new local transform.
struct LeafEdit {
  uint32_t leaf = 0;
  Transform local;
};

// round(fraction · leaves) distinct leaves chosen at random (in random order), each with a fresh
// random leaf transform drawn as at build time. Benchmarks alternate between applying `local`
// and restoring data.leaf_local[leaf], so that every repetition really changes the transforms.
std::vector<LeafEdit> makeLeafEdits(const BenchmarkSceneData& data, double fraction, uint32_t seed);

// World transform of every leaf, composed brute force (transform ∘ leaf; groups are identity).
std::vector<Transform> leafWorldTransforms(const BenchmarkSceneData& data);

// A perspective view: eye, look-at point, up; vertical field of view (radians), aspect (w/h),
// near and far distances. OSG gets it as Matrixd::lookAt / Matrixd::perspective, Tessera as the
// frustum below, so both cull against the same frustum.
struct BenchmarkView {
  Vec3f eye, target, up;
  float fov_y = 1;
  float aspect = 1;
  float near_distance = 1;
  float far_distance = 1000;
};

// The six frustum planes of a view with normals pointing inside, in Frustum's order (left,
// right, bottom, top, near, far).
Frustum viewFrustum(const BenchmarkView& view);

// A view looking straight down on the scene whose field of view is bisected until the number of
// leaves whose world bounding sphere meets the frustum is as close as it gets to fraction·leaves.
// fraction in [0, 1]. O(leaves · 40).
BenchmarkView benchmarkViewHolding(const BenchmarkSceneData& data, double fraction);

// Leaves whose world bounding sphere (box_sphere through leafWorldTransforms) is not wholly
// outside a plane: the brute-force count a hierarchical sphere cull reproduces.
size_t countLeavesInside(const BenchmarkSceneData& data, const Frustum& frustum);

// ---- The benchmark scene as a Tessera Scene ----

struct BenchmarkScene {
  Scene scene;
  MeshHandle box;
  std::vector<NodeId> leaves;  // leaf i of the data → its geometry node
};

// Builds the hierarchy in one batch (Scene::Batch: one O(n) re-layout). Does not call update():
// the first full update is what benchmark (1) measures.
BenchmarkScene makeBenchmarkScene(const BenchmarkSceneData& data);

// The edits as the arrays Scene::setLocals takes: node ids, the edited transforms and the
// build-time ones (data.leaf_local) to restore. Built once, outside any timed region.
struct LeafEditBatch {
  std::vector<NodeId> nodes;
  std::vector<Transform> edited, original;
};
LeafEditBatch makeLeafEditBatch(const BenchmarkScene& bench, const BenchmarkSceneData& data,
                                std::span<const LeafEdit> edits);

// Applies the edits with one Scene::setLocals call: the edited transforms, or with `restore`
// the build-time ones. The next update() recomputes exactly those leaves and their ancestors.
void applyLeafEdits(BenchmarkScene& bench, const LeafEditBatch& batch, bool restore);

}  // namespace tessera

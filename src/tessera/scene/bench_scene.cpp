// The scene-graph benchmark scene — see bench_scene.h (issue 3 "Speed"; seed 002 §2–4).
#include "tessera/scene/bench_scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/triangulate.h"

namespace tessera {
namespace {

constexpr float kCell = 40;         // grid spacing of the groups
constexpr float kTransformXY = 12;  // jitter of a transform in its cell
constexpr float kTransformZ = 4;
constexpr float kLeafOffset = 8;  // a leaf within ±8 of its transform

// Uniform in [0, 1) from the top 24 bits: the same on every standard library.
float unit(std::mt19937& rng) {
  return float(rng() >> 8) * (1.0f / 16777216.0f);
}
float uniform(std::mt19937& rng, float lo, float hi) {
  return lo + (hi - lo) * unit(rng);
}

// A uniformly random rotation (Shoemake's subgroup method on three uniforms).
Quat<float> randomRotation(std::mt19937& rng) {
  float u1 = unit(rng), u2 = unit(rng), u3 = unit(rng);
  float a = std::sqrt(1 - u1), b = std::sqrt(u1);
  float t2 = 2 * std::numbers::pi_v<float> * u2, t3 = 2 * std::numbers::pi_v<float> * u3;
  return Quat<float>{b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3)}
      .normalized();
}

Transform randomLeaf(std::mt19937& rng) {
  Quat<float> q = randomRotation(rng);
  float s = uniform(rng, 0.5f, 1.5f);
  Vec3f t{uniform(rng, -kLeafOffset, kLeafOffset), uniform(rng, -kLeafOffset, kLeafOffset),
          uniform(rng, -kLeafOffset, kLeafOffset)};
  return Transform::fromParts(q, s, t);
}

}  // namespace

BenchmarkShape benchmarkShape(size_t leaves) {
  BenchmarkShape s;
  if (leaves >= 1000) {
    s.leaves_per_transform = uint32_t(std::max<size_t>(1, (leaves + 500) / 1000));
  } else {
    s.groups = uint32_t(std::max<size_t>(1, (leaves + 5) / 10));
    s.leaves_per_transform = 1;
  }
  return s;
}

BenchmarkSceneData makeBenchmarkSceneData(const BenchmarkShape& shape, uint32_t seed) {
  BenchmarkSceneData d;
  d.shape = shape;
  std::mt19937 rng(seed);
  uint32_t columns = uint32_t(std::ceil(std::sqrt(double(shape.groups))));
  d.transform_local.reserve(shape.transforms());
  for (uint32_t g = 0; g < shape.groups; ++g) {
    Vec3f cell{(float(g % columns) + 0.5f) * kCell, (float(g / columns) + 0.5f) * kCell, 0};
    for (uint32_t t = 0; t < shape.transforms_per_group; ++t) {
      float yaw = uniform(rng, 0, 2 * std::numbers::pi_v<float>);
      Vec3f p = cell + Vec3f{uniform(rng, -kTransformXY, kTransformXY),
                             uniform(rng, -kTransformXY, kTransformXY),
                             uniform(rng, -kTransformZ, kTransformZ)};
      d.transform_local.push_back(
          Transform::fromParts(Quat<float>::fromAxisAngle({0, 0, 1}, yaw), 1, p));
    }
  }
  d.leaf_local.reserve(shape.leaves());
  for (size_t i = 0; i < shape.leaves(); ++i) d.leaf_local.push_back(randomLeaf(rng));
  d.box = triangulate(box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}).value());
  d.box_sphere = {{0, 0, 0}, std::sqrt(0.75f)};
  return d;
}

std::vector<LeafEdit> makeLeafEdits(const BenchmarkSceneData& data, double fraction,
                                    uint32_t seed) {
  size_t n = data.leaf_local.size();
  size_t k = size_t(std::llround(std::clamp(fraction, 0.0, 1.0) * double(n)));
  std::mt19937 rng(seed);
  std::vector<uint32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
  // Partial Fisher–Yates: the first k entries are k distinct leaves in random order.
  for (size_t i = 0; i < k; ++i) {
    size_t j = i + size_t(uint64_t(rng()) * (n - i) >> 32);
    std::swap(order[i], order[j]);
  }
  std::vector<LeafEdit> edits(k);
  for (size_t i = 0; i < k; ++i) edits[i] = {order[i], randomLeaf(rng)};
  return edits;
}

std::vector<Transform> leafWorldTransforms(const BenchmarkSceneData& data) {
  std::vector<Transform> world(data.leaf_local.size());
  uint32_t per = data.shape.leaves_per_transform;
  for (size_t i = 0; i < world.size(); ++i)
    world[i] = data.transform_local[i / per] * data.leaf_local[i];
  return world;
}

Frustum viewFrustum(const BenchmarkView& v) {
  Vec3f d = normalize(v.target - v.eye);  // view direction
  Vec3f r = normalize(cross(d, v.up));    // right
  Vec3f u = cross(r, d);                  // true up
  float ty = std::tan(v.fov_y / 2), tx = ty * v.aspect;
  // In view coordinates (x along r, y along u, z along d) the left plane is x = −tx·z, the
  // inside x + tx·z ≥ 0, so its inward normal is r + tx·d through the eye; likewise the others.
  auto side = [&](Vec3f axis, float t) { return Plane::fromPointNormal(v.eye, axis + d * t); };
  Frustum f;
  f.planes = {side(r, tx),
              side(-r, tx),
              side(u, ty),
              side(-u, ty),
              Plane::fromPointNormal(v.eye + d * v.near_distance, d),
              Plane::fromPointNormal(v.eye + d * v.far_distance, -d)};
  f.count = 6;
  return f;
}

namespace {
size_t countInside(const std::vector<Transform>& world, const Sphere& model, const Frustum& f) {
  size_t n = 0;
  for (const Transform& w : world) {
    Sphere s{w.applyPoint(model.center), w.scale * model.radius};
    n += f.classify(s) == PlaneSide::kOutside ? 0 : 1;
  }
  return n;
}
}  // namespace

size_t countLeavesInside(const BenchmarkSceneData& data, const Frustum& frustum) {
  return countInside(leafWorldTransforms(data), data.box_sphere, frustum);
}

BenchmarkView benchmarkViewHolding(const BenchmarkSceneData& data, double fraction) {
  uint32_t columns = uint32_t(std::ceil(std::sqrt(double(data.shape.groups))));
  uint32_t rows = (data.shape.groups + columns - 1) / columns;
  Vec3f centre{float(columns) * kCell / 2, float(rows) * kCell / 2, 0};
  float height = 2.5f * kCell * float(std::max(columns, rows));
  BenchmarkView v;
  v.eye = centre + Vec3f{0, 0, height};
  v.target = centre;
  v.up = {0, 1, 0};
  v.aspect = 1;
  v.near_distance = 1;
  v.far_distance = 2 * height;
  std::vector<Transform> world = leafWorldTransforms(data);
  auto count = [&](float fov) {
    v.fov_y = fov;
    return countInside(world, data.box_sphere, viewFrustum(v));
  };
  double want = std::clamp(fraction, 0.0, 1.0) * double(world.size());
  float lo = 1e-4f, hi = 2.8f;  // the count grows with the field of view
  for (int i = 0; i < 40; ++i) {
    float mid = (lo + hi) / 2;
    if (double(count(mid)) < want)
      lo = mid;
    else
      hi = mid;
  }
  size_t nlo = count(lo), nhi = count(hi);
  v.fov_y = std::abs(double(nlo) - want) <= std::abs(double(nhi) - want) ? lo : hi;
  return v;
}

BenchmarkScene makeBenchmarkScene(const BenchmarkSceneData& data) {
  BenchmarkScene b;
  b.box = b.scene.addMesh(data.box);
  b.leaves.reserve(data.leaf_local.size());
  const BenchmarkShape& sh = data.shape;
  // Every call below is valid by construction (live parents that take children, orthonormal
  // rotations, positive scales), so value() cannot fail.
  {
    Scene::Batch batch(b.scene);  // ends before b is returned
    size_t t = 0, l = 0;
    for (uint32_t g = 0; g < sh.groups; ++g) {
      NodeId group = b.scene.addGroup(b.scene.root()).value();
      for (uint32_t i = 0; i < sh.transforms_per_group; ++i, ++t) {
        NodeId xf = b.scene.addGroup(group, data.transform_local[t]).value();
        for (uint32_t j = 0; j < sh.leaves_per_transform; ++j, ++l)
          b.leaves.push_back(b.scene.addGeometry(xf, b.box, {}, data.leaf_local[l]).value());
      }
    }
  }
  return b;
}

LeafEditBatch makeLeafEditBatch(const BenchmarkScene& bench, const BenchmarkSceneData& data,
                                std::span<const LeafEdit> edits) {
  LeafEditBatch batch;
  batch.nodes.reserve(edits.size());
  batch.edited.reserve(edits.size());
  batch.original.reserve(edits.size());
  for (const LeafEdit& e : edits) {
    batch.nodes.push_back(bench.leaves[e.leaf]);
    batch.edited.push_back(e.local);
    batch.original.push_back(data.leaf_local[e.leaf]);
  }
  return batch;
}

void applyLeafEdits(BenchmarkScene& bench, const LeafEditBatch& batch, bool restore) {
  Status s = bench.scene.setLocals(batch.nodes, restore ? batch.original : batch.edited);
  TESSERA_ASSERT(s.isOk(), "benchmark leaf transform rejected");
  (void)s;
}

}  // namespace tessera

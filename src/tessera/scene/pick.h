// Picking — seed 002 §8 "Picking" (DoPick: the ray tested against each node's world bounding
// volume, a missed subtree skipped whole, the surviving geometry leaves intersected, and the
// results sorted along the ray). Below a geometry leaf the ray is taken into model space and
// cast through the mesh's BVH (spatial/bvh.h) instead of over every triangle.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/geometry/ray.h"
#include "tessera/scene/camera.h"
#include "tessera/scene/scene.h"
#include "tessera/spatial/bvh.h"

namespace tessera {

struct PickOptions {
  bool all = false;  // every hit along the ray (sorted); otherwise the nearest only
  float max_distance = std::numeric_limits<float>::infinity();
};

struct PickHit {
  float distance = 0;     // along the ray, in world units (the ray direction is normalised)
  Vec3f point{};          // world
  Vec3f normal{};         // world, unit: the interpolated vertex normal (face normal without),
                          // turned to face the ray's origin side
  Vec3f barycentric{};    // of the point in the triangle (w0, w1, w2)
  Vec2f uv{};             // interpolated texture coordinates (0, 0 without)
  NodeId node;            // the geometry leaf
  uint32_t triangle = 0;  // in the leaf's mesh
};

struct PickStats {
  uint32_t nodes_tested = 0;  // bounding volumes tested
  uint32_t leaves_cast = 0;   // geometry leaves whose BVH the ray entered
};

// Keeps one BVH per mesh resource (built on first use). The scene must be updated (world
// transforms and bounds); meshes edited after a pick need clearCache().
class ScenePicker {
 public:
  ScenePicker();
  ~ScenePicker();
  ScenePicker(ScenePicker&&) noexcept;
  ScenePicker& operator=(ScenePicker&&) noexcept;

  // Hits of `ray` (any direction length > 0) sorted by distance, then node, then triangle.
  // Switch and LOD nodes follow their active child. Errors: a zero or non-finite ray.
  Expected<std::vector<PickHit>> pick(const Scene& scene, const Ray& ray,
                                      const PickOptions& options = {}, PickStats* stats = nullptr);
  // The ray through the centre of pixel (x, y) of `camera` (Camera::pickRay at x + ½, y + ½).
  Expected<std::vector<PickHit>> pick(const Scene& scene, const Camera& camera, int x, int y,
                                      const PickOptions& options = {}, PickStats* stats = nullptr);
  void clearCache();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-off picks (the BVHs are built for the call).
Expected<std::vector<PickHit>> pick(const Scene& scene, const Ray& ray,
                                    const PickOptions& options = {});
Expected<std::vector<PickHit>> pick(const Scene& scene, const Camera& camera, int x, int y,
                                    const PickOptions& options = {});

}  // namespace tessera

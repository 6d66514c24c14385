// Batches of rays through one BVH — seed 004 "Ray casting": the primary rays of a camera (one
// through every pixel centre, R(t) = E + t·(P − E)) and arbitrary (incoherent) rays, cast in
// parallel over fixed chunks so the answers are the same on any thread count. What `tessera
// raycast` and the Embree comparison (bench/peers/raycast_peer.cpp) measure.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/scene/camera.h"
#include "tessera/spatial/bvh.h"

namespace tessera {

struct RayBatchStats {
  uint64_t rays = 0, hits = 0;
  double ms = 0;  // wall time of the casting
};

// The camera's primary rays (through pixel centres, row-major); `t_out` (if given) receives t
// per pixel (+inf for a miss).
RayBatchStats castPrimaryRays(const TriangleBvh& bvh, const Camera& camera,
                              std::vector<float>* t_out = nullptr);

// Closest hits of `rays` (t in [0, ∞)) into `hits` (same size).
RayBatchStats castRays(const TriangleBvh& bvh, std::span<const Ray> rays, std::span<RayHit> hits);

// `count` rays from points uniformly inside `box`, in directions uniform on the sphere, from a
// seeded generator whose output is the same on every platform.
std::vector<Ray> randomRays(const Aabb& box, size_t count, uint64_t seed);

}  // namespace tessera

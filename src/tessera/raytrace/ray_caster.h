// Ray casting of meshes — seed 004 "Ray casting" (a ray from the centre of projection through
// each pixel centre; the pixel belongs to the closest intersection) over the BVHs of
// spatial/bvh.h, with a two-level hierarchy for instances (seed 002 §8, picking and culling
// through bounding volumes).
//
// The same draw calls, camera and lights as the rasterizer (raster/pipeline.h), and the same
// shading formulas (raster/detail/shading.h: flat, Gouraud, Phong with Blinn-Phong specular), so
// a ray-cast image can be compared with a rasterized one pixel by pixel; optional shadow rays
// (any-hit towards each light). Rows of pixels are split into fixed tiles run in parallel;
// every pixel's value depends only on its own ray, so the image is bit-identical for any thread
// count. Textures are not sampled (the material's base colour is used).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/image.h"
#include "tessera/raster/pipeline.h"
#include "tessera/scene/camera.h"
#include "tessera/spatial/bvh.h"

namespace tessera {

struct RayCastOptions {
  bool shadows = false;  // any-hit rays towards each light (directional: to infinity)
  BvhOptions bvh;        // for the BVHs it builds
};

struct RayCastStats {
  double build_ms = 0;  // BVHs built by this frame (0 when all were cached)
  double trace_ms = 0;
  uint64_t rays = 0;  // primary rays (plus shadow rays)
  uint64_t hits = 0;  // primary rays that hit
};

// Per pixel of the last frame: the draw call and triangle seen there (kNoHit: none), and z′.
struct RayCastBuffers {
  std::vector<uint32_t> call, triangle;
  std::vector<float> depth;  // z′ as the rasterizer's depth buffer holds it; far where no hit
};

// One per thread of the caller; keeps the BVHs of the meshes it has seen (by mesh address and
// vertex/index counts: a caller that edits a mesh in place must call clearCache()).
class RayCaster {
 public:
  RayCaster();
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  Status render(const Camera& camera, std::span<const DrawCall> calls,
                std::span<const RasterLight> lights, const RasterOptions& raster,
                const RayCastOptions& options, Image& out, RayCastStats* stats = nullptr);
  const RayCastBuffers& buffers() const { return buffers_; }
  void clearCache();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RayCastBuffers buffers_;
};

}  // namespace tessera

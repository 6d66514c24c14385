// The renderer — DESIGN.md "How data flows through a frame": Scene::update → frustum culling
// (visibility) → discrete LOD → sorted draw list (seed 000 "State sorting", seed 002 §4
// deferred drawing) → raster backend → Image. Seed 002 §1 (camera) and §4 (drawing the scene).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/image.h"
#include "tessera/lod/clod_mesh.h"
#include "tessera/raster/hidden_line.h"
#include "tessera/raster/hsr.h"
#include "tessera/raster/hsr_sort.h"
#include "tessera/raster/pipeline.h"
#include "tessera/raytrace/ray_caster.h"
#include "tessera/scene/camera.h"
#include "tessera/scene/scene.h"
#include "tessera/visibility/frustum_cull.h"

namespace tessera {

struct RenderOptions {
  // Overrides of the scene's render state for every leaf (unset: the leaf's effective state).
  std::optional<Shading> shading;
  std::optional<CullMode> cull;
  bool wireframe = false;     // edges only
  bool wire_overlay = false;  // edges over the shaded image
  RasterOptions raster;       // background, ambient, SIMD switch
  double time = 0;            // passed to Scene::update (controllers)
  // The hidden-surface method (seed 004, raster/hsr.h): the z-buffer is the rasterizer; raycast
  // is raytrace/ray_caster.h with the same shading; the others draw the scene's polygons with
  // their flat-shaded colours (raster/hsr_sort.h, raster/hsr_image.h).
  HsrMethod hsr = HsrMethod::kZBuffer;
  // Appel's visible lines (raster/hidden_line.h) drawn instead of the surfaces.
  bool hidden_lines = false;
};

struct FrameStats {
  uint32_t nodes = 0;          // live scene nodes
  uint32_t nodes_visited = 0;  // by the frustum cull
  uint32_t nodes_culled = 0;   // subtree roots rejected by the frustum cull
  uint32_t visible_leaves = 0;
  uint32_t draw_calls = 0;
  uint32_t clod_instances = 0;          // drawn through their continuous LOD
  uint64_t clod_triangles_dropped = 0;  // full-detail triangles those levels left out
  RasterStats raster;
  HsrStats hsr;  // the method's own numbers when options.hsr is neither zbuffer nor raycast
  double update_ms = 0, cull_ms = 0, lod_ms = 0, sort_ms = 0, draw_ms = 0, frame_ms = 0;
};

// One per thread of the caller; keeps its buffers between frames.
class Renderer {
 public:
  // Renders `scene` (updated first) seen by `camera` into `out`. Lights: the effective lights
  // of each leaf; a scene without light nodes gets a default key light from above-left of the
  // camera. Errors: an image size over kMaxImageSide.
  Status render(Scene& scene, const Camera& camera, const RenderOptions& options, Image& out,
                FrameStats* stats = nullptr);
  // The visible lines of the last frame rendered with options.hidden_lines (for SVG output).
  const HiddenLineResult& hiddenLines() const { return hidden_lines_; }

 private:
  // Mip chains of the scene's textures, by texture handle; rebuilt when the image changes.
  struct CachedTexture {
    const uint8_t* data = nullptr;
    int width = 0, height = 0, channels = 0;
    Texture texture;
  };
  const Texture& texture(const Scene& scene, TextureHandle handle);

  Status drawHsr(const Camera& camera, const RenderOptions& options, Image& out, FrameStats& fs);

  Rasterizer raster_;
  RayCaster caster_;
  HsrBspCache bsp_cache_;
  HsrListPriorityCache priority_cache_;
  HiddenLineResult hidden_lines_;
  std::vector<DrawCall> calls_;
  std::vector<RasterLight> lights_;
  std::vector<CachedTexture> textures_;
  VisibleSet visible_;  // reused: the cull allocates nothing once it has grown
  // Continuous LOD: one level per instance (node id), made on first sight of the node.
  struct ClodInstance {
    uint32_t mesh = UINT32_MAX;
    std::unique_ptr<ClodMesh> lod;
  };
  std::vector<ClodInstance> clod_;
};

}  // namespace tessera

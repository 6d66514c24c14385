// The triangle pipeline of the software rasterizer — seed 004 slides 16–21 (triangle scan
// conversion by edge functions, z-buffer, interpolation, shading: flat, Gouraud, Phong) and
// 25–26 (strips and indexed meshes), seed 000 "Back-face culling", seed 002 §1 (model → world →
// camera → clip → screen). DESIGN.md "How data flows through a frame": Backend::draw.
//
// A frame, in stages (each reads arrays and writes arrays; times in RasterStats):
//  1. vertex: every draw call's vertices to clip space (world = ⟨sR∣T⟩ · model, clip =
//     projection · view · world), projected to fixed-point screen positions with outcodes; after
//     set-up, the vertices of the binned triangles only get their raster records (z′, 1/w,
//     world position, and for Gouraud the colour lit per vertex in world space).
//  2. set-up: per triangle, trivial reject against the clip volume, homogeneous clipping against
//     the near plane always, the far plane, and the sides only outside a guard band (so huge and
//     behind-the-eye triangles come out right); perspective divide; snap to fixed point with
//     kSubpixelBits; back-face culling by the sign of the fixed-point area; the centres of boxes
//     of ≤ 2 × 2 pixels tested (misses dropped); binning to the kTileSize × kTileSize tiles its
//     bounding box touches.
//  3. raster: each tile is owned by one thread, which walks the triangles binned to it in
//     submission order (draw call order, then triangle order) in tile-local depth and colour
//     buffers: 8×8 blocks are trivially rejected or accepted from the edge functions at their
//     corners, the rest tested per pixel (small Gouraud triangles from their coverage bits); the
//     top-left rule decides pixels on an edge, so a pixel on an edge shared by two triangles is
//     drawn exactly once; depth test on a float z-buffer holding the camera's z′; perspective-
//     correct attributes; shading; write. The finished tile is streamed to the frame buffers.
//
// Determinism. Coverage is decided in exact integer arithmetic; depth and every attribute are
// computed per pixel from per-triangle values by one fixed formula (no incremental float sums,
// no FMA: the project builds with -ffp-contract=off), so a pixel's value does not depend on the
// block path, the SIMD width or the thread that ran its tile; and a tile sees its triangles in
// submission order whatever the thread count. The image is bit-identical on any thread count
// and with SIMD on or off (tests/raster).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/core/image.h"
#include "tessera/core/transform.h"
#include "tessera/core/vec.h"
#include "tessera/mesh/polygon_mesh.h"
#include "tessera/raster/texture.h"
#include "tessera/scene/camera.h"
#include "tessera/scene/scene.h"

namespace tessera {

inline constexpr int kSubpixelBits = 8;  // fixed-point precision of screen positions
inline constexpr int kTileSize = 64;     // pixels per tile side (a tile is one thread's work)
inline constexpr int kBlockSize = 8;     // pixels per block side (trivial accept / reject)
// Largest image side; with the guard band it keeps fixed-point coordinates below 2^23 subpixels.
inline constexpr int kMaxImageSide = 16384;

// A light in world space, colour already scaled by its intensity.
struct RasterLight {
  LightType type = LightType::kDirectional;
  Vec3f direction{0, 0, -1};  // kDirectional: the direction the light travels (unit)
  Vec3f position{0, 0, 0};    // kPoint
  Vec3f color{1, 1, 1};
};

// Material as the rasterizer shades it: ambient + Σ lights (diffuse max(0, n·l) · base colour
// + Blinn-Phong specular (n·h)^shininess · specular), each term times the light colour.
// With a texture (and uv per vertex on the mesh) the base colour is multiplied by the texture's
// colour at the pixel: before lighting for Phong, after it for Gouraud and flat shading.
struct RasterMaterial {
  Vec4f base_color{0.8f, 0.8f, 0.8f, 1};
  Vec3f specular{0, 0, 0};
  float shininess = 0;
  const Texture* texture = nullptr;  // must outlive the render call
  // Alpha cutout (impostors, foliage): a textured pixel whose texel alpha is below 0.5 is not
  // drawn at all (no colour, no depth), so what shows through is what lies behind.
  bool alpha_cutout = false;
};

// How a draw call reads mesh.indices (seed 004 slides 25–26): a list (3 per triangle), a strip
// (triangle k = i_k, i_k+1, i_k+2, every other one reversed so all keep the first one's winding)
// or a fan (triangle k = i_0, i_k+1, i_k+2). In strips and fans kPrimitiveRestart starts a new
// strip or fan.
enum class Primitive : uint8_t { kTriangles, kTriangleStrip, kTriangleFan };
inline constexpr uint32_t kPrimitiveRestart = 0xffffffffu;

// One mesh drawn with one transform and one state. The mesh must outlive the render call.
// Normals: the mesh's per-vertex normals if it has them, else face normals (flat look).
struct DrawCall {
  const TriangleMesh* mesh = nullptr;
  Transform world;  // model → world
  RasterMaterial material;
  Shading shading = Shading::kPhong;
  CullMode cull = CullMode::kBack;
  bool depth_test = true;
  bool wireframe = false;     // edges only
  bool wire_overlay = false;  // edges drawn over the shaded triangles
  Primitive primitive = Primitive::kTriangles;
  uint32_t first_triangle = 0;           // of the triangles the primitive makes
  uint32_t triangle_count = UINT32_MAX;  // clamped to the mesh
  // Lights of this call; empty: the frame's lights (Rasterizer::render's `lights`).
  std::span<const RasterLight> lights;
};

// The triangle list (3 indices per triangle) of a call's primitive: the mesh's indices for
// kTriangles; strips and fans (kPrimitiveRestart honoured) expanded into `storage`.
std::span<const uint32_t> drawCallTriangles(const DrawCall& call, std::vector<uint32_t>& storage);

struct RasterOptions {
  Vec3f ambient{0.12f, 0.12f, 0.12f};
  Vec3f background{1, 1, 1};   // linear [0, 1]
  float background_alpha = 1;  // [0, 1]: 0 gives a transparent background (impostor textures)
  Vec3f wire_color{0.05f, 0.05f, 0.05f};
  bool simd = true;  // false: the scalar reference path (same image)
  // Tests: count, per pixel, the fragments of front-facing and back-facing triangles that
  // pass the coverage test (before the depth test). Sized width × height when non-null.
  std::vector<uint16_t>* front_counts = nullptr;
  std::vector<uint16_t>* back_counts = nullptr;
};

struct RasterStats {
  uint64_t triangles_submitted = 0;   // triangles of the draw calls
  uint64_t triangles_rejected = 0;    // wholly outside the clip volume
  uint64_t triangles_clipped = 0;     // that needed clipping (near/far, or outside the guard band)
  uint64_t triangles_culled = 0;      // back-face (or front-face) culled
  uint64_t triangles_degenerate = 0;  // zero area after snapping
  uint64_t triangles_rasterized = 0;  // set up and binned (after clipping, culling)
  uint64_t pixels_shaded = 0;         // fragments that passed the depth test
  uint64_t pixels_covered = 0;        // image pixels written at least once
  uint64_t vertices_transformed = 0;
  double vertex_ms = 0, setup_ms = 0, raster_ms = 0;  // raster includes the tile clears
};

// Renders the draw calls seen by `camera` (its image size is the output size, ≤ kMaxImageSide)
// into `out` (RGBA8, alpha 255 where covered, 255 background elsewhere). Reuses its buffers
// across frames; not thread-safe (one Rasterizer per thread of the caller).
class Rasterizer {
 public:
  Rasterizer();
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  Status render(const Camera& camera, std::span<const DrawCall> calls,
                std::span<const RasterLight> lights, const RasterOptions& options, Image& out,
                RasterStats* stats = nullptr);

  // The z-buffer of the last frame (z′ per pixel, row-major; the far value where nothing was
  // drawn: 1, or 0 with reversed depth).
  const std::vector<float>& depth() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera

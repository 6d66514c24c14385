// Mesa's software OpenGL (OSMesa, llvmpipe) as the independent reference and speed peer of the
// software rasterizer (tessera/raster/pipeline.h): tests/peers/osmesa_coverage_test.cpp compares
// coverage and depth with it, bench/peers/raster_peer.cpp races it.
//
// GL 3.3 core profile, one context per renderer, rendering into an RGBA8 + 24-bit depth
// framebuffer object of the caller's size (so glFinish does not copy the frame into OSMesa's
// window-system buffer, a cost Tessera's frame has no counterpart of). Meshes are uploaded once
// into a VBO (interleaved position and normal) and an IBO (32-bit indices); a frame is one
// glClear and, per draw, the uniforms and one glDrawElements. Lighting is per vertex in a GLSL
// vertex shader with the formula of RasterMaterial (ambient · base + Σ lights (max(0, n·l) ·
// base + (n·h)^shininess · specular) times the light colour, specular only where n·l > 0 and
// the material has a positive exponent and colour), so the peer does the work Tessera's
// Gouraud shading does; the shader is generated per set of light types and projection kind
// with the light loop unrolled, as an application would specialise it.
//
// Camera mapping. Tessera's camera coordinates are x = L·(X−E), y = U·(X−E), z = D·(X−E) with
// z the depth, positive in front; GL eye coordinates look down −z, so eye = (x, y, −z), i.e.
//   modelview  = diag(1, 1, −1, 1) · [Rᵀ −RᵀE; 0 1] · world,
//   projection = glFrustum(l, r, b, t, n, f)   (glOrtho for an orthographic camera).
// glFrustum's clip w is −z_eye = z and its window depth (z_ndc + 1)/2 = f/(f−n)·(1 − n/z) is
// the camera's z′ (glOrtho's is (z − n)/(f − n)); a reversed depth range is glDepthRange(1, 0)
// with GL_GREATER. GL's window x is x″, and its window y = H − y″ (row 0 at the bottom), so
// Tessera's row j is GL's row H−1−j: readBack() flips. Facing: GL decides it from the window
// winding, which is the winding seen on the image, so glFrontFace follows
// Camera::frontFaceWinding(). The matrices are built here from the camera's frame and
// frustum numbers (not from Camera::projectionMatrix()), so the reference does not share the
// code it checks.
//
// Threads: llvmpipe reads LP_NUM_THREADS when the first context of the process is created
// (Mesa keeps one screen per process), so create(…, threads) sets it before that, and a later
// create() with another count cannot change it (it reports an error instead of silently
// running with the wrong count).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/image.h"
#include "tessera/core/transform.h"
#include "tessera/mesh/polygon_mesh.h"
#include "tessera/raster/pipeline.h"
#include "tessera/scene/camera.h"

namespace tessera::peers {

// Lights the vertex shader takes per frame.
inline constexpr int kOsmesaMaxLights = 8;

// One uploaded mesh drawn with one transform and material.
struct OsmesaDraw {
  uint32_t mesh = 0;  // id from OsmesaRenderer::upload
  Transform world;    // model → world
  RasterMaterial material;
  CullMode cull = CullMode::kBack;
  bool depth_test = true;
};

struct OsmesaOptions {
  Vec3f ambient{0.12f, 0.12f, 0.12f};
  Vec3f background{1, 1, 1};  // RGB; alpha is cleared to 0 and fragments write 1 (coverage)
  // Counts the samples that pass the depth test with a GL_SAMPLES_PASSED query (costs a little:
  // leave off in timed frames).
  bool count_samples = false;
};

struct OsmesaFrameStats {
  uint64_t triangles_submitted = 0;
  uint64_t samples_passed = 0;  // with OsmesaOptions::count_samples
};

class OsmesaRenderer {
 public:
  // A width × height context. threads > 0 sets LP_NUM_THREADS for llvmpipe (see above);
  // 0 leaves the environment as it is. Errors name what failed (no OSMesa context, GL version,
  // a shader that does not compile).
  static Expected<OsmesaRenderer> create(int width, int height, int threads = 0);

  OsmesaRenderer(OsmesaRenderer&&) noexcept;
  OsmesaRenderer& operator=(OsmesaRenderer&&) noexcept;
  ~OsmesaRenderer();

  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Core Profile)
  // Mesa 22.3.6".
  const std::string& description() const;
  int width() const;
  int height() const;

  // Uploads positions, the per-vertex normals (or, without them, face normals on un-shared
  // vertices: the flat look Tessera gives such meshes) and indices; returns the mesh id.
  Expected<uint32_t> upload(const TriangleMesh& mesh);

  // Renders one frame and waits for it (glFinish), so a timer around draw() measures the
  // whole frame. The camera's image size must be the renderer's.
  Status draw(const Camera& camera, std::span<const OsmesaDraw> draws,
              std::span<const RasterLight> lights, const OsmesaOptions& options,
              OsmesaFrameStats* stats = nullptr);

  // The last frame, rows top to bottom like tessera::Image: RGBA8 colour (alpha 255 where a
  // fragment was written, 0 elsewhere), and optionally the window depth z′ per pixel
  // (row-major, the cleared far value where nothing was drawn) and the coverage mask
  // (1 where covered).
  Status readBack(Image& color, std::vector<float>* depth = nullptr,
                  std::vector<uint8_t>* coverage = nullptr);

 private:
  struct Impl;
  explicit OsmesaRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera::peers

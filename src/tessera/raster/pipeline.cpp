// The triangle pipeline — seed 004 slides 16–21 and 25–26, seed 000 "Back-face culling", seed
// 002 §1. See pipeline.h for the stages and the determinism argument; the comments here say how
// each stage does its part.
#include "tessera/raster/pipeline.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tessera/core/parallel.h"
#include "tessera/raster/detail/pixel_kernel.h"
#include "tessera/raster/detail/setup_kernel.h"
#include "tessera/raster/detail/shading.h"
#include "tessera/raster/detail/vertex_kernel.h"

namespace tessera {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr int64_t kOne = int64_t(1) << kSubpixelBits;  // one pixel in fixed point
constexpr int64_t kHalf = kOne / 2;

// Copies n bytes to dst with non-temporal (streaming) stores where dst is 16-byte aligned,
// plain copies for the rest: for frame-buffer rows written once a frame. streamFence() makes
// them visible (ordered) before the writer's work is handed over.
void streamCopy(void* dst, const void* src, size_t n) {
  auto* d = static_cast<uint8_t*>(dst);
  const auto* s = static_cast<const uint8_t*>(src);
#if defined(__SSE2__)
  const size_t head = std::min(n, (16 - (reinterpret_cast<uintptr_t>(d) & 15)) & 15);
  std::memcpy(d, s, head);
  d += head, s += head, n -= head;
  for (; n >= 16; d += 16, s += 16, n -= 16)
    _mm_stream_si128(reinterpret_cast<__m128i*>(d),
                     _mm_loadu_si128(reinterpret_cast<const __m128i*>(s)));
#endif
  std::memcpy(d, s, n);
}
void streamFence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}
// Guard band: pixels beyond the viewport on each side that need no clipping. With
// kMaxImageSide it keeps |fixed-point coordinates| < 2^23, so edge-function values (products of
// two coordinate differences) stay far below 2^53 and everything fits int64 exactly.
constexpr float kGuardPixels = 8192;

constexpr size_t kVertexGrain = 4096;
constexpr size_t kTriangleGrain = 8192;

using detail::kGuardBottom;
using detail::kGuardLeft;
using detail::kGuardRight;
using detail::kGuardTop;
using detail::kInvalid;
using detail::kNeedsClip;
using detail::kOutFar;
using detail::kOutNear;
using detail::kOutVolume;

// A vertex for clipping: clip position and the attributes clipping interpolates. Vertices made
// by clipping are kept in this form (with their projection) in their chunk.
struct ClipVertex {
  Vec4f clip;
  Vec3f world;
  Vec3f attr;  // Gouraud colour or world normal (Phong)
  Vec2f uv;
  int32_t fx = 0, fy = 0;
  float zs = 0, iw = 0;
};

// A triangle after set-up, in fixed point with area > 0 (vertices reordered if needed). Its
// vertex values stay in the vertex arrays (v[k] indexes them; kChunkVertex marks a vertex made
// by clipping, held by the triangle's chunk), so the record is small: the raster stage reads
// triangles scattered over the bins.
struct SetupTri {
  int32_t x[3], y[3];      // fixed point, kSubpixelBits
  uint32_t v[3];           // vertex indices
  int16_t x0, y0, x1, y1;  // pixel bounding box, inclusive, clamped to the image
  uint32_t call;
  bool front;
  Shading shading;
  // cover ≠ 0: the box has at most 2 × 2 pixels, the set-up tested their centres, and bit
  // 2·iy + ix says centre (x0 + ix, y0 + iy) is covered; e holds the (unbiased) edge
  // functions E_k at the centre of (x0, y0) (edge k runs from vertex k+1 to vertex k+2;
  // E_0 + E_1 + E_2 = twice the area), and every E_k at the box's centres fits int32.
  uint8_t cover;
  int32_t e[3];
};
constexpr uint32_t kChunkVertex = 0x80000000u;

struct Chunk {
  std::vector<SetupTri> tris;
  std::vector<ClipVertex> extra;      // vertices made by clipping
  std::vector<uint32_t> tile_offset;  // tiles + 1
  std::vector<SetupTri> binned;       // copies of `tris` grouped by tile (submission order)
  RasterStats stats;
};

// Signed distance of a clip-space point to clip plane k (≥ 0 inside): near, far, then the four
// guard-band sides.
float planeDistance(int k, const Vec4f& c, float gx, float gy) {
  switch (k) {
    case 0:
      return c.z;
    case 1:
      return c.w - c.z;
    case 2:
      return c.x + gx * c.w;
    case 3:
      return gx * c.w - c.x;
    case 4:
      return c.y + gy * c.w;
    default:
      return gy * c.w - c.y;
  }
}
constexpr uint16_t kPlaneBit[6] = {kOutNear,    kOutFar,      kGuardLeft,
                                   kGuardRight, kGuardBottom, kGuardTop};

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t) {
  auto l3 = [t](const Vec3f& u, const Vec3f& v) {
    return Vec3f{u.x + (v.x - u.x) * t, u.y + (v.y - u.y) * t, u.z + (v.z - u.z) * t};
  };
  ClipVertex r;
  r.clip = Vec4f{a.clip.x + (b.clip.x - a.clip.x) * t, a.clip.y + (b.clip.y - a.clip.y) * t,
                 a.clip.z + (b.clip.z - a.clip.z) * t, a.clip.w + (b.clip.w - a.clip.w) * t};
  r.world = l3(a.world, b.world);
  r.attr = l3(a.attr, b.attr);
  r.uv = Vec2f{a.uv.x + (b.uv.x - a.uv.x) * t, a.uv.y + (b.uv.y - a.uv.y) * t};
  return r;
}

// Sutherland–Hodgman against the planes in `mask` (bits of kPlaneBit); returns the vertex count
// (0 when nothing is left). `poly` has room for 3 + 6 vertices.
int clipPolygon(ClipVertex* poly, int n, uint16_t mask, float gx, float gy) {
  ClipVertex tmp[9];
  for (int k = 0; k < 6 && n > 0; ++k) {
    if (!(mask & kPlaneBit[k])) continue;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const ClipVertex& a = poly[i];
      const ClipVertex& b = poly[(i + 1) % n];
      const float da = planeDistance(k, a.clip, gx, gy);
      const float db = planeDistance(k, b.clip, gx, gy);
      if (da >= 0) tmp[m++] = a;
      if ((da >= 0) != (db >= 0)) tmp[m++] = lerp(a, b, da / (da - db));
    }
    n = m;
    std::copy(tmp, tmp + n, poly);
  }
  return n;
}

}  // namespace

// The values of one vertex the raster stage interpolates: one 32-byte record, so a triangle's
// three vertices cost three cache lines at most.
struct alignas(32) RasterVertex {
  float z = 0, iw = 0;  // z′ and 1/w
  Vec3f attr;           // Gouraud colour, or world normal
  Vec3f world;          // world position
};
static_assert(sizeof(RasterVertex) == 32);

// The per-pixel arithmetic shared by the raster paths (one fixed order of operations, so
// every path gives the same bits): depth from the screen-space barycentrics l_k, the
// perspective-correct ones b_k (weights l_k/w_k normalised), attributes from those.
inline float interpolateDepth(const RasterVertex rv[3], float l0, float l1, float l2) {
  return rv[0].z * l0 + rv[1].z * l1 + rv[2].z * l2;
}
inline void perspectiveWeights(const RasterVertex rv[3], float l0, float l1, float l2, float& b0,
                               float& b1, float& b2) {
  const float w0 = l0 * rv[0].iw, w1 = l1 * rv[1].iw, w2 = l2 * rv[2].iw;
  const float iw = 1.0f / (w0 + w1 + w2);
  b0 = w0 * iw, b1 = w1 * iw, b2 = w2 * iw;
}
inline Vec3f interpolateAttr(const RasterVertex rv[3], float b0, float b1, float b2) {
  return {rv[0].attr.x * b0 + rv[1].attr.x * b1 + rv[2].attr.x * b2,
          rv[0].attr.y * b0 + rv[1].attr.y * b1 + rv[2].attr.y * b2,
          rv[0].attr.z * b0 + rv[1].attr.z * b1 + rv[2].attr.z * b2};
}
inline void writeRgba(uint8_t* px, const Vec3f& rgb) {
  px[0] = toByte(rgb.x);
  px[1] = toByte(rgb.y);
  px[2] = toByte(rgb.z);
  px[3] = 255;
}

// Per-vertex results of the vertex stage. The set-up reads only the screen positions and
// outcodes (8 + 4 bytes a vertex), which the position pass writes for every vertex; the raster
// stage reads the records, which the attribute pass writes only for the vertices of binned
// triangles (`used`, marked by the set-up). Dense meshes bin a small part of their vertices,
// and the stage is bound by the bytes it writes.
struct alignas(8) ScreenXY {
  int32_t x, y;  // fixed point; kScreenSentinel when the outcode has kNeedsClip or kInvalid
};
struct VertexArrays {
  std::vector<ScreenXY> xy;
  std::vector<uint32_t> code;  // outcode (side bits from xy: detail::screenSideCode)
  std::vector<RasterVertex> rv;
  std::vector<uint8_t> used;  // 1: a binned triangle reads the record (cleared by the pass)

  void resize(size_t n) {
    xy.resize(n);
    code.resize(n);
    rv.resize(n);
    used.resize(n, 0);
  }
};

struct Rasterizer::Impl {
  // Frame constants.
  int width = 0, height = 0, tiles_x = 0, tiles_y = 0;
  float gx = 1, gy = 1;  // guard band in clip units (|x_c| ≤ gx w)
  bool reversed = false;
  bool front_ccw = true;  // front faces appear counter-clockwise on the image
  Vec3f eye, view_dir;
  bool perspective = true;
  Mat4f view_projection;

  std::span<const DrawCall> calls;
  std::span<const RasterLight> lights;
  const RasterOptions* options = nullptr;

  // Per call: first vertex in `verts`, first global triangle, effective shading.
  std::vector<size_t> vertex_base, triangle_base;
  std::vector<Shading> call_shading;
  std::vector<uint8_t> call_textured;  // texture set and uv per vertex
  // Per call: the lighting of the light kernel (Gouraud per vertex, Phong per pixel), and
  // whether its Phong pixels can take the SIMD path (integer shininess ≤ 256).
  std::vector<detail::LightKernelParams> call_light;
  std::vector<std::vector<detail::KernelLight>> call_kernel_lights;
  std::vector<uint8_t> call_phong_simd;
  std::vector<detail::VertexKernelParams> call_kp;
  std::vector<uint8_t> call_kernel_lighting;  // lit by the light kernel (else shade())
  std::vector<uint8_t> call_tiny;  // triangles with a tiny box (cover ≠ 0) may take shadeTiny
  VertexArrays verts;
  std::vector<Chunk> chunks;

  // Frame buffer.
  std::vector<float> depth;
  std::vector<uint64_t> tile_shaded, tile_covered;
  std::vector<uint8_t> depth_pending;  // per tile: depth not cleared yet (no triangle reached it)
  std::array<uint8_t, 4> clear_color{};
  std::array<float, kTileSize> clear_depth_row{};
  std::array<uint32_t, kTileSize> clear_color_row{};

  ShadeContext shadeContext(const DrawCall& c) const {
    ShadeContext s;
    s.material = &c.material;
    s.lights = c.lights.empty() ? lights : c.lights;
    s.ambient = options->ambient;
    s.eye = eye;
    s.view_dir = view_dir;
    s.perspective = perspective;
    return s;
  }

  void project(const Vec4f& c, int32_t& fx, int32_t& fy, float& zs, float& iw) const {
    detail::projectClip(c.x, c.y, c.z, c.w, 0.5f * float(width), 0.5f * float(height), perspective,
                        fx, fy, zs, iw);
  }

  // --- 1. vertex stage: positions for every vertex, then (after set-up) attributes ---
  void positionStage() {
    const size_t n_calls = calls.size();
    vertex_base.assign(n_calls + 1, 0);
    call_shading.resize(n_calls);
    call_textured.resize(n_calls);
    call_light.resize(n_calls);
    call_kernel_lights.resize(n_calls);
    call_phong_simd.assign(n_calls, 0);
    call_kp.resize(n_calls);
    call_kernel_lighting.assign(n_calls, 0);
    call_tiny.assign(n_calls, 0);
    for (size_t c = 0; c < n_calls; ++c) {
      const TriangleMesh& m = *calls[c].mesh;
      vertex_base[c + 1] = vertex_base[c] + m.positions.size();
      // Without vertex normals a mesh is shaded flat (face normals).
      call_shading[c] = m.normals.size() == m.positions.size() ? calls[c].shading : Shading::kFlat;
      call_textured[c] = calls[c].material.texture && m.uvs.size() == m.positions.size();
      call_tiny[c] = call_shading[c] == Shading::kGouraud && !call_textured[c] &&
                     !calls[c].wireframe && !calls[c].wire_overlay && !options->front_counts &&
                     !options->back_counts;
    }
    verts.resize(vertex_base[n_calls]);
    for (size_t c = 0; c < n_calls; ++c) {
      const DrawCall& call = calls[c];
      const Mat4f mvp = view_projection * call.world.toMatrix();
      detail::VertexKernelParams& kp = call_kp[c];
      for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) kp.mvp[4 * r + k] = mvp[r][k];
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) kp.rot[3 * r + k] = call.world.rotation[r][k];
      kp.scale = call.world.scale;
      kp.trans[0] = call.world.translation.x;
      kp.trans[1] = call.world.translation.y;
      kp.trans[2] = call.world.translation.z;
      kp.gx = gx;
      kp.gy = gy;
      kp.half_w = 0.5f * float(width);
      kp.half_h = 0.5f * float(height);
      kp.width = width;
      kp.height = height;
      kp.perspective = perspective;
      const Shading shading = call_shading[c];
      const ShadeContext sc = shadeContext(call);
      // Lighting by the light kernel (Gouraud colour or Phong world normal) when the exponent
      // is an integer it handles; otherwise shade() per vertex.
      detail::LightKernelParams& lp = call_light[c];
      std::vector<detail::KernelLight>& kernel_lights = call_kernel_lights[c];
      kernel_lights.clear();
      const bool lit = shading == Shading::kGouraud || shading == Shading::kPhong;
      const RasterMaterial& mat = call.material;
      const bool specular_on =
          mat.shininess > 0 && (mat.specular.x > 0 || mat.specular.y > 0 || mat.specular.z > 0);
      // The kernels raise to integer exponents ≤ 256 only (range test first: int(x) of a huge
      // float is undefined); Phong's vertex pass only rotates normals, so it always qualifies.
      const bool integer_power =
          specular_on && mat.shininess <= 256 && mat.shininess == float(int(mat.shininess));
      const bool kernel_power = !specular_on || integer_power;
      const bool kernel_lighting = lit && (shading == Shading::kPhong || kernel_power);
      call_phong_simd[c] = shading == Shading::kPhong && lit && kernel_power;
      call_kernel_lighting[c] = kernel_lighting;
      if (kernel_lighting) {
        std::copy(kp.rot, kp.rot + 9, lp.rot);
        lp.shade = shading == Shading::kGouraud;
        for (const RasterLight& l : sc.lights) {
          detail::KernelLight k;
          k.point = l.type == LightType::kPoint;
          k.dir[0] = l.direction.x, k.dir[1] = l.direction.y, k.dir[2] = l.direction.z;
          k.pos[0] = l.position.x, k.pos[1] = l.position.y, k.pos[2] = l.position.z;
          k.color[0] = l.color.x, k.color[1] = l.color.y, k.color[2] = l.color.z;
          kernel_lights.push_back(k);
        }
        lp.lights = kernel_lights.data();
        lp.light_count = kernel_lights.size();
        lp.ambient[0] = sc.ambient.x, lp.ambient[1] = sc.ambient.y, lp.ambient[2] = sc.ambient.z;
        lp.base[0] = mat.base_color.x, lp.base[1] = mat.base_color.y, lp.base[2] = mat.base_color.z;
        lp.specular[0] = mat.specular.x, lp.specular[1] = mat.specular.y;
        lp.specular[2] = mat.specular.z;
        lp.specular_on = specular_on;
        lp.shininess = specular_on ? int(mat.shininess) : 0;
        lp.eye[0] = eye.x, lp.eye[1] = eye.y, lp.eye[2] = eye.z;
        lp.view[0] = view_dir.x, lp.view[1] = view_dir.y, lp.view[2] = view_dir.z;
        lp.perspective = perspective;
      }
    }
    forVertexRanges([this](size_t c, size_t b, size_t e) { positionRange(c, b, e); });
  }

  // Runs body(c, b, e) for vertices b .. e − 1 of draw call c, over all calls, in parallel
  // grains of the concatenated vertex arrays: one dispatch for every call (a grain may span
  // several small ones).
  template <typename Body>
  void forVertexRanges(Body&& body) {
    parallelFor(vertex_base.back(), kVertexGrain, [&](size_t gb, size_t ge) {
      size_t c = size_t(std::upper_bound(vertex_base.begin(), vertex_base.end(), gb) -
                        vertex_base.begin()) -
                 1;
      for (size_t g = gb; g < ge;) {
        while (g >= vertex_base[c + 1]) ++c;
        const size_t e = std::min(ge, vertex_base[c + 1]);
        body(c, g - vertex_base[c], e - vertex_base[c]);
        g = e;
      }
    });
  }

  // The position pass over vertices [b, e) of call c: screen positions and outcodes.
  void positionRange(size_t c, size_t b, size_t e) {
    const float* positions = &calls[c].mesh->positions.data()->x;
    const size_t base = vertex_base[c];
    detail::VertexKernelOut screen{};
    screen.xy = &verts.xy[base + b].x;
    screen.code = &verts.code[base + b];
    detail::vertexKernel(call_kp[c], positions + 3 * b, e - b, screen, options->simd);
  }

  // The record of vertex i of call c, after the position pass: the attribute pass's values
  // for one vertex by the scalar kernels (the SIMD ones give the same bits), with its clip
  // position. Clipping uses it for the vertices of the triangles it cuts.
  RasterVertex vertexRecord(size_t c, size_t i, Vec4f& clip) const {
    const TriangleMesh& m = *calls[c].mesh;
    float f[9];
    int32_t fx, fy;
    uint32_t code;
    const detail::VertexKernelOut o{f,     f + 1, f + 2, f + 3, f + 4, f + 5,
                                    f + 6, &fx,   &fy,   f + 7, f + 8, &code};
    detail::vertexKernelScalarOne(call_kp[c], &m.positions[i].x, o);
    clip = Vec4f{f[0], f[1], f[2], f[3]};
    RasterVertex r;
    r.z = f[7];
    r.iw = f[8];
    r.world = Vec3f{f[4], f[5], f[6]};
    r.attr = Vec3f{0, 0, 0};
    if (call_kernel_lighting[c]) {
      float a[3];
      detail::lightKernelScalarOne(call_light[c], &m.normals[i].x, f[4], f[5], f[6], a);
      r.attr = Vec3f{a[0], a[1], a[2]};
    } else if (call_shading[c] == Shading::kGouraud) {
      r.attr = shadeVertex(shadeContext(calls[c]), c, i, r.world);
    }
    return r;
  }

  // The Gouraud colour of vertex i of call c by shade(), for calls the light kernel does not
  // cover (a non-integer shininess).
  Vec3f shadeVertex(const ShadeContext& sc, size_t c, size_t i, const Vec3f& world) const {
    const DrawCall& call = calls[c];
    return shade(sc, world, normalizeOrZero(call.world.applyNormal(call.mesh->normals[i])));
  }

  // The attribute pass: records of the vertices the set-up marked, through the kernels in
  // compacted batches (gathered positions and normals).
  void attributeStage() {
    forVertexRanges([this](size_t c, size_t b, size_t e) { attributeRange(c, b, e); });
  }

  // The attribute pass over vertices [b, e) of call c.
  void attributeRange(size_t c, size_t b, size_t e) {
    const DrawCall& call = calls[c];
    const TriangleMesh& m = *call.mesh;
    const size_t base = vertex_base[c];
    const bool kernel_lighting = call_kernel_lighting[c];
    const bool gouraud_scalar = !kernel_lighting && call_shading[c] == Shading::kGouraud;
    const ShadeContext sc = shadeContext(call);
    const float* positions = &m.positions.data()->x;
    const float* normals = kernel_lighting ? &m.normals.data()->x : nullptr;
    KernelScratch& ks = kernel_scratch;
    uint8_t* used = verts.used.data() + base;
    // The marked vertices of [b, e); a batch that marks a quarter or more is computed
    // whole (contiguous loads and stores), a sparser one gathered.
    ks.list.resize(e - b);
    uint32_t* list = ks.list.data();
    size_t n = 0;
    for (size_t i = b; i < e;) {
      uint64_t word = 1;
      if (i + 8 <= e) std::memcpy(&word, used + i, 8);
      if (!word) {  // eight unmarked vertices
        i += 8;
        continue;
      }
      list[n] = uint32_t(i);
      n += used[i] != 0;
      ++i;
    }
    if (n == 0) return;
    const bool dense = 4 * n >= e - b;
    if (dense) {
      n = e - b;
      for (size_t j = 0; j < n; ++j) list[j] = uint32_t(b + j);
    }
    std::memset(used + b, 0, e - b);
    ks.resize(n);
    const float* pos = positions + 3 * b;
    const float* nrm = kernel_lighting ? normals + 3 * b : nullptr;
    if (!dense) {
      ks.pos.resize(3 * n);
      if (kernel_lighting) ks.nrm.resize(3 * n);
      for (size_t j = 0; j < n; ++j) {
        std::memcpy(&ks.pos[3 * j], positions + 3 * size_t(list[j]), 3 * sizeof(float));
        if (kernel_lighting)
          std::memcpy(&ks.nrm[3 * j], normals + 3 * size_t(list[j]), 3 * sizeof(float));
      }
      pos = ks.pos.data();
      nrm = ks.nrm.data();
    }
    detail::vertexKernel(call_kp[c], pos, n, ks.out(), options->simd);
    if (kernel_lighting)
      detail::lightKernel(call_light[c], nrm, ks.f[4].data(), ks.f[5].data(), ks.f[6].data(), n,
                          ks.light.data(), options->simd);
    for (size_t j = 0; j < n; ++j) {
      RasterVertex& r = verts.rv[base + list[j]];
      r.world = Vec3f{ks.f[4][j], ks.f[5][j], ks.f[6][j]};
      r.z = ks.f[7][j];
      r.iw = ks.f[8][j];
      if (kernel_lighting)
        r.attr = Vec3f{ks.light[3 * j], ks.light[3 * j + 1], ks.light[3 * j + 2]};
      else if (gouraud_scalar)
        r.attr = shadeVertex(sc, c, list[j], r.world);
      else
        r.attr = Vec3f{0, 0, 0};
    }
  }

  // Per-thread structure-of-arrays outputs of the vertex kernel for one chunk.
  struct KernelScratch {
    std::vector<float> f[9];  // clip x y z w, world x y z, z′, 1/w
    std::vector<int32_t> fx, fy;
    std::vector<uint32_t> code;
    std::vector<float> light;     // 3 per vertex: colour or world normal
    std::vector<uint32_t> list;   // attribute pass: the marked vertices of the batch
    std::vector<float> pos, nrm;  // and their gathered positions and normals
    void resize(size_t n) {
      for (auto& v : f) v.resize(n);
      light.resize(3 * n);
      fx.resize(n);
      fy.resize(n);
      code.resize(n);
    }
    detail::VertexKernelOut out() {
      return {f[0].data(), f[1].data(), f[2].data(), f[3].data(), f[4].data(), f[5].data(),
              f[6].data(), fx.data(),   fy.data(),   f[7].data(), f[8].data(), code.data()};
    }
  };
  static thread_local KernelScratch kernel_scratch;

  // Strips and fans as triangle lists (each vertex is still transformed once: the vertex
  // stage works on the vertex arrays, so this costs O(indices) and no transforms).
  std::vector<std::vector<uint32_t>> expanded;
  std::vector<std::span<const uint32_t>> call_indices;
  void expandPrimitives() {
    expanded.resize(calls.size());
    call_indices.resize(calls.size());
    for (size_t c = 0; c < calls.size(); ++c)
      call_indices[c] = drawCallTriangles(calls[c], expanded[c]);
  }

  // --- 2. set-up and binning ---
  // One triangle with projected vertices (fixed-point x, y) and their indices.
  [[gnu::always_inline]] inline void setupTriangle(Chunk& ch, uint32_t call_index,
                                                   const int32_t x[3], const int32_t y[3],
                                                   const uint32_t v[3]) {
    const DrawCall& call = calls[call_index];
    const int64_t area = (int64_t(x[1]) - x[0]) * (int64_t(y[2]) - y[0]) -
                         (int64_t(y[1]) - y[0]) * (int64_t(x[2]) - x[0]);
    if (area == 0) {
      ++ch.stats.triangles_degenerate;
      return;
    }
    // Image y points down: a counter-clockwise triangle on the image has area < 0 here.
    const bool front = (area < 0) == front_ccw;
    if ((call.cull == CullMode::kBack && !front) || (call.cull == CullMode::kFront && front)) {
      ++ch.stats.triangles_culled;
      return;
    }
    int32_t px0, px1, py0, py1;
    detail::pixelBox(x, y, width, height, px0, px1, py0, py1);
    if (px0 > px1 || py0 > py1) {
      ++ch.stats.triangles_degenerate;  // covers no pixel centre
      return;
    }
    const int o1 = area < 0 ? 2 : 1, o2 = area < 0 ? 1 : 2;  // make the area positive
    // A box of at most 2 × 2 pixels (most triangles of dense meshes): test its centres now,
    // with the raster stage's edge functions and top-left rule, so misses are never binned
    // and the raster stage shades the covered ones from these values.
    int64_t e[3] = {0, 0, 0};  // at the centre of pixel (px0, py0)
    uint8_t cover = 0;         // bit 2·iy + ix: centre (px0 + ix, py0 + iy) covered
    bool cover_fits = true;    // every value below fits int32 (not so for a clamped huge box)
    const int32_t bw = px1 - px0, bh = py1 - py0;
    if (bw <= 1 && bh <= 1) {
      const int64_t cx = int64_t(px0) * kOne + kHalf, cy = int64_t(py0) * kOne + kHalf;
      // Edges B → C, C → A, A → B of the reordered triangle (A, B, C).
      const int from[3] = {o1, o2, 0}, to[3] = {o2, 0, o1};
      int64_t ex[3], ey[3];
      bool top_left[3];
      for (int k = 0; k < 3; ++k) {
        ex[k] = int64_t(x[to[k]]) - x[from[k]];
        ey[k] = int64_t(y[to[k]]) - y[from[k]];
        e[k] = ex[k] * (cy - y[from[k]]) - ey[k] * (cx - x[from[k]]);
        top_left[k] = ey[k] < 0 || (ey[k] == 0 && ex[k] > 0);
      }
      constexpr int64_t kLimit = int64_t(1) << 31;
      for (int iy = 0; iy <= bh; ++iy)
        for (int ix = 0; ix <= bw; ++ix) {
          bool in = true;
          for (int k = 0; k < 3; ++k) {
            const int64_t val = e[k] + iy * ex[k] * kOne - ix * ey[k] * kOne;
            cover_fits = cover_fits && val > -kLimit && val < kLimit;
            in = in && (val > 0 || (val == 0 && top_left[k]));
          }
          if (in) cover |= uint8_t(1 << (2 * iy + ix));
        }
      if (!cover) {
        ++ch.stats.triangles_degenerate;  // covers no pixel centre
        return;
      }
    }
    SetupTri& s = ch.tris.emplace_back();
    s.cover = cover_fits ? cover : 0;
    for (int k = 0; k < 3; ++k) s.e[k] = s.cover ? int32_t(e[k]) : 0;
    s.x[0] = x[0];
    s.y[0] = y[0];
    s.v[0] = v[0];
    s.x[1] = x[o1];
    s.y[1] = y[o1];
    s.v[1] = v[o1];
    s.x[2] = x[o2];
    s.y[2] = y[o2];
    s.v[2] = v[o2];
    s.x0 = int16_t(px0);
    s.x1 = int16_t(px1);
    s.y0 = int16_t(py0);
    s.y1 = int16_t(py1);
    s.call = call_index;
    s.front = front;
    s.shading = call_shading[call_index];
    ++ch.stats.triangles_rasterized;
  }

  // Set-up of triangle `tri` of draw call c: index check, trivial reject, clipping, then
  // setupTriangle for each piece.
  void setupOne(Chunk& ch, size_t c, size_t tri) {
    const DrawCall& call = calls[c];
    const TriangleMesh& m = *call.mesh;
    const std::span<const uint32_t> list = call_indices[c];
    const uint32_t* idx = list.data() + 3 * tri;
    ++ch.stats.triangles_submitted;
    const uint32_t nv = uint32_t(m.positions.size());
    if (idx[0] >= nv || idx[1] >= nv || idx[2] >= nv) {
      ++ch.stats.triangles_degenerate;  // bad index: skipped, never read
      return;
    }
    const uint32_t base = uint32_t(vertex_base[c]);
    const uint32_t v[3] = {base + idx[0], base + idx[1], base + idx[2]};
    const uint32_t o0 = verts.code[v[0]], o1 = verts.code[v[1]], o2 = verts.code[v[2]];
    if ((o0 & o1 & o2 & kOutVolume) || ((o0 | o1 | o2) & kInvalid)) {
      ++ch.stats.triangles_rejected;
      return;
    }
    const uint16_t any = uint16_t((o0 | o1 | o2) & kNeedsClip);
    if (!any) {
      const ScreenXY &s0 = verts.xy[v[0]], &s1 = verts.xy[v[1]], &s2 = verts.xy[v[2]];
      const int32_t x[3] = {s0.x, s1.x, s2.x};
      const int32_t y[3] = {s0.y, s1.y, s2.y};
      setupTriangle(ch, uint32_t(c), x, y, v);
      return;
    }
    ++ch.stats.triangles_clipped;
    ClipVertex poly[9];
    for (int k = 0; k < 3; ++k) {
      const RasterVertex r = vertexRecord(c, idx[k], poly[k].clip);
      poly[k].world = r.world;
      poly[k].attr = r.attr;
      poly[k].uv = call_textured[c] ? m.uvs[idx[k]] : Vec2f{0, 0};
    }
    const int n = clipPolygon(poly, 3, any, gx, gy);
    if (n < 3) return;
    const uint32_t first = uint32_t(ch.extra.size());
    for (int k = 0; k < n; ++k) {
      project(poly[k].clip, poly[k].fx, poly[k].fy, poly[k].zs, poly[k].iw);
      ch.extra.push_back(poly[k]);
    }
    for (int k = 1; k + 1 < n; ++k) {
      const uint32_t fv[3] = {kChunkVertex | first, kChunkVertex | (first + uint32_t(k)),
                              kChunkVertex | (first + uint32_t(k) + 1)};
      const int32_t x[3] = {poly[0].fx, poly[k].fx, poly[k + 1].fx};
      const int32_t y[3] = {poly[0].fy, poly[k].fy, poly[k + 1].fy};
      setupTriangle(ch, uint32_t(c), x, y, fv);
    }
  }
  // Per-thread outputs of the SIMD set-up pass (detail::ClassifyOut's arrays).
  struct ClassifyScratch {
    std::vector<uint32_t> u[6];  // keep, flags, v[3], box_x (then box_y below)
    std::vector<int32_t> i[9];   // x[3], y[3], e[3]
    std::vector<uint32_t> box_y;
    detail::ClassifyOut out(size_t n) {
      for (auto& a : u) a.resize(n);
      for (auto& a : i) a.resize(n);
      box_y.resize(n);
      return {u[0].data(),
              u[1].data(),
              {i[0].data(), i[1].data(), i[2].data()},
              {i[3].data(), i[4].data(), i[5].data()},
              {u[2].data(), u[3].data(), u[4].data()},
              u[5].data(),
              box_y.data(),
              {i[6].data(), i[7].data(), i[8].data()}};
    }
  };
  static thread_local ClassifyScratch classify_scratch;

  void setupChunk(size_t chunk_index, size_t begin, size_t end) {
    Chunk& ch = chunks[chunk_index];
    ch.tris.clear();
    ch.extra.clear();
    ch.stats = RasterStats{};
    size_t c = size_t(std::upper_bound(triangle_base.begin(), triangle_base.end(), begin) -
                      triangle_base.begin()) -
               1;
    // Per draw call run: the SIMD pre-pass counts the triangles it can decide; the rest go
    // through setupOne in their order.
    static_assert(sizeof(ScreenXY) == 2 * sizeof(int32_t));
    size_t g = begin;
    while (g < end) {
      while (g >= triangle_base[c + 1]) ++c;
      const DrawCall& call = calls[c];
      const size_t run_end = std::min(end, triangle_base[c + 1]);
      const size_t tri0 = call.first_triangle + (g - triangle_base[c]);
      const size_t count = run_end - g;
      detail::SetupKernelParams kp;
      kp.xy = reinterpret_cast<const int32_t*>(verts.xy.data());
      kp.code = verts.code.data();
      kp.base = uint32_t(vertex_base[c]);
      kp.vertex_count = uint32_t(call.mesh->positions.size());
      kp.cull = call.cull == CullMode::kBack ? 1 : call.cull == CullMode::kFront ? 2 : 0;
      kp.front_ccw = front_ccw;
      kp.width = width;
      kp.height = height;
      const detail::ClassifyOut out = classify_scratch.out(count + detail::kClassifyPadding);
      detail::ClassifyCounts decided;
      const size_t kept = detail::classifyTriangles(kp, call_indices[c].data() + 3 * tri0, count,
                                                    out, decided, options->simd);
      ch.stats.triangles_submitted += count;
      ch.stats.triangles_rejected += decided.rejected;
      ch.stats.triangles_degenerate += decided.degenerate;
      ch.stats.triangles_culled += decided.culled;
      const Shading shading = call_shading[c];
      for (size_t k = 0; k < kept; ++k) {
        if (!(out.flags[k] & detail::kKeptDecided)) {
          --ch.stats.triangles_submitted;  // setupOne counts it
          setupOne(ch, c, tri0 + out.keep[k]);
          continue;
        }
        SetupTri& s = ch.tris.emplace_back();
        for (int j = 0; j < 3; ++j) {
          s.x[j] = out.x[j][k];
          s.y[j] = out.y[j][k];
          s.v[j] = out.v[j][k];
        }
        s.x0 = int16_t(out.box_x[k] & 0xffff);
        s.x1 = int16_t(out.box_x[k] >> 16);
        s.y0 = int16_t(out.box_y[k] & 0xffff);
        s.y1 = int16_t(out.box_y[k] >> 16);
        s.call = uint32_t(c);
        s.front = (out.flags[k] & detail::kKeptFront) != 0;
        s.shading = shading;
        s.cover = uint8_t(out.flags[k] >> detail::kKeptCoverShift);  // small: E fit int32
        for (int j = 0; j < 3; ++j) s.e[j] = out.e[j][k];
        ++ch.stats.triangles_rasterized;
      }
      g = run_end;
    }
    // Bin: count per tile, then fill (counting sort keeps triangle order within a tile).
    const size_t tiles = size_t(tiles_x) * tiles_y;
    ch.tile_offset.assign(tiles + 1, 0);
    for (const SetupTri& t : ch.tris) {
      // Mark the records the raster stage will read (chunks mark concurrently: relaxed
      // atomic stores of the same value).
      for (uint32_t v : t.v)
        if (!(v & kChunkVertex))
          std::atomic_ref<uint8_t>(verts.used[v]).store(1, std::memory_order_relaxed);
      for (int ty = t.y0 / kTileSize; ty <= t.y1 / kTileSize; ++ty)
        for (int tx = t.x0 / kTileSize; tx <= t.x1 / kTileSize; ++tx)
          ++ch.tile_offset[size_t(ty) * tiles_x + tx + 1];
    }
    for (size_t i = 0; i < tiles; ++i) ch.tile_offset[i + 1] += ch.tile_offset[i];
    // The records themselves are copied into tile order (most triangles touch one tile), so
    // the raster stage reads each tile's triangles sequentially.
    ch.binned.resize(ch.tile_offset[tiles]);
    fill_scratch.assign(ch.tile_offset.begin(), ch.tile_offset.end() - 1);
    for (const SetupTri& t : ch.tris) {
      for (int ty = t.y0 / kTileSize; ty <= t.y1 / kTileSize; ++ty)
        for (int tx = t.x0 / kTileSize; tx <= t.x1 / kTileSize; ++tx)
          ch.binned[fill_scratch[size_t(ty) * tiles_x + tx]++] = t;
    }
  }
  static thread_local std::vector<uint32_t> fill_scratch;

  // --- 3. raster ---
  // The tile being drawn: its depth and colour are tile-local buffers (kTileSize pixels a
  // row, in cache), copied to the frame buffers when the tile is done.
  struct TileContext {
    int x0, y0;  // tile origin
    float* depth;
    uint8_t* color;  // RGBA
    uint64_t shaded = 0;
    std::array<uint64_t, kTileSize> covered{};  // bit x − x0 of row y − y0: pixel written
    size_t at(int x, int y) const { return size_t(y - y0) * kTileSize + size_t(x - x0); }
  };
  struct alignas(64) TileBuffers {
    float depth[kTileSize * kTileSize];
    uint32_t color[kTileSize * kTileSize];
  };
  static thread_local TileBuffers tile_buffers;
  static_assert(kTileSize == 64, "one 64-bit coverage mask per tile row");

  RasterVertex vertex(const Chunk& ch, uint32_t v) const {
    if (v & kChunkVertex) {
      const ClipVertex& c = ch.extra[v & ~kChunkVertex];
      return {c.zs, c.iw, c.attr, c.world};
    }
    return verts.rv[v];
  }

  // A Gouraud triangle with a box of ≤ 2 × 2 pixels, from the coverage and edge values the
  // set-up kept: rasterTriangle's per-pixel arithmetic without its per-triangle set-up (most
  // triangles of dense meshes).
  void shadeTiny(const Chunk& ch, const SetupTri& t, TileContext& tc) {
    // The 2 × 2 cover bits in the 4-wide layout of shadeCovered.
    const uint32_t cover = (t.cover & 3u) | ((t.cover & 12u) << 2);
    shadeCovered(ch, t, tc, cover, t.e);
  }

  // A Gouraud triangle with a box of ≤ 4 × 4 pixels and edge vectors below 2^14 subpixels:
  // its coverage here in int32 (exact at that size), then shadeCovered.
  bool shadeSmall(const Chunk& ch, const SetupTri& t, TileContext& tc) {
    constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};  // edge k: vertex k+1 → k+2
    int32_t ex[3], ey[3], e[3];
    const int32_t cx = t.x0 * int32_t(kOne) + int32_t(kHalf);
    const int32_t cy = t.y0 * int32_t(kOne) + int32_t(kHalf);
    for (int k = 0; k < 3; ++k) {
      ex[k] = t.x[kTo[k]] - t.x[kFrom[k]];
      ey[k] = t.y[kTo[k]] - t.y[kFrom[k]];
      if (ex[k] >= (1 << 14) || ex[k] <= -(1 << 14) || ey[k] >= (1 << 14) || ey[k] <= -(1 << 14))
        return false;
    }
    // The box is within 1 pixel of the vertices' bounding box, so |centre − vertex| < 2^14
    // too and every product below is < 2^28.
    for (int k = 0; k < 3; ++k) e[k] = ex[k] * (cy - t.y[kFrom[k]]) - ey[k] * (cx - t.x[kFrom[k]]);
    uint32_t cover = 0;
    const int w = t.x1 - t.x0, h = t.y1 - t.y0;
    for (int iy = 0; iy <= h; ++iy)
      for (int ix = 0; ix <= w; ++ix) {
        bool in = true;
        for (int k = 0; k < 3; ++k) {
          const int32_t v = e[k] + iy * ex[k] * int32_t(kOne) - ix * ey[k] * int32_t(kOne);
          const bool top_left = ey[k] < 0 || (ey[k] == 0 && ex[k] > 0);
          in = in && (v > 0 || (v == 0 && top_left));
        }
        cover |= uint32_t(in) << (4 * iy + ix);
      }
    shadeCovered(ch, t, tc, cover, e);
    return true;
  }

  // Shades the covered centres of a small box: bit 4·iy + ix of `cover` is centre
  // (x0 + ix, y0 + iy), e the (unbiased) edge functions at the centre of (x0, y0).
  // rasterTriangle's per-pixel arithmetic without its per-triangle set-up.
  void shadeCovered(const Chunk& ch, const SetupTri& t, TileContext& tc, uint32_t cover,
                    const int32_t e00[3]) {
    const RasterVertex rv[3] = {vertex(ch, t.v[0]), vertex(ch, t.v[1]), vertex(ch, t.v[2])};
    const float inv_area = 1.0f / float(int64_t(e00[0]) + e00[1] + e00[2]);
    const bool depth_test = calls[t.call].depth_test;
    constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};  // edge k: vertex k+1 → k+2
    for (uint32_t bits = cover; bits; bits &= bits - 1) {
      const int bit = __builtin_ctz(bits), ix = bit & 3, iy = bit >> 2;
      int32_t e[3];
      for (int k = 0; k < 3; ++k)
        e[k] = e00[k] + iy * (t.x[kTo[k]] - t.x[kFrom[k]]) * int32_t(kOne) -
               ix * (t.y[kTo[k]] - t.y[kFrom[k]]) * int32_t(kOne);
      const int x = t.x0 + ix, y = t.y0 + iy;
      // A box on a tile edge is binned to each tile it touches: shade this tile's part.
      if (unsigned(x - tc.x0) >= unsigned(kTileSize) || unsigned(y - tc.y0) >= unsigned(kTileSize))
        continue;
      const size_t pix = tc.at(x, y);
      const float l0 = float(e[0]) * inv_area, l1 = float(e[1]) * inv_area,
                  l2 = float(e[2]) * inv_area;
      const float z = interpolateDepth(rv, l0, l1, l2);
      if (depth_test) {
        const float dz = tc.depth[pix];
        if (reversed ? !(z > dz) : !(z < dz)) continue;
      }
      tc.depth[pix] = z;
      tc.covered[size_t(y - tc.y0)] |= uint64_t(1) << (x - tc.x0);
      ++tc.shaded;
      float b0, b1, b2;
      perspectiveWeights(rv, l0, l1, l2, b0, b1, b2);
      writeRgba(tc.color + pix * 4, interpolateAttr(rv, b0, b1, b2));
    }
  }

  // One triangle over the part of its box inside tile rectangle [tx0, tx1] × [ty0, ty1].
  void rasterTriangle(const Chunk& ch, const SetupTri& t, int tx0, int ty0, int tx1, int ty1,
                      TileContext& tc) {
    // Edge k runs from vertex k+1 to vertex k+2 (opposite vertex k): E_k(p) =
    // (b.x − a.x)(p.y − a.y) − (b.y − a.y)(p.x − a.x), ≥ 0 inside (area > 0). Top-left rule
    // (image y down): a pixel centre on an edge is inside when the edge is a left edge (dy < 0)
    // or a top edge (dy = 0, dx > 0); otherwise the value is biased by −1.
    const int x0 = std::max<int>(t.x0, tx0), x1 = std::min<int>(t.x1, tx1);
    const int y0 = std::max<int>(t.y0, ty0), y1 = std::min<int>(t.y1, ty1);
    if (x0 > x1 || y0 > y1) return;
    const DrawCall& call = calls[t.call];
    int64_t dx[3], dy[3], e0[3], bias[3];
    const int64_t px0 = int64_t(x0) * kOne + kHalf, py0 = int64_t(y0) * kOne + kHalf;
    constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};  // edge k: vertex k+1 → k+2
    for (int k = 0; k < 3; ++k) {
      const int a = kFrom[k], b = kTo[k];
      dx[k] = int64_t(t.x[b]) - t.x[a];
      dy[k] = int64_t(t.y[b]) - t.y[a];
      const bool top_left = dy[k] < 0 || (dy[k] == 0 && dx[k] > 0);
      bias[k] = top_left ? 0 : -1;
      e0[k] = dx[k] * (py0 - t.y[a]) - dy[k] * (px0 - t.x[a]) + bias[k];
    }
    // E_2 (edge 0 → 1) at vertex 2: twice the area, > 0.
    const int64_t area = dx[2] * (int64_t(t.y[2]) - t.y[0]) - dy[2] * (int64_t(t.x[2]) - t.x[0]);
    const float inv_area = 1.0f / float(area);
    const RasterVertex rv[3] = {vertex(ch, t.v[0]), vertex(ch, t.v[1]), vertex(ch, t.v[2])};
    const ShadeContext sc = shadeContext(call);
    Vec3f flat_color{0, 0, 0};
    if (t.shading == Shading::kFlat) {
      // The vertex order was made positive on the image, which flips the winding of back faces
      // (and of front faces of one handedness): shadeFlat orients the normal towards the eye.
      flat_color = shadeFlat(sc, rv[0].world, rv[1].world, rv[2].world);
    }
    // Texture coordinates and the per-triangle parts of their screen derivatives: with
    // w_k = λ_k/w_k, W = Σ w_k, U = Σ w_k u_k, u = U/W and ∂u/∂x = (∂U/∂x − u ∂W/∂x)/W, where
    // ∂λ_k/∂x = −dy_k/area, ∂λ_k/∂y = dx_k/area (in pixels) from the edge functions.
    const bool textured = call_textured[t.call];
    const Texture* texture = call.material.texture;
    Vec2f uv[3] = {{0, 0}, {0, 0}, {0, 0}};
    struct {
      float wx = 0, wy = 0, ux = 0, uy = 0, vx = 0, vy = 0;
    } tg;
    if (textured) {
      for (int k = 0; k < 3; ++k)
        uv[k] = (t.v[k] & kChunkVertex) ? ch.extra[t.v[k] & ~kChunkVertex].uv
                                        : call.mesh->uvs[t.v[k] - vertex_base[t.call]];
      for (int k = 0; k < 3; ++k) {
        const float gxk = float(-dy[k] * kOne) * inv_area * rv[k].iw;
        const float gyk = float(dx[k] * kOne) * inv_area * rv[k].iw;
        tg.wx += gxk;
        tg.wy += gyk;
        tg.ux += gxk * uv[k].x;
        tg.uy += gyk * uv[k].x;
        tg.vx += gxk * uv[k].y;
        tg.vy += gyk * uv[k].y;
      }
    }
    const bool depth_test = call.depth_test;
    const bool wire = call.wireframe || call.wire_overlay;
    float inv_len[3] = {0, 0, 0};
    if (wire)
      for (int k = 0; k < 3; ++k)
        inv_len[k] = 1.0f / (float(kOne) *
                             std::sqrt(float(dx[k]) * float(dx[k]) + float(dy[k]) * float(dy[k])));
    std::vector<uint16_t>* counts = t.front ? options->front_counts : options->back_counts;
    const Vec3f wire_color = options->wire_color;
    // Rows of Gouraud or flat pixels go through the SIMD pixel kernel when their edge values
    // fit int32 (the scalar loop below is the reference; both give the same bits).
    const bool phong_simd = t.shading == Shading::kPhong && call_phong_simd[t.call];
    const bool row_simd =
        options->simd && !wire && !counts && !textured &&
        (t.shading == Shading::kGouraud || t.shading == Shading::kFlat || phong_simd);
    constexpr int64_t kBlockLimit = int64_t(1) << 31;

    // One pixel whose centre the triangle covers (e: the biased edge values there): the scalar
    // reference the SIMD row kernel matches.
    auto shadePixel = [&](int x, int y, const int64_t* e) {
      if (counts) ++(*counts)[size_t(y) * size_t(width) + size_t(x)];
      const size_t pix = tc.at(x, y);
      // Barycentrics from the exact (unbiased) edge values.
      const float l0 = float(e[0] - bias[0]) * inv_area;
      const float l1 = float(e[1] - bias[1]) * inv_area;
      const float l2 = float(e[2] - bias[2]) * inv_area;
      const float z = interpolateDepth(rv, l0, l1, l2);
      if (depth_test) {
        const float dz = tc.depth[pix];
        if (reversed ? !(z > dz) : !(z < dz)) return;
      }
      bool on_wire = false;
      if (wire) {
        const float d =
            std::min({float(e[0] - bias[0]) * inv_len[0], float(e[1] - bias[1]) * inv_len[1],
                      float(e[2] - bias[2]) * inv_len[2]});
        on_wire = d < 0.75f;
        if (call.wireframe && !on_wire) return;
      }
      float b0, b1, b2;
      perspectiveWeights(rv, l0, l1, l2, b0, b1, b2);
      Vec4f texel{1, 1, 1, 1};
      if (textured && !on_wire) {
        const float iw = 1.0f / (l0 * rv[0].iw + l1 * rv[1].iw + l2 * rv[2].iw);
        const float u = uv[0].x * b0 + uv[1].x * b1 + uv[2].x * b2;
        const float v = uv[0].y * b0 + uv[1].y * b1 + uv[2].y * b2;
        // The footprint: d(u, v)/d(x, y) of the perspective-correct quotient.
        const float ux = (tg.ux - u * tg.wx) * iw, uy = (tg.uy - u * tg.wy) * iw;
        const float vx = (tg.vx - v * tg.wx) * iw, vy = (tg.vy - v * tg.wy) * iw;
        const float tw = float(texture->width()), th = float(texture->height());
        const float fx2 = (ux * tw) * (ux * tw) + (vx * th) * (vx * th);
        const float fy2 = (uy * tw) * (uy * tw) + (vy * th) * (vy * th);
        const float lod = 0.5f * std::log2(std::max(fx2, fy2));
        texel = texture->sample(u, v, lod);
        if (call.material.alpha_cutout && texel.w < 0.5f) return;
      }
      tc.depth[pix] = z;
      tc.covered[size_t(y - tc.y0)] |= uint64_t(1) << (x - tc.x0);
      ++tc.shaded;
      Vec3f rgb;
      if (on_wire) {
        rgb = wire_color;
      } else {
        const Vec3f tex{texel.x, texel.y, texel.z};
        if (t.shading == Shading::kFlat) {
          rgb = Vec3f{flat_color.x * tex.x, flat_color.y * tex.y, flat_color.z * tex.z};
        } else {
          const Vec3f a = interpolateAttr(rv, b0, b1, b2);
          if (t.shading == Shading::kGouraud) {
            rgb = Vec3f{a.x * tex.x, a.y * tex.y, a.z * tex.z};
          } else {
            const Vec3f p{rv[0].world.x * b0 + rv[1].world.x * b1 + rv[2].world.x * b2,
                          rv[0].world.y * b0 + rv[1].world.y * b1 + rv[2].world.y * b2,
                          rv[0].world.z * b0 + rv[1].world.z * b1 + rv[2].world.z * b2};
            Vec3f n = normalizeOrZero(a);
            if (!t.front) n = -n;
            const Vec4f& bc = call.material.base_color;
            rgb = shadeWithBase(sc, p, n, Vec3f{bc.x * tex.x, bc.y * tex.y, bc.z * tex.z});
          }
        }
      }
      writeRgba(tc.color + pix * 4, rgb);
    };
    // A one-pixel box was tested at set-up: the triangle covers that pixel's centre.
    if (t.x0 == t.x1 && t.y0 == t.y1) {
      shadePixel(x0, y0, e0);
      return;
    }
    // Tiny boxes (≤ 4 pixels): test each centre directly, no block logic.
    if ((x1 - x0 + 1) * (y1 - y0 + 1) <= 4) {
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          int64_t e[3];
          for (int k = 0; k < 3; ++k)
            e[k] = e0[k] + dx[k] * int64_t(y - y0) * kOne - dy[k] * int64_t(x - x0) * kOne;
          if (e[0] >= 0 && e[1] >= 0 && e[2] >= 0) shadePixel(x, y, e);
        }
      return;
    }
    // The SIMD kernel's per-triangle values (set up only for boxes that reach it).
    detail::PixelRow pr;
    if (row_simd) {
      for (int k = 0; k < 3; ++k) {
        pr.step[k] = int32_t(-dy[k] * kOne);  // exact when the block fits (checked per block)
        pr.row_step[k] = int32_t(dx[k] * kOne);
        pr.step64[k] = -dy[k] * kOne;
        pr.row_step64[k] = dx[k] * kOne;
        pr.bias[k] = int32_t(bias[k]);
        pr.z[k] = rv[k].z;
        pr.iw[k] = rv[k].iw;
        pr.attr[3 * k] = rv[k].attr.x;
        pr.attr[3 * k + 1] = rv[k].attr.y;
        pr.attr[3 * k + 2] = rv[k].attr.z;
      }
      pr.inv_area = inv_area;
      pr.flat[0] = flat_color.x, pr.flat[1] = flat_color.y, pr.flat[2] = flat_color.z;
      pr.gouraud = t.shading == Shading::kGouraud;
      pr.phong = phong_simd;
      pr.front = t.front;
      pr.light = &call_light[t.call];
      for (int k = 0; k < 3; ++k) {
        pr.world[3 * k] = rv[k].world.x;
        pr.world[3 * k + 1] = rv[k].world.y;
        pr.world[3 * k + 2] = rv[k].world.z;
      }
      pr.depth_test = depth_test;
      pr.reversed = reversed;
      pr.stride = kTileSize;
    }

    // A rectangle of at most kBlockSize² pixels: the edge values at its corner pixel centres
    // decide trivial reject (all < 0 on one edge) and accept (all ≥ 0 on every edge, no
    // per-pixel tests).
    auto block = [&](int cx0, int cy0, int cx1, int cy1) {
      // Edge values at the corner pixel centres of the clipped block: all < 0 on one edge →
      // reject; all ≥ 0 on every edge → accept without per-pixel tests.
      bool reject = false, accept = true, block_fits = true;
      int64_t ec[3];
      for (int k = 0; k < 3 && !reject; ++k) {
        ec[k] = e0[k] + dx[k] * int64_t(cy0 - y0) * kOne - dy[k] * int64_t(cx0 - x0) * kOne;
        const int64_t sx = -dy[k] * int64_t(cx1 - cx0) * kOne;
        const int64_t sy = dx[k] * int64_t(cy1 - cy0) * kOne;
        const int64_t lo = ec[k] + std::min<int64_t>(0, sx) + std::min<int64_t>(0, sy);
        const int64_t hi = ec[k] + std::max<int64_t>(0, sx) + std::max<int64_t>(0, sy);
        if (hi < 0) reject = true;
        if (lo < 0) accept = false;
        block_fits = block_fits && lo > -kBlockLimit && hi < kBlockLimit;
      }
      if (reject) return;
      // The whole block through the SIMD kernel when every edge value in it fits int32
      // (extremes at the corners: lo and hi above).
      if (row_simd) {
        pr.wide = !block_fits;
        for (int k = 0; k < 3; ++k) {
          pr.e[k] = int32_t(ec[k]);
          pr.e64[k] = ec[k];
        }
        pr.count = cx1 - cx0 + 1;
        pr.rows = cy1 - cy0 + 1;
        const size_t first = tc.at(cx0, cy0);
        pr.depth = tc.depth + first;
        pr.color = tc.color + first * 4;
        const uint64_t written = detail::shadePixelRow(pr);
        for (int r = 0; r < pr.rows; ++r) {
          const uint64_t bits = (written >> (8 * r)) & 0xff;
          tc.covered[size_t(cy0 + r - tc.y0)] |= bits << (cx0 - tc.x0);
        }
        tc.shaded += uint64_t(__builtin_popcountll(written));
        return;
      }
      for (int y = cy0; y <= cy1; ++y) {
        int64_t e[3];
        for (int k = 0; k < 3; ++k) e[k] = ec[k] + dx[k] * int64_t(y - cy0) * kOne;
        for (int x = cx0; x <= cx1; ++x) {
          if (x > cx0)
            for (int k = 0; k < 3; ++k) e[k] -= dy[k] * kOne;
          if (!accept && (e[0] < 0 || e[1] < 0 || e[2] < 0)) continue;
          shadePixel(x, y, e);
        }
      }
    };
    // A box within one block's size goes as one rectangle, wherever it lies on the block
    // grid; larger ones by blocks of kBlockSize² pixels aligned to the image grid.
    if (x1 - x0 < kBlockSize && y1 - y0 < kBlockSize) {
      block(x0, y0, x1, y1);
      return;
    }
    const int bx0 = x0 & ~(kBlockSize - 1), by0 = y0 & ~(kBlockSize - 1);
    for (int by = by0; by <= y1; by += kBlockSize)
      for (int bx = bx0; bx <= x1; bx += kBlockSize)
        block(std::max(bx, x0), std::max(by, y0), std::min(bx + kBlockSize - 1, x1),
              std::min(by + kBlockSize - 1, y1));
  }

  void rasterTile(size_t tile, uint8_t* image) {
    const int tx = int(tile % size_t(tiles_x)), ty = int(tile / size_t(tiles_x));
    const int x0 = tx * kTileSize, y0 = ty * kTileSize;
    const int x1 = std::min(width, x0 + kTileSize) - 1, y1 = std::min(height, y0 + kTileSize) - 1;
    // A tile no triangle reached gets the background, and keeps its depth uncleared until
    // depth() asks for it. The others are drawn in cleared tile-local buffers (in cache; no
    // frame-buffer clear), then copied out once with streaming stores: the frame buffers
    // are written once a frame and not read back here.
    bool empty = true;
    for (const Chunk& ch : chunks)
      empty = empty && ch.tile_offset[tile] == ch.tile_offset[tile + 1];
    const size_t row_bytes = size_t(x1 - x0 + 1) * 4;
    depth_pending[tile] = empty;
    if (empty) {
      for (int y = y0; y <= y1; ++y)
        streamCopy(image + (size_t(y) * size_t(width) + size_t(x0)) * 4, clear_color_row.data(),
                   row_bytes);
      streamFence();
      tile_shaded[tile] = tile_covered[tile] = 0;
      return;
    }
    TileBuffers& buf = tile_buffers;
    for (int r = 0; r < kTileSize; ++r) {
      std::memcpy(buf.depth + r * kTileSize, clear_depth_row.data(), sizeof(clear_depth_row));
      std::memcpy(buf.color + r * kTileSize, clear_color_row.data(), sizeof(clear_color_row));
    }
    TileContext tc{x0, y0, buf.depth, reinterpret_cast<uint8_t*>(buf.color)};
    constexpr uint32_t kAhead = 4;
    for (const Chunk& ch : chunks) {
      const uint32_t end = ch.tile_offset[tile + 1];
      for (uint32_t i = ch.tile_offset[tile]; i < end; ++i) {
        if (i + kAhead < end) {  // the vertex records are scattered: fetch them early
          const SetupTri& a = ch.binned[i + kAhead];
          for (uint32_t v : a.v)
            if (!(v & kChunkVertex)) __builtin_prefetch(&verts.rv[v]);
        }
        const SetupTri& t = ch.binned[i];
        if (t.cover && call_tiny[t.call])
          shadeTiny(ch, t, tc);
        else if (!(call_tiny[t.call] && t.x1 - t.x0 < 4 && t.y1 - t.y0 < 4 &&
                   shadeSmall(ch, t, tc)))
          rasterTriangle(ch, t, x0, y0, x1, y1, tc);
      }
    }
    for (int y = y0; y <= y1; ++y) {
      const size_t row = size_t(y) * size_t(width) + size_t(x0);
      streamCopy(depth.data() + row, buf.depth + (y - y0) * kTileSize, row_bytes);
      streamCopy(image + row * 4, buf.color + (y - y0) * kTileSize, row_bytes);
    }
    streamFence();
    tile_shaded[tile] = tc.shaded;
    uint64_t n = 0;
    for (uint64_t row : tc.covered) n += uint64_t(__builtin_popcountll(row));
    tile_covered[tile] = n;
  }
};

thread_local std::vector<uint32_t> Rasterizer::Impl::fill_scratch;
thread_local Rasterizer::Impl::TileBuffers Rasterizer::Impl::tile_buffers;
thread_local Rasterizer::Impl::ClassifyScratch Rasterizer::Impl::classify_scratch;
thread_local Rasterizer::Impl::KernelScratch Rasterizer::Impl::kernel_scratch;

std::span<const uint32_t> drawCallTriangles(const DrawCall& call, std::vector<uint32_t>& storage) {
  const std::vector<uint32_t>& in = call.mesh->indices;
  if (call.primitive == Primitive::kTriangles) return in;
  storage.clear();
  const bool strip = call.primitive == Primitive::kTriangleStrip;
  size_t start = 0;  // first index of the current strip or fan
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] == kPrimitiveRestart) {
      start = i + 1;
      continue;
    }
    if (i < start + 2) continue;
    const size_t k = i - start - 2;  // triangle number within this strip or fan
    if (strip) {
      const bool odd = k & 1;
      storage.push_back(in[i - 2 + (odd ? 1 : 0)]);
      storage.push_back(in[i - 1 - (odd ? 1 : 0)]);
      storage.push_back(in[i]);
    } else {
      storage.push_back(in[start]);
      storage.push_back(in[i - 1]);
      storage.push_back(in[i]);
    }
  }
  return storage;
}

Rasterizer::Rasterizer() : impl_(std::make_unique<Impl>()) {}
Rasterizer::~Rasterizer() = default;

const std::vector<float>& Rasterizer::depth() const {
  Impl& im = *impl_;
  for (size_t tile = 0; tile < im.depth_pending.size(); ++tile) {
    if (!im.depth_pending[tile]) continue;
    const int x0 = int(tile % size_t(im.tiles_x)) * kTileSize;
    const int y0 = int(tile / size_t(im.tiles_x)) * kTileSize;
    const int x1 = std::min(im.width, x0 + kTileSize), y1 = std::min(im.height, y0 + kTileSize);
    for (int y = y0; y < y1; ++y)
      std::memcpy(im.depth.data() + size_t(y) * size_t(im.width) + size_t(x0),
                  im.clear_depth_row.data(), size_t(x1 - x0) * 4);
    im.depth_pending[tile] = 0;
  }
  return im.depth;
}

Status Rasterizer::render(const Camera& camera, std::span<const DrawCall> calls,
                          std::span<const RasterLight> lights, const RasterOptions& options,
                          Image& out, RasterStats* stats) {
  Impl& im = *impl_;
  const int w = camera.imageWidth(), h = camera.imageHeight();
  if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide)
    return Status::errorf("render: image size {}x{} is outside 1..{} per side", w, h,
                          kMaxImageSide);
  for (size_t c = 0; c < calls.size(); ++c) {
    if (!calls[c].mesh) return Status::errorf("render: draw call {} has no mesh", c);
    if (calls[c].primitive == Primitive::kTriangles && calls[c].mesh->indices.size() % 3 != 0)
      return Status::errorf("render: draw call {}: index count {} is not a multiple of 3", c,
                            calls[c].mesh->indices.size());
  }
  RasterStats st;
  auto t0 = Clock::now();
  im.width = w;
  im.height = h;
  im.tiles_x = (w + kTileSize - 1) / kTileSize;
  im.tiles_y = (h + kTileSize - 1) / kTileSize;
  im.gx = 1 + 2 * kGuardPixels / float(w);
  im.gy = 1 + 2 * kGuardPixels / float(h);
  im.reversed = camera.depthRange() == DepthRange::kReversed;
  im.front_ccw = camera.frontFaceWinding() == ImageWinding::kCounterClockwise;
  im.eye = camera.eye();
  im.view_dir = camera.direction();
  im.perspective = camera.projection() == ProjectionKind::kPerspective;
  im.view_projection = camera.viewProjectionMatrix();
  im.calls = calls;
  im.lights = lights;
  im.options = &options;

  // Frame buffers: sized here (kept across frames of the same size), cleared by each tile's
  // owner in the raster stage.
  const size_t pixels = size_t(w) * size_t(h);
  im.depth.resize(pixels);
  if (out.width != w || out.height != h || out.channels != 4) out = Image(w, h, 4);
  im.clear_color = {toByte(options.background.x), toByte(options.background.y),
                    toByte(options.background.z),
                    uint8_t(std::lround(std::clamp(options.background_alpha, 0.0f, 1.0f) * 255))};
  im.clear_depth_row.fill(im.reversed ? 0.0f : 1.0f);
  {
    uint32_t rgba;
    std::memcpy(&rgba, im.clear_color.data(), 4);
    im.clear_color_row.fill(rgba);
  }
  if (options.front_counts) options.front_counts->assign(pixels, 0);
  if (options.back_counts) options.back_counts->assign(pixels, 0);

  im.positionStage();
  st.vertices_transformed = im.verts.xy.size();
  st.vertex_ms = msSince(t0);

  auto t1 = Clock::now();
  im.expandPrimitives();
  im.triangle_base.assign(calls.size() + 1, 0);
  for (size_t c = 0; c < calls.size(); ++c) {
    const size_t total = im.call_indices[c].size() / 3;
    const size_t first = std::min<size_t>(calls[c].first_triangle, total);
    const size_t count = std::min<size_t>(calls[c].triangle_count, total - first);
    im.triangle_base[c + 1] = im.triangle_base[c] + count;
  }
  const size_t triangles = im.triangle_base.back();
  const size_t n_chunks = chunkCount(triangles, kTriangleGrain);
  if (im.chunks.size() < n_chunks) im.chunks.resize(n_chunks);
  im.chunks.resize(n_chunks);
  parallelFor(n_chunks, 1, [&](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k)
      im.setupChunk(k, k * kTriangleGrain, std::min(triangles, (k + 1) * kTriangleGrain));
  });
  for (const Chunk& ch : im.chunks) {
    st.triangles_submitted += ch.stats.triangles_submitted;
    st.triangles_rejected += ch.stats.triangles_rejected;
    st.triangles_clipped += ch.stats.triangles_clipped;
    st.triangles_culled += ch.stats.triangles_culled;
    st.triangles_degenerate += ch.stats.triangles_degenerate;
    st.triangles_rasterized += ch.stats.triangles_rasterized;
  }
  st.setup_ms = msSince(t1);

  auto t_attr = Clock::now();
  im.attributeStage();
  st.vertex_ms += msSince(t_attr);

  auto t2 = Clock::now();
  const size_t tiles = size_t(im.tiles_x) * im.tiles_y;
  im.tile_shaded.assign(tiles, 0);
  im.tile_covered.assign(tiles, 0);
  im.depth_pending.assign(tiles, 0);
  uint8_t* image = out.pixels.data();
  parallelFor(tiles, 1, [&](size_t b, size_t e) {
    for (size_t t = b; t < e; ++t) im.rasterTile(t, image);
  });
  for (uint64_t s : im.tile_shaded) st.pixels_shaded += s;
  for (uint64_t c : im.tile_covered) st.pixels_covered += c;
  st.raster_ms = msSince(t2);
  if (stats) *stats = st;
  return Status::ok();
}

}  // namespace tessera

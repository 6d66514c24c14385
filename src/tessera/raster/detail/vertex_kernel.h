// The arithmetic core of the vertex stage (seed 002 §1: model → world → clip → screen; seed 004
// slide 16): positions to clip space, world space, outcodes, and the fixed-point screen
// position. A SIMD version through Highway (runtime dispatch to the widest target the CPU has)
// and a scalar one; both evaluate every lane with the same operations in the same order (no
// FMA: the project builds with -ffp-contract=off), so they give identical bits — the test in
// tests/raster/vertex_kernel_test.cpp checks it on random inputs.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace tessera::detail {

// Outcode bits (pipeline.cpp's clip volume and guard band).
enum : uint32_t {
  kOutLeft = 1,
  kOutRight = 2,
  kOutBottom = 4,
  kOutTop = 8,
  kOutNear = 16,  // z_c < 0
  kOutFar = 32,   // z_c > w
  kGuardLeft = 64,
  kGuardRight = 128,
  kGuardBottom = 256,
  kGuardTop = 512,
  kInvalid = 1024,  // a non-finite clip coordinate
};
inline constexpr uint32_t kOutVolume = 63;
inline constexpr uint32_t kOutSides = kOutLeft | kOutRight | kOutBottom | kOutTop;
inline constexpr uint32_t kNeedsClip =
    kOutNear | kOutFar | kGuardLeft | kGuardRight | kGuardBottom | kGuardTop;

struct VertexKernelParams {
  float mvp[16];    // rows of projection · view · world
  float rot[9];     // world rotation rows
  float scale = 1;  // world = (R p) · s + T
  float trans[3] = {0, 0, 0};
  float gx = 1, gy = 1;           // guard band: |x_c| ≤ gx w, |y_c| ≤ gy w
  float half_w = 1, half_h = 1;   // image size / 2
  int32_t width = 1, height = 1;  // image size (the screen form's side bits)
  bool perspective = true;        // 1/w kept for interpolation (orthographic: 1)
};

// The screen x and y of a vertex that needs clipping or is invalid (its outcode says which).
inline constexpr int32_t kScreenSentinel = INT32_MIN;

// The side bits of the outcode of a vertex inside the guard band, from its fixed-point screen
// position (8 subpixel bits): beyond x = 0, x = width, y = 0 (top) or y = height (bottom) of
// the image. A triangle whose three vertices share one of them covers no pixel centre.
inline uint32_t screenSideCode(int32_t fx, int32_t fy, int32_t width, int32_t height) {
  uint32_t code = 0;
  if (fx < 0) code |= kOutLeft;
  if (fx > width * 256) code |= kOutRight;
  if (fy > height * 256) code |= kOutBottom;
  if (fy < 0) code |= kOutTop;
  return code;
}

// Structure-of-arrays outputs, n entries each. fx, fy, zs, iw are meaningful only where the
// code has no kNeedsClip or kInvalid bit. The screen-only form (zs null) writes fx, fy and
// code alone; the screen form (zs null, xy set) writes xy and code alone, as the set-up reads
// them: xy = (fx, fy) pairs, both kScreenSentinel where the vertex needs clipping or is
// invalid, and the others' outcode side bits from the screen position (screenSideCode).
struct VertexKernelOut {
  float *cx, *cy, *cz, *cw;  // clip position
  float *wx, *wy, *wz;       // world position
  int32_t *fx, *fy;          // fixed-point screen position (8 subpixel bits)
  float *zs, *iw;            // z′ and 1/w
  uint32_t* code;
  int32_t* xy = nullptr;  // the screen form

  // The outputs of entry i.
  VertexKernelOut at(size_t i) const {
    VertexKernelOut o = *this;
    o.fx += i, o.fy += i, o.code += i;
    if (xy) o.xy += 2 * i;
    if (zs) {
      o.cx += i, o.cy += i, o.cz += i, o.cw += i, o.wx += i, o.wy += i, o.wz += i;
      o.zs += i, o.iw += i;
    }
    return o;
  }
};

// Clip position → fixed-point screen position (8 subpixel bits), z′ and 1/w (1 when not
// perspective): the projection of the vertex stage, also used for vertices made by clipping.
inline void projectClip(float cx, float cy, float cz, float cw, float half_w, float half_h,
                        bool perspective, int32_t& fx, int32_t& fy, float& zs, float& iw_out) {
  const float iw = 1.0f / cw;
  const float sx = (cx * iw + 1.0f) * half_w;
  const float sy = (1.0f - cy * iw) * half_h;
  fx = int32_t(std::floor(sx * 256.0f + 0.5f));
  fy = int32_t(std::floor(sy * 256.0f + 0.5f));
  zs = cz * iw;
  iw_out = perspective ? iw : 1.0f;
}

// One vertex by the scalar reference (the SIMD kernel's tail uses it too).
inline void vertexKernelScalarOne(const VertexKernelParams& p, const float* pos,
                                  const VertexKernelOut& o) {
  const float x = pos[0], y = pos[1], z = pos[2];
  const float* m = p.mvp;
  const float cx = m[0] * x + m[1] * y + m[2] * z + m[3];
  const float cy = m[4] * x + m[5] * y + m[6] * z + m[7];
  const float cz = m[8] * x + m[9] * y + m[10] * z + m[11];
  const float cw = m[12] * x + m[13] * y + m[14] * z + m[15];
  if (o.zs) {
    *o.cx = cx, *o.cy = cy, *o.cz = cz, *o.cw = cw;
    const float* r = p.rot;
    *o.wx = (r[0] * x + r[1] * y + r[2] * z) * p.scale + p.trans[0];
    *o.wy = (r[3] * x + r[4] * y + r[5] * z) * p.scale + p.trans[1];
    *o.wz = (r[6] * x + r[7] * y + r[8] * z) * p.scale + p.trans[2];
  }
  uint32_t code = 0;
  if (cx < -cw) code |= kOutLeft;
  if (cx > cw) code |= kOutRight;
  if (cy < -cw) code |= kOutBottom;
  if (cy > cw) code |= kOutTop;
  if (cz < 0) code |= kOutNear;
  if (cz > cw) code |= kOutFar;
  const float gxw = p.gx * cw, gyw = p.gy * cw;
  if (cx < -gxw) code |= kGuardLeft;
  if (cx > gxw) code |= kGuardRight;
  if (cy < -gyw) code |= kGuardBottom;
  if (cy > gyw) code |= kGuardTop;
  if (!(cx - cx == 0 && cy - cy == 0 && cz - cz == 0 && cw - cw == 0)) code = kInvalid;
  *o.code = code;
  if (code & (kNeedsClip | kInvalid)) {
    if (o.xy) {
      o.xy[0] = o.xy[1] = kScreenSentinel;
      return;
    }
    *o.fx = *o.fy = 0;
    if (o.zs) *o.zs = *o.iw = 0;
    return;
  }
  float zs, iw;
  int32_t fx, fy;
  projectClip(cx, cy, cz, cw, p.half_w, p.half_h, p.perspective, fx, fy, zs, iw);
  if (o.xy) {
    o.xy[0] = fx, o.xy[1] = fy;
    *o.code = (code & ~kOutSides) | screenSideCode(fx, fy, p.width, p.height);
    return;
  }
  *o.fx = fx, *o.fy = fy;
  if (o.zs) *o.zs = zs, *o.iw = iw;
}

// Per-vertex lighting (Gouraud) or the world normal (Phong), after the transform kernel:
// n_w = R n; Gouraud colour = ambient·base + Σ_lights [n̂·l > 0] (base (n̂·l) + specular
// ((n̂·ĥ)⁺)^shininess) · colour, with n̂ = n_w/|n_w| (0 if n_w = 0), l = −direction or
// normalize(position − p), ĥ = normalize(l + v), v = normalize(eye − p) (orthographic: −view).
// The same formula as detail/shading.h, in one fixed order for SIMD and scalar.
struct KernelLight {
  bool point = false;
  float dir[3] = {0, 0, -1};  // direction of travel (directional)
  float pos[3] = {0, 0, 0};   // position (point)
  float color[3] = {1, 1, 1};
};
struct LightKernelParams {
  float rot[9];
  bool shade = true;  // false: output the world normal R n only (Phong)
  const KernelLight* lights = nullptr;
  size_t light_count = 0;
  float ambient[3], base[3], specular[3];
  bool specular_on = false;
  int shininess = 0;  // an integer exponent in 1..256 (other exponents: lightScalarPow)
  float eye[3], view[3];
  bool perspective = true;
};

// x^e for an integer exponent e ≥ 0 by repeated squaring (0 for x ≤ 0): shared by the kernels
// and detail/shading.h, so every path raises the same way.
inline float kernelSpecularPower(float x, int e) {
  float r = 1, b = x;
  for (int k = e; k > 0; k >>= 1) {
    if (k & 1) r *= b;
    b *= b;
  }
  return x > 0 ? r : 0.0f;
}

// One vertex by the scalar reference.
inline void lightKernelScalarOne(const LightKernelParams& p, const float* nrm, float wx, float wy,
                                 float wz, float* out) {
  const float* r = p.rot;
  const float nx = r[0] * nrm[0] + r[1] * nrm[1] + r[2] * nrm[2];
  const float ny = r[3] * nrm[0] + r[4] * nrm[1] + r[5] * nrm[2];
  const float nz = r[6] * nrm[0] + r[7] * nrm[1] + r[8] * nrm[2];
  if (!p.shade) {
    out[0] = nx, out[1] = ny, out[2] = nz;
    return;
  }
  auto unit = [](float& x, float& y, float& z) {
    const float l2 = x * x + y * y + z * z;
    const float k = l2 > 0 ? 1.0f / std::sqrt(l2) : 0.0f;
    x *= k, y *= k, z *= k;
  };
  float ux = nx, uy = ny, uz = nz;
  unit(ux, uy, uz);
  float vx, vy, vz;
  if (p.perspective) {
    vx = p.eye[0] - wx, vy = p.eye[1] - wy, vz = p.eye[2] - wz;
    unit(vx, vy, vz);
  } else {
    vx = -p.view[0], vy = -p.view[1], vz = -p.view[2];
  }
  float o0 = p.ambient[0] * p.base[0], o1 = p.ambient[1] * p.base[1], o2 = p.ambient[2] * p.base[2];
  for (size_t i = 0; i < p.light_count; ++i) {
    const KernelLight& L = p.lights[i];
    float lx, ly, lz;
    if (L.point) {
      lx = L.pos[0] - wx, ly = L.pos[1] - wy, lz = L.pos[2] - wz;
      unit(lx, ly, lz);
    } else {
      lx = -L.dir[0], ly = -L.dir[1], lz = -L.dir[2];
    }
    const float nl = ux * lx + uy * ly + uz * lz;
    float t0 = p.base[0] * nl, t1 = p.base[1] * nl, t2 = p.base[2] * nl;
    if (p.specular_on) {
      float hx = lx + vx, hy = ly + vy, hz = lz + vz;
      unit(hx, hy, hz);
      const float d = ux * hx + uy * hy + uz * hz;
      const float s = kernelSpecularPower(d > 0 ? d : 0.0f, p.shininess);
      t0 = t0 + p.specular[0] * s, t1 = t1 + p.specular[1] * s, t2 = t2 + p.specular[2] * s;
    }
    if (nl > 0) {
      o0 = o0 + t0 * L.color[0], o1 = o1 + t1 * L.color[1], o2 = o2 + t2 * L.color[2];
    }
  }
  out[0] = o0, out[1] = o1, out[2] = o2;
}

// normals: n × (x, y, z); world position as three arrays; out: n × (r, g, b) interleaved.
void lightKernel(const LightKernelParams& p, const float* normals, const float* wx, const float* wy,
                 const float* wz, size_t n, float* out, bool simd);

// positions: n × (x, y, z) floats.
void vertexKernel(const VertexKernelParams& p, const float* positions, size_t n,
                  const VertexKernelOut& out, bool simd);

}  // namespace tessera::detail

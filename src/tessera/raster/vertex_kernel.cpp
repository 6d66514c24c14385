// See detail/vertex_kernel.h. This file is compiled once per Highway target (foreach_target.h
// re-includes it); HWY_ONCE guards the dispatcher and the scalar reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tessera/raster/vertex_kernel.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include <cmath>

#include "tessera/raster/detail/light_lanes-inl.h"
#include "tessera/raster/detail/vertex_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void VertexKernelSimd(const VertexKernelParams& p, const float* HWY_RESTRICT positions, size_t n,
                      const VertexKernelOut& out) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::RebindToUnsigned<decltype(d)> du;
  const size_t lanes = hn::Lanes(d);
  using V = hn::Vec<decltype(d)>;
  V m[16], r[9];
  for (int i = 0; i < 16; ++i) m[i] = hn::Set(d, p.mvp[i]);
  for (int i = 0; i < 9; ++i) r[i] = hn::Set(d, p.rot[i]);
  const V s = hn::Set(d, p.scale), tx = hn::Set(d, p.trans[0]), ty = hn::Set(d, p.trans[1]),
          tz = hn::Set(d, p.trans[2]);
  const V gx = hn::Set(d, p.gx), gy = hn::Set(d, p.gy), hw = hn::Set(d, p.half_w),
          hh = hn::Set(d, p.half_h), one = hn::Set(d, 1.0f), zero = hn::Zero(d),
          sub = hn::Set(d, 256.0f), half = hn::Set(d, 0.5f);
  const auto width256 = hn::Set(di, p.width * 256), height256 = hn::Set(di, p.height * 256);
  auto bit = [&](auto mask, uint32_t b) {
    return hn::IfThenElseZero(hn::RebindMask(du, mask), hn::Set(du, b));
  };
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    V x, y, z;
    hn::LoadInterleaved3(d, positions + 3 * i, x, y, z);
    // Row dot products left to right, as the scalar code: ((a·x + b·y) + c·z) + t.
    const V cx =
        hn::Add(hn::Add(hn::Add(hn::Mul(m[0], x), hn::Mul(m[1], y)), hn::Mul(m[2], z)), m[3]);
    const V cy =
        hn::Add(hn::Add(hn::Add(hn::Mul(m[4], x), hn::Mul(m[5], y)), hn::Mul(m[6], z)), m[7]);
    const V cz =
        hn::Add(hn::Add(hn::Add(hn::Mul(m[8], x), hn::Mul(m[9], y)), hn::Mul(m[10], z)), m[11]);
    const V cw =
        hn::Add(hn::Add(hn::Add(hn::Mul(m[12], x), hn::Mul(m[13], y)), hn::Mul(m[14], z)), m[15]);
    if (out.zs) {  // else the screen-only form (VertexKernelOut)
      hn::StoreU(cx, d, out.cx + i);
      hn::StoreU(cy, d, out.cy + i);
      hn::StoreU(cz, d, out.cz + i);
      hn::StoreU(cw, d, out.cw + i);
      const V wx = hn::Add(
          hn::Mul(hn::Add(hn::Add(hn::Mul(r[0], x), hn::Mul(r[1], y)), hn::Mul(r[2], z)), s), tx);
      const V wy = hn::Add(
          hn::Mul(hn::Add(hn::Add(hn::Mul(r[3], x), hn::Mul(r[4], y)), hn::Mul(r[5], z)), s), ty);
      const V wz = hn::Add(
          hn::Mul(hn::Add(hn::Add(hn::Mul(r[6], x), hn::Mul(r[7], y)), hn::Mul(r[8], z)), s), tz);
      hn::StoreU(wx, d, out.wx + i);
      hn::StoreU(wy, d, out.wy + i);
      hn::StoreU(wz, d, out.wz + i);
    }
    // Outcodes.
    const V nw = hn::Neg(cw);
    auto code = hn::Or(bit(hn::Lt(cx, nw), kOutLeft), bit(hn::Gt(cx, cw), kOutRight));
    code = hn::Or(code, hn::Or(bit(hn::Lt(cy, nw), kOutBottom), bit(hn::Gt(cy, cw), kOutTop)));
    code = hn::Or(code, hn::Or(bit(hn::Lt(cz, zero), kOutNear), bit(hn::Gt(cz, cw), kOutFar)));
    const V gxw = hn::Mul(gx, cw), gyw = hn::Mul(gy, cw);
    code = hn::Or(
        code, hn::Or(bit(hn::Lt(cx, hn::Neg(gxw)), kGuardLeft), bit(hn::Gt(cx, gxw), kGuardRight)));
    code = hn::Or(
        code, hn::Or(bit(hn::Lt(cy, hn::Neg(gyw)), kGuardBottom), bit(hn::Gt(cy, gyw), kGuardTop)));
    // x − x is 0 exactly for finite x, NaN otherwise.
    const auto finite =
        hn::And(hn::And(hn::Eq(hn::Sub(cx, cx), zero), hn::Eq(hn::Sub(cy, cy), zero)),
                hn::And(hn::Eq(hn::Sub(cz, cz), zero), hn::Eq(hn::Sub(cw, cw), zero)));
    code = hn::IfThenElse(hn::RebindMask(du, finite), code, hn::Set(du, kInvalid));
    // Projection; zero where the vertex needs clipping (as the scalar code), ConvertTo
    // saturating whatever those lanes computed.
    const auto valid =
        hn::RebindMask(d, hn::Eq(hn::And(code, hn::Set(du, kNeedsClip | kInvalid)), hn::Zero(du)));
    const V iw = hn::Div(one, cw);
    const V sx = hn::Mul(hn::Add(hn::Mul(cx, iw), one), hw);
    const V sy = hn::Mul(hn::Sub(one, hn::Mul(cy, iw)), hh);
    const auto vi = hn::RebindMask(di, valid);
    const auto fx = hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(sx, sub), half)));
    const auto fy = hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(sy, sub), half)));
    if (out.xy) {
      // The screen form (screenForm): the sentinel for vertices that need clipping, side
      // bits from the screen position for the others.
      const auto sentinel = hn::Set(di, kScreenSentinel);
      const auto side = hn::Or(
          hn::Or(bit(hn::Lt(fx, hn::Zero(di)), kOutLeft), bit(hn::Gt(fx, width256), kOutRight)),
          hn::Or(bit(hn::Gt(fy, height256), kOutBottom), bit(hn::Lt(fy, hn::Zero(di)), kOutTop)));
      const auto vu = hn::RebindMask(du, valid);
      code = hn::IfThenElse(vu, hn::Or(hn::AndNot(hn::Set(du, kOutSides), code), side), code);
      hn::StoreInterleaved2(hn::IfThenElse(vi, fx, sentinel), hn::IfThenElse(vi, fy, sentinel), di,
                            out.xy + 2 * i);
      hn::StoreU(code, du, out.code + i);
      continue;
    }
    hn::StoreU(code, du, out.code + i);
    hn::StoreU(hn::IfThenElseZero(vi, fx), di, out.fx + i);
    hn::StoreU(hn::IfThenElseZero(vi, fy), di, out.fy + i);
    if (out.zs) {
      hn::StoreU(hn::IfThenElseZero(valid, hn::Mul(cz, iw)), d, out.zs + i);
      hn::StoreU(hn::IfThenElseZero(valid, p.perspective ? iw : one), d, out.iw + i);
    }
  }
  // The tail, one vertex at a time with the same operations.
  for (; i < n; ++i) {
    vertexKernelScalarOne(p, positions + 3 * i, out.at(i));
  }
}

void LightKernelSimd(const LightKernelParams& p, const float* HWY_RESTRICT normals,
                     const float* HWY_RESTRICT wxp, const float* HWY_RESTRICT wyp,
                     const float* HWY_RESTRICT wzp, size_t n, float* HWY_RESTRICT out) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const size_t lanes = hn::Lanes(d);
  V r[9];
  for (int i = 0; i < 9; ++i) r[i] = hn::Set(d, p.rot[i]);
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    V mx, my, mz;
    hn::LoadInterleaved3(d, normals + 3 * i, mx, my, mz);
    const V nx = hn::Add(hn::Add(hn::Mul(r[0], mx), hn::Mul(r[1], my)), hn::Mul(r[2], mz));
    const V ny = hn::Add(hn::Add(hn::Mul(r[3], mx), hn::Mul(r[4], my)), hn::Mul(r[5], mz));
    const V nz = hn::Add(hn::Add(hn::Mul(r[6], mx), hn::Mul(r[7], my)), hn::Mul(r[8], mz));
    if (!p.shade) {
      hn::StoreInterleaved3(nx, ny, nz, d, out + 3 * i);
      continue;
    }
    const V wx = hn::LoadU(d, wxp + i), wy = hn::LoadU(d, wyp + i), wz = hn::LoadU(d, wzp + i);
    V ux = nx, uy = ny, uz = nz;
    unitLanes(d, ux, uy, uz);
    V o0, o1, o2;
    lightLanesImpl(d, p, ux, uy, uz, wx, wy, wz, o0, o1, o2);
    hn::StoreInterleaved3(o0, o1, o2, d, out + 3 * i);
  }
  for (; i < n; ++i) lightKernelScalarOne(p, normals + 3 * i, wxp[i], wyp[i], wzp[i], out + 3 * i);
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

HWY_EXPORT(VertexKernelSimd);
HWY_EXPORT(LightKernelSimd);

void lightKernel(const LightKernelParams& p, const float* normals, const float* wx, const float* wy,
                 const float* wz, size_t n, float* out, bool simd) {
  if (simd) {
    HWY_DYNAMIC_DISPATCH(LightKernelSimd)(p, normals, wx, wy, wz, n, out);
    return;
  }
  for (size_t i = 0; i < n; ++i)
    lightKernelScalarOne(p, normals + 3 * i, wx[i], wy[i], wz[i], out + 3 * i);
}

void vertexKernel(const VertexKernelParams& p, const float* positions, size_t n,
                  const VertexKernelOut& out, bool simd) {
  if (simd) {
    HWY_DYNAMIC_DISPATCH(VertexKernelSimd)(p, positions, n, out);
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    vertexKernelScalarOne(p, positions + 3 * i, out.at(i));
  }
}

}  // namespace tessera::detail
#endif  // HWY_ONCE

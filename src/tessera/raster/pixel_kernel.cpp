// See detail/pixel_kernel.h. Compiled once per Highway target (foreach_target.h re-includes
// this file); HWY_ONCE guards the dispatcher.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tessera/raster/pixel_kernel.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "tessera/raster/detail/light_lanes-inl.h"
#include "tessera/raster/detail/pixel_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

uint64_t ShadePixelRowSimd(const PixelRow& r) {
  const hn::CappedTag<float, 8> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::RebindToUnsigned<decltype(df)> du;
  using VF = hn::Vec<decltype(df)>;
  using VI = hn::Vec<decltype(di)>;
  const int lanes = int(hn::Lanes(df));
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), c255 = hn::Set(df, 255.0f),
           half = hn::Set(df, 0.5f), inv_area = hn::Set(df, r.inv_area);
  const VI minus1 = hn::Set(di, -1);
  const VI s0 = hn::Set(di, r.step[0]), s1 = hn::Set(di, r.step[1]), s2 = hn::Set(di, r.step[2]);
  const VI b0i = hn::Set(di, r.bias[0]), b1i = hn::Set(di, r.bias[1]), b2i = hn::Set(di, r.bias[2]);
  const VF z0 = hn::Set(df, r.z[0]), z1 = hn::Set(df, r.z[1]), z2 = hn::Set(df, r.z[2]);
  const VF iw0 = hn::Set(df, r.iw[0]), iw1 = hn::Set(df, r.iw[1]), iw2 = hn::Set(df, r.iw[2]);
  const VF a0r = hn::Set(df, r.attr[0]), a0g = hn::Set(df, r.attr[1]), a0b = hn::Set(df, r.attr[2]);
  const VF a1r = hn::Set(df, r.attr[3]), a1g = hn::Set(df, r.attr[4]), a1b = hn::Set(df, r.attr[5]);
  const VF a2r = hn::Set(df, r.attr[6]), a2g = hn::Set(df, r.attr[7]), a2b = hn::Set(df, r.attr[8]);
  const auto alpha = hn::Set(du, 0xff000000u);
  auto toByte = [&](VF v) {
    const VI t = hn::ConvertTo(di, hn::Add(hn::Mul(v, c255), half));
    const VI b = hn::IfThenElse(hn::RebindMask(di, hn::Ge(v, one)), hn::Set(di, 255), t);
    return hn::BitCast(du, hn::IfThenElseZero(hn::RebindMask(di, hn::Gt(v, zero)), b));
  };
  auto unit = [&](VF& x, VF& y, VF& z) { unitLanes(df, x, y, z); };
  auto lightLanes = [&](const LightKernelParams& p, VF ux, VF uy, VF uz, VF wx, VF wy, VF wz,
                        VF& o0, VF& o1,
                        VF& o2) { lightLanesImpl(df, p, ux, uy, uz, wx, wy, wz, o0, o1, o2); };
  uint64_t written = 0;
  for (int row = 0; row < r.rows; ++row) {
    // Modular (wrap-around) arithmetic: a step may not fit int32 on its own, but the values
    // the caller checked do, and wrap-around gives them exactly.
    auto at = [row](int32_t e, int32_t s) {
      return int32_t(uint32_t(e) + uint32_t(row) * uint32_t(s));
    };
    const int32_t re0 = at(r.e[0], r.row_step[0]), re1 = at(r.e[1], r.row_step[1]),
                  re2 = at(r.e[2], r.row_step[2]);
    float* depth_row = r.depth + size_t(row) * r.stride;
    uint32_t* color_row = reinterpret_cast<uint32_t*>(r.color) + size_t(row) * r.stride;
    for (int x0 = 0; x0 < r.count; x0 += lanes) {
      const auto valid = hn::FirstN(di, size_t(r.count - x0));
      VF l0, l1, l2;
      hn::Mask<decltype(di)> inside;
      if (!r.wide) {
        const VI lane = hn::Add(hn::Iota(di, 0), hn::Set(di, x0));
        const VI e0 = hn::Add(hn::Set(di, re0), hn::Mul(lane, s0));
        const VI e1 = hn::Add(hn::Set(di, re1), hn::Mul(lane, s1));
        const VI e2 = hn::Add(hn::Set(di, re2), hn::Mul(lane, s2));
        inside = hn::And(
            valid, hn::And(hn::Gt(e0, minus1), hn::And(hn::Gt(e1, minus1), hn::Gt(e2, minus1))));
        if (hn::AllFalse(di, inside)) continue;
        l0 = hn::Mul(hn::ConvertTo(df, hn::Sub(e0, b0i)), inv_area);
        l1 = hn::Mul(hn::ConvertTo(df, hn::Sub(e1, b1i)), inv_area);
        l2 = hn::Mul(hn::ConvertTo(df, hn::Sub(e2, b2i)), inv_area);
      } else {
        // Edge values beyond int32 (big triangles): exact int64 per pixel, as the scalar
        // loop computes them, then the same float conversion; the rest stays in lanes.
        alignas(32) float f0[8], f1[8], f2[8];
        alignas(32) int32_t in[8];
        for (int i = 0; i < lanes; ++i) {
          const int64_t x = x0 + i;
          const int64_t g0 = r.e64[0] + row * r.row_step64[0] + x * r.step64[0];
          const int64_t g1 = r.e64[1] + row * r.row_step64[1] + x * r.step64[1];
          const int64_t g2 = r.e64[2] + row * r.row_step64[2] + x * r.step64[2];
          in[i] = (x0 + i < r.count && g0 >= 0 && g1 >= 0 && g2 >= 0) ? -1 : 0;
          f0[i] = float(g0 - r.bias[0]) * r.inv_area;
          f1[i] = float(g1 - r.bias[1]) * r.inv_area;
          f2[i] = float(g2 - r.bias[2]) * r.inv_area;
        }
        inside = hn::Ne(hn::Load(di, in), hn::Zero(di));
        if (hn::AllFalse(di, inside)) continue;
        l0 = hn::Load(df, f0), l1 = hn::Load(df, f1), l2 = hn::Load(df, f2);
      }
      const VF z = hn::Add(hn::Add(hn::Mul(z0, l0), hn::Mul(z1, l1)), hn::Mul(z2, l2));
      auto pass = hn::RebindMask(df, inside);
      float* dp = depth_row + x0;
      if (r.depth_test) {
        const VF old_depth = hn::MaskedLoad(pass, df, dp);
        pass = hn::And(pass, r.reversed ? hn::Gt(z, old_depth) : hn::Lt(z, old_depth));
        if (hn::AllFalse(df, pass)) continue;
      }
      hn::BlendedStore(z, pass, df, dp);
      VF cr, cg, cb;
      if (r.gouraud || r.phong) {
        const VF w0 = hn::Mul(l0, iw0), w1 = hn::Mul(l1, iw1), w2 = hn::Mul(l2, iw2);
        const VF iw = hn::Div(one, hn::Add(hn::Add(w0, w1), w2));
        const VF b0 = hn::Mul(w0, iw), b1 = hn::Mul(w1, iw), b2 = hn::Mul(w2, iw);
        cr = hn::Add(hn::Add(hn::Mul(a0r, b0), hn::Mul(a1r, b1)), hn::Mul(a2r, b2));
        cg = hn::Add(hn::Add(hn::Mul(a0g, b0), hn::Mul(a1g, b1)), hn::Mul(a2g, b2));
        cb = hn::Add(hn::Add(hn::Mul(a0b, b0), hn::Mul(a1b, b1)), hn::Mul(a2b, b2));
        if (r.phong) {
          const VF px = hn::Add(
              hn::Add(hn::Mul(hn::Set(df, r.world[0]), b0), hn::Mul(hn::Set(df, r.world[3]), b1)),
              hn::Mul(hn::Set(df, r.world[6]), b2));
          const VF py = hn::Add(
              hn::Add(hn::Mul(hn::Set(df, r.world[1]), b0), hn::Mul(hn::Set(df, r.world[4]), b1)),
              hn::Mul(hn::Set(df, r.world[7]), b2));
          const VF pz = hn::Add(
              hn::Add(hn::Mul(hn::Set(df, r.world[2]), b0), hn::Mul(hn::Set(df, r.world[5]), b1)),
              hn::Mul(hn::Set(df, r.world[8]), b2));
          VF nx = cr, ny = cg, nz = cb;
          unit(nx, ny, nz);
          if (!r.front) nx = hn::Neg(nx), ny = hn::Neg(ny), nz = hn::Neg(nz);
          lightLanes(*r.light, nx, ny, nz, px, py, pz, cr, cg, cb);
        }
      } else {
        cr = hn::Set(df, r.flat[0]), cg = hn::Set(df, r.flat[1]), cb = hn::Set(df, r.flat[2]);
      }
      // toByte: NaN and ≤ 0 → 0, ≥ 1 → 255, else truncate(v·255 + ½); RGBA little-endian.
      const auto packed = hn::Or(hn::Or(alpha, toByte(cr)), hn::Or(hn::ShiftLeft<8>(toByte(cg)),
                                                                   hn::ShiftLeft<16>(toByte(cb))));
      hn::BlendedStore(packed, hn::RebindMask(du, pass), du, color_row + x0);
      uint8_t bits[8] = {0};
      hn::StoreMaskBits(df, pass, bits);
      written |= uint64_t(bits[0]) << (8 * row + x0);
    }
  }
  return written;
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

HWY_EXPORT(ShadePixelRowSimd);

uint64_t shadePixelRow(const PixelRow& row) {
  return HWY_DYNAMIC_DISPATCH(ShadePixelRowSimd)(row);
}

}  // namespace tessera::detail
#endif  // HWY_ONCE

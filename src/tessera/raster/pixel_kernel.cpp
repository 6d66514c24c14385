// See detail/pixel_kernel.h. Compiled once per Highway target (foreach_target.h re-includes
// this file); HWY_ONCE guards the dispatcher.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tessera/raster/pixel_kernel.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "tessera/raster/detail/pixel_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

uint32_t ShadePixelRowSimd(const PixelRow& r) {
  const hn::CappedTag<float, 8> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::RebindToUnsigned<decltype(df)> du;
  using VF = hn::Vec<decltype(df)>;
  using VI = hn::Vec<decltype(di)>;
  const int lanes = int(hn::Lanes(df));
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), c255 = hn::Set(df, 255.0f),
           half = hn::Set(df, 0.5f), inv_area = hn::Set(df, r.inv_area);
  uint32_t written = 0;
  for (int x0 = 0; x0 < r.count; x0 += lanes) {
    const int n = r.count - x0 < lanes ? r.count - x0 : lanes;
    const auto valid = hn::FirstN(di, size_t(n));
    const VI lane = hn::Add(hn::Iota(di, 0), hn::Set(di, x0));
    VI e[3];
    auto inside = valid;
    for (int k = 0; k < 3; ++k) {
      e[k] = hn::Add(hn::Set(di, r.e[k]), hn::Mul(lane, hn::Set(di, r.step[k])));
      inside = hn::And(inside, hn::Gt(e[k], hn::Set(di, -1)));  // e ≥ 0
    }
    if (hn::AllFalse(di, inside)) continue;
    VF l[3];
    for (int k = 0; k < 3; ++k)
      l[k] = hn::Mul(hn::ConvertTo(df, hn::Sub(e[k], hn::Set(di, r.bias[k]))), inv_area);
    const VF z =
        hn::Add(hn::Add(hn::Mul(hn::Set(df, r.z[0]), l[0]), hn::Mul(hn::Set(df, r.z[1]), l[1])),
                hn::Mul(hn::Set(df, r.z[2]), l[2]));
    auto pass = hn::RebindMask(df, inside);
    float* dp = r.depth + x0;
    const VF old_depth = hn::MaskedLoad(pass, df, dp);
    if (r.depth_test)
      pass = hn::And(pass, r.reversed ? hn::Gt(z, old_depth) : hn::Lt(z, old_depth));
    if (hn::AllFalse(df, pass)) continue;
    hn::BlendedStore(z, pass, df, dp);
    VF rgb[3];
    if (r.gouraud) {
      const VF w0 = hn::Mul(l[0], hn::Set(df, r.iw[0])), w1 = hn::Mul(l[1], hn::Set(df, r.iw[1])),
               w2 = hn::Mul(l[2], hn::Set(df, r.iw[2]));
      const VF iw = hn::Div(one, hn::Add(hn::Add(w0, w1), w2));
      const VF b0 = hn::Mul(w0, iw), b1 = hn::Mul(w1, iw), b2 = hn::Mul(w2, iw);
      for (int c = 0; c < 3; ++c)
        rgb[c] = hn::Add(
            hn::Add(hn::Mul(hn::Set(df, r.attr[c]), b0), hn::Mul(hn::Set(df, r.attr[3 + c]), b1)),
            hn::Mul(hn::Set(df, r.attr[6 + c]), b2));
    } else {
      for (int c = 0; c < 3; ++c) rgb[c] = hn::Set(df, r.flat[c]);
    }
    // toByte: NaN and ≤ 0 → 0, ≥ 1 → 255, else truncate(v·255 + ½).
    hn::Vec<decltype(du)> packed = hn::Set(du, 0xff000000u);
    for (int c = 0; c < 3; ++c) {
      const VI t = hn::ConvertTo(di, hn::Add(hn::Mul(rgb[c], c255), half));
      VI b = hn::IfThenElse(hn::RebindMask(di, hn::Ge(rgb[c], one)), hn::Set(di, 255), t);
      b = hn::IfThenElseZero(hn::RebindMask(di, hn::Gt(rgb[c], zero)), b);
      packed = hn::Or(packed, hn::ShiftLeftSame(hn::BitCast(du, b), 8 * c));
    }
    const auto pass_u = hn::RebindMask(du, pass);
    hn::BlendedStore(packed, pass_u, du, reinterpret_cast<uint32_t*>(r.color) + x0);
    uint8_t bits[8] = {0};
    hn::StoreMaskBits(df, pass, bits);
    written |= uint32_t(bits[0]) << x0;
  }
  return written;
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

HWY_EXPORT(ShadePixelRowSimd);

uint32_t shadePixelRow(const PixelRow& row) {
  return HWY_DYNAMIC_DISPATCH(ShadePixelRowSimd)(row);
}

}  // namespace tessera::detail
#endif  // HWY_ONCE

// See detail/setup_kernel.h. Compiled once per Highway target (foreach_target.h re-includes
// this file); HWY_ONCE guards the dispatcher.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tessera/raster/setup_kernel.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include <algorithm>

#include "tessera/raster/detail/setup_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void ClassifySimd(const SetupKernelParams& p, const uint32_t* HWY_RESTRICT indices, size_t count,
                  int32_t* HWY_RESTRICT out) {
  const hn::ScalableTag<int32_t> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  using V = hn::Vec<decltype(d)>;
  const size_t lanes = hn::Lanes(d);
  const V zero = hn::Zero(d), limit = hn::Set(d, 1 << 15), three = hn::Set(d, 3);
  const V w1 = hn::Set(d, p.width - 1), h1 = hn::Set(d, p.height - 1);
  const V c128 = hn::Set(d, 128), c129 = hn::Set(d, 129), onev = hn::Set(d, 1);
  const auto vcount = hn::Set(du, p.vertex_count);
  const auto ubase = hn::Set(du, p.base);
  size_t t = 0;
  for (; t + lanes <= count; t += lanes) {
    hn::Vec<decltype(du)> i0, i1, i2;
    hn::LoadInterleaved3(du, indices + 3 * t, i0, i1, i2);
    const auto in_range =
        hn::And(hn::And(hn::Lt(i0, vcount), hn::Lt(i1, vcount)), hn::Lt(i2, vcount));
    // Out-of-range lanes gather vertex 0 of the call and are left to the scalar set-up.
    const V g0 = hn::Mul(hn::BitCast(d, hn::Add(hn::IfThenElseZero(in_range, i0), ubase)), three);
    const V g1 = hn::Mul(hn::BitCast(d, hn::Add(hn::IfThenElseZero(in_range, i1), ubase)), three);
    const V g2 = hn::Mul(hn::BitCast(d, hn::Add(hn::IfThenElseZero(in_range, i2), ubase)), three);
    const V x0 = hn::GatherIndex(d, p.screen, g0), y0 = hn::GatherIndex(d, p.screen + 1, g0);
    const V x1 = hn::GatherIndex(d, p.screen, g1), y1 = hn::GatherIndex(d, p.screen + 1, g1);
    const V x2 = hn::GatherIndex(d, p.screen, g2), y2 = hn::GatherIndex(d, p.screen + 1, g2);
    const V c0 = hn::GatherIndex(d, p.screen + 2, g0), c1 = hn::GatherIndex(d, p.screen + 2, g1),
            c2 = hn::GatherIndex(d, p.screen + 2, g2);
    const auto rejected = hn::RebindMask(
        d, hn::And(in_range, hn::Or(hn::Ne(hn::And(hn::BitCast(du, hn::And(hn::And(c0, c1), c2)),
                                                   hn::Set(du, kOutVolume)),
                                           hn::Zero(du)),
                                    hn::Ne(hn::And(hn::BitCast(du, hn::Or(hn::Or(c0, c1), c2)),
                                                   hn::Set(du, kInvalid)),
                                           hn::Zero(du)))));
    const auto clip =
        hn::Ne(hn::And(hn::Or(hn::Or(c0, c1), c2), hn::Set(d, int32_t(kNeedsClip))), zero);
    const V dx1 = hn::Sub(x1, x0), dy1 = hn::Sub(y1, y0), dx2 = hn::Sub(x2, x0),
            dy2 = hn::Sub(y2, y0);
    const V big = hn::Max(hn::Max(hn::Abs(dx1), hn::Abs(dy1)), hn::Max(hn::Abs(dx2), hn::Abs(dy2)));
    const auto small = hn::Lt(big, limit);
    const auto decided = hn::AndNot(clip, hn::And(small, hn::RebindMask(d, in_range)));
    const V area = hn::Sub(hn::Mul(dx1, dy2), hn::Mul(dy1, dx2));
    const auto degenerate = hn::Eq(area, zero);
    const auto ccw = hn::Lt(area, zero);
    const auto front = p.front_ccw ? ccw : hn::Not(ccw);
    const auto culled = p.cull == 1 ? hn::Not(front) : p.cull == 2 ? front : hn::FirstN(d, 0);
    const V xmin = hn::Min(hn::Min(x0, x1), x2), xmax = hn::Max(hn::Max(x0, x1), x2);
    const V ymin = hn::Min(hn::Min(y0, y1), y2), ymax = hn::Max(hn::Max(y0, y1), y2);
    const V px0 = hn::Max(zero, hn::Add(hn::ShiftRight<8>(hn::Sub(xmin, c129)), onev));
    const V px1 = hn::Min(w1, hn::ShiftRight<8>(hn::Sub(xmax, c128)));
    const V py0 = hn::Max(zero, hn::Add(hn::ShiftRight<8>(hn::Sub(ymin, c129)), onev));
    const V py1 = hn::Min(h1, hn::ShiftRight<8>(hn::Sub(ymax, c128)));
    auto empty = hn::Or(hn::Gt(px0, px1), hn::Gt(py0, py1));
    // One candidate pixel: its centre tested as the scalar set-up does (vertices ordered to a
    // positive area, edges B→C, C→A, A→B, top-left rule); all values < 2^24 here, exact.
    const auto single = hn::And(hn::Eq(px0, px1), hn::Eq(py0, py1));
    if (!hn::AllFalse(d, single)) {
      const V cx = hn::Add(hn::ShiftLeft<8>(px0), c128), cy = hn::Add(hn::ShiftLeft<8>(py0), c128);
      const V bx = hn::IfThenElse(ccw, x2, x1), by = hn::IfThenElse(ccw, y2, y1);
      const V qx = hn::IfThenElse(ccw, x1, x2), qy = hn::IfThenElse(ccw, y1, y2);
      auto covers = [&](V ax, V ay, V ex_to, V ey_to) {
        const V ex = hn::Sub(ex_to, ax), ey = hn::Sub(ey_to, ay);
        const V e = hn::Sub(hn::Mul(ex, hn::Sub(cy, ay)), hn::Mul(ey, hn::Sub(cx, ax)));
        const auto top_left = hn::Or(hn::Lt(ey, zero), hn::And(hn::Eq(ey, zero), hn::Gt(ex, zero)));
        return hn::Or(hn::Gt(e, zero), hn::And(hn::Eq(e, zero), top_left));
      };
      const auto inside =
          hn::And(hn::And(covers(bx, by, qx, qy), covers(qx, qy, x0, y0)), covers(x0, y0, bx, by));
      empty = hn::Or(empty, hn::AndNot(inside, single));
    }
    // The scalar order of decisions: rejected, degenerate area, culled, empty box.
    V cls = hn::IfThenElse(empty, hn::Set(d, kTriDegenerate), zero);
    cls = hn::IfThenElse(culled, hn::Set(d, kTriCulled), cls);
    cls = hn::IfThenElse(degenerate, hn::Set(d, kTriDegenerate), cls);
    cls = hn::IfThenElseZero(decided, cls);
    cls = hn::IfThenElse(rejected, hn::Set(d, kTriRejected), cls);
    hn::StoreU(cls, d, out + t);
  }
  for (; t < count; ++t) out[t] = classifyTriangleScalar(p, indices + 3 * t);
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

HWY_EXPORT(ClassifySimd);

void classifyTriangles(const SetupKernelParams& p, const uint32_t* indices, size_t count,
                       int32_t* out, bool simd) {
  if (simd) {
    HWY_DYNAMIC_DISPATCH(ClassifySimd)(p, indices, count, out);
    return;
  }
  for (size_t t = 0; t < count; ++t) out[t] = classifyTriangleScalar(p, indices + 3 * t);
}

}  // namespace tessera::detail
#endif  // HWY_ONCE

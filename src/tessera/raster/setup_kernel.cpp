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

size_t ClassifySimd(const SetupKernelParams& p, const uint32_t* HWY_RESTRICT indices, size_t count,
                    const ClassifyOut& out, ClassifyCounts& counts) {
#if HWY_TARGET == HWY_SCALAR  // one lane: no halves to gather into; the scalar loop
  size_t kept = 0;
  for (size_t t = 0; t < count; ++t) classifyOneScalar(p, indices, uint32_t(t), out, kept, counts);
  return kept;
#else
  const hn::ScalableTag<int32_t> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::Repartition<int64_t, decltype(d)> d64;
  using V = hn::Vec<decltype(d)>;
  using VU = hn::Vec<decltype(du)>;
  const size_t lanes = hn::Lanes(d);
  const V zero = hn::Zero(d), limit = hn::Set(d, 1 << 15);
  const V w1 = hn::Set(d, p.width - 1), h1 = hn::Set(d, p.height - 1);
  const V w256 = hn::Set(d, p.width * 256), h256 = hn::Set(d, p.height * 256);
  const V c128 = hn::Set(d, 128), c129 = hn::Set(d, 129), onev = hn::Set(d, 1);
  const V sentinel = hn::Set(d, kScreenSentinel);
  const VU vcount = hn::Set(du, p.vertex_count), ubase = hn::Set(du, p.base);
  const V iota = hn::Iota(d, 0);
  const int64_t* xy = reinterpret_cast<const int64_t*>(p.xy);
  // Screen positions of `lanes` vertices: two 64-bit gathers of (x, y) pairs, split into x
  // and y lanes in triangle order.
  // Screen positions of `lanes` vertices: scalar 64-bit loads of the (x, y) pairs (faster
  // than the gather instructions on the CPU measured, Zen 4), split into x and y lanes.
  auto gather = [&](VU g, V& x, V& y) {
    HWY_ALIGN uint32_t at[hn::MaxLanes(du)];
    HWY_ALIGN int64_t pair[hn::MaxLanes(du)];
    hn::Store(g, du, at);
    for (size_t k = 0; k < lanes; ++k) pair[k] = xy[at[k]];
    const auto lo = hn::Load(d64, pair), hi = hn::Load(d64, pair + lanes / 2);
    x = hn::ConcatEven(d, hn::BitCast(d, hi), hn::BitCast(d, lo));
    y = hn::ConcatOdd(d, hn::BitCast(d, hi), hn::BitCast(d, lo));
  };
  size_t t = 0, kept = 0;
  size_t n_rejected = 0, n_degenerate = 0, n_culled = 0;  // in registers, not through `counts`
  for (; t + lanes <= count; t += lanes) {
    VU i0, i1, i2;
    hn::LoadInterleaved3(du, indices + 3 * t, i0, i1, i2);
    const auto in_range = hn::RebindMask(
        d, hn::And(hn::And(hn::Lt(i0, vcount), hn::Lt(i1, vcount)), hn::Lt(i2, vcount)));
    // Out-of-range lanes gather vertex 0 of the call and are left to the scalar set-up.
    const auto ok = hn::RebindMask(du, in_range);
    V x0, y0, x1, y1, x2, y2;
    gather(hn::Add(hn::IfThenElseZero(ok, i0), ubase), x0, y0);
    gather(hn::Add(hn::IfThenElseZero(ok, i1), ubase), x1, y1);
    gather(hn::Add(hn::IfThenElseZero(ok, i2), ubase), x2, y2);
    // A vertex that needs clipping (or is invalid) has the sentinel: the scalar set-up
    // decides its triangles from the outcodes.
    const auto clip =
        hn::Or(hn::Or(hn::Eq(x0, sentinel), hn::Eq(x1, sentinel)), hn::Eq(x2, sentinel));
    const V dx1 = hn::Sub(x1, x0), dy1 = hn::Sub(y1, y0), dx2 = hn::Sub(x2, x0),
            dy2 = hn::Sub(y2, y0);
    const V big = hn::Max(hn::Max(hn::Abs(dx1), hn::Abs(dy1)), hn::Max(hn::Abs(dx2), hn::Abs(dy2)));
    const auto small = hn::Lt(big, limit);
    const auto decided = hn::AndNot(clip, hn::And(small, in_range));
    const V area = hn::Sub(hn::Mul(dx1, dy2), hn::Mul(dy1, dx2));
    const auto degenerate = hn::Eq(area, zero);
    const auto ccw = hn::Lt(area, zero);
    const auto front = p.front_ccw ? ccw : hn::Not(ccw);
    const auto culled = p.cull == 1 ? hn::Not(front) : p.cull == 2 ? front : hn::FirstN(d, 0);
    const V xmin = hn::Min(hn::Min(x0, x1), x2), xmax = hn::Max(hn::Max(x0, x1), x2);
    const V ymin = hn::Min(hn::Min(y0, y1), y2), ymax = hn::Max(hn::Max(y0, y1), y2);
    // Wholly beyond one side of the image: the outcode test, in the screen-position form the
    // outcodes of such vertices have (screenSideCode).
    const auto rejected =
        hn::AndNot(clip, hn::And(in_range, hn::Or(hn::Or(hn::Lt(xmax, zero), hn::Gt(xmin, w256)),
                                                  hn::Or(hn::Lt(ymax, zero), hn::Gt(ymin, h256)))));
    const V px0 = hn::Max(zero, hn::Add(hn::ShiftRight<8>(hn::Sub(xmin, c129)), onev));
    const V px1 = hn::Min(w1, hn::ShiftRight<8>(hn::Sub(xmax, c128)));
    const V py0 = hn::Max(zero, hn::Add(hn::ShiftRight<8>(hn::Sub(ymin, c129)), onev));
    const V py1 = hn::Min(h1, hn::ShiftRight<8>(hn::Sub(ymax, c128)));
    auto empty = hn::Or(hn::Gt(px0, px1), hn::Gt(py0, py1));
    // A box of at most 2 × 2 pixels: its centres tested as the scalar set-up does (vertices
    // ordered to a positive area, edges B→C, C→A, A→B, top-left rule; all values < 2^24
    // here, exact). Bit 2·iy + ix of `cover`: centre (px0 + ix, py0 + iy) covered; none
    // covered → the triangle covers no pixel centre.
    const V bw = hn::Sub(px1, px0), bh = hn::Sub(py1, py0), two = hn::Set(d, 2);
    // (Only lanes that may survive: culled and zero-area ones need no coverage.)
    const auto tiny = hn::AndNot(hn::Or(empty, hn::Or(culled, degenerate)),
                                 hn::And(hn::Lt(bw, two), hn::Lt(bh, two)));
    V edge[3] = {zero, zero, zero};  // at the centre of pixel (px0, py0), for tiny boxes
    V cover = zero;
    if (!hn::AllFalse(d, tiny)) {
      const V cx = hn::Add(hn::ShiftLeft<8>(px0), c128), cy = hn::Add(hn::ShiftLeft<8>(py0), c128);
      const V bx = hn::IfThenElse(ccw, x2, x1), by = hn::IfThenElse(ccw, y2, y1);
      const V qx = hn::IfThenElse(ccw, x1, x2), qy = hn::IfThenElse(ccw, y1, y2);
      const V from_x[3] = {bx, qx, x0}, from_y[3] = {by, qy, y0};
      const V to_x[3] = {qx, x0, bx}, to_y[3] = {qy, y0, by};
      V step_x[3], step_y[3];  // per pixel right, per pixel down
      hn::Mask<decltype(d)> top_left[3];
      for (int k = 0; k < 3; ++k) {
        const V ex = hn::Sub(to_x[k], from_x[k]), ey = hn::Sub(to_y[k], from_y[k]);
        edge[k] = hn::Sub(hn::Mul(ex, hn::Sub(cy, from_y[k])), hn::Mul(ey, hn::Sub(cx, from_x[k])));
        step_x[k] = hn::Neg(hn::ShiftLeft<8>(ey));
        step_y[k] = hn::ShiftLeft<8>(ex);
        top_left[k] = hn::Or(hn::Lt(ey, zero), hn::And(hn::Eq(ey, zero), hn::Gt(ex, zero)));
      }
      // The other three centres only when some lane's box has them (mostly one pixel).
      const int centres = hn::AllFalse(d, hn::And(tiny, hn::Gt(hn::Or(bw, bh), zero))) ? 1 : 4;
      for (int c = 0; c < centres; ++c) {
        const int ix = c & 1, iy = c >> 1;
        auto in = hn::And(hn::Gt(bw, hn::Set(d, ix - 1)), hn::Gt(bh, hn::Set(d, iy - 1)));
        for (int k = 0; k < 3; ++k) {
          V e = edge[k];
          if (ix) e = hn::Add(e, step_x[k]);
          if (iy) e = hn::Add(e, step_y[k]);
          in = hn::And(in, hn::Or(hn::Gt(e, zero), hn::And(hn::Eq(e, zero), top_left[k])));
        }
        cover = hn::Or(cover, hn::IfThenElseZero(in, hn::Set(d, 1 << (2 * iy + ix))));
      }
      cover = hn::IfThenElseZero(tiny, cover);
      empty = hn::Or(empty, hn::And(tiny, hn::Eq(cover, zero)));
    }
    // The scalar order of decisions: rejected, degenerate area, culled, empty box.
    const auto is_rejected = rejected;
    const auto is_degenerate = hn::AndNot(is_rejected, hn::And(decided, degenerate));
    const auto is_culled =
        hn::AndNot(is_rejected, hn::And(hn::AndNot(degenerate, culled), decided));
    const auto is_empty =
        hn::AndNot(is_rejected, hn::And(decided, hn::AndNot(hn::Or(degenerate, culled), empty)));
    const auto kept_mask =
        hn::Not(hn::Or(hn::Or(is_rejected, is_degenerate), hn::Or(is_culled, is_empty)));
    n_rejected += hn::CountTrue(d, is_rejected);
    n_degenerate += hn::CountTrue(d, is_degenerate) + hn::CountTrue(d, is_empty);
    n_culled += hn::CountTrue(d, is_culled);
    // The kept lanes, compressed in registers and stored whole (the arrays have room for a
    // vector beyond `count`; the memory form of the compress instruction is microcoded and
    // slow on some CPUs, Zen 4): the triangle number, and for the decided survivors their
    // set-up record — vertices ordered to a positive area (B and C swapped when the area is
    // negative), the pixel box, the facing.
    auto put = [&](V v, int32_t* dst) { hn::StoreU(hn::Compress(v, kept_mask), d, dst + kept); };
    auto putu = [&](VU v, uint32_t* dst) {
      put(hn::BitCast(d, v), reinterpret_cast<int32_t*>(dst));
    };
    put(hn::Add(iota, hn::Set(d, int32_t(t))), reinterpret_cast<int32_t*>(out.keep));
    const auto survivor = hn::And(kept_mask, decided);
    const V flags =
        hn::Or(hn::Or(hn::IfThenElseZero(survivor, onev), hn::IfThenElseZero(front, hn::Set(d, 2))),
               hn::ShiftLeft<kKeptCoverShift>(cover));
    put(flags, reinterpret_cast<int32_t*>(out.flags));
    if (!hn::AllFalse(d, survivor)) {
      const auto ccw_u = hn::RebindMask(du, ccw);
      const VU v0 = hn::Add(i0, ubase), v1 = hn::Add(i1, ubase), v2 = hn::Add(i2, ubase);
      put(x0, out.x[0]);
      put(y0, out.y[0]);
      put(hn::IfThenElse(ccw, x2, x1), out.x[1]);
      put(hn::IfThenElse(ccw, y2, y1), out.y[1]);
      put(hn::IfThenElse(ccw, x1, x2), out.x[2]);
      put(hn::IfThenElse(ccw, y1, y2), out.y[2]);
      putu(v0, out.v[0]);
      putu(hn::IfThenElse(ccw_u, v2, v1), out.v[1]);
      putu(hn::IfThenElse(ccw_u, v1, v2), out.v[2]);
      putu(hn::BitCast(du, hn::Or(px0, hn::ShiftLeft<16>(px1))), out.box_x);
      putu(hn::BitCast(du, hn::Or(py0, hn::ShiftLeft<16>(py1))), out.box_y);
      for (int k = 0; k < 3; ++k) put(edge[k], out.e[k]);
    }
    kept += hn::CountTrue(d, kept_mask);
  }
  counts.rejected += n_rejected;
  counts.degenerate += n_degenerate;
  counts.culled += n_culled;
  for (; t < count; ++t) classifyOneScalar(p, indices, uint32_t(t), out, kept, counts);
  return kept;
#endif
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

HWY_EXPORT(ClassifySimd);

size_t classifyTriangles(const SetupKernelParams& p, const uint32_t* indices, size_t count,
                         const ClassifyOut& out, ClassifyCounts& counts, bool simd) {
  if (simd) return HWY_DYNAMIC_DISPATCH(ClassifySimd)(p, indices, count, out, counts);
  size_t kept = 0;
  for (size_t t = 0; t < count; ++t) classifyOneScalar(p, indices, uint32_t(t), out, kept, counts);
  return kept;
}

}  // namespace tessera::detail
#endif  // HWY_ONCE

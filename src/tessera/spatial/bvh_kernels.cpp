// BVH traversal kernels for every SIMD target (Highway, runtime dispatch) — seed 004 "Ray
// casting". See detail/bvh_kernels.h for what they guarantee; the scalar reference is
// TriangleBvh::intersectScalar and intersectTriangle in bvh.cpp, whose arithmetic each lane
// repeats operation for operation.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tessera/spatial/bvh_kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include <limits>

#include "tessera/spatial/detail/bvh_kernels.h"

#ifndef TESSERA_SPATIAL_BVH_KERNELS_ONCE
#define TESSERA_SPATIAL_BVH_KERNELS_ONCE
namespace tessera::detail {

constexpr int kKernelStack = 256;         // ≥ 3 · depth + 1 of any tree TriangleBvh::build makes
constexpr float kFarWiden = 1.00000024f;  // bvh.cpp's slab widening (Ize 2013)

using KernelEntry = TraversalEntry;

// The scalar watertight test of one lane of a block (bvh.cpp's intersectTriangle), for the
// rare lanes whose float edge values are exactly zero.
inline bool blockLaneScalar(const PreparedRay& r, const BvhBlock4& b, int lane, float t_min,
                            float t_max, RayHit& hit) {
  BvhTriangle t;
  t.v0 = {b.v[0][0][lane], b.v[0][1][lane], b.v[0][2][lane]};
  t.v1 = {b.v[1][0][lane], b.v[1][1][lane], b.v[1][2][lane]};
  t.v2 = {b.v[2][0][lane], b.v[2][1][lane], b.v[2][2][lane]};
  t.id = b.id[lane];
  return intersectTriangle(r, t, t_min, t_max, hit);
}

}  // namespace tessera::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- one ray: eight boxes, then four triangles, per pass ----

// Entry distances of the kBvhWidth children in t0, and a bit per child entered within
// [t_min, t_max].
template <class D>
inline unsigned Slabs(D d, const BvhNode& n, const PreparedRay& r, float t_min, float t_max,
                      float* t0) {
  const size_t lanes = hn::Lanes(d);
  const bool nx = r.inv_direction.x < 0, ny = r.inv_direction.y < 0, nz = r.inv_direction.z < 0;
  const float* nxp = nx ? n.hi_x : n.lo_x;
  const float* fxp = nx ? n.lo_x : n.hi_x;
  const float* nyp = ny ? n.hi_y : n.lo_y;
  const float* fyp = ny ? n.lo_y : n.hi_y;
  const float* nzp = nz ? n.hi_z : n.lo_z;
  const float* fzp = nz ? n.lo_z : n.hi_z;
  const auto ox = hn::Set(d, r.origin.x), oy = hn::Set(d, r.origin.y), oz = hn::Set(d, r.origin.z);
  const auto ix = hn::Set(d, r.inv_direction.x), iy = hn::Set(d, r.inv_direction.y),
             iz = hn::Set(d, r.inv_direction.z);
  const auto tmin = hn::Set(d, t_min), tmax = hn::Set(d, t_max), widen = hn::Set(d, kFarWiden);
  unsigned mask = 0;
  for (size_t k = 0; k < size_t(kBvhWidth); k += lanes) {
    const auto a = hn::Mul(hn::Sub(hn::LoadU(d, nxp + k), ox), ix);
    const auto b = hn::Mul(hn::Sub(hn::LoadU(d, nyp + k), oy), iy);
    const auto c = hn::Mul(hn::Sub(hn::LoadU(d, nzp + k), oz), iz);
    const auto e = hn::Mul(hn::Sub(hn::LoadU(d, fxp + k), ox), ix);
    const auto f = hn::Mul(hn::Sub(hn::LoadU(d, fyp + k), oy), iy);
    const auto g = hn::Mul(hn::Sub(hn::LoadU(d, fzp + k), oz), iz);
    const auto tn = hn::Max(hn::Max(hn::Max(a, b), c), tmin);
    const auto tf = hn::Min(hn::Mul(hn::Min(hn::Min(e, f), g), widen), tmax);
    hn::StoreU(tn, d, t0 + k);
    uint8_t bits[8] = {0};
    hn::StoreMaskBits(d, hn::Le(tn, tf), bits);
    mask |= unsigned(bits[0]) << k;
  }
  return mask & ((1u << kBvhWidth) - 1);
}

// The four triangles of block b against one ray; updates `hit` (nearer, or as near with a
// smaller id), lanes in order. Returns whether any lane updated.
template <class D>
inline bool Block4(D d, const BvhBlock4& b, const PreparedRay& r, float t_min, float t_max,
                   RayHit& hit) {
  const size_t lanes = hn::Lanes(d);
  const float o[3] = {r.origin.x, r.origin.y, r.origin.z};
  const auto okx = hn::Set(d, o[r.kx]), oky = hn::Set(d, o[r.ky]), okz = hn::Set(d, o[r.kz]);
  const auto sx = hn::Set(d, r.sx), sy = hn::Set(d, r.sy), sz = hn::Set(d, r.sz);
  const auto zero = hn::Zero(d);
  bool updated = false;
  for (size_t k = 0; k < 4; k += lanes) {
    // A = v0 − o in the permuted axes, then sheared: exactly intersectTriangle's operations.
    const auto akz = hn::Sub(hn::LoadU(d, b.v[0][r.kz] + k), okz);
    const auto bkz = hn::Sub(hn::LoadU(d, b.v[1][r.kz] + k), okz);
    const auto ckz = hn::Sub(hn::LoadU(d, b.v[2][r.kz] + k), okz);
    const auto ax = hn::Sub(hn::Sub(hn::LoadU(d, b.v[0][r.kx] + k), okx), hn::Mul(sx, akz));
    const auto ay = hn::Sub(hn::Sub(hn::LoadU(d, b.v[0][r.ky] + k), oky), hn::Mul(sy, akz));
    const auto bx = hn::Sub(hn::Sub(hn::LoadU(d, b.v[1][r.kx] + k), okx), hn::Mul(sx, bkz));
    const auto by = hn::Sub(hn::Sub(hn::LoadU(d, b.v[1][r.ky] + k), oky), hn::Mul(sy, bkz));
    const auto cx = hn::Sub(hn::Sub(hn::LoadU(d, b.v[2][r.kx] + k), okx), hn::Mul(sx, ckz));
    const auto cy = hn::Sub(hn::Sub(hn::LoadU(d, b.v[2][r.ky] + k), oky), hn::Mul(sy, ckz));
    const auto u = hn::Sub(hn::Mul(cx, by), hn::Mul(cy, bx));
    const auto v = hn::Sub(hn::Mul(ax, cy), hn::Mul(ay, cx));
    const auto w = hn::Sub(hn::Mul(bx, ay), hn::Mul(by, ax));
    const auto on_edge = hn::Or(hn::Or(hn::Eq(u, zero), hn::Eq(v, zero)), hn::Eq(w, zero));
    const auto pos = hn::And(hn::And(hn::Gt(u, zero), hn::Gt(v, zero)), hn::Gt(w, zero));
    const auto neg = hn::And(hn::And(hn::Lt(u, zero), hn::Lt(v, zero)), hn::Lt(w, zero));
    const auto det = hn::Add(hn::Add(u, v), w);
    const auto num = hn::Add(hn::Add(hn::Mul(u, hn::Mul(sz, akz)), hn::Mul(v, hn::Mul(sz, bkz))),
                             hn::Mul(w, hn::Mul(sz, ckz)));
    const auto t = hn::Div(num, det);
    const auto in_range = hn::And(hn::Ge(t, hn::Set(d, t_min)), hn::Le(t, hn::Set(d, t_max)));
    const auto accept = hn::And(hn::And(hn::Or(pos, neg), hn::Ne(det, zero)), in_range);
    uint8_t edge_bits[8] = {0}, accept_bits[8] = {0};
    hn::StoreMaskBits(d, on_edge, edge_bits);
    hn::StoreMaskBits(d, accept, accept_bits);
    unsigned edge = edge_bits[0], acc = accept_bits[0];
    if (!(edge | acc)) continue;
    alignas(64) float ts[16], vs[16], ws[16], dets[16];
    hn::StoreU(t, d, ts);
    hn::StoreU(v, d, vs);
    hn::StoreU(w, d, ws);
    hn::StoreU(det, d, dets);
    for (size_t l = 0; l < lanes && k + l < 4; ++l) {
      const int lane = int(k + l);
      if ((edge >> l) & 1) {
        updated |= blockLaneScalar(r, b, lane, t_min, t_max, hit);
        continue;
      }
      if (!((acc >> l) & 1)) continue;
      const float tl = ts[l];
      const uint32_t id = b.id[lane];
      if (tl > hit.t || (tl == hit.t && id >= hit.triangle)) continue;
      const float inv = 1.0f / dets[l];
      hit.t = tl, hit.triangle = id, hit.u = vs[l] * inv, hit.v = ws[l] * inv;
      updated = true;
    }
  }
  return updated;
}

void Intersect1(const BvhView& bvh, const PreparedRay& r, float t_min, float t_max, RayHit& hit) {
  const hn::CappedTag<float, kBvhWidth> dn;  // nodes
  const hn::CappedTag<float, 4> d;           // leaf blocks
  KernelEntry stack[kKernelStack];
  int sp = 0;
  float best = t_max;
  alignas(32) float t0[kBvhWidth];
  // The nearest entered child is taken next without going through the stack; the others are
  // pushed far to near. A popped entry is skipped when it starts beyond the best hit.
  KernelEntry cur{bvh.root, t_min};
  for (;;) {
    if (cur.ref >= 0) {
      const BvhNode& n = bvh.nodes[size_t(cur.ref)];
      unsigned mask = Slabs(dn, n, r, t_min, best, t0);
      if (mask) {
        const int k0 = __builtin_ctz(mask);
        const unsigned rest = mask & (mask - 1);
        if (rest == 0) {  // one child: no stack traffic
          cur = {n.child[k0], t0[k0]};
          continue;
        }
        if ((rest & (rest - 1)) == 0) {  // two: push the farther, take the nearer
          const int k1 = __builtin_ctz(rest);
          const bool first_near = t0[k0] <= t0[k1];
          const int near_k = first_near ? k0 : k1, far_k = first_near ? k1 : k0;
          stack[sp++] = {n.child[far_k], t0[far_k]};
          cur = {n.child[near_k], t0[near_k]};
          continue;
        }
        pushNearestLast(n, mask, t0, stack, sp);
        cur = stack[--sp];
        continue;
      }
    } else {
      const uint32_t packed = uint32_t(~cur.ref);
      const uint32_t first = packed >> 4, blocks = ((packed & 15) + 4) / 4;
      for (uint32_t blk = first; blk < first + blocks; ++blk)
        if (Block4(d, bvh.blocks[blk], r, t_min, best, hit)) best = hit.t;
    }
    do {
      if (sp == 0) return;
      cur = stack[--sp];
    } while (cur.t > best);
  }
}

bool Occluded1(const BvhView& bvh, const PreparedRay& r, float t_min, float t_max) {
  const hn::CappedTag<float, kBvhWidth> dn;  // nodes
  const hn::CappedTag<float, 4> d;           // leaf blocks
  int32_t stack[kKernelStack];
  int sp = 0;
  stack[sp++] = bvh.root;
  alignas(32) float t0[kBvhWidth];
  while (sp > 0) {
    const int32_t ref = stack[--sp];
    if (ref >= 0) {
      const BvhNode& n = bvh.nodes[size_t(ref)];
      for (unsigned mask = Slabs(dn, n, r, t_min, t_max, t0); mask; mask &= mask - 1)
        stack[sp++] = n.child[__builtin_ctz(mask)];
      continue;
    }
    const uint32_t packed = uint32_t(~ref);
    const uint32_t first = packed >> 4, blocks = ((packed & 15) + 4) / 4;
    for (uint32_t blk = first; blk < first + blocks; ++blk) {
      RayHit h;
      if (Block4(d, bvh.blocks[blk], r, t_min, t_max, h)) return true;
    }
  }
  return false;
}

// ---- 16 rays: SIMD over the rays ----

void Intersect16(const BvhView& bvh, const RayPacket16& p, RayHit* hits) {
  const hn::CappedTag<float, 16> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const size_t lanes = hn::Lanes(d);
  alignas(64) float best_t[16], best_u[16], best_v[16];
  alignas(64) uint32_t best_id[16];
  for (int k = 0; k < 16; ++k)
    best_t[k] = std::numeric_limits<float>::infinity(), best_id[k] = kNoHit, best_u[k] = 0,
    best_v[k] = 0;
  const float* o[3] = {p.ox, p.oy, p.oz};
  const auto zero = hn::Zero(d), widen = hn::Set(d, kFarWiden);
  KernelEntry stack[kKernelStack];
  int sp = 0;
  stack[sp++] = {bvh.root, 0};
  // The farthest best distance of the packet: a node entered beyond it helps no ray.
  auto packetFar = [&] {
    auto m = hn::Load(d, best_t);
    for (size_t k = lanes; k < 16; k += lanes) m = hn::Max(m, hn::Load(d, best_t + k));
    return hn::GetLane(hn::MaxOfLanes(d, m));
  };
  float far = std::numeric_limits<float>::infinity();
  while (sp > 0) {
    const KernelEntry e = stack[--sp];
    if (e.t > far) continue;
    if (e.ref >= 0) {
      const BvhNode& n = bvh.nodes[size_t(e.ref)];
      unsigned mask = 0;
      float t0[kBvhWidth];
      for (int c = 0; c < kBvhWidth; ++c) {
        if (n.child[c] == kEmptyChild) continue;
        const auto lx = hn::Set(d, n.lo_x[c]), hx = hn::Set(d, n.hi_x[c]);
        const auto ly = hn::Set(d, n.lo_y[c]), hy = hn::Set(d, n.hi_y[c]);
        const auto lz = hn::Set(d, n.lo_z[c]), hz = hn::Set(d, n.hi_z[c]);
        auto nearest = hn::Set(d, std::numeric_limits<float>::infinity());
        bool any = false;
        for (size_t k = 0; k < 16; k += lanes) {
          const auto ox = hn::Load(d, p.ox + k), oy = hn::Load(d, p.oy + k),
                     oz = hn::Load(d, p.oz + k);
          const auto ix = hn::Load(d, p.ix + k), iy = hn::Load(d, p.iy + k),
                     iz = hn::Load(d, p.iz + k);
          // min/max of the two slab distances picks the same product the single-ray kernel
          // picks by the direction's sign: the same values.
          const auto ax = hn::Mul(hn::Sub(lx, ox), ix), bx = hn::Mul(hn::Sub(hx, ox), ix);
          const auto ay = hn::Mul(hn::Sub(ly, oy), iy), by = hn::Mul(hn::Sub(hy, oy), iy);
          const auto az = hn::Mul(hn::Sub(lz, oz), iz), bz = hn::Mul(hn::Sub(hz, oz), iz);
          const auto tn =
              hn::Max(hn::Max(hn::Max(hn::Min(ax, bx), hn::Min(ay, by)), hn::Min(az, bz)), zero);
          const auto tf = hn::Min(
              hn::Mul(hn::Min(hn::Min(hn::Max(ax, bx), hn::Max(ay, by)), hn::Max(az, bz)), widen),
              hn::Load(d, best_t + k));
          const auto in = hn::Le(tn, tf);
          if (!hn::AllFalse(d, in)) {
            any = true;
            nearest =
                hn::Min(nearest,
                        hn::IfThenElse(in, tn, hn::Set(d, std::numeric_limits<float>::infinity())));
          }
        }
        if (!any) continue;
        mask |= 1u << c;
        t0[c] = hn::GetLane(hn::MinOfLanes(d, nearest));
      }
      if (mask) pushNearestLast(n, mask, t0, stack, sp);
      continue;
    }
    const uint32_t packed = uint32_t(~e.ref);
    const uint32_t first = packed >> 4, count = (packed & 15) + 1;
    for (uint32_t i = 0; i < count; ++i) {
      const BvhBlock4& b = bvh.blocks[first + i / 4];
      const int lane = int(i % 4);
      const uint32_t id = b.id[lane];
      const auto vkx0 = hn::Set(d, b.v[0][p.kx][lane]), vky0 = hn::Set(d, b.v[0][p.ky][lane]),
                 vkz0 = hn::Set(d, b.v[0][p.kz][lane]);
      const auto vkx1 = hn::Set(d, b.v[1][p.kx][lane]), vky1 = hn::Set(d, b.v[1][p.ky][lane]),
                 vkz1 = hn::Set(d, b.v[1][p.kz][lane]);
      const auto vkx2 = hn::Set(d, b.v[2][p.kx][lane]), vky2 = hn::Set(d, b.v[2][p.ky][lane]),
                 vkz2 = hn::Set(d, b.v[2][p.kz][lane]);
      for (size_t k = 0; k < 16; k += lanes) {
        const auto okx = hn::Load(d, o[p.kx] + k), oky = hn::Load(d, o[p.ky] + k),
                   okz = hn::Load(d, o[p.kz] + k);
        const auto sx = hn::Load(d, p.sx + k), sy = hn::Load(d, p.sy + k),
                   sz = hn::Load(d, p.sz + k);
        const auto akz = hn::Sub(vkz0, okz), bkz = hn::Sub(vkz1, okz), ckz = hn::Sub(vkz2, okz);
        const auto ax = hn::Sub(hn::Sub(vkx0, okx), hn::Mul(sx, akz));
        const auto ay = hn::Sub(hn::Sub(vky0, oky), hn::Mul(sy, akz));
        const auto bx = hn::Sub(hn::Sub(vkx1, okx), hn::Mul(sx, bkz));
        const auto by = hn::Sub(hn::Sub(vky1, oky), hn::Mul(sy, bkz));
        const auto cx = hn::Sub(hn::Sub(vkx2, okx), hn::Mul(sx, ckz));
        const auto cy = hn::Sub(hn::Sub(vky2, oky), hn::Mul(sy, ckz));
        const auto u = hn::Sub(hn::Mul(cx, by), hn::Mul(cy, bx));
        const auto v = hn::Sub(hn::Mul(ax, cy), hn::Mul(ay, cx));
        const auto w = hn::Sub(hn::Mul(bx, ay), hn::Mul(by, ax));
        const auto on_edge = hn::Or(hn::Or(hn::Eq(u, zero), hn::Eq(v, zero)), hn::Eq(w, zero));
        const auto pos = hn::And(hn::And(hn::Gt(u, zero), hn::Gt(v, zero)), hn::Gt(w, zero));
        const auto neg = hn::And(hn::And(hn::Lt(u, zero), hn::Lt(v, zero)), hn::Lt(w, zero));
        const auto det = hn::Add(hn::Add(u, v), w);
        const auto num =
            hn::Add(hn::Add(hn::Mul(u, hn::Mul(sz, akz)), hn::Mul(v, hn::Mul(sz, bkz))),
                    hn::Mul(w, hn::Mul(sz, ckz)));
        const auto t = hn::Div(num, det);
        const auto bt = hn::Load(d, best_t + k);
        const auto bid = hn::Load(du, best_id + k);
        const auto nearer = hn::Or(
            hn::Lt(t, bt), hn::And(hn::Eq(t, bt), hn::RebindMask(d, hn::Lt(hn::Set(du, id), bid))));
        const auto accept =
            hn::And(hn::And(hn::And(hn::Or(pos, neg), hn::Ne(det, zero)), hn::Ge(t, zero)),
                    hn::AndNot(on_edge, nearer));
        if (!hn::AllFalse(d, accept)) {
          const auto inv = hn::Div(hn::Set(d, 1.0f), det);
          hn::Store(hn::IfThenElse(accept, t, bt), d, best_t + k);
          hn::Store(hn::IfThenElse(hn::RebindMask(du, accept), hn::Set(du, id), bid), du,
                    best_id + k);
          hn::Store(hn::IfThenElse(accept, hn::Mul(v, inv), hn::Load(d, best_u + k)), d,
                    best_u + k);
          hn::Store(hn::IfThenElse(accept, hn::Mul(w, inv), hn::Load(d, best_v + k)), d,
                    best_v + k);
        }
        // After the vector update: the scalar result for these rays then sees it.
        if (!hn::AllFalse(d, on_edge)) {
          // Exactly zero edge values in float: these rays take the scalar test (double).
          uint8_t bits[8] = {0};
          hn::StoreMaskBits(d, on_edge, bits);
          for (size_t l = 0; l < lanes; ++l) {
            const uint32_t bit = (uint32_t(bits[l / 8]) >> (l % 8)) & 1;
            if (!bit) continue;
            const int ray = int(k + l);
            RayHit h{best_t[ray], best_id[ray], best_u[ray], best_v[ray]};
            if (blockLaneScalar(p.prepared(ray), b, lane, 0, std::numeric_limits<float>::infinity(),
                                h))
              best_t[ray] = h.t, best_id[ray] = h.triangle, best_u[ray] = h.u, best_v[ray] = h.v;
          }
        }
      }
    }
    far = packetFar();
  }
  for (int k = 0; k < p.count; ++k) hits[k] = RayHit{best_t[k], best_id[k], best_u[k], best_v[k]};
}

// ---- build: binning ----

void BinPrims(BuildPrim* prims, uint32_t n, const float* lo, const float* scale, int nb,
              BuildBin* bins) {
  const hn::CappedTag<float, 4> d;
  const hn::RebindToSigned<decltype(d)> di;
  const size_t lanes = hn::Lanes(d);
  const float inf = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < nb; ++b) {
      BuildBin& bin = bins[a * 16 + b];
      for (int k = 0; k < 4; ++k) bin.lo[k] = bin.clo[k] = inf, bin.hi[k] = bin.chi[k] = -inf;
      bin.count = 0;
    }
  const auto top = hn::Set(di, nb - 1);
  alignas(16) int32_t idx[4];
  for (uint32_t i = 0; i < n; ++i) {
    BuildPrim& p = prims[i];
    for (size_t k = 0; k < 4; k += lanes) {
      const auto c = hn::Load(d, p.c + k);
      const auto rel = hn::Mul(hn::Sub(c, hn::Load(d, lo + k)), hn::Load(d, scale + k));
      hn::Store(hn::Min(hn::ConvertTo(di, rel), top), di, idx + k);
    }
    for (int a = 0; a < 3; ++a) {
      BuildBin& bin = bins[a * 16 + idx[a]];
      for (size_t k = 0; k < 4; k += lanes) {
        const auto c = hn::Load(d, p.c + k);
        hn::Store(hn::Min(hn::Load(d, bin.lo + k), hn::LoadU(d, p.lo + k)), d, bin.lo + k);
        hn::Store(hn::Max(hn::Load(d, bin.hi + k), hn::Load(d, p.hi + k)), d, bin.hi + k);
        hn::Store(hn::Min(hn::Load(d, bin.clo + k), c), d, bin.clo + k);
        hn::Store(hn::Max(hn::Load(d, bin.chi + k), c), d, bin.chi + k);
      }
      ++bin.count;
    }
    p.bins = uint32_t(idx[0]) | uint32_t(idx[1]) << 8 | uint32_t(idx[2]) << 16;
  }
}

// bvh.cpp's area() of a box given as lanes (lo, hi).
inline float laneArea(const float* lo, const float* hi) {
  const float ex = hi[0] - lo[0], ey = hi[1] - lo[1], ez = hi[2] - lo[2];
  if (!(ex >= 0 && ey >= 0 && ez >= 0)) return 0;
  return 2 * (ex * ey + ey * ez + ez * ex);
}

void SweepBins(const BuildBin* bins, int nb, float* left_area, float* right_area) {
  const hn::CappedTag<float, 4> d;
  const size_t lanes = hn::Lanes(d);
  const float inf = std::numeric_limits<float>::infinity();
  alignas(16) float lo[4], hi[4];
  for (int dir = 0; dir < 2; ++dir) {
    for (size_t k = 0; k < 4; k += lanes) {
      hn::Store(hn::Set(d, inf), d, lo + k);
      hn::Store(hn::Set(d, -inf), d, hi + k);
    }
    for (int i = 0; i < nb; ++i) {
      const int b = dir == 0 ? i : nb - 1 - i;
      for (size_t k = 0; k < 4; k += lanes) {
        hn::Store(hn::Min(hn::Load(d, lo + k), hn::Load(d, bins[b].lo + k)), d, lo + k);
        hn::Store(hn::Max(hn::Load(d, hi + k), hn::Load(d, bins[b].hi + k)), d, hi + k);
      }
      (dir == 0 ? left_area : right_area)[b] = laneArea(lo, hi);
    }
  }
}

// ---- packets: PreparedRay's and pickRay's formulas over the lanes ----

void PreparePacket16(RayPacket16& p) {
  const hn::CappedTag<float, 16> d;
  const size_t lanes = hn::Lanes(d);
  const PreparedRay r0(Ray{{p.ox[0], p.oy[0], p.oz[0]}, {p.dx[0], p.dy[0], p.dz[0]}});
  p.kx = r0.kx, p.ky = r0.ky, p.kz = r0.kz;
  float* dir[3] = {p.dx, p.dy, p.dz};
  const auto tiny = hn::Set(d, 1e-30f), huge = hn::Set(d, 1e30f), one = hn::Set(d, 1.0f);
  const auto zero = hn::Zero(d);
  const bool neg0 = dir[p.kz][0] < 0;
  bool coherent = true;
  for (size_t k = 0; k < 16; k += lanes) {
    const auto x = hn::Load(d, p.dx + k), y = hn::Load(d, p.dy + k), z = hn::Load(d, p.dz + k);
    const auto ax = hn::Abs(x), ay = hn::Abs(y), az = hn::Abs(z);
    // kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2), as PreparedRay picks it.
    const auto x_gt_y = hn::Gt(ax, ay);
    const auto is0 = hn::And(x_gt_y, hn::Gt(ax, az));
    const auto is1 = hn::AndNot(x_gt_y, hn::Gt(ay, az));
    const auto is2 = hn::Not(hn::Or(is0, is1));
    const auto kz_ok = p.kz == 0 ? is0 : (p.kz == 1 ? is1 : is2);
    const auto dkz = hn::Load(d, dir[p.kz] + k);
    const auto sign_ok = neg0 ? hn::Lt(dkz, zero) : hn::Not(hn::Lt(dkz, zero));
    coherent = coherent && hn::AllTrue(d, hn::And(kz_ok, sign_ok));
    auto inv = [&](hn::Vec<decltype(d)> v) {
      const auto small = hn::Lt(hn::Abs(v), tiny);
      return hn::IfThenElse(small, hn::CopySign(huge, v),
                            hn::Div(one, hn::IfThenElse(small, one, v)));
    };
    hn::Store(inv(x), d, p.ix + k);
    hn::Store(inv(y), d, p.iy + k);
    hn::Store(inv(z), d, p.iz + k);
  }
  p.coherent = coherent;
  if (!coherent) return;  // traced one by one from prepared(k)
  for (size_t k = 0; k < 16; k += lanes) {
    const auto dkz = hn::Load(d, dir[p.kz] + k);
    const auto is_zero = hn::Eq(dkz, zero);
    const auto den = hn::IfThenElse(is_zero, one, dkz);
    hn::Store(hn::IfThenElse(is_zero, zero, hn::Div(hn::Load(d, dir[p.kx] + k), den)), d, p.sx + k);
    hn::Store(hn::IfThenElse(is_zero, zero, hn::Div(hn::Load(d, dir[p.ky] + k), den)), d, p.sy + k);
    hn::Store(hn::IfThenElse(is_zero, one, hn::Div(one, den)), d, p.sz + k);
  }
}

void PinholePacket16(const PinholeRays& c, const float* px, const float* py, RayPacket16& p) {
  const hn::CappedTag<float, 16> d;
  const size_t lanes = hn::Lanes(d);
  const auto one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f), half = hn::Set(d, 0.5f);
  const auto w = hn::Set(d, c.width), h = hn::Set(d, c.height);
  const auto l = hn::Set(d, c.l), rl = hn::Set(d, c.r - c.l);
  const auto b = hn::Set(d, c.b), tb = hn::Set(d, c.t - c.b);
  for (size_t k = 0; k < 16; k += lanes) {
    // xp = 2x/w − 1, yp = 1 − 2y/h; cx = l + (xp + 1)·½·(r − l), cy = b + (yp + 1)·½·(t − b);
    // dir = (L·cx + U·cy) + D·n, normalised unless zero — pickRay's operations in its order.
    const auto xp = hn::Sub(hn::Div(hn::Mul(two, hn::Load(d, px + k)), w), one);
    const auto yp = hn::Sub(one, hn::Div(hn::Mul(two, hn::Load(d, py + k)), h));
    const auto cx = hn::Add(l, hn::Mul(hn::Mul(hn::Add(xp, one), half), rl));
    const auto cy = hn::Add(b, hn::Mul(hn::Mul(hn::Add(yp, one), half), tb));
    const auto dx =
        hn::Add(hn::Add(hn::Mul(hn::Set(d, c.left.x), cx), hn::Mul(hn::Set(d, c.up.x), cy)),
                hn::Set(d, c.dir_near.x));
    const auto dy =
        hn::Add(hn::Add(hn::Mul(hn::Set(d, c.left.y), cx), hn::Mul(hn::Set(d, c.up.y), cy)),
                hn::Set(d, c.dir_near.y));
    const auto dz =
        hn::Add(hn::Add(hn::Mul(hn::Set(d, c.left.z), cx), hn::Mul(hn::Set(d, c.up.z), cy)),
                hn::Set(d, c.dir_near.z));
    const auto len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz)));
    const auto div = hn::IfThenElse(hn::Gt(len, hn::Zero(d)), len, one);
    hn::Store(hn::Div(dx, div), d, p.dx + k);
    hn::Store(hn::Div(dy, div), d, p.dy + k);
    hn::Store(hn::Div(dz, div), d, p.dz + k);
    hn::Store(hn::Set(d, c.eye.x), d, p.ox + k);
    hn::Store(hn::Set(d, c.eye.y), d, p.oy + k);
    hn::Store(hn::Set(d, c.eye.z), d, p.oz + k);
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

HWY_EXPORT(Intersect1);
HWY_EXPORT(Occluded1);
HWY_EXPORT(Intersect16);
HWY_EXPORT(PreparePacket16);
HWY_EXPORT(PinholePacket16);
HWY_EXPORT(BinPrims);
HWY_EXPORT(SweepBins);

void sweepBins(const BuildBin* bins, int nb, float* left_area, float* right_area) {
  HWY_DYNAMIC_DISPATCH(SweepBins)(bins, nb, left_area, right_area);
}

void binPrims(BuildPrim* prims, uint32_t n, const float lo[4], const float scale[4], int nb,
              BuildBin* bins) {
  HWY_DYNAMIC_DISPATCH(BinPrims)(prims, n, lo, scale, nb, bins);
}

void preparePacket16(RayPacket16& packet) {
  HWY_DYNAMIC_DISPATCH(PreparePacket16)(packet);
}

void pinholePacket16(const PinholeRays& camera, const float px[16], const float py[16],
                     RayPacket16& packet) {
  HWY_DYNAMIC_DISPATCH(PinholePacket16)(camera, px, py, packet);
}

void bvhIntersect1(const BvhView& bvh, const PreparedRay& ray, float t_min, float t_max,
                   RayHit& hit) {
  HWY_DYNAMIC_DISPATCH(Intersect1)(bvh, ray, t_min, t_max, hit);
}

bool bvhOccluded1(const BvhView& bvh, const PreparedRay& ray, float t_min, float t_max) {
  return HWY_DYNAMIC_DISPATCH(Occluded1)(bvh, ray, t_min, t_max);
}

void bvhIntersect16(const BvhView& bvh, const RayPacket16& packet, RayHit hits[16]) {
  HWY_DYNAMIC_DISPATCH(Intersect16)(bvh, packet, hits);
}

}  // namespace tessera::detail
#endif  // HWY_ONCE

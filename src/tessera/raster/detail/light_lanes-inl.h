// Seed 004 "Shading" (Blinn–Phong per vertex and per pixel). Per-target Highway code shared by the
// light kernel (vertex_kernel.cpp) and the pixel kernel (pixel_kernel.cpp): normalizing lanes of
// vectors, and the lighting formula of detail/vertex_kernel.h (equal to detail/shading.h's shade())
// for lanes of unit normals. Included once per target by each of those files (Highway's -inl.h
// convention: the guard toggles with HWY_TARGET_TOGGLE).
#if defined(TESSERA_RASTER_LIGHT_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_RASTER_LIGHT_LANES_INL_H_
#undef TESSERA_RASTER_LIGHT_LANES_INL_H_
#else
#define TESSERA_RASTER_LIGHT_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include "tessera/raster/detail/vertex_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D>
HWY_INLINE void unitLanes(D d, hn::Vec<D>& x, hn::Vec<D>& y, hn::Vec<D>& z) {
  const auto l2 = hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(z, z));
  const auto k =
      hn::IfThenElseZero(hn::Gt(l2, hn::Zero(d)), hn::Div(hn::Set(d, 1.0f), hn::Sqrt(l2)));
  x = hn::Mul(x, k), y = hn::Mul(y, k), z = hn::Mul(z, k);
}

// The light kernel's formula (detail/vertex_kernel.h) for unit normals n at points p.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void lightLanesImpl(D d, const LightKernelParams& p, V ux, V uy, V uz, V wx, V wy, V wz,
                               V& o0, V& o1, V& o2) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  V vx, vy, vz;
  if (p.perspective) {
    vx = hn::Sub(hn::Set(d, p.eye[0]), wx), vy = hn::Sub(hn::Set(d, p.eye[1]), wy);
    vz = hn::Sub(hn::Set(d, p.eye[2]), wz);
    unitLanes(d, vx, vy, vz);
  } else {
    vx = hn::Set(d, -p.view[0]), vy = hn::Set(d, -p.view[1]), vz = hn::Set(d, -p.view[2]);
  }
  o0 = hn::Set(d, p.ambient[0] * p.base[0]), o1 = hn::Set(d, p.ambient[1] * p.base[1]);
  o2 = hn::Set(d, p.ambient[2] * p.base[2]);
  for (size_t li = 0; li < p.light_count; ++li) {
    const KernelLight& L = p.lights[li];
    V lx, ly, lz;
    if (L.point) {
      lx = hn::Sub(hn::Set(d, L.pos[0]), wx), ly = hn::Sub(hn::Set(d, L.pos[1]), wy);
      lz = hn::Sub(hn::Set(d, L.pos[2]), wz);
      unitLanes(d, lx, ly, lz);
    } else {
      lx = hn::Set(d, -L.dir[0]), ly = hn::Set(d, -L.dir[1]), lz = hn::Set(d, -L.dir[2]);
    }
    const V nl = hn::Add(hn::Add(hn::Mul(ux, lx), hn::Mul(uy, ly)), hn::Mul(uz, lz));
    V t0 = hn::Mul(hn::Set(d, p.base[0]), nl), t1 = hn::Mul(hn::Set(d, p.base[1]), nl),
      t2 = hn::Mul(hn::Set(d, p.base[2]), nl);
    if (p.specular_on) {
      V hx = hn::Add(lx, vx), hy = hn::Add(ly, vy), hz = hn::Add(lz, vz);
      unitLanes(d, hx, hy, hz);
      const V dd = hn::Add(hn::Add(hn::Mul(ux, hx), hn::Mul(uy, hy)), hn::Mul(uz, hz));
      const V x = hn::IfThenElseZero(hn::Gt(dd, zero), dd);
      V rr = one, b = x;
      for (int k = p.shininess; k > 0; k >>= 1) {
        if (k & 1) rr = hn::Mul(rr, b);
        b = hn::Mul(b, b);
      }
      const V s = hn::IfThenElseZero(hn::Gt(x, zero), rr);
      t0 = hn::Add(t0, hn::Mul(hn::Set(d, p.specular[0]), s));
      t1 = hn::Add(t1, hn::Mul(hn::Set(d, p.specular[1]), s));
      t2 = hn::Add(t2, hn::Mul(hn::Set(d, p.specular[2]), s));
    }
    const auto lit = hn::Gt(nl, zero);
    o0 = hn::IfThenElse(lit, hn::Add(o0, hn::Mul(t0, hn::Set(d, L.color[0]))), o0);
    o1 = hn::IfThenElse(lit, hn::Add(o1, hn::Mul(t1, hn::Set(d, L.color[1]))), o1);
    o2 = hn::IfThenElse(lit, hn::Add(o2, hn::Mul(t2, hn::Set(d, L.color[2]))), o2);
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_RASTER_LIGHT_LANES_INL_H_

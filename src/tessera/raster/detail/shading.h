// Local illumination of the rasterizer — seed 004 "Shading" (ambient + diffuse + specular per
// light; flat = once per triangle, Gouraud = per vertex then interpolated, Phong = the normal
// interpolated and lit per pixel) with the Blinn-Phong half vector for the specular term.
// Straight-line float code, the same on every path (the project builds with -ffp-contract=off),
// so the same inputs give the same bytes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "tessera/core/vec.h"
#include "tessera/raster/detail/vertex_kernel.h"
#include "tessera/raster/pipeline.h"

namespace tessera {

struct ShadeContext {
  const RasterMaterial* material = nullptr;
  std::span<const RasterLight> lights;
  Vec3f ambient{0, 0, 0};
  Vec3f eye{0, 0, 0};
  Vec3f view_dir{0, 0, 1};  // orthographic: the direction of view
  bool perspective = true;
};

inline Vec3f normalizeOrZero(const Vec3f& v) {
  const float l2 = v.x * v.x + v.y * v.y + v.z * v.z;
  if (!(l2 > 0)) return {0, 0, 0};
  const float k = 1.0f / std::sqrt(l2);
  return {v.x * k, v.y * k, v.z * k};
}

inline float dot3(const Vec3f& a, const Vec3f& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// x^e for x in [0, 1], e ≥ 0: integer exponents up to 256 by repeated squaring (the kernels'
// function, so both paths agree), std::pow otherwise.
inline float specularPower(float x, float e) {
  if (x <= 0) return 0;
  if (e >= 0 && e <= 256 && float(int(e)) == e) return detail::kernelSpecularPower(x, int(e));
  return std::pow(x, e);
}

// Colour of world point p with unit normal n (zero normal: ambient only) for diffuse colour
// `base` (the material's, or textured).
inline Vec3f shadeWithBase(const ShadeContext& c, const Vec3f& p, const Vec3f& n,
                           const Vec3f& base) {
  const RasterMaterial& m = *c.material;
  Vec3f out{c.ambient.x * base.x, c.ambient.y * base.y, c.ambient.z * base.z};
  const Vec3f v = c.perspective ? normalizeOrZero(c.eye - p) : -c.view_dir;
  const bool specular =
      m.shininess > 0 && (m.specular.x > 0 || m.specular.y > 0 || m.specular.z > 0);
  for (const RasterLight& light : c.lights) {
    Vec3f l;
    if (light.type == LightType::kDirectional)
      l = -light.direction;
    else
      l = normalizeOrZero(light.position - p);
    const float nl = dot3(n, l);
    if (!(nl > 0)) continue;
    Vec3f term{base.x * nl, base.y * nl, base.z * nl};
    if (specular) {
      const Vec3f h = normalizeOrZero(l + v);
      const float s = specularPower(std::max(0.0f, dot3(n, h)), m.shininess);
      term = Vec3f{term.x + m.specular.x * s, term.y + m.specular.y * s, term.z + m.specular.z * s};
    }
    out = Vec3f{out.x + term.x * light.color.x, out.y + term.y * light.color.y,
                out.z + term.z * light.color.z};
  }
  return out;
}

inline Vec3f shade(const ShadeContext& c, const Vec3f& p, const Vec3f& n) {
  const Vec4f& b = c.material->base_color;
  return shadeWithBase(c, p, n, Vec3f{b.x, b.y, b.z});
}

// [0, 1] → 0..255, rounded; NaN → 0.
// Flat shading of the triangle with world corners w0, w1, w2: its face normal turned towards the
// eye (whichever winding the triangle shows), lit at the centroid. The rasterizer, the
// hidden-surface methods and the ray caster all shade flat triangles by this.
inline Vec3f shadeFlat(const ShadeContext& c, const Vec3f& w0, const Vec3f& w1, const Vec3f& w2) {
  const Vec3f n = normalizeOrZero(cross(w1 - w0, w2 - w0));
  const Vec3f centre = (w0 + w1 + w2) * (1.0f / 3.0f);
  const Vec3f to_eye = c.perspective ? c.eye - centre : -c.view_dir;
  return shade(c, centre, dot(n, to_eye) < 0 ? -n : n);
}

inline uint8_t toByte(float v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  return uint8_t(int(v * 255.0f + 0.5f));
}

}  // namespace tessera

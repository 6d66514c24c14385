// View frustum as up to six planes with inward unit normals, and the plane-at-a-time
// classification of bounding volumes against them — seed 002 §2 "Hierarchical culling"
// (plane-at-a-time culling) and seed 000 "Culling" (view-frustum culling of bounding volumes).
//
// A point X is inside the frustum when every plane has n·X − d ≥ 0 (the positive side of
// geometry/plane.h). A bounding volume is classified plane by plane:
//   sphere (c, ρ):  s = n·c − d;  s < −ρ → outside,  s ≥ ρ → inside,  else straddling.
//   box (centre c, half extent e):  the box's projected radius onto n is ρ = |n|·e
//       (= |n.x| e.x + |n.y| e.y + |n.z| e.z); the same three cases with that ρ. This is the
//       n-vertex/p-vertex test written without selecting the vertices: c ± ρ along n are exactly
//       the signed distances of the p- and n-vertex.
// "Outside one plane" proves the volume misses the frustum; "inside every plane" proves it is
// contained. Straddling several planes does not prove an intersection (the volume may sit
// outside a frustum corner) — the plane-at-a-time test is conservative, as the seed says.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "tessera/geometry/aabb.h"
#include "tessera/geometry/plane.h"
#include "tessera/geometry/sphere.h"

namespace tessera {

enum class PlaneSide : uint8_t { kOutside, kStraddling, kInside };

// Sphere against one plane. The caller handles empty spheres (radius < 0).
inline PlaneSide classify(const Plane& p, const Sphere& s) {
  float dist = dot(p.normal, s.center) - p.d;
  if (dist < -s.radius) return PlaneSide::kOutside;
  if (dist >= s.radius) return PlaneSide::kInside;
  return PlaneSide::kStraddling;
}

// Box against one plane by the centre-extent form of the n-/p-vertex test.
inline PlaneSide classify(const Plane& p, const Aabb& b) {
  Vec3f c = b.center();
  Vec3f e = b.extent() * 0.5f;
  float dist = dot(p.normal, c) - p.d;
  float rho = std::abs(p.normal.x) * e.x + std::abs(p.normal.y) * e.y + std::abs(p.normal.z) * e.z;
  if (dist < -rho) return PlaneSide::kOutside;
  if (dist >= rho) return PlaneSide::kInside;
  return PlaneSide::kStraddling;
}

struct Frustum {
  // The order Camera::frustum() fills them in; any order works for culling.
  enum PlaneIndex : uint32_t { kLeft, kRight, kBottom, kTop, kNear, kFar };
  static constexpr uint32_t kMaxPlanes = 6;

  std::array<Plane, kMaxPlanes> planes{};
  uint32_t count = 0;

  uint32_t allPlanesMask() const { return (1u << count) - 1u; }
  bool contains(const Vec3f& x) const {
    for (uint32_t i = 0; i < count; ++i)
      if (planes[i].signedDistance(x) < 0) return false;
    return true;
  }

  // Plane-at-a-time classification against the planes in `mask` (bit i = plane i). Returns
  // kOutside at the first plane the volume is outside of; otherwise kInside if the volume is
  // inside all planes in the mask and kStraddling if not. `straddled` (optional) receives the
  // planes of the mask the volume straddles.
  template <typename Volume>
  PlaneSide classify(const Volume& v, uint32_t mask, uint32_t* straddled = nullptr) const {
    uint32_t left = 0;
    for (uint32_t m = mask & allPlanesMask(); m != 0; m &= m - 1) {
      uint32_t i = static_cast<uint32_t>(__builtin_ctz(m));
      PlaneSide side = tessera::classify(planes[i], v);
      if (side == PlaneSide::kOutside) {
        if (straddled) *straddled = 0;
        return PlaneSide::kOutside;
      }
      if (side == PlaneSide::kStraddling) left |= 1u << i;
    }
    if (straddled) *straddled = left;
    return left == 0 ? PlaneSide::kInside : PlaneSide::kStraddling;
  }
  template <typename Volume>
  PlaneSide classify(const Volume& v) const {
    return classify(v, allPlanesMask());
  }
};

}  // namespace tessera

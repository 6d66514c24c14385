// Oriented bounding box: centre, three orthonormal axes and the half-extents along them — the
// box of seed 002 §10 (OBB trees) and §11 (separating axes). A point x is inside when
// |axis[i]·(x − center)| ≤ extent[i] for i = 0, 1, 2. Negative extents mean empty.
#pragma once

#include <cmath>

#include "tessera/core/mat.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"

namespace tessera {

template <typename T>
struct ObbT {
  Vec3<T> center{};
  Vec3<T> axis[3]{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // orthonormal, right-handed
  Vec3<T> extent{-1, -1, -1};                        // half-lengths along the axes

  static ObbT fromAabb(const AabbT<T>& b) {
    ObbT o;
    if (b.isEmpty()) return o;
    o.center = b.center();
    o.extent = b.extent() * T(0.5);
    return o;
  }
  bool isEmpty() const { return extent.x < 0 || extent.y < 0 || extent.z < 0; }
  // Box coordinates of a world point (along the axes, from the centre).
  Vec3<T> toLocal(const Vec3<T>& p) const {
    const Vec3<T> d = p - center;
    return {dot(axis[0], d), dot(axis[1], d), dot(axis[2], d)};
  }
  Vec3<T> toWorld(const Vec3<T>& local) const {
    return center + axis[0] * local.x + axis[1] * local.y + axis[2] * local.z;
  }
  bool contains(const Vec3<T>& p) const {
    const Vec3<T> q = toLocal(p);
    return std::abs(q.x) <= extent.x && std::abs(q.y) <= extent.y && std::abs(q.z) <= extent.z;
  }
  // Corner k: bit i of k set → +extent along axis i.
  Vec3<T> corner(int k) const {
    return toWorld({(k & 1) ? extent.x : -extent.x, (k & 2) ? extent.y : -extent.y,
                    (k & 4) ? extent.z : -extent.z});
  }
  // Half-width of the box's projection on direction d (scaled by |d|): Σ e_i |axis_i · d|.
  T projectedRadius(const Vec3<T>& d) const {
    return extent.x * std::abs(dot(axis[0], d)) + extent.y * std::abs(dot(axis[1], d)) +
           extent.z * std::abs(dot(axis[2], d));
  }
  // Rotation whose rows are the axes (world → box).
  Mat3<T> rotation() const { return Mat3<T>::fromRows(axis[0], axis[1], axis[2]); }
};

using Obb = ObbT<float>;
using Obbd = ObbT<double>;

}  // namespace tessera

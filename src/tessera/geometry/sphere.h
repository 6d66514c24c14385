// Bounding sphere (centre, radius). Radius < 0 means empty.
#pragma once

#include <algorithm>

#include "tessera/core/vec.h"

namespace tessera {

template <typename T>
struct SphereT {
  Vec3<T> center{};
  T radius = -1;

  bool isEmpty() const { return radius < 0; }
  bool contains(const Vec3<T>& p) const { return lengthSquared(p - center) <= radius * radius; }

  // Smallest sphere holding both: if one contains the other it is the answer; else the new
  // sphere spans the two far points along the line of centres.
  static SphereT merge(const SphereT& a, const SphereT& b) {
    if (a.isEmpty()) return b;
    if (b.isEmpty()) return a;
    Vec3<T> d = b.center - a.center;
    T dist = length(d);
    if (dist + b.radius <= a.radius) return a;
    if (dist + a.radius <= b.radius) return b;
    T r = (dist + a.radius + b.radius) / 2;
    Vec3<T> c = a.center + d * ((r - a.radius) / dist);
    return {c, r};
  }
};

using Sphere = SphereT<float>;
using Sphered = SphereT<double>;

}  // namespace tessera

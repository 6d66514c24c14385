// Bounding sphere (centre, radius). Radius < 0 means empty.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "tessera/core/vec.h"

namespace tessera {

template <typename T>
struct SphereT {
  Vec3<T> center{};
  T radius = -1;

  bool isEmpty() const { return radius < 0; }
  bool contains(const Vec3<T>& p) const { return lengthSquared(p - center) <= radius * radius; }

  // The sphere about the centre of the points' bounding box through the farthest point (empty
  // for no points), in O(n); its radius is at most √3 times the minimal one.
  static SphereT aroundBoxCentre(std::span<const Vec3<T>> points) {
    if (points.empty()) return {};
    Vec3<T> lo = points[0], hi = points[0];
    for (const Vec3<T>& p : points) lo = tessera::min(lo, p), hi = tessera::max(hi, p);
    const Vec3<T> c = (lo + hi) * T(0.5);
    T r2 = 0;
    for (const Vec3<T>& p : points) r2 = std::max(r2, lengthSquared(p - c));
    return {c, std::sqrt(r2)};
  }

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

// Axis-aligned bounding box. An empty box has min = +inf, max = −inf so that merging into it
// is the identity; `isEmpty` tells.
#pragma once

#include <limits>
#include <span>

#include "tessera/core/vec.h"

namespace tessera {

template <typename T>
struct AabbT {
  Vec3<T> min{std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(),
              std::numeric_limits<T>::infinity()};
  Vec3<T> max{-std::numeric_limits<T>::infinity(), -std::numeric_limits<T>::infinity(),
              -std::numeric_limits<T>::infinity()};

  static AabbT fromPoints(std::span<const Vec3<T>> points) {
    AabbT box;
    for (const auto& p : points) box.extend(p);
    return box;
  }
  bool isEmpty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  void extend(const Vec3<T>& p) {
    min = tessera::min(min, p);
    max = tessera::max(max, p);
  }
  void extend(const AabbT& b) {
    min = tessera::min(min, b.min);
    max = tessera::max(max, b.max);
  }
  Vec3<T> center() const { return (min + max) * T(0.5); }
  Vec3<T> extent() const { return max - min; }
  bool contains(const Vec3<T>& p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y && p.z >= min.z &&
           p.z <= max.z;
  }
  bool overlaps(const AabbT& b) const {
    return min.x <= b.max.x && b.min.x <= max.x && min.y <= b.max.y && b.min.y <= max.y &&
           min.z <= b.max.z && b.min.z <= max.z;
  }
  T surfaceArea() const {
    if (isEmpty()) return T(0);
    Vec3<T> e = extent();
    return 2 * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
  bool operator==(const AabbT&) const = default;
};

using Aabb = AabbT<float>;
using Aabbd = AabbT<double>;

}  // namespace tessera

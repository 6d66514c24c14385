// Capsule: the points within `radius` of a segment (a swept sphere).
#pragma once

#include "tessera/geometry/ray.h"

namespace tessera {

template <typename T>
struct CapsuleT {
  SegmentT<T> segment{};
  T radius = 0;
};

using Capsule = CapsuleT<float>;
using Capsuled = CapsuleT<double>;

}  // namespace tessera

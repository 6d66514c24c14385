// Placeholder translation unit so the geometry library has an object file; the primitives are
// header-only so far (intersection queries arrive with the collision issue).
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/plane.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/sphere.h"

namespace tessera {
template struct AabbT<float>;
template struct SphereT<float>;
template struct PlaneT<float>;
}  // namespace tessera

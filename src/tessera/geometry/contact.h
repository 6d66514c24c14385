// Contact of two overlapping solids — the result of the collision find queries of seed 002 §8
// ("the find query says where"), shared by intersect_linear.h (spheres, capsules, boxes,
// triangles) and separating_axis.h (boxes).
#pragma once

#include "tessera/core/vec.h"

namespace tessera {

// Contact of two overlapping solids A and B: `normal` is the unit direction from A towards B
// (moving B by normal·depth separates them, to touching), `depth` ≥ 0 the penetration, `point`
// the midpoint of the deepest points of A into B and of B into A. Those two deepest points lie
// on A's support plane along the normal, n·x = max_A n·x, and on B's support plane along −n,
// n·x = min_B n·x, which are `depth` apart; so the point is always on the mid-plane between
// them. Each query says which two points it takes.
template <typename T>
struct Contact {
  Vec3<T> point;
  Vec3<T> normal;
  T depth;
};

}  // namespace tessera

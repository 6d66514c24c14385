// Broad phase for many objects — seed 002 §9 ("the N-body problem": sort the bounding
// intervals along an axis and sweep, so only objects whose intervals overlap are paired).
// Sweep and prune on axis-aligned boxes: the boxes are sorted by their minimum along the axis
// of largest spread of the box centres, swept with an active list, and a pair is reported when
// the boxes overlap on all three axes (closed boxes: touching counts) and their collision
// groups allow it. O(n log n + k + s) for k reported pairs and s interval overlaps on the sweep
// axis.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "tessera/geometry/aabb.h"

namespace tessera {

// Collision filtering: objects a and b may collide when (group_a & mask_b) and
// (group_b & mask_a) are both non-zero. The default puts every object in group 1 and lets it
// collide with everything.
struct CollisionFilter {
  uint32_t group = 1;
  uint32_t mask = 0xffffffffu;
};

// Candidate pairs (i, j), i < j, sorted, of boxes that overlap and whose filters allow it.
// `filters` is empty (all collide) or one per box. Empty boxes never pair.
std::vector<std::pair<uint32_t, uint32_t>> sweepAndPrune(
    std::span<const Aabb> boxes, std::span<const CollisionFilter> filters = {});

}  // namespace tessera

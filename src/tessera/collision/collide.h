// One entry point for the narrow-phase queries between two posed meshes — the rigid-body API
// of issue 7: collide(a, pose_a, b, pose_b, options) → result, over the trees of obb_tree.h
// (seed 002 §10: OBB trees and their double recursion) and the estimate of penetration.h.
//
// The trees are immutable after their build and every query keeps its state on its own stack:
// any number of threads may query the same trees at once.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "tessera/collision/obb_tree.h"
#include "tessera/collision/penetration.h"

namespace tessera {

enum class CollideQuery : uint8_t {
  kBoolean,      // colliding only (stops at the first intersecting triangle pair)
  kContacts,     // colliding and every intersecting triangle pair
  kDistance,     // colliding and the minimum distance with witnesses (0 when colliding)
  kPenetration,  // colliding and the penetration-depth estimate
};

struct CollideOptions {
  CollideQuery query = CollideQuery::kBoolean;
};

struct CollideResult {
  bool colliding = false;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;  // kContacts: (a's, b's triangle), sorted
  TreeDistance distance;                             // kDistance
  Penetration penetration;                           // kPenetration
};

CollideResult collide(const ObbTree& a, const Pose& pose_a, const ObbTree& b, const Pose& pose_b,
                      const CollideOptions& options);

}  // namespace tessera

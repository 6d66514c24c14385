// See collide.h.
#include "tessera/collision/collide.h"

namespace tessera {

CollideResult collide(const ObbTree& a, const Pose& pose_a, const ObbTree& b, const Pose& pose_b,
                      const CollideOptions& options) {
  CollideResult r;
  switch (options.query) {
    case CollideQuery::kBoolean:
      r.colliding = collide(a, pose_a, b, pose_b);
      break;
    case CollideQuery::kContacts:
      r.pairs = contacts(a, pose_a, b, pose_b);
      r.colliding = !r.pairs.empty();
      break;
    case CollideQuery::kDistance:
      r.distance = minimumDistance(a, pose_a, b, pose_b);
      r.colliding = r.distance.distance == 0;
      break;
    case CollideQuery::kPenetration:
      r.penetration = penetration(a, pose_a, b, pose_b);
      r.colliding = r.penetration.colliding;
      break;
  }
  return r;
}

}  // namespace tessera

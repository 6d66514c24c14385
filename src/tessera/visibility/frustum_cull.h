// Hierarchical view-frustum culling over the pre-order scene arrays — seed 002 §2 "Hierarchical
// culling" and §4 (Spatial::OnDraw: plane-at-a-time culling, plane states turned off for the
// children of a node inside a plane), seed 000 "Hierarchical View Frustum Culling" (outside →
// stop, inside → render all leaves, intersecting → next level; test only planes intersecting the
// parent; frame-to-frame coherence: test first the plane that rejected the node last frame).
//
// Traversal. Slots are visited in pre-order with an explicit stack (no recursion). A node's
// world bound is tested against the planes still active (the plane mask); outside one plane →
// the subtree [slot, slot + subtree_size) is skipped in O(1). A plane the node is fully inside
// is cleared from the mask its descendants inherit, so a subtree inside every plane (mask 0) is
// walked linearly and its geometry leaves appended without a single plane test. The mask lives
// on the stack, one entry per depth at which it changed, and is restored when the subtree ends.
// Switch and LOD slots traverse only their active child (found by hopping over the earlier
// children's subtrees); the stack entry for that child resumes after the whole switch subtree.
//
// Exactness. If every interior bound contains its children's bounds, the result equals the
// per-leaf test of each (reachable) geometry leaf against all planes, and the mask of a visible
// leaf is exactly the set of planes its own bound straddles (a plane dropped above it is one the
// leaf is inside too). Empty bounds (radius < 0 / empty box) are rejected.
//
// Cost: O(visited nodes × active planes); no allocation once the VisibleSet has grown to the
// scene's visible size (its vectors and the traversal stack are reused across calls).
#pragma once

#include <cstdint>
#include <vector>

#include "tessera/geometry/frustum.h"
#include "tessera/scene/scene_arrays.h"

namespace tessera {

enum class CullBound : uint8_t { kSphere, kBox };

struct CullOptions {
  bool plane_masks = true;  // drop planes a parent is fully inside
  bool coherence = true;    // use the CullCoherence passed in (if any)
  CullBound bound = CullBound::kSphere;
};

struct CullStats {
  uint32_t nodes_visited =
      0;  // slots the traversal reached (tested or walked in an inside subtree)
  uint32_t planes_tested = 0;    // bound-versus-plane classifications
  uint32_t nodes_rejected = 0;   // subtree roots found outside a plane
  uint32_t accepted_inside = 0;  // subtree roots found inside every plane (mask became 0)
  uint32_t leaves_visible = 0;   // geometry leaves appended
};

class CullCoherence;
class VisibleSet;

// Culls `scene` against `frustum` into `out` (cleared first). `coherence` may be null.
void cullFrustum(const SceneArrays& scene, const Frustum& frustum, VisibleSet& out,
                 CullCoherence* coherence = nullptr, const CullOptions& options = {});

// The renderer's input: visible geometry leaves in pre-order, each with the planes it still
// straddles (bit i = frustum plane i; the renderer clips only against those; 0 = no clipping).
class VisibleSet {
 public:
  std::vector<uint32_t> slots;
  std::vector<NodeId> ids;
  std::vector<uint8_t> plane_masks;
  CullStats stats;

  size_t size() const { return slots.size(); }
  void clear();  // keeps capacity

 private:
  friend void cullFrustum(const SceneArrays&, const Frustum&, VisibleSet&, CullCoherence*,
                          const CullOptions&);
  struct StackEntry {
    uint32_t end;     // first slot after the range this entry covers
    uint32_t resume;  // where to continue once `end` is reached (> end after a switch's child)
    uint32_t mask;    // planes active inside the range
  };
  std::vector<StackEntry> stack_;
};

// Per-slot memory of the plane that rejected the slot in the previous cull (kNone if none).
// Owned by the caller, one per (scene, camera) pair; cullFrustum resizes it (and forgets
// everything) when the scene's slot count changes.
class CullCoherence {
 public:
  static constexpr uint8_t kNone = 0xff;
  void reset(size_t slot_count) { last_plane_.assign(slot_count, kNone); }
  size_t size() const { return last_plane_.size(); }
  uint8_t lastRejectingPlane(uint32_t slot) const { return last_plane_[slot]; }

 private:
  friend void cullFrustum(const SceneArrays&, const Frustum&, VisibleSet&, CullCoherence*,
                          const CullOptions&);
  std::vector<uint8_t> last_plane_;
};

}  // namespace tessera

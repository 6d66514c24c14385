// Hierarchical view-frustum culling with plane masks and frame-to-frame coherence — seed 002 §2,
// §4 (plane-at-a-time culling, plane states off for children), seed 000 "Hierarchical View
// Frustum Culling". See frustum_cull.h for the traversal and its exactness argument.
#include "tessera/visibility/frustum_cull.h"

#include "tessera/core/assert.h"

namespace tessera {

void VisibleSet::clear() {
  slots.clear();
  ids.clear();
  plane_masks.clear();
  stats = {};
}

namespace {

// One node's test against the planes of `mask`, the coherence hint first. Returns false if the
// node is outside a plane (and records that plane in `hint`); else true with `mask` reduced to
// the planes the node straddles (when masks are on).
template <typename Volume>
inline bool testNode(const Volume& v, const Frustum& fr, uint32_t& mask, uint8_t* hint,
                     bool plane_masks, uint32_t& planes_tested) {
  uint32_t todo = mask;
  uint32_t keep = mask;
  if (hint != nullptr && *hint < Frustum::kMaxPlanes && ((todo >> *hint) & 1u)) {
    uint32_t i = *hint;
    ++planes_tested;
    PlaneSide side = classify(fr.planes[i], v);
    if (side == PlaneSide::kOutside) return false;
    if (side == PlaneSide::kInside) keep &= ~(1u << i);
    todo &= ~(1u << i);
  }
  for (; todo != 0; todo &= todo - 1) {
    uint32_t i = static_cast<uint32_t>(__builtin_ctz(todo));
    ++planes_tested;
    PlaneSide side = classify(fr.planes[i], v);
    if (side == PlaneSide::kOutside) {
      if (hint != nullptr) *hint = static_cast<uint8_t>(i);
      return false;
    }
    if (side == PlaneSide::kInside) keep &= ~(1u << i);
  }
  if (plane_masks) mask = keep;
  return true;
}

template <CullBound kBound>
void cullImpl(const SceneArrays& sc, const Frustum& fr, uint8_t* coherence, bool plane_masks,
              std::vector<uint32_t>& slots, std::vector<NodeId>& ids, std::vector<uint8_t>& masks,
              CullStats& st, auto& stack) {
  const uint32_t n = static_cast<uint32_t>(sc.size());
  const NodeKind* kind = sc.kind.data();
  const uint32_t* size = sc.subtree_size.data();
  const NodeId* id = sc.id.data();
  const Sphere* sphere = sc.world_sphere.data();
  const Aabb* box = sc.world_box.data();

  auto isEmpty = [&](uint32_t s) {
    if constexpr (kBound == CullBound::kSphere) {
      return sphere[s].radius < 0;
    } else {
      return box[s].isEmpty();
    }
  };

  if (stack.size() < 16) stack.resize(16);
  uint32_t sp = 0;
  auto push = [&](uint32_t end, uint32_t resume, uint32_t mask) {
    if (sp == stack.size()) stack.resize(stack.size() * 2);
    stack[sp++] = {end, resume, mask};
  };
  push(n, n, fr.allPlanesMask());

  uint32_t visited = 0, planes = 0, rejected = 0, inside = 0;
  uint32_t slot = 0;
  for (;;) {
    while (slot >= stack[sp - 1].end) {
      slot = stack[sp - 1].resume;
      if (--sp == 0) break;
    }
    if (sp == 0) break;
    const uint32_t parent_mask = stack[sp - 1].mask;
    const uint32_t sub = size[slot];
    ++visited;
    uint32_t mask = parent_mask;
    if (mask != 0) {
      if (isEmpty(slot)) {
        ++rejected;
        slot += sub;
        continue;
      }
      uint8_t* hint = coherence != nullptr ? coherence + slot : nullptr;
      bool keep;
      if constexpr (kBound == CullBound::kSphere) {
        keep = testNode(sphere[slot], fr, mask, hint, plane_masks, planes);
      } else {
        keep = testNode(box[slot], fr, mask, hint, plane_masks, planes);
      }
      if (!keep) {
        ++rejected;
        slot += sub;
        continue;
      }
      if (mask == 0) ++inside;
    }
    const NodeKind k = kind[slot];
    if (k == NodeKind::kSwitch || k == NodeKind::kLod) {
      uint32_t active = sc.active_child[slot];
      uint32_t end = slot + sub;
      uint32_t c = slot + 1;
      for (uint32_t i = 0; i < active && c < end; ++i) c += size[c];
      if (active == kNoSlot || c >= end) {
        slot = end;
        continue;
      }
      push(c + size[c], end, mask);
      slot = c;
      continue;
    }
    if (k == NodeKind::kGeometry && !(parent_mask == 0 && isEmpty(slot))) {
      slots.push_back(slot);
      ids.push_back(id[slot]);
      masks.push_back(static_cast<uint8_t>(mask));
    }
    if (mask != parent_mask && sub > 1) push(slot + sub, slot + sub, mask);
    ++slot;
  }
  st.nodes_visited = visited;
  st.planes_tested = planes;
  st.nodes_rejected = rejected;
  st.accepted_inside = inside;
  st.leaves_visible = static_cast<uint32_t>(slots.size());
}

}  // namespace

void cullFrustum(const SceneArrays& scene, const Frustum& frustum, VisibleSet& out,
                 CullCoherence* coherence, const CullOptions& options) {
  out.clear();
  const size_t n = scene.size();
  if (n == 0) return;  // (a frustum with no planes accepts every reachable leaf)
  TESSERA_ASSERT(
      scene.subtree_size.size() == n && scene.kind.size() == n && scene.active_child.size() == n,
      "cullFrustum: SceneArrays spans must all have size() entries");
  TESSERA_ASSERT(options.bound == CullBound::kSphere ? scene.world_sphere.size() == n
                                                     : scene.world_box.size() == n,
                 "cullFrustum: the chosen bound array must have size() entries");
  TESSERA_ASSERT(scene.subtree_size[0] == n, "cullFrustum: slot 0 must be the root of all slots");
  uint8_t* hint = nullptr;
  if (coherence != nullptr && options.coherence) {
    if (coherence->size() != n) coherence->reset(n);
    hint = coherence->last_plane_.data();
  }
  if (options.bound == CullBound::kSphere) {
    cullImpl<CullBound::kSphere>(scene, frustum, hint, options.plane_masks, out.slots, out.ids,
                                 out.plane_masks, out.stats, out.stack_);
  } else {
    cullImpl<CullBound::kBox>(scene, frustum, hint, options.plane_masks, out.slots, out.ids,
                              out.plane_masks, out.stats, out.stack_);
  }
}

}  // namespace tessera

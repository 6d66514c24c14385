// The scene hierarchy — seed 002 §2–4 "Scene graph management" (UpdateGS: transforms down,
// bounds up, minimal set of update roots; UpdateRS: render state push/pop; controllers) and
// seed 000 "Scene graphs". See scene.h for the layout and the rules.
//
// Two representations are kept:
//  - per node id (cold, authoritative for topology): parent, first/last child, siblings, the
//    slot, the name, the state-attachment index. Edits change these links in O(1).
//  - per slot (hot, pre-order): everything the passes read. A re-layout walks the links once
//    (explicit stack) and gathers every per-slot array into the new order, O(n).
// Inside a batch a new node gets a slot at the end of the arrays (order not pre-order yet), so
// setters and queries keep working; the re-layout happens at the outermost endEdit().
#include "tessera/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "tessera/core/parallel.h"

namespace tessera {

namespace {

constexpr uint8_t kDirtyTransform = 1;  // the subtree's world transforms must be recomputed
constexpr uint8_t kDirtyBound = 2;      // this node's bounds (and its ancestors') must be
constexpr uint8_t kPending = 4;         // marked for the children-first bound pass
static_assert((kDirtyTransform | kDirtyBound | kPending) < 8, "the flag scan reads the low 3 bits");

bool canHaveChildren(NodeKind k) {
  return k == NodeKind::kGroup || k == NodeKind::kSwitch || k == NodeKind::kLod ||
         k == NodeKind::kBillboard;
}

const char* kindName(NodeKind k) {
  switch (k) {
    case NodeKind::kGroup:
      return "group";
    case NodeKind::kGeometry:
      return "geometry";
    case NodeKind::kSwitch:
      return "switch";
    case NodeKind::kLod:
      return "lod";
    case NodeKind::kBillboard:
      return "billboard";
    case NodeKind::kLight:
      return "light";
    case NodeKind::kCamera:
      return "camera";
  }
  return "?";
}

// The first slot in [s, end) whose flag byte is non-zero, or end: eight bytes at a time (the
// flags use the low 3 bits), so clean stretches of the arrays cost almost nothing.
uint32_t nextFlagged(const uint8_t* d, uint32_t s, uint32_t end) {
  while (s + 8 <= end) {
    uint64_t word;
    std::memcpy(&word, d + s, 8);
    const uint64_t nonzero = (word | word >> 1 | word >> 2) & 0x0101010101010101ull;
    if (nonzero != 0) return s + uint32_t(__builtin_ctzll(nonzero)) / 8;
    s += 8;
  }
  while (s < end && d[s] == 0) ++s;
  return s;
}

// Straight-line code: setLocal runs it per call and the generic Vec3 helpers were a fifth of
// the dirty-update benchmark (perf). Any non-finite value makes `poison` NaN (x·0 is NaN for
// ±inf and NaN), so the common case is one branch.
Status checkTransform(const Transform& t) {
  const Mat3f& r = t.rotation;
  const Vec3f &r0 = r.m[0], &r1 = r.m[1], &r2 = r.m[2];
  const float poison = (t.translation.x + t.translation.y + t.translation.z + r0.x + r0.y + r0.z +
                        r1.x + r1.y + r1.z + r2.x + r2.y + r2.z + t.scale) *
                       0.0f;
  if (poison != 0.0f || !(t.scale > 0)) {
    if (!std::isfinite(t.scale) || !(t.scale > 0))
      return Status::errorf("transform scale {} is not finite and positive", t.scale);
    if (!isFinite(t.translation)) return Status::error("transform translation is not finite");
    if (!isFinite(r0) || !isFinite(r1) || !isFinite(r2))
      return Status::error("transform rotation is not finite");
    // All finite: the sum overflowed (huge translation); the checks below decide.
  }
  // Columns orthonormal (RᵀR = I) and det +1: anything else is shear, non-uniform scale or a
  // reflection, which a ⟨sR∣T⟩ node transform does not represent.
  constexpr float kTol = 1e-3f;
  const float d00 = r0.x * r0.x + r1.x * r1.x + r2.x * r2.x;
  const float d11 = r0.y * r0.y + r1.y * r1.y + r2.y * r2.y;
  const float d22 = r0.z * r0.z + r1.z * r1.z + r2.z * r2.z;
  const float d01 = r0.x * r0.y + r1.x * r1.y + r2.x * r2.y;
  const float d02 = r0.x * r0.z + r1.x * r1.z + r2.x * r2.z;
  const float d12 = r0.y * r0.z + r1.y * r1.z + r2.y * r2.z;
  const float err = std::max(std::max(std::max(std::abs(d00 - 1), std::abs(d11 - 1)),
                                      std::max(std::abs(d22 - 1), std::abs(d01))),
                             std::max(std::abs(d02), std::abs(d12)));
  if (err > kTol)
    return Status::errorf(
        "transform rotation is not orthonormal (error {}): non-uniform scale and shear are not "
        "supported in node transforms",
        err);
  const float det = r0.x * (r1.y * r2.z - r1.z * r2.y) - r0.y * (r1.x * r2.z - r1.z * r2.x) +
                    r0.z * (r1.x * r2.y - r1.y * r2.x);
  if (det < 0) return Status::error("transform rotation is a reflection (det < 0)");
  return Status::ok();
}

// Straight-line component arithmetic for the hot pass: the generic Vec3 operators loop over an
// index (operator[] is a ternary chain) and GCC -O2 does not inline them all (perf showed
// out-of-line dot() calls).
#define TESSERA_HOT [[gnu::always_inline]] inline
TESSERA_HOT Vec3f mulAdd(const Mat3f& r, const Vec3f& v, float s, const Vec3f& t) {
  const Vec3f& r0 = r.m[0];
  const Vec3f& r1 = r.m[1];
  const Vec3f& r2 = r.m[2];
  return {(r0.x * v.x + r0.y * v.y + r0.z * v.z) * s + t.x,
          (r1.x * v.x + r1.y * v.y + r1.z * v.z) * s + t.y,
          (r2.x * v.x + r2.y * v.y + r2.z * v.z) * s + t.z};
}

// Leaf bounds: sphere (c, r) → (sRc + T, s r); box centre → sRc + T, half-extent → |sR| e.
TESSERA_HOT void leafBounds(const Transform& w, const Sphere& ms, const Aabb& mb, Sphere& ws,
                            Aabb& wb) {
  if (ms.radius < 0) {
    ws = Sphere{};
  } else {
    ws.center = mulAdd(w.rotation, ms.center, w.scale, w.translation);
    ws.radius = ms.radius * w.scale;
  }
  if (mb.min.x > mb.max.x) {
    wb = Aabb{};
    return;
  }
  const Vec3f mc{(mb.min.x + mb.max.x) * 0.5f, (mb.min.y + mb.max.y) * 0.5f,
                 (mb.min.z + mb.max.z) * 0.5f};
  const Vec3f c = mulAdd(w.rotation, mc, w.scale, w.translation);
  const float h = 0.5f * w.scale;
  const Vec3f e{(mb.max.x - mb.min.x) * h, (mb.max.y - mb.min.y) * h, (mb.max.z - mb.min.z) * h};
  const Vec3f& r0 = w.rotation.m[0];
  const Vec3f& r1 = w.rotation.m[1];
  const Vec3f& r2 = w.rotation.m[2];
  const float ex = std::abs(r0.x) * e.x + std::abs(r0.y) * e.y + std::abs(r0.z) * e.z;
  const float ey = std::abs(r1.x) * e.x + std::abs(r1.y) * e.y + std::abs(r1.z) * e.z;
  const float ez = std::abs(r2.x) * e.x + std::abs(r2.y) * e.y + std::abs(r2.z) * e.z;
  wb.min = Vec3f{c.x - ex, c.y - ey, c.z - ez};
  wb.max = Vec3f{c.x + ex, c.y + ey, c.z + ez};
}

// out = a ∘ b = ⟨sa sb Ra Rb ∣ sa Ra Tb + Ta⟩, written out on the row members so the hot pass
// gets straight-line code (the generic Mat3 product indexes rows and columns in loops).
TESSERA_HOT void compose(const Transform& a, const Transform& b, Transform& out) {
  const Vec3f& b0 = b.rotation.m[0];
  const Vec3f& b1 = b.rotation.m[1];
  const Vec3f& b2 = b.rotation.m[2];
  Mat3f r;
  for (int i = 0; i < 3; ++i) {
    const Vec3f& ai = a.rotation.m[i];
    r.m[i] = Vec3f{ai.x * b0.x + ai.y * b1.x + ai.z * b2.x, ai.x * b0.y + ai.y * b1.y + ai.z * b2.y,
                   ai.x * b0.z + ai.y * b1.z + ai.z * b2.z};
  }
  out.translation = mulAdd(a.rotation, b.translation, a.scale, a.translation);
  out.rotation = r;
  out.scale = a.scale * b.scale;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct Scene::Impl {
  // Resources.
  std::vector<MeshResource> meshes;
  std::vector<Material> materials;
  std::vector<Image> textures;

  // Per id.
  std::vector<uint32_t> slot_of;  // kNoSlot when removed
  std::vector<NodeId> parent_id, first_child, last_child, next_sibling, prev_sibling;
  std::vector<std::string> names;
  std::vector<uint32_t> attach_index;  // into `attachments`, or kNoSlot
  size_t live = 0;

  // Per slot.
  std::vector<NodeId> id;
  std::vector<uint32_t> parent, subtree_size, active_child, payload;
  std::vector<NodeKind> kind;
  std::vector<Transform> local, world;
  std::vector<Sphere> world_sphere;
  std::vector<Aabb> world_box;
  // Model bound of a slot as an index into `model_bounds` (0 = none, m + 1 = mesh m): instances
  // share one entry, so the update pass reads one hot table instead of 40 bytes per slot.
  std::vector<uint32_t> model_bound;
  struct ModelBound {
    Sphere sphere;
    Aabb box;
  };
  std::vector<ModelBound> model_bounds{ModelBound{}};
  // Scratch of the geometric pass.
  std::vector<uint32_t> leaf_list, pending, level, level_start, by_level;
  std::vector<uint8_t> dirty;
  std::vector<EffectiveState> effective;

  // Kind payloads (indexed by `payload`; entries of removed nodes are left unused).
  struct GeometryPayload {
    MeshHandle mesh;
    MaterialHandle material;
  };
  std::vector<GeometryPayload> geometries;
  std::vector<LodParams> lods;
  std::vector<BillboardParams> billboards;
  std::vector<Mat3f> facing;  // per billboard payload
  std::vector<Light> lights;
  std::vector<CameraNodeParams> cameras;
  std::vector<NodeId> lod_nodes, billboard_nodes;

  // Render state.
  std::vector<StateAttachments> attachments;
  std::vector<NodeId> light_pool;
  bool rs_dirty = true;

  // Controllers.
  struct ControllerEntry {
    NodeId node;
    std::unique_ptr<Controller> controller;  // null once removed
  };
  std::vector<ControllerEntry> controllers;
  size_t controller_live = 0;

  int edit_depth = 0;
  bool layout_dirty = false;
  UpdateStats stats;

  bool live_id(NodeId n) const { return n.value < slot_of.size() && slot_of[n.value] != kNoSlot; }
  uint32_t slot(NodeId n) const { return slot_of[n.value]; }

  // Appends a node with its slot at the end of the arrays and links it as the last child.
  NodeId newNode(NodeId par, NodeKind k, uint32_t pay, const Transform& t, std::string_view nm) {
    NodeId n{uint32_t(slot_of.size())};
    uint32_t s = uint32_t(id.size());
    slot_of.push_back(s);
    parent_id.push_back(par);
    first_child.push_back({});
    last_child.push_back({});
    next_sibling.push_back({});
    prev_sibling.push_back({});
    names.emplace_back(nm);
    attach_index.push_back(kNoSlot);
    ++live;
    if (par.valid()) link(n, par);

    id.push_back(n);
    parent.push_back(par.valid() ? slot(par) : kNoSlot);
    subtree_size.push_back(1);
    active_child.push_back(k == NodeKind::kSwitch ? 0 : kNoSlot);
    payload.push_back(pay);
    kind.push_back(k);
    local.push_back(t);
    world.push_back(t);
    world_sphere.push_back({});
    world_box.push_back({});
    model_bound.push_back(k == NodeKind::kGeometry ? geometries[pay].mesh.index + 1 : 0);
    dirty.push_back(kDirtyTransform);
    rs_dirty = true;
    return n;
  }

  void link(NodeId n, NodeId par) {
    parent_id[n.value] = par;
    prev_sibling[n.value] = last_child[par.value];
    next_sibling[n.value] = {};
    if (last_child[par.value].valid())
      next_sibling[last_child[par.value].value] = n;
    else
      first_child[par.value] = n;
    last_child[par.value] = n;
  }
  void unlink(NodeId n) {
    NodeId par = parent_id[n.value];
    NodeId p = prev_sibling[n.value], q = next_sibling[n.value];
    if (p.valid())
      next_sibling[p.value] = q;
    else
      first_child[par.value] = q;
    if (q.valid())
      prev_sibling[q.value] = p;
    else
      last_child[par.value] = p;
    prev_sibling[n.value] = next_sibling[n.value] = {};
    parent_id[n.value] = {};
  }

  // After a topology edit: outside a batch re-lay out now, inside one later.
  void edited() {
    layout_dirty = true;
    rs_dirty = true;
    if (edit_depth == 0) relayout();
  }

  template <typename T>
  static void gather(std::vector<T>& v, const std::vector<uint32_t>& old_slot) {
    std::vector<T> out;
    out.reserve(old_slot.size());
    for (uint32_t s : old_slot) out.push_back(std::move(v[s]));
    v = std::move(out);
  }

  // O(n): pre-order walk of the links with an explicit stack, then gather every slot array.
  void relayout() {
    std::vector<uint32_t> old_slot;
    old_slot.reserve(live);
    std::vector<NodeId> stack{NodeId{0}};
    while (!stack.empty()) {
      NodeId n = stack.back();
      stack.pop_back();
      old_slot.push_back(slot_of[n.value]);
      for (NodeId c = last_child[n.value]; c.valid(); c = prev_sibling[c.value]) stack.push_back(c);
    }
    gather(id, old_slot);
    gather(active_child, old_slot);
    gather(payload, old_slot);
    gather(kind, old_slot);
    gather(local, old_slot);
    gather(world, old_slot);
    gather(world_sphere, old_slot);
    gather(world_box, old_slot);
    gather(model_bound, old_slot);
    gather(dirty, old_slot);
    const uint32_t n = uint32_t(old_slot.size());
    for (uint32_t s = 0; s < n; ++s) slot_of[id[s].value] = s;
    parent.assign(n, kNoSlot);
    subtree_size.assign(n, 1);
    for (uint32_t s = 1; s < n; ++s) parent[s] = slot_of[parent_id[id[s].value].value];
    for (uint32_t s = n; s-- > 1;) subtree_size[parent[s]] += subtree_size[s];
    // A switch or LOD whose active child was removed shows none.
    for (uint32_t s = 0; s < n; ++s) {
      if (kind[s] != NodeKind::kSwitch && kind[s] != NodeKind::kLod) continue;
      if (active_child[s] != kNoSlot && active_child[s] >= childCount(s)) active_child[s] = kNoSlot;
    }
    effective.clear();
    layout_dirty = false;
    rs_dirty = true;
  }

  uint32_t childCount(uint32_t s) const {
    uint32_t count = 0;
    for (uint32_t c = s + 1, end = s + subtree_size[s]; c < end; c += subtree_size[c]) ++count;
    return count;
  }

  void markTransform(uint32_t s) { dirty[s] |= kDirtyTransform; }

  // --- The geometric pass (UpdateGS without the controllers). ---
  TESSERA_HOT void computeWorld(uint32_t s) {
    uint32_t p = parent[s];
    if (p == kNoSlot)
      world[s] = local[s];
    else
      compose(world[p], local[s], world[s]);
    if (kind[s] == NodeKind::kBillboard) world[s].rotation = world[s].rotation * facing[payload[s]];
  }
  // Children that are all leaves sit in consecutive slots: independent loads, several
  // accumulators, no walk by subtree size (the common case under transform nodes).
  void leafChildrenBounds(uint32_t s, uint32_t end) {
    const Aabb* b = world_box.data();
    float x0 = b[s + 1].min.x, y0 = b[s + 1].min.y, z0 = b[s + 1].min.z;
    float x1 = b[s + 1].max.x, y1 = b[s + 1].max.y, z1 = b[s + 1].max.z;
    for (uint32_t c = s + 2; c < end; ++c) {
      x0 = std::min(x0, b[c].min.x);
      y0 = std::min(y0, b[c].min.y);
      z0 = std::min(z0, b[c].min.z);
      x1 = std::max(x1, b[c].max.x);
      y1 = std::max(y1, b[c].max.y);
      z1 = std::max(z1, b[c].max.z);
    }
    const Aabb box{Vec3f{x0, y0, z0}, Vec3f{x1, y1, z1}};
    world_box[s] = box;
    if (box.isEmpty()) {
      world_sphere[s] = Sphere{};
      return;
    }
    const Vec3f centre = box.center();
    const Sphere* sp = world_sphere.data();
    float r0 = 0, r1 = 0;  // two chains so the square roots overlap
    uint32_t c = s + 1;
    for (; c + 1 < end; c += 2) {
      const Sphere &a = sp[c], &b2 = sp[c + 1];
      const float ax = a.center.x - centre.x, ay = a.center.y - centre.y,
                  az = a.center.z - centre.z;
      const float bx = b2.center.x - centre.x, by = b2.center.y - centre.y,
                  bz = b2.center.z - centre.z;
      const float ra = std::sqrt(ax * ax + ay * ay + az * az) + a.radius;
      const float rb = std::sqrt(bx * bx + by * by + bz * bz) + b2.radius;
      if (a.radius >= 0) r0 = std::max(r0, ra);
      if (b2.radius >= 0) r1 = std::max(r1, rb);
    }
    if (c < end) {
      const Sphere& a = sp[c];
      const float ax = a.center.x - centre.x, ay = a.center.y - centre.y,
                  az = a.center.z - centre.z;
      if (a.radius >= 0) r0 = std::max(r0, std::sqrt(ax * ax + ay * ay + az * az) + a.radius);
    }
    world_sphere[s] = Sphere{centre, std::max(r0, r1)};
  }
  void interiorBounds(uint32_t s) {
    const uint32_t end = s + subtree_size[s];
    {
      uint32_t all_leaves = 1;
      for (uint32_t c = s + 1; c < end; ++c) all_leaves &= uint32_t(subtree_size[c] == 1);
      if (all_leaves) return leafChildrenBounds(s, end);
    }
    Aabb box;
    for (uint32_t c = s + 1; c < end; c += subtree_size[c]) {
      const Aabb& b = world_box[c];
      box.min = Vec3f{std::min(box.min.x, b.min.x), std::min(box.min.y, b.min.y),
                      std::min(box.min.z, b.min.z)};
      box.max = Vec3f{std::max(box.max.x, b.max.x), std::max(box.max.y, b.max.y),
                      std::max(box.max.z, b.max.z)};
    }
    world_box[s] = box;
    if (box.isEmpty()) {
      world_sphere[s] = Sphere{};
      return;
    }
    // Centre of the merged box; radius reaches the far side of every child sphere.
    Vec3f centre = box.center();
    float r = 0;
    for (uint32_t c = s + 1; c < end; c += subtree_size[c]) {
      const Sphere& cs = world_sphere[c];
      const float dx = cs.center.x - centre.x, dy = cs.center.y - centre.y,
                  dz = cs.center.z - centre.z;
      if (cs.radius >= 0) r = std::max(r, std::sqrt(dx * dx + dy * dy + dz * dz) + cs.radius);
    }
    world_sphere[s] = Sphere{centre, r};
  }
  TESSERA_HOT void leaf(uint32_t s) {
    const ModelBound& m = model_bounds[model_bound[s]];
    leafBounds(world[s], m.sphere, m.box, world_sphere[s], world_box[s]);
  }
  void bounds(uint32_t s) {
    if (subtree_size[s] > 1)
      interiorBounds(s);
    else
      leaf(s);
  }

  static constexpr size_t kLeafGrain = 2048;  // leaves per parallel chunk
  static constexpr size_t kNodeGrain = 64;    // interior nodes per parallel chunk

  void updateLeaves(size_t begin, size_t end) {
    constexpr size_t kAhead = 8;
    for (size_t i = begin; i < end; ++i) {
      if (i + kAhead < end) {
        const uint32_t a = leaf_list[i + kAhead];
        __builtin_prefetch(&local[a]);
        __builtin_prefetch(&world[a], 1);
        __builtin_prefetch(&world_sphere[a], 1);
        __builtin_prefetch(&world_box[a], 1);
        __builtin_prefetch(&parent[a]);
        __builtin_prefetch(&model_bound[a]);
      }
      const uint32_t k = leaf_list[i];
      computeWorld(k);
      leaf(k);
    }
  }

  // The children-first bound pass over the slots flagged kPending in [lo, hi]; clears the flags
  // and returns how many bounds it recomputed. Every ancestor of a pending slot is pending, so
  // the pending slots form a tree: its levels (pending ancestors counted) are independent, and
  // each level, deepest first, is split over threads in fixed chunks — the same result on any
  // thread count, as every bound is computed from its children alone.
  uint32_t pendingBounds(uint32_t lo, uint32_t hi) {
    uint8_t* d = dirty.data();
    pending.clear();
    for (uint32_t k = nextFlagged(d, lo, hi + 1); k <= hi; k = nextFlagged(d, k + 1, hi + 1)) {
      if (d[k] & kPending) {
        d[k] = 0;
        pending.push_back(k);
      }
    }
    const uint32_t count = uint32_t(pending.size());
    size_t children = 0;  // work estimate: slots below the pending nodes, at most n
    if (count > kNodeGrain) children = subtree_size[pending.front()];
    if (count <= kNodeGrain || children < 4 * kLeafGrain) {
      for (uint32_t i = count; i-- > 0;) bounds(pending[i]);
      return count;
    }
    // Level of each pending slot (pending order is pre-order, so parents come first).
    level.resize(id.size());
    uint32_t deepest = 0;
    for (uint32_t k : pending) {
      const uint32_t p = parent[k];
      level[k] = p == kNoSlot || p < lo ? 0 : level[p] + 1;
      deepest = std::max(deepest, level[k]);
    }
    // Counting sort by level (stable: slot order within a level).
    level_start.assign(deepest + 2, 0);
    for (uint32_t k : pending) ++level_start[level[k] + 1];
    for (uint32_t l = 0; l <= deepest; ++l) level_start[l + 1] += level_start[l];
    by_level.resize(count);
    {
      std::vector<uint32_t> fill(level_start.begin(), level_start.end() - 1);
      for (uint32_t k : pending) by_level[fill[level[k]]++] = k;
    }
    for (uint32_t l = deepest + 1; l-- > 0;) {
      const uint32_t b = level_start[l], e = level_start[l + 1];
      parallelFor(e - b, kNodeGrain, [&](size_t i0, size_t i1) {
        for (size_t i = i0; i < i1; ++i) bounds(by_level[b + i]);
      });
    }
    return count;
  }

  void geometricPass() {
    if (layout_dirty) relayout();
    const uint32_t n = uint32_t(id.size());
    uint8_t* d = dirty.data();
    uint32_t roots = 0, transforms = 0, bound_count = 0;
    uint32_t lo = n, hi = 0;  // range of pending slots
    auto markAncestors = [&](uint32_t s) {
      for (uint32_t p = parent[s]; p != kNoSlot && !(d[p] & kPending); p = parent[p]) {
        d[p] |= kPending;
        lo = std::min(lo, p);
        hi = std::max(hi, p);
      }
    };
    // Forward: transforms down, from each update root over its whole slot range.
    uint32_t s = 0;
    while ((s = nextFlagged(d, s, n)) < n) {
      const uint8_t f = d[s];
      if ((f & kDirtyTransform) && subtree_size[s] == 1) {
        // A dirty leaf whose parent is clean: deferred to the prefetching loop below (its
        // parent's world is current, as any dirty ancestor's range would have covered it).
        ++roots;
        leaf_list.push_back(s);
        d[s] = 0;
        markAncestors(s);
        ++s;
      } else if (f & kDirtyTransform) {
        ++roots;
        const uint32_t end = s + subtree_size[s];
        transforms += end - s;
        for (uint32_t k = s; k < end; ++k) {
          computeWorld(k);
          if (subtree_size[k] == 1) {
            leaf(k);
            ++bound_count;
            d[k] = 0;
          } else {
            d[k] = kPending;
            lo = std::min(lo, k);
            hi = std::max(hi, k);
          }
        }
        markAncestors(s);
        s = end;
      } else if (f & kDirtyBound) {
        d[s] = kPending;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
        markAncestors(s);
        ++s;
      } else {
        ++s;
      }
    }
    // The lone dirty leaves, scattered over the arrays: prefetch a few ahead so that the cache
    // misses overlap (the scattered slots defeat the hardware prefetcher). Each leaf writes its
    // own slots only, so fixed chunks on any number of threads give the same arrays.
    {
      const size_t m = leaf_list.size();
      parallelFor(m, kLeafGrain, [&](size_t begin, size_t end) { updateLeaves(begin, end); });
      transforms += uint32_t(m);
      bound_count += uint32_t(m);
      leaf_list.clear();
    }
    // Bounds up, children before parents, only the pending slots.
    if (lo <= hi) bound_count += pendingBounds(lo, hi);
    stats.update_roots = roots;
    stats.transforms_recomputed = transforms;
    stats.bounds_recomputed = bound_count;
  }

  // --- The render-state pass (UpdateRS). In pre-order the parent slot has been done, and its
  // effective state is exactly the top of the seed's push/pop stack when the node is visited. ---
  void renderStatePass() {
    if (layout_dirty) relayout();
    const uint32_t n = uint32_t(id.size());
    effective.assign(n, EffectiveState{});
    light_pool.clear();
    for (uint32_t s = 0; s < n; ++s) {
      EffectiveState st = parent[s] == kNoSlot ? EffectiveState{} : effective[parent[s]];
      uint32_t ai = attach_index[id[s].value];
      if (ai != kNoSlot) {
        const StateAttachments& a = attachments[ai];
        if (a.has(StateType::kMaterial)) st.material = a.material;
        if (a.has(StateType::kTexture)) st.texture = a.texture;
        if (a.has(StateType::kCullMode)) st.cull_mode = a.cull_mode;
        if (a.has(StateType::kDepthTest)) st.depth_test = a.depth_test;
        if (a.has(StateType::kWireframe)) st.wireframe = a.wireframe;
        if (a.has(StateType::kShading)) st.shading = a.shading;
        if (a.has(StateType::kLights) && !a.lights.empty()) {
          uint32_t begin = uint32_t(light_pool.size());
          for (uint32_t i = 0; i < st.light_count; ++i)
            light_pool.push_back(light_pool[st.light_begin + i]);
          for (NodeId l : a.lights) {
            if (!live_id(l)) continue;
            auto first = light_pool.begin() + begin;
            if (std::find(first, light_pool.end(), l) == light_pool.end()) light_pool.push_back(l);
          }
          st.light_begin = begin;
          st.light_count = uint32_t(light_pool.size()) - begin;
        }
      }
      // Interior nodes carry the inherited attachments only; a geometry leaf resolves them
      // against its own material (nothing inherits from a leaf).
      if (kind[s] == NodeKind::kGeometry) {
        if (!st.material.valid()) st.material = geometries[payload[s]].material;
        if (!st.texture.valid() && st.material.valid())
          st.texture = materials[st.material.index].texture;
      }
      effective[s] = st;
    }
    rs_dirty = false;
  }

  // Finishes an add: O(depth) subtree-size fix-up on the append path, else a re-layout (or a
  // deferred one inside a batch).
  void finishAdd(bool append, uint32_t parent_slot) {
    if (append) {
      for (uint32_t p = parent_slot; p != kNoSlot; p = parent[p]) ++subtree_size[p];
      rs_dirty = true;
    } else {
      edited();
    }
  }

  StateAttachments& attachmentsFor(NodeId node) {
    uint32_t& ai = attach_index[node.value];
    if (ai == kNoSlot) {
      ai = uint32_t(attachments.size());
      attachments.emplace_back();
    }
    rs_dirty = true;
    return attachments[ai];
  }

  void flushBatchIfNeeded() {
    if (edit_depth == 0 && layout_dirty) relayout();
  }
};

// ---------------------------------------------------------------------------------------------

RotationController::RotationController(Vec3f axis, float radians_per_second, const Transform& base)
    : axis_(axis), speed_(radians_per_second), base_(base) {}  // kept as given: streams exactly

bool RotationController::update(double t, Scene& scene, NodeId node) {
  double angle = std::fmod(double(speed_) * t, 2 * 3.14159265358979323846);
  Transform spin = Transform::fromRotation(Quat<float>::fromAxisAngle(axis_, float(angle)));
  return scene.setLocal(node, base_ * spin).isOk();
}

// ---------------------------------------------------------------------------------------------

Scene::Scene() : impl_(std::make_unique<Impl>()) {
  impl_->newNode(NodeId{}, NodeKind::kGroup, 0, Transform{}, "root");
}
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

// ---- Resources ----

namespace {

// Box = AABB of the points; sphere = its centre, radius the largest distance to a point.
void boundPoints(std::span<const Vec3f> points, MeshResource& r) {
  r.model_box = Aabb::fromPoints(points);
  if (!r.model_box.isEmpty()) {
    r.model_sphere = Sphere::aroundBoxCentre(points);
    // Round the radius up by a few ulps so every vertex tests inside despite rounding.
    r.model_sphere.radius *= 1 + 4e-7f;
  }
}

}  // namespace

MeshHandle Scene::addMesh(TriangleMesh mesh) {
  MeshResource r;
  boundPoints(mesh.positions, r);
  r.mesh = std::move(mesh);
  impl_->model_bounds.push_back({r.model_sphere, r.model_box});
  impl_->meshes.push_back(std::move(r));
  return MeshHandle{uint32_t(impl_->meshes.size() - 1)};
}

Expected<MeshHandle> Scene::addClodMesh(std::shared_ptr<const CollapseSequence> sequence,
                                        float pixel_error) {
  if (!sequence || sequence->indices.empty())
    return Status::error("continuous LOD mesh: the collapse sequence is empty");
  if (!(pixel_error >= 0) || !std::isfinite(pixel_error))
    return Status::errorf("continuous LOD mesh: pixel error {} is not a finite value ≥ 0",
                          pixel_error);
  MeshResource r;
  std::vector<Vec3f> every_position = sequence->positions;  // and where collapses move them
  for (const CollapseRecord& c : sequence->records) every_position.push_back(c.keep_after);
  boundPoints(every_position, r);
  r.mesh.positions = sequence->positions;
  r.mesh.normals = sequence->normals;
  r.mesh.indices = sequence->indices;
  r.clod = std::move(sequence);
  r.clod_pixel_error = pixel_error;
  impl_->model_bounds.push_back({r.model_sphere, r.model_box});
  impl_->meshes.push_back(std::move(r));
  return MeshHandle{uint32_t(impl_->meshes.size() - 1)};
}
Expected<MaterialHandle> Scene::addMaterial(const Material& material) {
  if (material.texture.valid() && material.texture.index >= impl_->textures.size())
    return Status::errorf(
        "material: texture handle {} is not a texture of this scene ({} textures)",
        material.texture.index, impl_->textures.size());
  impl_->materials.push_back(material);
  return MaterialHandle{uint32_t(impl_->materials.size() - 1)};
}
TextureHandle Scene::addTexture(Image image) {
  impl_->textures.push_back(std::move(image));
  return TextureHandle{uint32_t(impl_->textures.size() - 1)};
}
const MeshResource& Scene::mesh(MeshHandle h) const {
  TESSERA_ASSERT(h.index < impl_->meshes.size(), "invalid mesh handle");
  return impl_->meshes[h.index];
}
const Material& Scene::material(MaterialHandle h) const {
  TESSERA_ASSERT(h.index < impl_->materials.size(), "invalid material handle");
  return impl_->materials[h.index];
}
const Image& Scene::texture(TextureHandle h) const {
  TESSERA_ASSERT(h.index < impl_->textures.size(), "invalid texture handle");
  return impl_->textures[h.index];
}
size_t Scene::meshCount() const {
  return impl_->meshes.size();
}
size_t Scene::materialCount() const {
  return impl_->materials.size();
}
size_t Scene::textureCount() const {
  return impl_->textures.size();
}

// ---- Node creation ----

namespace {

Status checkParent(const Scene& scene, NodeId parent) {
  if (!scene.contains(parent))
    return Status::errorf("parent node {} is not a node of this scene",
                          parent.valid() ? int64_t(parent.value) : int64_t(-1));
  if (!canHaveChildren(scene.kind(parent)))
    return Status::errorf("parent node {} is a {} node, which cannot have children", parent.value,
                          kindName(scene.kind(parent)));
  return Status::ok();
}

}  // namespace

#define TESSERA_SCENE_ADD_PROLOGUE(parent, local)                             \
  if (Status st = checkParent(*this, parent); !st) return st;                 \
  if (Status st = checkTransform(local); !st) return st.withContext("local"); \
  Impl& im = *impl_;                                                          \
  const uint32_t parent_slot = im.slot(parent);                               \
  const bool append = im.edit_depth == 0 && !im.layout_dirty &&               \
                      parent_slot + im.subtree_size[parent_slot] == im.id.size()

Expected<NodeId> Scene::addGroup(NodeId parent, const Transform& local, std::string_view name) {
  TESSERA_SCENE_ADD_PROLOGUE(parent, local);
  NodeId n = im.newNode(parent, NodeKind::kGroup, 0, local, name);
  im.finishAdd(append, parent_slot);
  return n;
}

Expected<NodeId> Scene::addGeometry(NodeId parent, MeshHandle mesh, MaterialHandle material,
                                    const Transform& local, std::string_view name) {
  TESSERA_SCENE_ADD_PROLOGUE(parent, local);
  if (!mesh.valid() || mesh.index >= im.meshes.size())
    return Status::errorf("geometry node: mesh handle {} is not a mesh of this scene ({} meshes)",
                          mesh.valid() ? int64_t(mesh.index) : int64_t(-1), im.meshes.size());
  if (material.valid() && material.index >= im.materials.size())
    return Status::errorf("geometry node: material handle {} is not a material of this scene",
                          material.index);
  im.geometries.push_back({mesh, material});
  NodeId n =
      im.newNode(parent, NodeKind::kGeometry, uint32_t(im.geometries.size() - 1), local, name);
  im.finishAdd(append, parent_slot);
  return n;
}

Expected<NodeId> Scene::addSwitch(NodeId parent, const Transform& local, std::string_view name) {
  TESSERA_SCENE_ADD_PROLOGUE(parent, local);
  NodeId n = im.newNode(parent, NodeKind::kSwitch, 0, local, name);
  im.finishAdd(append, parent_slot);
  return n;
}

Expected<NodeId> Scene::addLod(NodeId parent, LodParams lod, const Transform& local,
                               std::string_view name) {
  TESSERA_SCENE_ADD_PROLOGUE(parent, local);
  if (!isFinite(lod.center)) return Status::error("LOD node: centre is not finite");
  if (!std::isfinite(lod.hysteresis) || lod.hysteresis < 0)
    return Status::errorf("LOD node: hysteresis {} is not finite and ≥ 0", lod.hysteresis);
  for (size_t i = 0; i < lod.ranges.size(); ++i) {
    const LodRange& r = lod.ranges[i];
    if (std::isnan(r.near) || std::isnan(r.far) || r.far < r.near || r.near < 0)
      return Status::errorf("LOD node: range {} [{}, {}) is not 0 ≤ near ≤ far", i, r.near, r.far);
  }
  im.lods.push_back(std::move(lod));
  NodeId n = im.newNode(parent, NodeKind::kLod, uint32_t(im.lods.size() - 1), local, name);
  im.lod_nodes.push_back(n);
  im.finishAdd(append, parent_slot);
  return n;
}

Expected<NodeId> Scene::addBillboard(NodeId parent, const BillboardParams& billboard,
                                     const Transform& local, std::string_view name) {
  TESSERA_SCENE_ADD_PROLOGUE(parent, local);
  BillboardParams b = billboard;
  if (b.mode == BillboardMode::kAxisAligned) {
    // The axis is kept as given (so it streams back bit for bit) and normalized where used.
    // A finite axis whose squared length overflows normalizes to zero: refused here too.
    Vec3f unit = normalize(b.axis);
    if (!isFinite(b.axis) || !(lengthSquared(unit) > 0.5f))
      return Status::error("billboard node: axis is zero or not finite");
    if (std::abs(unit.z) > 0.999f)
      return Status::error("billboard node: axis is parallel to the facing axis +z");
  }
  im.billboards.push_back(b);
  im.facing.push_back(Mat3f::identity());
  NodeId n =
      im.newNode(parent, NodeKind::kBillboard, uint32_t(im.billboards.size() - 1), local, name);
  im.billboard_nodes.push_back(n);
  im.finishAdd(append, parent_slot);
  return n;
}

Expected<NodeId> Scene::addLight(NodeId parent, const Light& light, const Transform& local,
                                 std::string_view name) {
  TESSERA_SCENE_ADD_PROLOGUE(parent, local);
  im.lights.push_back(light);
  NodeId n = im.newNode(parent, NodeKind::kLight, uint32_t(im.lights.size() - 1), local, name);
  im.finishAdd(append, parent_slot);
  return n;
}

Expected<NodeId> Scene::addCamera(NodeId parent, const CameraNodeParams& camera,
                                  const Transform& local, std::string_view name) {
  TESSERA_SCENE_ADD_PROLOGUE(parent, local);
  if (!(camera.near > 0) || !(camera.far > camera.near) || !std::isfinite(camera.far) ||
      !(camera.fov_y > 0 && camera.fov_y < 3.14159265f) || !(camera.aspect > 0))
    return Status::errorf(
        "camera node: need 0 < near < far, 0 < fov_y < π, aspect > 0 (got near "
        "{}, far {}, fov_y {}, aspect {})",
        camera.near, camera.far, camera.fov_y, camera.aspect);
  im.cameras.push_back(camera);
  NodeId n = im.newNode(parent, NodeKind::kCamera, uint32_t(im.cameras.size() - 1), local, name);
  im.finishAdd(append, parent_slot);
  return n;
}

#undef TESSERA_SCENE_ADD_PROLOGUE

// ---- Topology edits ----

Status Scene::remove(NodeId node) {
  Impl& im = *impl_;
  if (!contains(node))
    return Status::errorf("remove: node {} is not a node of this scene",
                          node.valid() ? int64_t(node.value) : int64_t(-1));
  if (node == root()) return Status::error("remove: the root cannot be removed");
  NodeId par = im.parent_id[node.value];
  im.dirty[im.slot(par)] |= kDirtyBound;
  im.unlink(node);
  // Free the subtree's ids (explicit stack over the links).
  std::vector<NodeId> stack{node};
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    for (NodeId c = im.first_child[n.value]; c.valid(); c = im.next_sibling[c.value])
      stack.push_back(c);
    im.id[im.slot_of[n.value]] = NodeId{};
    im.slot_of[n.value] = kNoSlot;
    im.first_child[n.value] = im.last_child[n.value] = {};
    im.next_sibling[n.value] = im.prev_sibling[n.value] = {};
    im.parent_id[n.value] = {};
    if (im.attach_index[n.value] != kNoSlot) {
      im.attachments[im.attach_index[n.value]] = StateAttachments{};
      im.attach_index[n.value] = kNoSlot;
    }
    --im.live;
  }
  for (auto& e : im.controllers) {
    if (e.controller && !im.live_id(e.node)) {
      e.controller.reset();
      --im.controller_live;
    }
  }
  for (auto& a : im.attachments) {
    std::erase_if(a.lights, [&](NodeId l) { return !im.live_id(l); });
  }
  std::erase_if(im.lod_nodes, [&](NodeId l) { return !im.live_id(l); });
  std::erase_if(im.billboard_nodes, [&](NodeId l) { return !im.live_id(l); });
  im.edited();
  return Status::ok();
}

Status Scene::reparent(NodeId node, NodeId new_parent) {
  Impl& im = *impl_;
  if (!contains(node))
    return Status::errorf("reparent: node {} is not a node of this scene",
                          node.valid() ? int64_t(node.value) : int64_t(-1));
  if (node == root()) return Status::error("reparent: the root cannot be moved");
  if (Status st = checkParent(*this, new_parent); !st) return st.withContext("reparent");
  for (NodeId a = new_parent; a.valid(); a = im.parent_id[a.value]) {
    if (a == node)
      return Status::errorf(
          "reparent: new parent {} is in the subtree of node {} (that would make a cycle)",
          new_parent.value, node.value);
  }
  im.dirty[im.slot(im.parent_id[node.value])] |= kDirtyBound;
  im.unlink(node);
  im.link(node, new_parent);
  im.markTransform(im.slot(node));
  im.edited();
  return Status::ok();
}

void Scene::beginEdit() {
  ++impl_->edit_depth;
}
void Scene::endEdit() {
  TESSERA_ASSERT(impl_->edit_depth > 0, "endEdit without beginEdit");
  if (impl_->edit_depth > 0 && --impl_->edit_depth == 0 && impl_->layout_dirty) impl_->relayout();
}

// ---- Per-node values ----

Status Scene::setLocal(NodeId node, const Transform& t) {
  Impl& im = *impl_;
  if (!contains(node))
    return Status::errorf("setLocal: node {} is not a node of this scene",
                          node.valid() ? int64_t(node.value) : int64_t(-1));
  if (Status st = checkTransform(t); !st) return st.withContext("setLocal");
  uint32_t s = im.slot(node);
  im.local[s] = t;
  im.dirty[s] |= kDirtyTransform;
  return Status::ok();
}

Status Scene::setLocals(std::span<const NodeId> nodes, std::span<const Transform> locals) {
  Impl& im = *impl_;
  if (nodes.size() != locals.size())
    return Status::errorf("setLocals: {} nodes but {} transforms", nodes.size(), locals.size());
  const size_t count = nodes.size();
  for (size_t i = 0; i < count; ++i) {
    if (!contains(nodes[i]))
      return Status::errorf("setLocals: entry {}: node {} is not a node of this scene", i,
                            nodes[i].valid() ? int64_t(nodes[i].value) : int64_t(-1));
    if (Status st = checkTransform(locals[i]); !st)
      return st.withContext(fmt::format("setLocals: entry {}", i));
  }
  // The checks above brought slot_of[] in; prefetch the per-slot targets a few entries ahead.
  constexpr size_t kAhead = 8;
  for (size_t i = 0; i < count; ++i) {
    if (i + kAhead < count) {
      const uint32_t a = im.slot(nodes[i + kAhead]);
      __builtin_prefetch(&im.local[a], 1);
      __builtin_prefetch(&im.dirty[a], 1);
    }
    const uint32_t s = im.slot(nodes[i]);
    im.local[s] = locals[i];
    im.dirty[s] |= kDirtyTransform;
  }
  return Status::ok();
}

Status Scene::setActiveChild(NodeId node, uint32_t child_index) {
  Impl& im = *impl_;
  if (!contains(node) || kind(node) != NodeKind::kSwitch)
    return Status::errorf("setActiveChild: node {} is not a switch node of this scene",
                          node.valid() ? int64_t(node.value) : int64_t(-1));
  im.flushBatchIfNeeded();
  uint32_t count = 0;
  for (NodeId c = im.first_child[node.value]; c.valid(); c = im.next_sibling[c.value]) ++count;
  if (child_index != kNoSlot && child_index >= count)
    return Status::errorf("setActiveChild: child index {} but switch node {} has {} children",
                          child_index, node.value, count);
  im.active_child[im.slot(node)] = child_index;
  return Status::ok();
}

Status Scene::setMaterial(NodeId node, MaterialHandle material) {
  Impl& im = *impl_;
  if (!contains(node) || kind(node) != NodeKind::kGeometry)
    return Status::errorf("setMaterial: node {} is not a geometry node of this scene",
                          node.valid() ? int64_t(node.value) : int64_t(-1));
  if (material.valid() && material.index >= im.materials.size())
    return Status::errorf("setMaterial: material handle {} is not a material of this scene",
                          material.index);
  im.geometries[im.payload[im.slot(node)]].material = material;
  im.rs_dirty = true;
  return Status::ok();
}

Status Scene::setName(NodeId node, std::string_view name) {
  if (!contains(node)) return Status::error("setName: not a node of this scene");
  impl_->names[node.value] = std::string(name);
  return Status::ok();
}

// ---- Queries ----

bool Scene::contains(NodeId node) const {
  return impl_->live_id(node);
}
size_t Scene::nodeCount() const {
  return impl_->live;
}

#define TESSERA_SCENE_SLOT(node)                                   \
  TESSERA_ASSERT(contains(node), "not a live node of this scene"); \
  const uint32_t s = impl_->slot(node)

NodeKind Scene::kind(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  return impl_->kind[s];
}
const Transform& Scene::local(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  return impl_->local[s];
}
const Transform& Scene::world(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  return impl_->world[s];
}
const Sphere& Scene::worldSphere(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  return impl_->world_sphere[s];
}
const Aabb& Scene::worldBox(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  return impl_->world_box[s];
}
uint32_t Scene::activeChild(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  return impl_->active_child[s];
}
MeshHandle Scene::meshOf(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  TESSERA_ASSERT(impl_->kind[s] == NodeKind::kGeometry, "meshOf: not a geometry node");
  return impl_->geometries[impl_->payload[s]].mesh;
}
MaterialHandle Scene::materialOf(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  TESSERA_ASSERT(impl_->kind[s] == NodeKind::kGeometry, "materialOf: not a geometry node");
  return impl_->geometries[impl_->payload[s]].material;
}
const LodParams& Scene::lod(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  TESSERA_ASSERT(impl_->kind[s] == NodeKind::kLod, "lod: not a LOD node");
  return impl_->lods[impl_->payload[s]];
}
const BillboardParams& Scene::billboard(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  TESSERA_ASSERT(impl_->kind[s] == NodeKind::kBillboard, "billboard: not a billboard node");
  return impl_->billboards[impl_->payload[s]];
}
const Light& Scene::light(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  TESSERA_ASSERT(impl_->kind[s] == NodeKind::kLight, "light: not a light node");
  return impl_->lights[impl_->payload[s]];
}
const CameraNodeParams& Scene::camera(NodeId node) const {
  TESSERA_SCENE_SLOT(node);
  TESSERA_ASSERT(impl_->kind[s] == NodeKind::kCamera, "camera: not a camera node");
  return impl_->cameras[impl_->payload[s]];
}
#undef TESSERA_SCENE_SLOT

const std::string& Scene::name(NodeId node) const {
  TESSERA_ASSERT(contains(node), "not a live node of this scene");
  return impl_->names[node.value];
}
NodeId Scene::parent(NodeId node) const {
  TESSERA_ASSERT(contains(node), "not a live node of this scene");
  return impl_->parent_id[node.value];
}
std::vector<NodeId> Scene::children(NodeId node) const {
  TESSERA_ASSERT(contains(node), "not a live node of this scene");
  std::vector<NodeId> out;
  for (NodeId c = impl_->first_child[node.value]; c.valid(); c = impl_->next_sibling[c.value])
    out.push_back(c);
  return out;
}

Expected<CameraNodeFrame> Scene::cameraFrame(NodeId node) const {
  if (!contains(node) || kind(node) != NodeKind::kCamera)
    return Status::errorf("cameraFrame: node {} is not a camera node of this scene",
                          node.valid() ? int64_t(node.value) : int64_t(-1));
  const Transform& w = world(node);
  CameraNodeFrame f;
  f.eye = w.translation;
  f.direction = w.rotation * Vec3f{0, 0, -1};
  f.up = w.rotation * Vec3f{0, 1, 0};
  f.right = w.rotation * Vec3f{1, 0, 0};
  return f;
}

uint32_t Scene::slotOf(NodeId node) const {
  return contains(node) ? impl_->slot(node) : kNoSlot;
}
NodeId Scene::idAt(uint32_t slot) const {
  return slot < impl_->id.size() ? impl_->id[slot] : NodeId{};
}

SceneArrays Scene::arrays() const {
  const Impl& im = *impl_;
  return SceneArrays{im.id,           im.parent, im.subtree_size, im.kind,
                     im.active_child, im.world,  im.world_sphere, im.world_box};
}

// ---- Update ----

const UpdateStats& Scene::update(double t) {
  Impl& im = *impl_;
  TESSERA_ASSERT(im.edit_depth == 0, "Scene::update inside an edit batch");
  im.stats = UpdateStats{};
  uint32_t ran = 0;
  if (im.controller_live > 0) {
    for (size_t i = 0; i < im.controllers.size(); ++i) {
      Controller* c = im.controllers[i].controller.get();
      if (!c) continue;
      c->update(t, *this, im.controllers[i].node);
      ++ran;
    }
  }
  im.geometricPass();
  im.stats.controllers_run = ran;
  if (im.rs_dirty) {
    im.renderStatePass();
    im.stats.render_state_recomputed = true;
  }
  return im.stats;
}
const UpdateStats& Scene::lastUpdateStats() const {
  return impl_->stats;
}

void Scene::selectLod(const Vec3f& eye) {
  Impl& im = *impl_;
  im.flushBatchIfNeeded();
  for (NodeId n : im.lod_nodes) {
    const uint32_t s = im.slot(n);
    const LodParams& p = im.lods[im.payload[s]];
    const uint32_t count = std::min<uint32_t>(uint32_t(p.ranges.size()), im.childCount(s));
    const float d = distance(im.world[s].applyPoint(p.center), eye);
    const uint32_t prev = im.active_child[s];
    if (prev != kNoSlot && prev < count && d >= p.ranges[prev].near - p.hysteresis &&
        d < p.ranges[prev].far + p.hysteresis)
      continue;  // inside the previous choice's band: keep it
    uint32_t choice = kNoSlot;
    for (uint32_t i = 0; i < count; ++i) {
      if (d >= p.ranges[i].near && d < p.ranges[i].far) {
        choice = i;
        break;
      }
    }
    im.active_child[s] = choice;
  }
}

void Scene::updateBillboards(const Vec3f& eye, const Vec3f& camera_up, const Vec3f& view_dir) {
  Impl& im = *impl_;
  im.flushBatchIfNeeded();
  if (im.billboard_nodes.empty()) return;
  std::vector<uint32_t> slots;
  for (NodeId n : im.billboard_nodes) slots.push_back(im.slot(n));
  std::sort(slots.begin(), slots.end());
  // Screen-aligned target frame: columns right, up, back (= −view_dir).
  Vec3f back = normalize(-view_dir);
  Vec3f right = normalize(cross(camera_up, back));
  Vec3f up = cross(back, right);
  const Mat3f target = Mat3f::fromColumns(right, up, back);
  uint32_t changed_end = 0;  // end of the last billboard range changed but not yet propagated
  for (uint32_t s : slots) {
    // A billboard inside one turned earlier needs its parent's new world transform first.
    if (s < changed_end) {
      im.geometricPass();
      changed_end = 0;
    }
    const uint32_t p = im.parent[s];
    const Transform pre = p == kNoSlot ? im.local[s] : im.world[p] * im.local[s];
    const BillboardParams& b = im.billboards[im.payload[s]];
    Mat3f f = Mat3f::identity();
    if (b.mode == BillboardMode::kScreenAligned) {
      f = transpose(pre.rotation) * target;  // pre.R · F = target
    } else {
      // Turn about the local axis a so that local +z, projected on the plane ⟂ a, points at
      // the eye's projection: angle = atan2(a·(z × v), z·v) with both vectors in that plane.
      const Vec3f a = normalize(b.axis);
      Vec3f v = transpose(pre.rotation) * (eye - pre.translation);
      v = v - a * dot(a, v);
      Vec3f z = Vec3f{0, 0, 1} - a * a.z;
      if (lengthSquared(v) > 1e-12f && lengthSquared(z) > 1e-12f) {
        float angle = std::atan2(dot(a, cross(z, v)), dot(z, v));
        f = Quat<float>::fromAxisAngle(a, angle).toMatrix();
      }
    }
    im.facing[im.payload[s]] = f;
    im.markTransform(s);
    changed_end = std::max(changed_end, s + im.subtree_size[s]);
  }
  im.geometricPass();
}

// ---- Render state ----

namespace {
Status badNode(const char* what, NodeId node) {
  return Status::errorf("{}: node {} is not a node of this scene", what,
                        node.valid() ? int64_t(node.value) : int64_t(-1));
}
}  // namespace

Status Scene::attachMaterial(NodeId node, MaterialHandle material) {
  if (!contains(node)) return badNode("attachMaterial", node);
  if (!material.valid() || material.index >= impl_->materials.size())
    return Status::errorf("attachMaterial: material handle {} is not a material of this scene",
                          material.valid() ? int64_t(material.index) : int64_t(-1));
  StateAttachments& a = impl_->attachmentsFor(node);
  a.material = material;
  a.mask |= 1 << int(StateType::kMaterial);
  return Status::ok();
}
Status Scene::attachTexture(NodeId node, TextureHandle texture) {
  if (!contains(node)) return badNode("attachTexture", node);
  if (!texture.valid() || texture.index >= impl_->textures.size())
    return Status::errorf("attachTexture: texture handle {} is not a texture of this scene",
                          texture.valid() ? int64_t(texture.index) : int64_t(-1));
  StateAttachments& a = impl_->attachmentsFor(node);
  a.texture = texture;
  a.mask |= 1 << int(StateType::kTexture);
  return Status::ok();
}
Status Scene::attachLight(NodeId node, NodeId light) {
  if (!contains(node)) return badNode("attachLight", node);
  if (!contains(light) || kind(light) != NodeKind::kLight)
    return Status::errorf("attachLight: node {} is not a light node of this scene",
                          light.valid() ? int64_t(light.value) : int64_t(-1));
  StateAttachments& a = impl_->attachmentsFor(node);
  if (std::find(a.lights.begin(), a.lights.end(), light) == a.lights.end())
    a.lights.push_back(light);
  a.mask |= 1 << int(StateType::kLights);
  return Status::ok();
}
Status Scene::attachCullMode(NodeId node, CullMode mode) {
  if (!contains(node)) return badNode("attachCullMode", node);
  StateAttachments& a = impl_->attachmentsFor(node);
  a.cull_mode = mode;
  a.mask |= 1 << int(StateType::kCullMode);
  return Status::ok();
}
Status Scene::attachDepthTest(NodeId node, bool enabled) {
  if (!contains(node)) return badNode("attachDepthTest", node);
  StateAttachments& a = impl_->attachmentsFor(node);
  a.depth_test = enabled;
  a.mask |= 1 << int(StateType::kDepthTest);
  return Status::ok();
}
Status Scene::attachWireframe(NodeId node, bool enabled) {
  if (!contains(node)) return badNode("attachWireframe", node);
  StateAttachments& a = impl_->attachmentsFor(node);
  a.wireframe = enabled;
  a.mask |= 1 << int(StateType::kWireframe);
  return Status::ok();
}
Status Scene::attachShading(NodeId node, Shading shading) {
  if (!contains(node)) return badNode("attachShading", node);
  StateAttachments& a = impl_->attachmentsFor(node);
  a.shading = shading;
  a.mask |= 1 << int(StateType::kShading);
  return Status::ok();
}
Status Scene::detach(NodeId node, StateType type) {
  if (!contains(node)) return badNode("detach", node);
  uint32_t ai = impl_->attach_index[node.value];
  if (ai == kNoSlot) return Status::ok();
  StateAttachments& a = impl_->attachments[ai];
  a.mask &= uint8_t(~(1 << int(type)));
  if (type == StateType::kLights) a.lights.clear();
  impl_->rs_dirty = true;
  return Status::ok();
}
Status Scene::detachLight(NodeId node, NodeId light) {
  if (!contains(node)) return badNode("detachLight", node);
  uint32_t ai = impl_->attach_index[node.value];
  if (ai == kNoSlot) return Status::ok();
  StateAttachments& a = impl_->attachments[ai];
  std::erase(a.lights, light);
  if (a.lights.empty()) a.mask &= uint8_t(~(1 << int(StateType::kLights)));
  impl_->rs_dirty = true;
  return Status::ok();
}
const StateAttachments* Scene::attachments(NodeId node) const {
  if (!contains(node)) return nullptr;
  uint32_t ai = impl_->attach_index[node.value];
  if (ai == kNoSlot || impl_->attachments[ai].mask == 0) return nullptr;
  return &impl_->attachments[ai];
}

void Scene::updateRenderState() {
  if (impl_->rs_dirty || impl_->layout_dirty) impl_->renderStatePass();
}

Expected<RenderState> Scene::effectiveState(NodeId node) const {
  const Impl& im = *impl_;
  if (!contains(node)) return badNode("effectiveState", node);
  if (im.rs_dirty || im.layout_dirty || im.effective.size() != im.id.size())
    return Status::error("effectiveState: render state is out of date; call update() first");
  const EffectiveState& e = im.effective[im.slot(node)];
  RenderState r;
  r.material = e.material;
  r.texture = e.texture;
  auto ls = effectiveLights(e);
  r.lights.assign(ls.begin(), ls.end());
  r.cull_mode = e.cull_mode;
  r.depth_test = e.depth_test;
  r.wireframe = e.wireframe;
  r.shading = e.shading;
  return r;
}
std::span<const EffectiveState> Scene::effectiveStates() const {
  return impl_->effective;
}
std::span<const NodeId> Scene::effectiveLights(const EffectiveState& state) const {
  return std::span<const NodeId>(impl_->light_pool).subspan(state.light_begin, state.light_count);
}

// ---- Controllers ----

Expected<ControllerId> Scene::addController(NodeId node, std::unique_ptr<Controller> controller) {
  if (!contains(node)) return badNode("addController", node);
  if (!controller) return Status::error("addController: null controller");
  impl_->controllers.push_back({node, std::move(controller)});
  ++impl_->controller_live;
  return ControllerId{uint32_t(impl_->controllers.size() - 1)};
}
Status Scene::removeController(ControllerId id) {
  if (!id.valid() || id.value >= impl_->controllers.size() ||
      !impl_->controllers[id.value].controller)
    return Status::errorf("removeController: {} is not a controller of this scene",
                          id.valid() ? int64_t(id.value) : int64_t(-1));
  impl_->controllers[id.value].controller.reset();
  --impl_->controller_live;
  return Status::ok();
}
std::vector<const Controller*> Scene::controllersOf(NodeId node) const {
  std::vector<const Controller*> out;
  for (const auto& e : impl_->controllers)
    if (e.controller && e.node == node) out.push_back(e.controller.get());
  return out;
}
size_t Scene::controllerCount() const {
  return impl_->controller_live;
}

}  // namespace tessera
#undef TESSERA_HOT

// The scene's hot data as it is laid out for the passes that read it (DESIGN.md "Data-oriented
// scene"): every node in one flat array in pre-order, so that a node's subtree is the slot range
// [slot, slot + subtree_size[slot]) and a pass can skip a rejected subtree in O(1).
//
// This header is the contract between the scene module (which owns and updates the arrays) and
// the passes after it (visibility culling, LOD selection, draw-list building, streaming), so
// that those can be written and tested against hand-made arrays without a Scene.
#pragma once

#include <compare>
#include <cstdint>
#include <limits>
#include <span>

#include "tessera/core/transform.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/sphere.h"

namespace tessera {

// A stable handle to a node: it survives edits that move the node to another slot.
struct NodeId {
  static constexpr uint32_t kInvalid = std::numeric_limits<uint32_t>::max();
  uint32_t value = kInvalid;
  constexpr bool valid() const { return value != kInvalid; }
  friend constexpr auto operator<=>(NodeId, NodeId) = default;
};

enum class NodeKind : uint8_t {
  kGroup,      // interior node, transform only
  kGeometry,   // leaf: a shared mesh + a material
  kSwitch,     // interior: only the active child is traversed
  kLod,        // interior: discrete LOD, the child chosen by distance to the eye
  kBillboard,  // interior: orientation follows the camera
  kLight,      // leaf
  kCamera,     // leaf
};

inline constexpr uint32_t kNoSlot = std::numeric_limits<uint32_t>::max();

// Read-only view of the pre-order arrays, valid after Scene::update() until the next edit.
// All spans have one entry per slot; slot 0 is the root.
struct SceneArrays {
  std::span<const NodeId> id;              // slot → node
  std::span<const uint32_t> parent;        // slot of the parent; kNoSlot for the root
  std::span<const uint32_t> subtree_size;  // slots in the subtree, the node itself included
  std::span<const NodeKind> kind;
  // For kSwitch and kLod slots: the index (0, 1, …) among the node's children of the child that
  // is traversed, or kNoSlot for none; ignored for other kinds.
  std::span<const uint32_t> active_child;
  std::span<const Transform> world;      // world transform (parent ∘ local)
  std::span<const Sphere> world_sphere;  // world bounding sphere; empty (radius < 0) if no geometry
  std::span<const Aabb> world_box;       // world bounding box; empty if no geometry

  size_t size() const { return id.size(); }
};

}  // namespace tessera

// Draw-list sorting by render-state change cost — seed 000 "State Sorting" (state changes are
// expensive, some more than others and the cost depends on the hardware: define a sorting
// function on states and sort to minimise the change cost) and seed 002 §4 (deferred drawing:
// collect the visible leaves, sort by render state, then draw).
//
// Key. Each DrawItem gets a 64-bit key: bit 63 = transparent (opaque items first); for opaque
// items the four state ids follow in the configured cost order, the most expensive state in the
// highest 15 bits (so items are grouped by it first, then by the next, …); for transparent
// items the 32 bits below bit 63 hold the depth, far first (back to front), then the state
// fields of the two most expensive states. Sorting by key, ties broken by the original position,
// is stable and deterministic. Ids wider than 15 bits are replaced by their dense rank among the
// items (same order), so any uint32 id works.
//
// Why the primary key is optimal: with n distinct values of the most expensive state, any order
// changes that state at least n times (each value must be bound once, the first included);
// grouping by it reaches n. The secondary states are then minimised within each group (the
// lexicographic order is a heuristic for them across group boundaries, not an optimum).
//
// Depth orders: front-to-back (ascending view-space depth; occlusion culling, early-z) and
// back-to-front (descending; blending), both stable.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace tessera {

enum class RenderStateKind : uint8_t { kShader, kTexture, kMaterial, kMesh };
inline constexpr int kRenderStateKinds = 4;

struct DrawItem {
  uint32_t mesh = 0;
  uint32_t material = 0;
  uint32_t texture = 0;
  uint32_t shader = 0;  // shader or shading mode
  float depth = 0;      // view-space distance along D (camera z)
  bool transparent = false;
  uint32_t payload = 0;  // the caller's index (visible-set entry, instance, …)

  uint32_t state(RenderStateKind k) const;
};

struct StateCosts {
  // Most expensive first; a permutation of the four kinds.
  std::array<RenderStateKind, kRenderStateKinds> order{
      RenderStateKind::kShader, RenderStateKind::kTexture, RenderStateKind::kMaterial,
      RenderStateKind::kMesh};
  // Cost of one change of each kind, indexed by RenderStateKind.
  std::array<double, kRenderStateKinds> weight{8, 4, 2, 1};
};

struct StateChangeCount {
  // Changes per kind, indexed by RenderStateKind; binding the first item's state counts as one.
  std::array<uint32_t, kRenderStateKinds> changes{};
  double weighted = 0;  // Σ changes[k] · weight[k]
};

// State changes when drawing `items` in this order.
StateChangeCount countStateChanges(std::span<const DrawItem> items, const StateCosts& costs = {});

// The key of the header comment, for ids that fit in 15 bits (asserted).
uint64_t stateSortKey(const DrawItem& item, const StateCosts& costs = {});

// All items by state (ignoring `transparent` and depth), stable.
void sortByState(std::span<DrawItem> items, const StateCosts& costs = {});
// Opaque items sorted by state, then transparent items back to front — the usual frame order.
void sortForRendering(std::span<DrawItem> items, const StateCosts& costs = {});
void sortFrontToBack(std::span<DrawItem> items);
void sortBackToFront(std::span<DrawItem> items);

}  // namespace tessera

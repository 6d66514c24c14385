// Draw-list sorting by state-change cost — seed 000 "State Sorting", seed 002 §4 (deferred
// sorted drawing). Key layout and the optimality argument in state_sort.h.
#include "tessera/scene/state_sort.h"

#include <algorithm>
#include <bit>
#include <utility>

#include "tessera/core/assert.h"

namespace tessera {

namespace {

constexpr uint32_t kFieldBits = 15;
constexpr uint32_t kFieldMax = (1u << kFieldBits) - 1;

// Float → unsigned with the same order (negative values flipped), so depth sorts as integers.
uint32_t orderedBits(float f) {
  if (f == 0.0f) f = 0.0f;  // −0 sorts with +0
  uint32_t u = std::bit_cast<uint32_t>(f);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

uint64_t keyOf(const std::array<uint32_t, kRenderStateKinds>& s, float depth, bool transparent,
               const StateCosts& costs) {
  uint64_t key = 0;
  if (!transparent) {
    for (int i = 0; i < kRenderStateKinds; ++i)
      key |= uint64_t(s[static_cast<int>(costs.order[i])]) << (kFieldBits * (3 - i));
    return key;
  }
  key = uint64_t(1) << 63;
  key |= uint64_t(~orderedBits(depth)) << 31;  // far first
  key |= uint64_t(s[static_cast<int>(costs.order[0])]) << kFieldBits;
  key |= uint64_t(s[static_cast<int>(costs.order[1])]);
  return key;
}

std::array<uint32_t, kRenderStateKinds> statesOf(const DrawItem& d) {
  return {d.shader, d.texture, d.material, d.mesh};  // RenderStateKind order
}

// Sorts by keys computed by `make(item, ranked states)`, ties by position; ids ranked if wide.
template <typename MakeKey>
void sortByKey(std::span<DrawItem> items, MakeKey make) {
  const size_t n = items.size();
  if (n < 2) return;
  // Dense ranks for any kind whose ids do not fit in the key's field.
  std::array<std::vector<uint32_t>, kRenderStateKinds> ranks;
  for (int k = 0; k < kRenderStateKinds; ++k) {
    uint32_t mx = 0;
    for (const DrawItem& d : items) mx = std::max(mx, statesOf(d)[k]);
    if (mx <= kFieldMax) continue;
    std::vector<uint32_t>& r = ranks[k];
    for (const DrawItem& d : items) r.push_back(statesOf(d)[k]);
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  for (size_t i = 0; i < n; ++i) {
    auto s = statesOf(items[i]);
    for (int k = 0; k < kRenderStateKinds; ++k)
      if (!ranks[k].empty())
        s[k] = static_cast<uint32_t>(std::lower_bound(ranks[k].begin(), ranks[k].end(), s[k]) -
                                     ranks[k].begin());
    keyed[i] = {make(items[i], s), static_cast<uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());  // (key, position) pairs are distinct: stable
  std::vector<DrawItem> copy(items.begin(), items.end());
  for (size_t i = 0; i < n; ++i) items[i] = copy[keyed[i].second];
}

}  // namespace

uint32_t DrawItem::state(RenderStateKind k) const {
  return statesOf(*this)[static_cast<int>(k)];
}

StateChangeCount countStateChanges(std::span<const DrawItem> items, const StateCosts& costs) {
  StateChangeCount c;
  for (size_t i = 0; i < items.size(); ++i) {
    auto s = statesOf(items[i]);
    for (int k = 0; k < kRenderStateKinds; ++k)
      if (i == 0 || s[k] != statesOf(items[i - 1])[k]) ++c.changes[k];
  }
  for (int k = 0; k < kRenderStateKinds; ++k) c.weighted += c.changes[k] * costs.weight[k];
  return c;
}

uint64_t stateSortKey(const DrawItem& item, const StateCosts& costs) {
  auto s = statesOf(item);
  for (uint32_t v : s) TESSERA_ASSERT(v <= kFieldMax, "stateSortKey: id wider than 15 bits");
  return keyOf(s, item.depth, item.transparent, costs);
}

void sortByState(std::span<DrawItem> items, const StateCosts& costs) {
  sortByKey(items, [&](const DrawItem&, const std::array<uint32_t, kRenderStateKinds>& s) {
    return keyOf(s, 0.0f, false, costs);
  });
}

void sortForRendering(std::span<DrawItem> items, const StateCosts& costs) {
  sortByKey(items, [&](const DrawItem& d, const std::array<uint32_t, kRenderStateKinds>& s) {
    return keyOf(s, d.depth, d.transparent, costs);
  });
}

void sortFrontToBack(std::span<DrawItem> items) {
  std::stable_sort(items.begin(), items.end(), [](const DrawItem& a, const DrawItem& b) {
    return orderedBits(a.depth) < orderedBits(b.depth);
  });
}

void sortBackToFront(std::span<DrawItem> items) {
  std::stable_sort(items.begin(), items.end(), [](const DrawItem& a, const DrawItem& b) {
    return orderedBits(a.depth) > orderedBits(b.depth);
  });
}

}  // namespace tessera

// An indexed binary min-heap of (key, id) pairs — seed 002 §18 "Even Better" (a heap whose
// records know their heap index, so a changed weight is an O(log n) update, not a search) and
// §19 (removing an edge that is not at the root). The seed removes by setting the weight to −∞
// and bubbling it to the root; moving the last entry into the hole and sifting it is the same
// O(log n) without the detour. Ties break by id, so the order is the same on every machine.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "tessera/core/assert.h"

namespace tessera::detail {

class EdgeHeap {
 public:
  static constexpr uint32_t kAbsent = ~0u;

  // Heapify all ids 0..keys.size()−1 in O(n).
  void build(std::span<const float> keys) {
    entries_.resize(keys.size());
    where_.resize(keys.size());
    for (uint32_t i = 0; i < keys.size(); ++i) entries_[i] = {keys[i], i};
    for (size_t i = entries_.size() / 2; i-- > 0;) siftDown(i);
    for (uint32_t i = 0; i < entries_.size(); ++i) where_[entries_[i].id] = i;
  }
  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  uint32_t top() const { return entries_[0].id; }
  float topKey() const { return entries_[0].key; }
  // The id at heap position i (< size()): positions 1 and 2 hold the next root candidates.
  uint32_t idAt(size_t i) const { return entries_[i].id; }
  bool contains(uint32_t id) const { return id < where_.size() && where_[id] != kAbsent; }
  float key(uint32_t id) const { return entries_[where_[id]].key; }

  void update(uint32_t id, float key) {
    TESSERA_ASSERT(contains(id), "EdgeHeap::update of an id not in the heap");
    uint32_t i = where_[id];
    Entry& e = entries_[i];
    bool up = less({key, id}, e);
    e.key = key;
    if (up)
      siftUp(i);
    else
      siftDown(i);
  }
  void remove(uint32_t id) {
    TESSERA_ASSERT(contains(id), "EdgeHeap::remove of an id not in the heap");
    uint32_t i = where_[id];
    where_[id] = kAbsent;
    Entry last = entries_.back();
    entries_.pop_back();
    if (i == entries_.size()) return;
    entries_[i] = last;
    where_[last.id] = i;
    if (i > 0 && less(last, entries_[(i - 1) / 2]))
      siftUp(i);
    else
      siftDown(i);
  }

 private:
  struct Entry {
    float key;
    uint32_t id;
  };
  static bool less(const Entry& a, const Entry& b) {
    return a.key < b.key || (a.key == b.key && a.id < b.id);
  }
  void siftUp(size_t i) {
    Entry e = entries_[i];
    while (i > 0) {
      size_t parent = (i - 1) / 2;
      if (!less(e, entries_[parent])) break;
      entries_[i] = entries_[parent];
      where_[entries_[i].id] = uint32_t(i);
      i = parent;
    }
    entries_[i] = e;
    where_[e.id] = uint32_t(i);
  }
  void siftDown(size_t i) {
    Entry e = entries_[i];
    size_t n = entries_.size();
    for (;;) {
      size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && less(entries_[child + 1], entries_[child])) ++child;
      if (!less(entries_[child], e)) break;
      entries_[i] = entries_[child];
      where_[entries_[i].id] = uint32_t(i);
      i = child;
    }
    entries_[i] = e;
    where_[e.id] = uint32_t(i);
  }

  std::vector<Entry> entries_;
  std::vector<uint32_t> where_;  // id → index in entries_, kAbsent once removed
};

}  // namespace tessera::detail

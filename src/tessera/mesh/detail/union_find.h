// Union-find (disjoint sets) over integer ids — the helper behind seed 000 "Polygonal Meshes"
// (components, fans and boundary loops in topology.cpp) and "File formats" (welding a face set
// in weld.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tessera::detail {

// Union-find over [0, n) with path halving; the smaller index becomes the root, so the result
// does not depend on the order of the unions.
class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) {
    for (size_t i = 0; i < n; ++i) parent_[i] = uint32_t(i);
  }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // Returns true when a and b were in different sets.
  bool unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b)
      parent_[b] = a;
    else
      parent_[a] = b;
    return true;
  }
  std::vector<uint32_t>& parents() { return parent_; }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace tessera::detail

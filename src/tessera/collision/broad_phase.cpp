// See broad_phase.h.
#include "tessera/collision/broad_phase.h"

#include <algorithm>
#include <numeric>

namespace tessera {

std::vector<std::pair<uint32_t, uint32_t>> sweepAndPrune(std::span<const Aabb> boxes,
                                                         std::span<const CollisionFilter> filters) {
  const uint32_t n = uint32_t(boxes.size());
  std::vector<uint32_t> order;
  order.reserve(n);
  for (uint32_t i = 0; i < n; ++i)
    if (!boxes[i].isEmpty()) order.push_back(i);
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  if (order.size() < 2) return pairs;
  // The sweep axis: the largest variance of the box centres (fewest overlaps to sweep).
  double mean[3] = {0, 0, 0}, var[3] = {0, 0, 0};
  for (uint32_t i : order) {
    const Vec3f c = boxes[i].center();
    mean[0] += c.x, mean[1] += c.y, mean[2] += c.z;
  }
  for (double& m : mean) m /= double(order.size());
  for (uint32_t i : order) {
    const Vec3f c = boxes[i].center();
    var[0] += (c.x - mean[0]) * (c.x - mean[0]);
    var[1] += (c.y - mean[1]) * (c.y - mean[1]);
    var[2] += (c.z - mean[2]) * (c.z - mean[2]);
  }
  const int axis = var[0] >= var[1] && var[0] >= var[2] ? 0 : var[1] >= var[2] ? 1 : 2;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const float ma = boxes[a].min[axis], mb = boxes[b].min[axis];
    return ma < mb || (ma == mb && a < b);
  });
  auto allowed = [&](uint32_t a, uint32_t b) {
    if (filters.empty()) return true;
    return (filters[a].group & filters[b].mask) != 0 && (filters[b].group & filters[a].mask) != 0;
  };
  // Active list: the boxes whose interval on the axis may still reach later minima.
  std::vector<uint32_t> active;
  for (uint32_t i : order) {
    const float lo = boxes[i].min[axis];
    size_t kept = 0;
    for (uint32_t j : active) {
      if (boxes[j].max[axis] < lo) continue;  // ends before i starts: done with j
      active[kept++] = j;
      if (boxes[i].overlaps(boxes[j]) && allowed(i, j))
        pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
    active.resize(kept);
    active.push_back(i);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace tessera

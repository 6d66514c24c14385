// kd-tree build and queries — seed 000 "Optimization structures" → "KD Trees"; SAH after
// MacDonald and Booth (1990) as in pbrt's kd-tree, binned. See kdtree.h.
#include "tessera/spatial/kdtree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

namespace tessera {

namespace {

constexpr size_t kMaxNodes = size_t(1) << 31;
constexpr uint32_t kMaxSahBins = 256;
constexpr uint32_t kPointStackSize = 64;  // > the depth of any point tree (⌈log2 2^28⌉ + 1)

float centre(float lo, float hi) {
  return std::clamp(0.5f * lo + 0.5f * hi, lo, hi);
}

struct SplitPlane {
  uint8_t axis;
  float split;
};

// The SAH's measure of a cell: its surface area, or — for a cell flat on two axes, whose
// children are too — its length, so the ratios below stay defined.
double cellMeasure(const Aabb& c) {
  const double a = c.surfaceArea();
  if (a > 0) return a;
  const Vec3f e = c.extent();
  return double(e.x) + double(e.y) + double(e.z);
}

struct Pending {
  uint32_t node, depth;
  Aabb cell;
  std::vector<uint32_t> items;
};

// Sends each item below the plane when its box reaches x[axis] ≤ split, above when it reaches
// x[axis] ≥ split (both for a straddler). False when the split separates nothing: every item
// went to both sides.
bool partition(const std::vector<uint32_t>& items, const std::vector<Aabb>& boxes, SplitPlane p,
               std::vector<uint32_t>& below, std::vector<uint32_t>& above) {
  below.clear();
  above.clear();
  below.reserve(items.size());
  above.reserve(items.size());
  for (uint32_t id : items) {
    if (boxes[id].min[p.axis] <= p.split) below.push_back(id);
    if (boxes[id].max[p.axis] >= p.split) above.push_back(id);
  }
  return below.size() < items.size() || above.size() < items.size();
}

// The seed's alternating axes: x, y, z by depth, passing over an axis on which the cell has no
// interior point to split at or whose split would separate nothing (a plane through items that
// all straddle it), so that a flat or elongated cell is still divided along an axis that helps.
std::optional<SplitPlane> medianPlane(const Pending& p, const std::vector<Aabb>& boxes, bool object,
                                      std::vector<float>& scratch, std::vector<uint32_t>& below,
                                      std::vector<uint32_t>& above) {
  for (uint32_t k = 0; k < 3; ++k) {
    const uint8_t axis = uint8_t((p.depth + k) % 3);
    const float lo = p.cell.min[axis], hi = p.cell.max[axis], mid = centre(lo, hi);
    if (!(lo < mid && mid < hi)) continue;
    float split = mid;
    if (object) {
      scratch.clear();
      for (uint32_t id : p.items)
        scratch.push_back(0.5f * boxes[id].min[axis] + 0.5f * boxes[id].max[axis]);
      const auto m = scratch.begin() + std::ptrdiff_t(scratch.size() / 2);
      std::nth_element(scratch.begin(), m, scratch.end());
      if (lo < *m && *m < hi) split = *m;
    }
    if (partition(p.items, boxes, {axis, split}, below, above)) return SplitPlane{axis, split};
  }
  return std::nullopt;
}

// Binned SAH: bin b of an axis covers [lo + b·w, lo + (b+1)·w); an item is counted below the
// plane between bins k−1 and k when its (cell-clipped) box starts in a bin < k, above when it
// ends in a bin ≥ k. None when no plane is cheaper than the leaf's C_isect · N.
std::optional<SplitPlane> sahPlane(const Pending& p, const std::vector<Aabb>& boxes,
                                   const KdTreeOptions& o, std::vector<uint32_t>& starts,
                                   std::vector<uint32_t>& ends) {
  const uint32_t bins = o.sah_bins;
  const double n = double(p.items.size());
  const double measure = cellMeasure(p.cell);
  if (!(measure > 0)) return std::nullopt;
  double best = double(o.intersection_cost) * n;
  std::optional<SplitPlane> plane;
  for (uint8_t axis = 0; axis < 3; ++axis) {
    const float lo = p.cell.min[axis], hi = p.cell.max[axis], ext = hi - lo;
    if (!(ext > 0)) continue;
    const float scale = float(bins) / ext;
    const auto bin = [&](float x) { return std::clamp(int((x - lo) * scale), 0, int(bins) - 1); };
    starts.assign(bins, 0);
    ends.assign(bins, 0);
    for (uint32_t id : p.items) {
      ++starts[size_t(bin(std::max(boxes[id].min[axis], lo)))];
      ++ends[size_t(bin(std::min(boxes[id].max[axis], hi)))];
    }
    // above(k) = items ending in bins ≥ k: all of them minus those ending below k.
    uint64_t below = 0, ended = 0;
    for (uint32_t k = 1; k < bins; ++k) {
      below += starts[k - 1];
      ended += ends[k - 1];
      const uint64_t above = p.items.size() - ended;
      const float split = lo + ext * (float(k) / float(bins));
      if (!(lo < split && split < hi)) continue;
      Aabb b = p.cell, a = p.cell;
      b.max[axis] = split;
      a.min[axis] = split;
      const double cost = double(o.traversal_cost) +
                          double(o.intersection_cost) *
                              (cellMeasure(b) * double(below) + cellMeasure(a) * double(above)) /
                              measure;
      if (cost < best) {
        best = cost;
        plane = SplitPlane{axis, split};
      }
    }
  }
  return plane;
}

}  // namespace

Expected<KdTree> KdTree::build(const TriangleMesh& mesh, const KdTreeOptions& options) {
  Expected<MeshItems> items = meshItems(mesh, "kd-tree");
  if (!items) return items.status();
  return make(std::move(items->boxes), std::move(items->triangles), options);
}

Expected<KdTree> KdTree::build(std::span<const Aabb> boxes, const KdTreeOptions& options) {
  if (boxes.size() > kMaxSpatialItems)
    return Status::errorf("kd-tree: {} boxes, at most {} are supported", boxes.size(),
                          kMaxSpatialItems);
  return make(std::vector<Aabb>(boxes.begin(), boxes.end()), {}, options);
}

Expected<KdTree> KdTree::make(std::vector<Aabb> boxes, std::vector<Triangle3> triangles,
                              const KdTreeOptions& o) {
  if (o.max_items == 0) return Status::errorf("kd-tree: max_items must be ≥ 1, got 0");
  if (o.max_depth > kKdMaxDepth)
    return Status::errorf("kd-tree: max_depth {} is above the limit {}", o.max_depth, kKdMaxDepth);
  if (!(o.max_duplication >= 1))
    return Status::errorf("kd-tree: max_duplication must be ≥ 1, got {}", o.max_duplication);
  if (o.split == KdSplit::kSah) {
    if (o.sah_bins < 2 || o.sah_bins > kMaxSahBins)
      return Status::errorf("kd-tree: sah_bins {} is outside 2 … {}", o.sah_bins, kMaxSahBins);
    if (!(o.traversal_cost > 0) || !(o.intersection_cost > 0) || !std::isfinite(o.traversal_cost) ||
        !std::isfinite(o.intersection_cost))
      return Status::errorf("kd-tree: SAH costs must be positive and finite, got {} and {}",
                            o.traversal_cost, o.intersection_cost);
  }

  KdTree tree;
  tree.item_count_ = boxes.size();
  tree.boxes_ = std::move(boxes);
  tree.triangles_ = std::move(triangles);
  std::vector<uint32_t> ids;
  for (size_t i = 0; i < tree.boxes_.size(); ++i)
    if (isStorable(tree.boxes_[i])) {
      ids.push_back(uint32_t(i));
      tree.bounds_.extend(tree.boxes_[i]);
    }
  tree.skipped_ = tree.item_count_ - ids.size();
  if (ids.empty()) return tree;
  tree.scene_abs_ = detail::maxAbsCoordinate(tree.bounds_);

  const uint64_t stored = ids.size();
  const uint32_t max_depth =
      o.max_depth != 0
          ? o.max_depth
          : std::min(kKdMaxDepth, uint32_t(std::lround(8 + 1.3 * std::log2(double(stored)))));
  const uint64_t budget = std::max<uint64_t>(
      stored, uint64_t(std::min(double(o.max_duplication) * double(stored), double(UINT32_MAX))));
  uint64_t total = stored;

  std::deque<Pending> queue;
  tree.nodes_.push_back({});
  queue.push_back({0, 0, tree.bounds_, std::move(ids)});
  std::vector<uint32_t> below, above, starts, ends;
  std::vector<float> scratch;
  while (!queue.empty()) {
    Pending p = std::move(queue.front());
    queue.pop_front();
    const uint64_t count = p.items.size();
    // A plane, with the items already partitioned into below and above.
    std::optional<SplitPlane> plane;
    if (count > o.max_items && p.depth < max_depth && tree.nodes_.size() + 2 <= kMaxNodes) {
      if (o.split == KdSplit::kSah) {
        plane = sahPlane(p, tree.boxes_, o, starts, ends);
        if (plane && !partition(p.items, tree.boxes_, *plane, below, above)) plane.reset();
      } else {
        plane =
            medianPlane(p, tree.boxes_, o.split == KdSplit::kObjectMedian, scratch, below, above);
      }
    }
    if (plane) {
      const uint64_t sum = below.size() + above.size();
      if (total - count + sum > budget)
        plane.reset();
      else
        total = total - count + sum;
    }
    if (!plane) {
      tree.nodes_[p.node] = {0, Node::kLeaf, 0, uint32_t(tree.items_.size()), uint32_t(count)};
      tree.items_.insert(tree.items_.end(), p.items.begin(), p.items.end());
      tree.depth_ = std::max(tree.depth_, p.depth);
      continue;
    }
    const uint32_t child = uint32_t(tree.nodes_.size());
    tree.nodes_.resize(tree.nodes_.size() + 2);
    tree.nodes_[p.node] = {plane->split, plane->axis, child, 0, 0};
    Aabb b = p.cell, a = p.cell;
    b.max[plane->axis] = plane->split;
    a.min[plane->axis] = plane->split;
    queue.push_back({child, p.depth + 1, b, std::move(below)});
    queue.push_back({child + 1, p.depth + 1, a, std::move(above)});
  }
  detail::toDepthFirstOrder<2>(tree.nodes_, tree.items_);
  return tree;
}

void KdTree::overlapping(const Aabb& query, std::vector<uint32_t>& out) const {
  out.clear();
  if (nodes_.empty() || !query.overlaps(bounds_)) return;
  std::array<uint32_t, kKdMaxDepth + 2> stack;
  size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (n.isLeaf()) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k)
        if (boxes_[items_[k]].overlaps(query)) out.push_back(items_[k]);
      continue;
    }
    if (query.max[n.axis] >= n.split) stack[top++] = n.child + 1;
    if (query.min[n.axis] <= n.split) stack[top++] = n.child;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::vector<uint32_t> KdTree::overlapping(const Aabb& query) const {
  std::vector<uint32_t> out;
  overlapping(query, out);
  return out;
}

namespace {

// One step of the ordered walk. The cell below the plane, grown by the pad, is where
// x[axis] ≤ split + pad, i.e. (for direction d > 0) t ≤ (split + pad − o)/d; the cell above,
// x[axis] ≥ split − pad, is t ≥ (split − pad − o)/d; for d < 0 the inequalities turn. The near
// child (the one the ray starts in) gets [t0, its end], the far child [its start, t1]; an
// empty part is not visited. With d = 0 the ray stays on one side (or, within the pad of the
// plane, on both) for the whole interval.
struct Interval {
  uint32_t node;
  float t0, t1;
};

// Returns the number of parts to visit (0, 1 or 2): parts[0] first.
inline int splitInterval(const KdTree::Node& n, const detail::PaddedRay& r, const Interval& in,
                         Interval parts[2]) {
  const int a = n.axis;
  const float o = r.origin[a], d = r.direction[a];
  const uint32_t below = n.child, above = n.child + 1;
  if (d == 0) {
    const bool b = o <= n.split + r.pad, u = o >= n.split - r.pad;
    int k = 0;
    if (b) parts[k++] = {below, in.t0, in.t1};
    if (u) parts[k++] = {above, in.t0, in.t1};
    return k;
  }
  const float tb = (n.split + r.pad - o) * r.inv_direction[a];
  const float ta = (n.split - r.pad - o) * r.inv_direction[a];
  Interval near, far;
  if (d > 0) {
    near = {below, in.t0, std::min(in.t1, tb)};
    far = {above, std::max(in.t0, ta), in.t1};
  } else {
    near = {above, in.t0, std::min(in.t1, ta)};
    far = {below, std::max(in.t0, tb), in.t1};
  }
  int k = 0;
  if (near.t0 <= near.t1) parts[k++] = near;
  if (far.t0 <= far.t1) parts[k++] = far;
  return k;
}

}  // namespace

// The classic ordered traversal (Havran's TA_B without the entry/exit point bookkeeping):
// descend into the near part, keep the far part on the stack, skip a popped part that starts
// beyond the best hit. Parts are popped in the order they start, so the first leaf whose hit
// lies before the next waiting part ends the search.
std::optional<MeshHit> KdTree::closestHit(const Ray& ray, float t_max) const {
  TESSERA_ASSERT(nodes_.empty() || hasTriangles(), "KdTree::closestHit on a tree of boxes");
  detail::PaddedRay r;
  float t0, t1;
  if (nodes_.empty() || !hasTriangles() || !detail::padRay(ray, t_max, scene_abs_, r) ||
      !detail::clipPadded(r, bounds_.min, bounds_.max, t0, t1))
    return std::nullopt;
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  std::array<Interval, kKdMaxDepth + 2> stack;
  size_t top = 0;
  stack[top++] = {0, t0, t1};
  std::optional<MeshHit> best;
  while (top > 0) {
    Interval cur = stack[--top];
    bool alive = !best || cur.t0 <= best->t;
    while (alive && !nodes_[cur.node].isLeaf()) {
      Interval parts[2];
      const int k = splitInterval(nodes_[cur.node], r, cur, parts);
      if (k == 0) break;
      if (k == 2) stack[top++] = parts[1];
      cur = parts[0];
      alive = !best || cur.t0 <= best->t;
    }
    if (!alive || !nodes_[cur.node].isLeaf()) continue;
    const Node& n = nodes_[cur.node];
    for (uint32_t i = n.first; i < n.first + n.count; ++i)
      detail::offerStoredTriangle(r, line, triangles_[items_[i]], boxes_[items_[i]], items_[i],
                                  best);
  }
  return best;
}

bool KdTree::anyHit(const Ray& ray, float t_max) const {
  TESSERA_ASSERT(nodes_.empty() || hasTriangles(), "KdTree::anyHit on a tree of boxes");
  detail::PaddedRay r;
  float t0, t1;
  if (nodes_.empty() || !hasTriangles() || !detail::padRay(ray, t_max, scene_abs_, r) ||
      !detail::clipPadded(r, bounds_.min, bounds_.max, t0, t1))
    return false;
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  std::array<Interval, kKdMaxDepth + 2> stack;
  size_t top = 0;
  stack[top++] = {0, t0, t1};
  while (top > 0) {
    const Interval cur = stack[--top];
    const Node& n = nodes_[cur.node];
    if (n.isLeaf()) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i)
        if (detail::testStoredTriangle(r, line, triangles_[items_[i]], boxes_[items_[i]]))
          return true;
      continue;
    }
    Interval parts[2];
    const int k = splitInterval(n, r, cur, parts);
    for (int j = k - 1; j >= 0; --j) stack[top++] = parts[j];
  }
  return false;
}

// ---- Points -----------------------------------------------------------------------------------

Expected<KdPointTree> KdPointTree::build(std::span<const Vec3f> points,
                                         const KdPointTreeOptions& options) {
  if (options.leaf_points == 0) return Status::errorf("kd point tree: leaf_points must be ≥ 1");
  if (points.size() > kMaxSpatialItems)
    return Status::errorf("kd point tree: {} points, at most {} are supported", points.size(),
                          kMaxSpatialItems);
  KdPointTree tree;
  for (size_t i = 0; i < points.size(); ++i)
    if (isFinite(points[i])) {
      tree.ids_.push_back(uint32_t(i));
      tree.bounds_.extend(points[i]);
    }
  tree.skipped_ = points.size() - tree.ids_.size();
  if (tree.ids_.empty()) return tree;

  struct Task {
    uint32_t node, depth;
  };
  std::vector<Task> stack{{0, 0}};
  tree.nodes_.push_back({0, Node::kLeaf, 0, 0, uint32_t(tree.ids_.size())});
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    const uint32_t first = tree.nodes_[task.node].first, count = tree.nodes_[task.node].count;
    tree.depth_ = std::max(tree.depth_, task.depth);
    if (count <= options.leaf_points) continue;
    Aabb box;
    for (uint32_t i = first; i < first + count; ++i) box.extend(points[tree.ids_[i]]);
    const Vec3f e = box.extent();
    const uint8_t axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    if (!(e[axis] > 0)) continue;  // all points coincide: one leaf
    // Median by (coordinate, index), a total order, so the tree does not depend on the order
    // nth_element leaves equal coordinates in.
    const auto begin = tree.ids_.begin() + first, mid = begin + count / 2;
    std::nth_element(begin, mid, begin + count, [&](uint32_t a, uint32_t b) {
      const float pa = points[a][axis], pb = points[b][axis];
      return pa < pb || (pa == pb && a < b);
    });
    const uint32_t child = uint32_t(tree.nodes_.size());
    const uint32_t half = count / 2;
    tree.nodes_[task.node].split = points[*mid][axis];
    tree.nodes_[task.node].axis = axis;
    tree.nodes_[task.node].child = child;
    tree.nodes_.push_back({0, Node::kLeaf, 0, first, half});
    tree.nodes_.push_back({0, Node::kLeaf, 0, first + half, count - half});
    stack.push_back({child + 1, task.depth + 1});
    stack.push_back({child, task.depth + 1});
  }
  tree.points_.resize(tree.ids_.size());
  for (size_t i = 0; i < tree.ids_.size(); ++i) tree.points_[i] = points[tree.ids_[i]];
  return tree;
}

namespace {

// Squared distances from q to the nearest and the farthest point of a box, summed x, y, z like
// lengthSquared: by monotonicity of rounding, lengthSquared(p − q) of any p in the box as
// computed lies between the two as computed.
float nearestDistanceSquared(const Aabb& b, const Vec3f& q) {
  Vec3f g;
  for (int a = 0; a < 3; ++a)
    g[a] = q[a] < b.min[a] ? b.min[a] - q[a] : (q[a] > b.max[a] ? q[a] - b.max[a] : 0.0f);
  return lengthSquared(g);
}
float farthestDistanceSquared(const Aabb& b, const Vec3f& q) {
  Vec3f g;
  for (int a = 0; a < 3; ++a) g[a] = std::max(std::abs(q[a] - b.min[a]), std::abs(b.max[a] - q[a]));
  return lengthSquared(g);
}

struct PointEntry {
  uint32_t node;
  Aabb cell;
};

// The children's cells of an inner node: below gets max[axis] = split, above min[axis] = split.
inline void childCells(const KdPointTree::Node& n, const Aabb& cell, Aabb& below, Aabb& above) {
  below = above = cell;
  below.max[n.axis] = n.split;
  above.min[n.axis] = n.split;
}

}  // namespace

void KdPointTree::nearest(const Vec3f& query, uint32_t k, std::vector<PointNeighbour>& out) const {
  out.clear();
  if (nodes_.empty() || k == 0 || !isFinite(query)) return;
  // `out` is a max-heap in isNearer order: out.front() is the k-th nearest so far.
  std::array<PointEntry, kPointStackSize> stack;
  size_t top = 0;
  stack[top++] = {0, bounds_};
  while (top > 0) {
    const PointEntry e = stack[--top];
    if (out.size() == k && nearestDistanceSquared(e.cell, query) > out.front().distance_squared)
      continue;
    const Node& n = nodes_[e.node];
    if (n.isLeaf()) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i) {
        const PointNeighbour c{ids_[i], lengthSquared(points_[i] - query)};
        if (out.size() < k) {
          out.push_back(c);
          std::push_heap(out.begin(), out.end(), isNearer);
        } else if (isNearer(c, out.front())) {
          std::pop_heap(out.begin(), out.end(), isNearer);
          out.back() = c;
          std::push_heap(out.begin(), out.end(), isNearer);
        }
      }
      continue;
    }
    Aabb below, above;
    childCells(n, e.cell, below, above);
    const bool below_first = query[n.axis] <= n.split;
    stack[top++] = below_first ? PointEntry{n.child + 1, above} : PointEntry{n.child, below};
    stack[top++] = below_first ? PointEntry{n.child, below} : PointEntry{n.child + 1, above};
  }
  std::sort_heap(out.begin(), out.end(), isNearer);
}

std::vector<PointNeighbour> KdPointTree::nearest(const Vec3f& query, uint32_t k) const {
  std::vector<PointNeighbour> out;
  nearest(query, k, out);
  return out;
}

void KdPointTree::withinRadius(const Vec3f& query, float radius, std::vector<uint32_t>& out) const {
  out.clear();
  if (nodes_.empty() || !(radius >= 0) || !isFinite(query)) return;
  const float r2 = radius * radius;
  std::array<PointEntry, kPointStackSize> stack;
  size_t top = 0;
  stack[top++] = {0, bounds_};
  while (top > 0) {
    const PointEntry e = stack[--top];
    if (nearestDistanceSquared(e.cell, query) > r2) continue;
    const Node& n = nodes_[e.node];
    if (farthestDistanceSquared(e.cell, query) <= r2) {  // the whole cell is inside
      out.insert(out.end(), ids_.begin() + n.first, ids_.begin() + n.first + n.count);
      continue;
    }
    if (n.isLeaf()) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i)
        if (lengthSquared(points_[i] - query) <= r2) out.push_back(ids_[i]);
      continue;
    }
    Aabb below, above;
    childCells(n, e.cell, below, above);
    stack[top++] = {n.child + 1, above};
    stack[top++] = {n.child, below};
  }
  std::sort(out.begin(), out.end());
}

std::vector<uint32_t> KdPointTree::withinRadius(const Vec3f& query, float radius) const {
  std::vector<uint32_t> out;
  withinRadius(query, radius, out);
  return out;
}

}  // namespace tessera

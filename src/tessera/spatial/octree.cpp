// Octree build and queries — seed 000 "Optimization structures" → "Quadtree / Octree"; and the
// pieces octree.h shares with the kd-tree and the uniform grid (mesh items, brute-force
// references, padded rays). See octree.h.
#include "tessera/spatial/octree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

namespace tessera {

// ---- Shared ------------------------------------------------------------------------------------

Expected<MeshItems> meshItems(const TriangleMesh& mesh, const char* what) {
  if (mesh.indices.size() % 3 != 0)
    return Status::errorf("{}: index count {} is not a multiple of 3", what, mesh.indices.size());
  const size_t n = mesh.triangleCount();
  if (n > kMaxSpatialItems)
    return Status::errorf("{}: {} triangles, at most {} are supported", what, n, kMaxSpatialItems);
  MeshItems items;
  items.triangles.resize(n);
  items.boxes.resize(n);
  for (size_t t = 0; t < n; ++t) {
    Triangle3& tri = items.triangles[t];
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * t + size_t(k)];
      if (v >= mesh.positions.size())
        return Status::errorf("{}: triangle {} uses vertex {}, the mesh has {} vertices", what, t,
                              v, mesh.positions.size());
      tri.v[k] = mesh.positions[v];
      finite = finite && isFinite(tri.v[k]);
    }
    if (finite)
      for (const Vec3f& p : tri.v) items.boxes[t].extend(p);
  }
  return items;
}

std::optional<MeshHit> closestHitBruteForce(std::span<const Triangle3> triangles, const Ray& ray,
                                            float t_max) {
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  std::optional<MeshHit> best;
  for (size_t i = 0; i < triangles.size(); ++i)
    detail::offerTriangle(line, triangles[i], uint32_t(i), best);
  return best;
}

bool anyHitBruteForce(std::span<const Triangle3> triangles, const Ray& ray, float t_max) {
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  for (const Triangle3& t : triangles)
    if (testIntersection(line, t)) return true;
  return false;
}

std::vector<uint32_t> overlappingBruteForce(std::span<const Aabb> boxes, const Aabb& query) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < boxes.size(); ++i)
    if (isStorable(boxes[i]) && boxes[i].overlaps(query)) out.push_back(uint32_t(i));
  return out;
}

namespace detail {

float maxAbsCoordinate(const Aabb& box) {
  float m = 0;
  for (int i = 0; i < 3; ++i) m = std::max({m, std::abs(box.min[i]), std::abs(box.max[i])});
  return m;
}

bool padRay(const Ray& ray, float t_max, float scene_abs, PaddedRay& out) {
  if (!rayLinear(ray, t_max).isUsable()) return false;
  const Vec3f& d = ray.direction;
  if (d.x == 0 && d.y == 0 && d.z == 0) return false;
  out.origin = ray.origin;
  out.direction = d;
  for (int i = 0; i < 3; ++i) out.inv_direction[i] = d[i] != 0 ? 1.0f / d[i] : 0.0f;
  out.t_max = t_max;
  const float origin_abs =
      std::max({std::abs(ray.origin.x), std::abs(ray.origin.y), std::abs(ray.origin.z)});
  // The floor keeps the pad a normal number when the scene and origin are near zero.
  constexpr float kFloor = 64 * std::numeric_limits<float>::min();
  out.pad =
      kTraversalPadUlps * std::numeric_limits<float>::epsilon() * (scene_abs + origin_abs) + kFloor;
  return true;
}

}  // namespace detail

// ---- Octree ------------------------------------------------------------------------------------

namespace {

// A traversal stack: each expansion pops one entry and pushes at most eight.
constexpr size_t kStackSize = 7 * kOctreeMaxDepth + 8;
// Nodes are indexed by uint32; a build stops splitting before it runs out of them.
constexpr size_t kMaxNodes = size_t(1) << 31;

float centre(float lo, float hi) {
  return std::clamp(0.5f * lo + 0.5f * hi, lo, hi);
}

// A cell can split when every axis has its centre strictly inside.
bool splittable(const Aabb& cell) {
  for (int a = 0; a < 3; ++a) {
    const float m = centre(cell.min[a], cell.max[a]);
    if (!(cell.min[a] < m && m < cell.max[a])) return false;
  }
  return true;
}

// Octants whose closed cell the box overlaps: per axis the lower half when min ≤ mid, the upper
// when max ≥ mid; bit a of an octant picks the half on axis a.
template <typename F>
void forEachOverlappedOctant(const Aabb& box, const Vec3f& mid, F&& f) {
  bool half[3][2];
  for (int a = 0; a < 3; ++a) {
    half[a][0] = box.min[a] <= mid[a];
    half[a][1] = box.max[a] >= mid[a];
  }
  for (uint32_t oct = 0; oct < 8; ++oct)
    if (half[0][oct & 1] && half[1][(oct >> 1) & 1] && half[2][(oct >> 2) & 1]) f(oct);
}

}  // namespace

Aabb Octree::childCell(const Aabb& cell, uint32_t octant) {
  Aabb c;
  for (int a = 0; a < 3; ++a) {
    const float mid = centre(cell.min[a], cell.max[a]);
    const bool upper = (octant >> a) & 1;
    c.min[a] = upper ? mid : cell.min[a];
    c.max[a] = upper ? cell.max[a] : mid;
  }
  return c;
}

Expected<Octree> Octree::build(const TriangleMesh& mesh, const OctreeOptions& options) {
  Expected<MeshItems> items = meshItems(mesh, "octree");
  if (!items) return items.status();
  return make(std::move(items->boxes), std::move(items->triangles), options);
}

Expected<Octree> Octree::build(std::span<const Aabb> boxes, const OctreeOptions& options) {
  if (boxes.size() > kMaxSpatialItems)
    return Status::errorf("octree: {} boxes, at most {} are supported", boxes.size(),
                          kMaxSpatialItems);
  return make(std::vector<Aabb>(boxes.begin(), boxes.end()), {}, options);
}

Expected<Octree> Octree::make(std::vector<Aabb> boxes, std::vector<Triangle3> triangles,
                              const OctreeOptions& o) {
  if (o.max_items == 0) return Status::errorf("octree: max_items must be ≥ 1, got 0");
  if (o.max_depth > kOctreeMaxDepth)
    return Status::errorf("octree: max_depth {} is above the limit {}", o.max_depth,
                          kOctreeMaxDepth);
  if (!(o.max_duplication >= 1))
    return Status::errorf("octree: max_duplication must be ≥ 1, got {}", o.max_duplication);

  Octree tree;
  tree.item_count_ = boxes.size();
  tree.boxes_ = std::move(boxes);
  tree.triangles_ = std::move(triangles);
  std::vector<uint32_t> ids;
  Aabb bounds;
  for (size_t i = 0; i < tree.boxes_.size(); ++i)
    if (isStorable(tree.boxes_[i])) {
      ids.push_back(uint32_t(i));
      bounds.extend(tree.boxes_[i]);
    }
  tree.skipped_ = tree.item_count_ - ids.size();
  if (ids.empty()) return tree;

  // The root cube at the lower corner, its upper corner rounded up until it holds every box
  // (and clamped to the largest float, where it stops being a cube).
  const float side = maxComponent(bounds.extent());
  tree.root_.min = bounds.min;
  for (int a = 0; a < 3; ++a) {
    float hi = std::min(bounds.min[a] + side, std::numeric_limits<float>::max());
    while (hi < bounds.max[a]) hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
    tree.root_.max[a] = hi;
  }
  tree.scene_abs_ = detail::maxAbsCoordinate(tree.root_);

  const uint64_t stored = ids.size();
  const uint64_t budget = std::max<uint64_t>(
      stored, uint64_t(std::min(double(o.max_duplication) * double(stored), double(UINT32_MAX))));
  uint64_t total = stored;  // references held by the leaves and the cells still pending

  struct Pending {
    uint32_t node, depth;
    Aabb cell;
    std::vector<uint32_t> items;
  };
  std::deque<Pending> queue;
  tree.nodes_.push_back({});
  queue.push_back({0, 0, tree.root_, std::move(ids)});
  std::array<std::vector<uint32_t>, 8> parts;
  while (!queue.empty()) {
    Pending p = std::move(queue.front());
    queue.pop_front();
    const uint64_t count = p.items.size();
    bool split = count > o.max_items && p.depth < o.max_depth && splittable(p.cell) &&
                 tree.nodes_.size() + 8 <= kMaxNodes;
    uint64_t sum = 0;
    if (split) {
      const Vec3f mid = childCell(p.cell, 0).max;
      for (auto& part : parts) part.clear();
      for (uint32_t id : p.items)
        forEachOverlappedOctant(tree.boxes_[id], mid, [&](uint32_t oct) {
          parts[oct].push_back(id);
          ++sum;
        });
      split = total - count + sum <= budget;
    }
    if (!split) {
      tree.nodes_[p.node] = {0, uint32_t(tree.items_.size()), uint32_t(count)};
      tree.items_.insert(tree.items_.end(), p.items.begin(), p.items.end());
      tree.depth_ = std::max(tree.depth_, p.depth);
      continue;
    }
    total = total - count + sum;
    const uint32_t child = uint32_t(tree.nodes_.size());
    tree.nodes_.resize(tree.nodes_.size() + 8);
    tree.nodes_[p.node].child = child;
    for (uint32_t oct = 0; oct < 8; ++oct)
      queue.push_back({child + oct, p.depth + 1, childCell(p.cell, oct), std::move(parts[oct])});
  }
  detail::toDepthFirstOrder<8>(tree.nodes_, tree.items_);
  return tree;
}

void Octree::overlapping(const Aabb& query, std::vector<uint32_t>& out) const {
  out.clear();
  if (nodes_.empty() || !query.overlaps(root_)) return;
  struct Entry {
    uint32_t node;
    Aabb cell;
  };
  std::array<Entry, kStackSize> stack;
  size_t top = 0;
  stack[top++] = {0, root_};
  while (top > 0) {
    const Entry e = stack[--top];
    const Node& n = nodes_[e.node];
    if (n.isLeaf()) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k)
        if (boxes_[items_[k]].overlaps(query)) out.push_back(items_[k]);
      continue;
    }
    for (uint32_t oct = 0; oct < 8; ++oct) {
      const Aabb c = childCell(e.cell, oct);
      if (c.overlaps(query)) stack[top++] = {n.child + oct, c};
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::vector<uint32_t> Octree::overlapping(const Aabb& query) const {
  std::vector<uint32_t> out;
  overlapping(query, out);
  return out;
}

// Depth first, children nearest first: the hit children of a cell are sorted by their (padded)
// entry parameter and pushed farthest first. A popped cell whose entry lies beyond the best hit
// so far is skipped: every triangle it holds that the ray hits is hit at or after that entry
// (octree.h, "Conservative traversal"), so it can neither beat nor tie the best.
std::optional<MeshHit> Octree::closestHit(const Ray& ray, float t_max) const {
  TESSERA_ASSERT(nodes_.empty() || hasTriangles(), "Octree::closestHit on a tree of boxes");
  detail::PaddedRay r;
  float t0, t1;
  if (nodes_.empty() || !hasTriangles() || !detail::padRay(ray, t_max, scene_abs_, r) ||
      !detail::clipPadded(r, root_.min, root_.max, t0, t1))
    return std::nullopt;
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  struct Entry {
    uint32_t node;
    float t0;
    Aabb cell;
  };
  std::array<Entry, kStackSize> stack;
  size_t top = 0;
  stack[top++] = {0, t0, root_};
  std::optional<MeshHit> best;
  while (top > 0) {
    const Entry e = stack[--top];
    if (best && e.t0 > best->t) continue;
    const Node& n = nodes_[e.node];
    if (n.isLeaf()) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k)
        detail::offerStoredTriangle(r, line, triangles_[items_[k]], boxes_[items_[k]], items_[k],
                                    best);
      continue;
    }
    Entry hit[8];
    int count = 0;
    for (uint32_t oct = 0; oct < 8; ++oct) {
      const Aabb c = childCell(e.cell, oct);
      float c0, c1;
      if (!detail::clipPadded(r, c.min, c.max, c0, c1) || (best && c0 > best->t)) continue;
      int k = count++;  // insertion by entry, then octant (stable: deterministic order)
      for (; k > 0 && hit[k - 1].t0 > c0; --k) hit[k] = hit[k - 1];
      hit[k] = {n.child + oct, c0, c};
    }
    for (int k = count - 1; k >= 0; --k) stack[top++] = hit[k];
  }
  return best;
}

bool Octree::anyHit(const Ray& ray, float t_max) const {
  TESSERA_ASSERT(nodes_.empty() || hasTriangles(), "Octree::anyHit on a tree of boxes");
  detail::PaddedRay r;
  float t0, t1;
  if (nodes_.empty() || !hasTriangles() || !detail::padRay(ray, t_max, scene_abs_, r) ||
      !detail::clipPadded(r, root_.min, root_.max, t0, t1))
    return false;
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  struct Entry {
    uint32_t node;
    Aabb cell;
  };
  std::array<Entry, kStackSize> stack;
  size_t top = 0;
  stack[top++] = {0, root_};
  while (top > 0) {
    const Entry e = stack[--top];
    const Node& n = nodes_[e.node];
    if (n.isLeaf()) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k)
        if (detail::testStoredTriangle(r, line, triangles_[items_[k]], boxes_[items_[k]]))
          return true;
      continue;
    }
    for (uint32_t oct = 0; oct < 8; ++oct) {
      const Aabb c = childCell(e.cell, oct);
      if (detail::clipPadded(r, c.min, c.max, t0, t1)) stack[top++] = {n.child + oct, c};
    }
  }
  return false;
}

}  // namespace tessera

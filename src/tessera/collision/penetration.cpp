// See penetration.h.
#include "tessera/collision/penetration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "tessera/geometry/distance.h"
#include "tessera/geometry/intersect_linear.h"
#include "tessera/geometry/separating_axis.h"

namespace tessera {
namespace {

// Crossings of the ray p + t·d, t ≥ 0, with the mesh.
uint32_t crossings(const ObbTree& tree, const Vec3d& p, const Vec3d& d) {
  const LinearT<double> ray{p, d, 0.0, std::numeric_limits<double>::infinity()};
  uint32_t count = 0;
  std::vector<uint32_t> stack{0};
  while (!stack.empty()) {
    const ObbTree::Node& n = tree.nodes()[stack.back()];
    stack.pop_back();
    if (!testIntersection(ray, n.box)) continue;
    if (n.isLeaf()) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i)
        count += testIntersection(ray, tree.triangles()[i]);
      continue;
    }
    stack.push_back(n.child);
    stack.push_back(n.child + 1);
  }
  return count;
}

// The vertices of `from` (in its frame) that lie in leaves whose boxes meet `region` (a box in
// from's frame), without repeats.
std::vector<Vec3d> verticesNear(const ObbTree& from, const Obbd& region) {
  std::vector<Vec3d> out;
  std::vector<uint32_t> stack{0};
  while (!stack.empty()) {
    const ObbTree::Node& n = from.nodes()[stack.back()];
    stack.pop_back();
    if (!testIntersection(n.box, region)) continue;
    if (n.isLeaf()) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i)
        for (const Vec3d& v : from.triangles()[i].v)
          if (region.contains(v)) out.push_back(v);
      continue;
    }
    stack.push_back(n.child);
    stack.push_back(n.child + 1);
  }
  std::sort(out.begin(), out.end(), [](const Vec3d& x, const Vec3d& y) {
    return x.x != y.x ? x.x < y.x : (x.y != y.y ? x.y < y.y : x.z < y.z);
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const Vec3d& x, const Vec3d& y) {
                          return x.x == y.x && x.y == y.y && x.z == y.z;
                        }),
            out.end());
  return out;
}

// The deepest vertex of `from` inside `into`: `rel` places from's frame in into's.
void deepest(const ObbTree& from, const ObbTree& into, const Pose& rel, bool from_is_a,
             Penetration& best, const Pose& into_pose) {
  // into's root box in from's frame.
  const Obbd region = transformed(into.nodes()[0].box, rel.inverse());
  for (const Vec3d& v : verticesNear(from, region)) {
    const Vec3d q = rel.apply(v);
    if (!containsPoint(into, q)) continue;
    const PointDistance d = closestPoint(into, q);
    if (d.distance > best.depth) {
      best.depth = d.distance;
      best.point = into_pose.apply(q);
      best.surface = into_pose.apply(d.closest);
      best.a_inside_b = from_is_a;
    }
  }
}

}  // namespace

bool containsPoint(const ObbTree& tree, const Vec3d& p) {
  if (tree.empty() || !tree.nodes()[0].box.contains(p)) return false;
  // Three fixed directions, far from the axes and from each other.
  static const Vec3d kDirections[3] = {normalize(Vec3d{0.5773, 0.6911, 0.4349}),
                                       normalize(Vec3d{-0.7193, 0.2241, 0.6575}),
                                       normalize(Vec3d{0.1349, -0.8623, 0.4884})};
  int odd = 0;
  for (const Vec3d& d : kDirections) odd += crossings(tree, p, d) & 1;
  return odd >= 2;
}

PointDistance closestPoint(const ObbTree& tree, const Vec3d& p) {
  PointDistance best;
  best.distance = std::numeric_limits<double>::infinity();
  if (tree.empty()) return best;
  struct Item {
    double bound;
    uint32_t node;
    bool operator>(const Item& o) const {
      return bound > o.bound || (bound == o.bound && node > o.node);
    }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  queue.push({distance(p, tree.nodes()[0].box).distance, 0});
  while (!queue.empty()) {
    const Item item = queue.top();
    queue.pop();
    if (item.bound >= best.distance) break;
    const ObbTree::Node& n = tree.nodes()[item.node];
    if (n.isLeaf()) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i) {
        const DistanceResult<double> r = distance(p, tree.triangles()[i]);
        if (r.distance < best.distance) {
          best.distance = r.distance;
          best.closest = r.closest[1];
          best.triangle = tree.triangleId(i);
        }
      }
      continue;
    }
    for (uint32_t c : {n.child, n.child + 1}) {
      const double bound = distance(p, tree.nodes()[c].box).distance;
      if (bound < best.distance) queue.push({bound, c});
    }
  }
  return best;
}

Penetration penetration(const ObbTree& a, const Pose& pa, const ObbTree& b, const Pose& pb) {
  Penetration best;
  if (a.empty() || b.empty()) return best;
  // a's frame to b's, and back.
  const Pose a_to_b = relative(pb, pa), b_to_a = relative(pa, pb);
  // Surfaces apart: either one mesh holds the other (then it holds any one vertex of it) or
  // no vertex is inside.
  best.colliding = collide(a, pa, b, pb);
  if (!best.colliding && !containsPoint(b, a_to_b.apply(a.triangles()[0].v[0])) &&
      !containsPoint(a, b_to_a.apply(b.triangles()[0].v[0])))
    return best;
  deepest(a, b, a_to_b, true, best, pb);
  deepest(b, a, b_to_a, false, best, pa);
  return best;
}

}  // namespace tessera

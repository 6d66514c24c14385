// See obb_tree.h.
#include "tessera/collision/obb_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "tessera/core/parallel.h"
#include "tessera/geometry/distance.h"
#include "tessera/geometry/obb_fit.h"
#include "tessera/geometry/separating_axis.h"
#include "tessera/geometry/triangle_exact.h"

namespace tessera {

namespace {

// First and second moments of a set of points about a fixed origin: their sum and the sum of
// their outer products (the six distinct entries). Sums of moments are the moments of the
// union, so a node's covariance costs one addition per triangle. The covariance only picks the
// box axes, whose extents are then fitted to the points themselves: the rounding of the
// moments' cancellation can cost tightness, never containment.
struct Moments {
  Vec3d s{0, 0, 0};
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;

  void add(const Vec3d& p) {
    s = s + p;
    xx += p.x * p.x, xy += p.x * p.y, xz += p.x * p.z;
    yy += p.y * p.y, yz += p.y * p.z, zz += p.z * p.z;
  }
  Moments& operator+=(const Moments& o) {
    s = s + o.s;
    xx += o.xx, xy += o.xy, xz += o.xz, yy += o.yy, yz += o.yz, zz += o.zz;
    return *this;
  }
  // Covariance times n (the eigenvectors do not depend on the scale) of n points.
  Mat3<double> covariance(double n) const {
    const Vec3d m = s / n;
    return Mat3<double>::fromRows({xx - n * m.x * m.x, xy - n * m.x * m.y, xz - n * m.x * m.z},
                                  {xy - n * m.x * m.y, yy - n * m.y * m.y, yz - n * m.y * m.z},
                                  {xz - n * m.x * m.z, yz - n * m.y * m.z, zz - n * m.z * m.z});
  }
};

// Meshes of at least kParallelTriangles are built in parallel below the top kParallelDepth
// levels (16 subtrees).
constexpr uint32_t kParallelDepth = 4;
constexpr size_t kParallelTriangles = 4096;

// The box axes need not be exact eigenvectors: axes off by ~1e-3 rad loosen a box by ~0.1%
// of its size (measured: no change in the query rates, a one-thread build 5–10% faster
// than at 1e-6).
constexpr double kAxisTolerance = 1e-3;

// The triangles shared by every builder: the permutation `order` (reordered in place as nodes
// split; builders work on disjoint ranges of it), with the centroids and moments precomputed,
// so that no triangle is copied until the tree order is final.
struct BuildInput {
  const ObbTreeOptions& options;
  const std::vector<Triangle3d>& tris;
  std::vector<uint32_t> order;
  std::vector<Vec3d> centroids;
  std::vector<Moments> moments;  // of each triangle's vertices, about the mesh's first vertex
};

// A range of order[] still to be built: the node `index` over order[first, first + count).
struct BuildTask {
  uint32_t index, first, count, depth;
};

// Builds nodes into the tree's array: a subtree's root in its given slot, its descendants in
// pairs from `next` on; with its own scratch.
struct Builder {
  BuildInput& in;
  ObbTree::Node* nodes;
  uint32_t next;                     // the slot of the next child pair
  std::vector<Vec3d> points;         // scratch
  std::vector<double> keys, sorted;  // scratch
  std::vector<uint32_t> moved;       // scratch

  // A node's box: its axes are the eigenvectors of the covariance of its triangles' vertices
  // (from the per-triangle moments, summed), except for a node of at most two triangles,
  // which gets the frame of its first triangle (its longest edge, the normal): tight for a
  // single triangle or a nearly flat pair and without an eigen-decomposition. A degenerate
  // triangle falls back to the covariance.
  Obbd fit(uint32_t first, uint32_t count) {
    points.clear();
    for (uint32_t k = first; k < first + count; ++k)
      for (const Vec3d& v : in.tris[in.order[k]].v) points.push_back(v);
    if (in.options.axis_aligned) {
      // The coordinate axes, cycled (keeping them right-handed) so that the thinnest is the
      // third: the normal of the node's rectangle swept sphere.
      const Obbd box = fitObbToAxes(Mat3<double>::identity(), points);
      const int k = box.extent.x <= std::min(box.extent.y, box.extent.z)
                        ? 0
                        : (box.extent.y <= box.extent.z ? 1 : 2);
      const Mat3<double> id = Mat3<double>::identity();
      return fitObbToAxes(Mat3<double>::fromRows(id[(k + 1) % 3], id[(k + 2) % 3], id[k]), points);
    }
    if (count <= 2) {
      const Triangle3d& t = in.tris[in.order[first]];
      int longest = 0;
      double best = -1;
      for (int e = 0; e < 3; ++e) {
        const double l = lengthSquared(t.v[(e + 1) % 3] - t.v[e]);
        if (l > best) best = l, longest = e;
      }
      const Vec3d n = t.normalTimesTwiceArea();
      if (best > 0 && lengthSquared(n) > 0) {
        const Vec3d x = normalize(t.v[(longest + 1) % 3] - t.v[longest]), z = normalize(n);
        return fitObbToAxes(Mat3<double>::fromRows(x, cross(z, x), z), points);
      }
    }
    Moments sum;
    for (uint32_t k = first; k < first + count; ++k) sum += in.moments[in.order[k]];
    Vec3d values;
    Mat3<double> axes;
    symmetricEigen(sum.covariance(3.0 * count), values, axes, kAxisTolerance);
    return fitObbToAxes(axes, points);
  }

  // Builds the subtree of `root` (a node already in `nodes`): fit its box, then split the
  // triangles by their centroids projected on the box's longest axis (at the mean or the
  // median), trying the other axes when one side would be empty, and halving by count when
  // every centroid projects to one value. Ranges reaching depth `stop_depth` are not built but
  // handed to `frontier` (when given). An explicit stack, not recursion: a skewed mesh may
  // give a deep tree.
  void build(const BuildTask& root, uint32_t stop_depth, std::vector<BuildTask>* frontier) {
    std::vector<BuildTask> tasks{root};
    while (!tasks.empty()) {
      const BuildTask task = tasks.back();
      tasks.pop_back();
      const uint32_t index = task.index, first = task.first, count = task.count;
      if (frontier && task.depth == stop_depth && count > in.options.leaf_triangles) {
        frontier->push_back(task);
        continue;
      }
      const Obbd box = fit(first, count);
      ObbTree::Node& node = nodes[index];
      node.box = box;
      // A single triangle is flat in its own frame: its rectangle is the box's face.
      node.rect[0] = box.extent.x;
      node.rect[1] = box.extent.y;
      if (count > 1) {
        const Rssd rss = fitRss(box, points);
        node.rect[0] = rss.length[0];
        node.rect[1] = rss.length[1];
        const Vec3d offset = box.toLocal(rss.center);
        node.rect_offset[0] = offset.x;
        node.rect_offset[1] = offset.y;
      }
      if (count <= in.options.leaf_triangles) {
        node.first = first;
        node.count = count;
        continue;
      }
      const uint32_t mid = split(box, first, count);
      const uint32_t child = next;
      next += 2;
      node.child = child;
      tasks.push_back({child + 1, mid, first + count - mid, task.depth + 1});
      tasks.push_back({child, first, mid - first, task.depth + 1});
    }
  }

  // Reorders order[first, first + count) into two non-empty runs; returns where the second
  // starts.
  uint32_t split(const Obbd& box, uint32_t first, uint32_t count) {
    int axes[3] = {0, 1, 2};
    std::sort(axes, axes + 3, [&](int i, int j) { return box.extent[i] > box.extent[j]; });
    uint32_t* begin = in.order.data() + first;
    for (int axis : axes) {
      const Vec3d dir = box.axis[axis];
      keys.resize(count);
      for (uint32_t k = 0; k < count; ++k) keys[k] = dot(dir, in.centroids[begin[k]]);
      double at;
      if (in.options.split == ObbSplit::kMedian) {
        sorted.assign(keys.begin(), keys.end());
        std::nth_element(sorted.begin(), sorted.begin() + count / 2, sorted.end());
        at = sorted[count / 2];
      } else {
        at = 0;
        for (double k : keys) at += k;
        at /= double(count);
      }
      // Stable: a triangle's place among equals follows the mesh order.
      uint32_t n_left = 0;
      for (uint32_t k = 0; k < count; ++k) n_left += keys[k] < at;
      if (n_left == 0 || n_left == count) continue;
      moved.resize(count);
      uint32_t l = 0, r = n_left;
      for (uint32_t k = 0; k < count; ++k) moved[keys[k] < at ? l++ : r++] = begin[k];
      std::copy(moved.begin(), moved.end(), begin);
      return first + n_left;
    }
    return first + count / 2;  // every centroid projects to one value on every axis
  }
};

Triangle3d transformed(const Triangle3d& t, const Pose& p) {
  Triangle3d o;
  for (int i = 0; i < 3; ++i) o.v[i] = p.apply(t.v[i]);
  return o;
}

// The double recursion: visits pairs (node of a, node of b) whose boxes overlap, descending
// the node with the larger box (by its largest extent), depth first, and calls leaf(ia, ib)
// for leaf pairs; leaf returns true to stop.
template <typename Leaf>
void descend(const ObbTree& a, const ObbTree& b, const Pose& rel, Leaf&& leaf) {
  if (a.empty() || b.empty()) return;
  std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}};
  // b's box placed in a's frame, kept while consecutive pairs share b's node (after a split of
  // a's node its nearer child comes next with the same b node).
  uint32_t placed = UINT32_MAX;
  Obbd box_b;
  while (!stack.empty()) {
    const auto [ia, ib] = stack.back();
    stack.pop_back();
    const ObbTree::Node& na = a.nodes()[ia];
    const ObbTree::Node& nb = b.nodes()[ib];
    if (ib != placed) {
      box_b = transformed(nb.box, rel);
      placed = ib;
    }
    if (!testIntersection(na.box, box_b)) continue;
    if (na.isLeaf() && nb.isLeaf()) {
      if (leaf(na, nb)) return;
      continue;
    }
    const double ea = std::max({na.box.extent.x, na.box.extent.y, na.box.extent.z});
    const double eb = std::max({nb.box.extent.x, nb.box.extent.y, nb.box.extent.z});
    // The child whose centre is nearer the other box's centre goes first: on the benchmark's
    // colliding poses this finds the first contact after half as many box tests as the fixed
    // order (128 against 276 a query), and a quarter as many as farther-first.
    if (!na.isLeaf() && (nb.isLeaf() || ea >= eb)) {
      const uint32_t c = na.child;
      const bool near_first = lengthSquared(a.nodes()[c].box.center - box_b.center) <=
                              lengthSquared(a.nodes()[c + 1].box.center - box_b.center);
      stack.emplace_back(near_first ? c + 1 : c, ib);  // popped second
      stack.emplace_back(near_first ? c : c + 1, ib);
    } else {
      const uint32_t c = nb.child;
      auto distance2 = [&](uint32_t k) {
        return lengthSquared(rel.apply(b.nodes()[k].box.center) - na.box.center);
      };
      const bool near_first = distance2(c) <= distance2(c + 1);
      stack.emplace_back(ia, near_first ? c + 1 : c);
      stack.emplace_back(ia, near_first ? c : c + 1);
    }
  }
}

// Node b's box in the frame of node a's box, from b's box already placed in a's mesh frame:
// r[i][j] = a.axis[i] · b.axis[j], t = b's centre in a's box coordinates.
struct BoxPair {
  Mat3<double> r;
  Vec3d t;
};

inline BoxPair boxPair(const Obbd& a, const Obbd& placed_b) {
  BoxPair f;
  const Vec3d d = placed_b.center - a.center;
  f.t = {dot(a.axis[0], d), dot(a.axis[1], d), dot(a.axis[2], d)};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) f.r[i][j] = dot(a.axis[i], placed_b.axis[j]);
  return f;
}

// The distance bound of a node pair (b's box placed in a's mesh frame by `rel`): the distance
// between their rectangle swept spheres. (The gap between the boxes on their face axes, tried
// as a second bound, cost more than the pairs it pruned.)
inline double nodeBound(const ObbTree::Node& a, const ObbTree::Node& b, const Obbd& placed_b,
                        const Pose& rel) {
  const BoxPair f = boxPair(a.box, placed_b);
  // b's rectangle centre relative to a's, in a's box frame.
  const Vec3d t{
      f.t.x + f.r[0][0] * b.rect_offset[0] + f.r[0][1] * b.rect_offset[1] - a.rect_offset[0],
      f.t.y + f.r[1][0] * b.rect_offset[0] + f.r[1][1] * b.rect_offset[1] - a.rect_offset[1],
      f.t.z + f.r[2][0] * b.rect_offset[0] + f.r[2][1] * b.rect_offset[1]};
  const double rect = rectangleDistanceSquared(a.rect[0], a.rect[1], f.r, t, b.rect[0], b.rect[1]);
  // The sizes and positions, by their L1 norms (≥ the lengths, no square roots).
  auto l1 = [](const Vec3d& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); };
  const double scale = l1(a.box.center) + l1(b.box.center) + l1(rel.translation) + a.rect[0] +
                       a.rect[1] + b.rect[0] + b.rect[1] + a.box.extent.z + b.box.extent.z +
                       std::abs(a.rect_offset[0]) + std::abs(a.rect_offset[1]) +
                       std::abs(b.rect_offset[0]) + std::abs(b.rect_offset[1]);
  return distanceLowerBound(rect, a.box.extent.z, b.box.extent.z, scale);
}

// A lower bound on the distance between two triangles: how far one lies entirely on one side
// of the other's plane (0 when both planes cut the other triangle, or for a zero-area one).
double planeGap(const Triangle3d& a, const Triangle3d& b) {
  auto side = [](const Triangle3d& t, const Triangle3d& o) {
    const Vec3d n = t.normalTimesTwiceArea();
    const double nn = length(n);
    if (!(nn > 0)) return 0.0;
    const double h0 = dot(n, o.v[0] - t.v[0]), h1 = dot(n, o.v[1] - t.v[0]),
                 h2 = dot(n, o.v[2] - t.v[0]);
    const double lo = std::min({h0, h1, h2}), hi = std::max({h0, h1, h2});
    return std::max({0.0, lo, -hi}) / nn;
  };
  return std::max(side(a, b), side(b, a));
}

}  // namespace

Pose relative(const Pose& pa, const Pose& pb) {
  const Mat3<double> rt = transpose(pa.rotation);
  return {rt * pb.rotation, rt * (pb.translation - pa.translation)};
}

Obbd transformed(const Obbd& box, const Pose& p) {
  Obbd o = box;
  o.center = p.apply(box.center);
  for (int i = 0; i < 3; ++i) o.axis[i] = p.rotation * box.axis[i];
  return o;
}

Expected<ObbTree> ObbTree::build(const TriangleMesh& mesh, const ObbTreeOptions& options) {
  if (options.leaf_triangles == 0) return Status::errorf("OBB tree: leaf_triangles must be ≥ 1");
  if (mesh.indices.size() % 3 != 0)
    return Status::errorf("OBB tree: index count {} is not a multiple of 3", mesh.indices.size());
  ObbTree tree;
  const size_t n = mesh.triangleCount();
  tree.triangles_.resize(n);
  tree.ids_.resize(n);
  for (size_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * t + size_t(k)];
      if (v >= mesh.positions.size())
        return Status::errorf("OBB tree: triangle {} uses vertex {}, the mesh has {}", t, v,
                              mesh.positions.size());
      const Vec3f& p = mesh.positions[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return Status::errorf("OBB tree: vertex {} (of triangle {}) is not finite", v, t);
      tree.triangles_[t].v[k] = Vec3d{p.x, p.y, p.z};
    }
    tree.ids_[t] = uint32_t(t);
  }
  if (n == 0) return tree;
  BuildInput in{options, tree.triangles_, {}, {}, {}};
  in.order.resize(n);
  in.centroids.resize(n);
  in.moments.resize(n);
  const Vec3d origin = tree.triangles_[0].v[0];
  for (uint32_t t = 0; t < uint32_t(n); ++t) {
    in.order[t] = t;
    in.centroids[t] = tree.triangles_[t].centroid();
    for (const Vec3d& v : tree.triangles_[t].v) in.moments[t].add(v - origin);
  }
  // The top kParallelDepth levels in order, then the subtrees below them in parallel, straight
  // into the node array: a subtree of c triangles has at most 2c − 1 nodes (exactly that with
  // one triangle per leaf), so each gets a fixed range after the top's nodes, in frontier
  // order, and the layout does not depend on the threads. Ranges left partly unused (leaves of
  // several triangles) are closed up afterwards.
  tree.nodes_.resize(2 * n - 1);
  Builder top{in, tree.nodes_.data(), 1, {}, {}, {}, {}};
  std::vector<BuildTask> frontier;
  top.build({0, 0, uint32_t(n), 0}, n >= kParallelTriangles ? kParallelDepth : UINT32_MAX,
            &frontier);
  std::vector<uint32_t> start(frontier.size()), end(frontier.size());
  uint32_t cursor = top.next;
  for (size_t i = 0; i < frontier.size(); ++i) {
    start[i] = cursor;
    cursor += 2 * frontier[i].count - 2;
  }
  parallelFor(frontier.size(), 1, [&](size_t begin, size_t stop) {
    for (size_t i = begin; i < stop; ++i) {
      Builder sub{in, tree.nodes_.data(), start[i], {}, {}, {}, {}};
      sub.build({frontier[i].index, frontier[i].first, frontier[i].count, 0}, 0, nullptr);
      end[i] = sub.next;
    }
  });
  uint32_t size = top.next;
  bool full = true;  // every range used up (always so with one triangle per leaf)
  for (size_t i = 0; i < frontier.size(); ++i)
    full = full && end[i] == (i + 1 < frontier.size() ? start[i + 1] : cursor);
  if (full) {
    size = frontier.empty() ? top.next : cursor;
  } else {
    // Close up the ranges: range i moves down by the slots left unused before it.
    std::vector<uint32_t> moved_to(frontier.size());
    size = top.next;
    for (size_t i = 0; i < frontier.size(); ++i) {
      moved_to[i] = size;
      size += end[i] - start[i];
    }
    auto relocate = [&](uint32_t c) {
      const size_t i = size_t(std::upper_bound(start.begin(), start.end(), c) - start.begin());
      return i == 0 ? c : c - start[i - 1] + moved_to[i - 1];
    };
    for (size_t i = 0; i < frontier.size(); ++i)
      std::copy(tree.nodes_.begin() + start[i], tree.nodes_.begin() + end[i],
                tree.nodes_.begin() + moved_to[i]);
    for (uint32_t k = 0; k < size; ++k)
      if (!tree.nodes_[k].isLeaf()) tree.nodes_[k].child = relocate(tree.nodes_[k].child);
  }
  tree.nodes_.resize(size);
  const std::vector<uint32_t>& order = in.order;
  // Triangles in tree order.
  std::vector<Triangle3d> ordered(n);
  for (size_t k = 0; k < n; ++k) {
    ordered[k] = tree.triangles_[order[k]];
    tree.ids_[k] = order[k];
  }
  tree.triangles_ = std::move(ordered);
  return tree;
}

bool collide(const ObbTree& a, const Pose& pa, const ObbTree& b, const Pose& pb) {
  const Pose rel = relative(pa, pb);
  bool hit = false;
  descend(a, b, rel, [&](const ObbTree::Node& na, const ObbTree::Node& nb) {
    for (uint32_t j = nb.first; j < nb.first + nb.count && !hit; ++j) {
      const Triangle3d tb = transformed(b.triangles()[j], rel);
      for (uint32_t i = na.first; i < na.first + na.count && !hit; ++i)
        hit = testIntersectionExact(a.triangles()[i], tb);
    }
    return hit;
  });
  return hit;
}

std::vector<std::pair<uint32_t, uint32_t>> contacts(const ObbTree& a, const Pose& pa,
                                                    const ObbTree& b, const Pose& pb) {
  const Pose rel = relative(pa, pb);
  std::vector<std::pair<uint32_t, uint32_t>> out;
  descend(a, b, rel, [&](const ObbTree::Node& na, const ObbTree::Node& nb) {
    for (uint32_t j = nb.first; j < nb.first + nb.count; ++j) {
      const Triangle3d tb = transformed(b.triangles()[j], rel);
      for (uint32_t i = na.first; i < na.first + na.count; ++i)
        if (testIntersectionExact(a.triangles()[i], tb))
          out.emplace_back(a.triangleId(i), b.triangleId(j));
    }
    return false;
  });
  std::sort(out.begin(), out.end());
  return out;
}

// Best-first branch and bound over node pairs ordered by their lower bound (nodeBound, the RSS
// distance): a pair whose bound is no less than the best distance found cannot improve
// it, and since pairs come out in increasing bound, the first such pair ends the search. A
// pair is expanded into its children on the larger side, or on both sides when the two boxes
// are of a size (fewer expansions for the same bounds); leaf pairs get exact triangle
// distances, after the plane-gap filter.
TreeDistance minimumDistance(const ObbTree& a, const Pose& pa, const ObbTree& b, const Pose& pb) {
  TreeDistance best;
  best.distance = std::numeric_limits<double>::infinity();
  best.triangle_a = best.triangle_b = UINT32_MAX;
  if (a.empty() || b.empty()) return best;
  const Pose rel = relative(pa, pb);
  // Ordered by the bound alone: equal bounds come out in an order fixed by the sequence of
  // operations, which depends only on the input, so the result is deterministic.
  struct Item {
    double bound;
    uint32_t ia, ib;
    bool operator>(const Item& o) const { return bound > o.bound; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  Vec3d wa{}, wb{};  // witnesses in a's frame
  // The pair to expand next: taken from the queue, or kept from the last expansion when its
  // nearest child pair is no farther than the queue's best (what the queue would give back).
  Item item{nodeBound(a.nodes()[0], b.nodes()[0], transformed(b.nodes()[0].box, rel), rel), 0, 0};
  while (item.bound < best.distance) {
    const ObbTree::Node& na = a.nodes()[item.ia];
    const ObbTree::Node& nb = b.nodes()[item.ib];
    Item next[4]{};
    int n_next = 0;
    if (na.isLeaf() && nb.isLeaf()) {
      for (uint32_t j = nb.first; j < nb.first + nb.count; ++j) {
        const Triangle3d tb = transformed(b.triangles()[j], rel);
        for (uint32_t i = na.first; i < na.first + na.count; ++i) {
          if (planeGap(a.triangles()[i], tb) >= best.distance) continue;
          const DistanceResult<double> r = distance(a.triangles()[i], tb);
          if (r.distance < best.distance) {
            best.distance = r.distance;
            best.triangle_a = a.triangleId(i);
            best.triangle_b = b.triangleId(j);
            wa = r.closest[0];
            wb = r.closest[1];
          }
        }
      }
      if (best.distance == 0) break;
    } else {
      const double ea = std::max({na.box.extent.x, na.box.extent.y, na.box.extent.z});
      const double eb = std::max({nb.box.extent.x, nb.box.extent.y, nb.box.extent.z});
      // Descend a, b, or both when their boxes are of a size (each within twice the other).
      const bool split_a = !na.isLeaf() && (nb.isLeaf() || 2 * ea >= eb);
      const bool split_b = !nb.isLeaf() && (na.isLeaf() || 2 * eb >= ea);
      const uint32_t a0 = split_a ? na.child : item.ia, a1 = split_a ? na.child + 1 : item.ia;
      const uint32_t b0 = split_b ? nb.child : item.ib, b1 = split_b ? nb.child + 1 : item.ib;
      for (uint32_t jb = b0; jb <= b1; ++jb) {
        const ObbTree::Node& child_b = b.nodes()[jb];
        const Obbd placed = transformed(child_b.box, rel);  // shared by a's children
        for (uint32_t ja = a0; ja <= a1; ++ja)
          next[n_next++] = {nodeBound(a.nodes()[ja], child_b, placed, rel), ja, jb};
      }
    }
    // Continue with the nearest child pair if the queue holds nothing nearer; queue the rest.
    int nearest = -1;
    for (int k = 0; k < n_next; ++k)
      if (next[k].bound < best.distance && (nearest < 0 || next[nearest] > next[k])) nearest = k;
    for (int k = 0; k < n_next; ++k)
      if (k != nearest && next[k].bound < best.distance) queue.push(next[k]);
    if (nearest >= 0) {
      if (queue.empty() || !(next[nearest] > queue.top())) {
        item = next[nearest];
        continue;
      }
      queue.push(next[nearest]);
    }
    if (queue.empty()) break;
    item = queue.top();
    queue.pop();
  }
  best.point_a = pa.apply(wa);
  best.point_b = pa.apply(wb);
  return best;
}

}  // namespace tessera

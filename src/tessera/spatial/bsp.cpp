// BSP tree of convex polygons — seed 004 slides 32–35 (makeBSP with "choose five candidates",
// showBSP) and seed 000 "Optimization structures" (BSP; BSP in Painter's Algorithm). See bsp.h.
#include "tessera/spatial/bsp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "tessera/geometry/predicates.h"

namespace tessera {

namespace {

// The range in which orient3d is exact (predicates.h): 0 or 2^−300 ≤ |x| ≤ 2^300.
bool inPredicateRange(double x) {
  const double a = std::fabs(x);
  return a == 0 || (a >= 0x1p-300 && a <= 0x1p300);
}

bool collinear(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  // Three points are collinear iff their projections onto the three coordinate planes are.
  return orient2dSign({a.x, a.y}, {b.x, b.y}, {c.x, c.y}) == 0 &&
         orient2dSign({a.y, a.z}, {b.y, b.z}, {c.y, c.z}) == 0 &&
         orient2dSign({a.z, a.x}, {b.z, b.x}, {c.z, c.x}) == 0;
}

// Twice the area vector of a polygon (fan from its first vertex): its length is twice the area
// of a planar convex polygon.
Vec3d areaVector(std::span<const Vec3d> v) {
  Vec3d s{0, 0, 0};
  for (size_t k = 1; k + 1 < v.size(); ++k) s += cross(v[k] - v[0], v[k + 1] - v[0]);
  return s;
}

double area(std::span<const Vec3d> v) {
  return 0.5 * length(areaVector(v));
}

// The reference triangle of a polygon: three vertices that span its plane, the best
// conditioned the double arithmetic finds (the vertex farthest from v0, then the one making
// the largest triangle with them), confirmed non-collinear exactly; otherwise the first exactly
// non-collinear triple. False: every triple is collinear (a degenerate polygon).
bool referenceTriangle(std::span<const Vec3d> v, std::array<Vec3d, 3>& ref) {
  const size_t n = v.size();
  if (n < 3) return false;
  size_t i = 1;
  for (size_t k = 2; k < n; ++k)
    if (lengthSquared(v[k] - v[0]) > lengthSquared(v[i] - v[0])) i = k;
  size_t j = i == 1 ? 2 : 1;
  double best = -1;
  for (size_t k = 1; k < n; ++k) {
    if (k == i) continue;
    const double a = lengthSquared(cross(v[i] - v[0], v[k] - v[0]));
    if (a > best) best = a, j = k;
  }
  if (!collinear(v[0], v[i], v[j])) {
    ref = {v[0], v[std::min(i, j)], v[std::max(i, j)]};
    return true;
  }
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b)
      for (size_t c = b + 1; c < n; ++c)
        if (!collinear(v[a], v[b], v[c])) {
          ref = {v[a], v[b], v[c]};
          return true;
        }
  return false;
}

bool lexLess(const Vec3d& a, const Vec3d& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

enum class Side { kCoplanar, kFront, kBack, kSpanning };

// A polygon (or piece of one) while the tree is built.
struct WorkPolygon {
  uint32_t first, count;  // Builder::pool
  uint32_t polygon;       // the input polygon it is (part of)
  uint32_t cut;           // its split history so far
};

struct WorkItem {
  std::vector<uint32_t> polygons;  // Builder::work indices
  uint32_t parent;                 // kBspNone for the root
  bool front;                      // which child of the parent it becomes
  uint32_t depth;
};

class Builder {
 public:
  Builder(const BspOptions& options, std::vector<uint32_t> ids, BspTree& tree)
      : ids_(std::move(ids)), opt_(options), tree_(tree) {}

  uint32_t addInput(std::span<const Vec3d> v, uint32_t polygon) {
    WorkPolygon w{uint32_t(pool_.size()), uint32_t(v.size()), polygon, kBspNone};
    pool_.insert(pool_.end(), v.begin(), v.end());
    work_.push_back(w);
    return uint32_t(work_.size() - 1);
  }

  void build(std::vector<uint32_t> all) {
    if (all.empty()) return;
    std::vector<WorkItem> stack;
    stack.push_back({std::move(all), kBspNone, false, 1});
    while (!stack.empty()) {
      WorkItem item = std::move(stack.back());
      stack.pop_back();
      process(item, stack);
    }
  }

 private:
  std::span<const Vec3d> verts(const WorkPolygon& w) const {
    return {pool_.data() + w.first, w.count};
  }

  int vertexSide(const std::array<Vec3d, 3>& r, const Vec3d& p) const {
    // orient3d > 0 when p is below the plane (opposite to the normal (b − a) × (c − a)).
    return -orient3dSign(r[0], r[1], r[2], p);
  }

  // The exact side of w against the plane of reference triangle r; `signs` gets the side of
  // each vertex when the answer is not kCoplanar.
  Side classify(const WorkPolygon& w, const std::array<Vec3d, 3>& r, std::vector<int>* signs) {
    // A piece of a polygon is coplanar when its input polygon is, whatever the rounding of its
    // new vertices; an uncut polygon's vertices are its input ones, which decide it alone.
    if (w.cut != kBspNone) {
      const std::array<Vec3d, 3>& own = tree_.reference[w.polygon];
      if (vertexSide(r, own[0]) == 0 && vertexSide(r, own[1]) == 0 && vertexSide(r, own[2]) == 0)
        return Side::kCoplanar;
    }
    bool pos = false, neg = false;
    if (signs) signs->resize(w.count);
    for (uint32_t k = 0; k < w.count; ++k) {
      const int s = vertexSide(r, pool_[w.first + k]);
      if (signs) (*signs)[k] = s;
      pos = pos || s > 0;
      neg = neg || s < 0;
    }
    if (pos && neg) return Side::kSpanning;
    if (pos) return Side::kFront;
    if (neg) return Side::kBack;
    return Side::kCoplanar;  // every vertex on the plane (a non-planar input polygon)
  }

  uint32_t chooseSplitter(const std::vector<uint32_t>& list) {
    const size_t n = list.size();
    const size_t k = std::clamp<size_t>(size_t(std::max(opt_.candidates, 1)), 1, n);
    uint32_t best = list[0];
    double best_score = std::numeric_limits<double>::infinity();
    if (k == 1 || n == 1) return best;
    for (size_t c = 0; c < k; ++c) {
      const uint32_t cand = list[c * n / k];  // evenly spaced: deterministic
      const std::array<Vec3d, 3>& r = tree_.reference[work_[cand].polygon];
      double split = 0, front = 0, back = 0;
      for (uint32_t p : list) {
        if (p == cand) continue;
        switch (classify(work_[p], r, nullptr)) {
          case Side::kFront:
            ++front;
            break;
          case Side::kBack:
            ++back;
            break;
          case Side::kSpanning:
            ++split, ++front, ++back;
            break;
          case Side::kCoplanar:
            break;
        }
      }
      const double score =
          opt_.split_weight * split + opt_.balance_weight * std::fabs(front - back);
      if (score < best_score) best_score = score, best = cand;
    }
    return best;
  }

  // Cuts w by node's plane into its front and back pieces (signs from classify). Returns false
  // when the cut would leave a sliver: then `side` says where the whole polygon goes.
  bool split(const WorkPolygon& w, const std::vector<int>& signs, uint32_t node, uint32_t& front,
             uint32_t& back, Side& side) {
    const Planed& plane = tree_.nodes[node].plane;
    std::vector<Vec3d>& fv = scratch_front_;
    std::vector<Vec3d>& bv = scratch_back_;
    fv.clear(), bv.clear();
    const auto push = [](std::vector<Vec3d>& out, const Vec3d& p) {
      if (out.empty() || !(out.back() == p)) out.push_back(p);
    };
    for (uint32_t k = 0; k < w.count; ++k) {
      const uint32_t k1 = (k + 1) % w.count;
      const Vec3d& a = pool_[w.first + k];
      const Vec3d& b = pool_[w.first + k1];
      const int sa = signs[k], sb = signs[k1];
      if (sa >= 0) push(fv, a);
      if (sa <= 0) push(bv, a);
      if (sa * sb < 0) {
        // From the lexicographically smaller endpoint, so the neighbour across a shared edge
        // computes the same point.
        const bool swap = lexLess(b, a);
        const Vec3d& p = swap ? b : a;
        const Vec3d& q = swap ? a : b;
        const double dp = plane.signedDistance(p), dq = plane.signedDistance(q);
        double t = dp - dq != 0 ? dp / (dp - dq) : 0.5;
        t = std::clamp(t, 0.0, 1.0);
        const Vec3d x = p + (q - p) * t;
        push(fv, x);
        push(bv, x);
      }
    }
    while (fv.size() > 1 && fv.front() == fv.back()) fv.pop_back();
    while (bv.size() > 1 && bv.front() == bv.back()) bv.pop_back();
    const double af = fv.size() >= 3 ? area(fv) : 0.0;
    const double ab = bv.size() >= 3 ? area(bv) : 0.0;
    if (std::min(af, ab) <= opt_.sliver_area * (af + ab)) {
      side = af >= ab ? Side::kFront : Side::kBack;
      ++tree_.stats.slivers_avoided;
      return false;
    }
    const auto add = [&](const std::vector<Vec3d>& v, int s) {
      tree_.cuts.push_back({w.cut, node, s});
      WorkPolygon piece{uint32_t(pool_.size()), uint32_t(v.size()), w.polygon,
                        uint32_t(tree_.cuts.size() - 1)};
      pool_.insert(pool_.end(), v.begin(), v.end());
      work_.push_back(piece);
      return uint32_t(work_.size() - 1);
    };
    front = add(fv, +1);
    back = add(bv, -1);
    ++tree_.stats.splits;
    return true;
  }

  void process(WorkItem& item, std::vector<WorkItem>& stack) {
    const uint32_t splitter = chooseSplitter(item.polygons);
    const uint32_t node = uint32_t(tree_.nodes.size());
    {
      BspNode nd;
      const std::array<Vec3d, 3>& r = tree_.reference[work_[splitter].polygon];
      nd.plane = Planed::fromPoints(r[0], r[1], r[2]);
      nd.polygon = work_[splitter].polygon;
      nd.first_fragment = uint32_t(tree_.fragments.size());
      tree_.nodes.push_back(nd);
    }
    if (item.parent == kBspNone) {
      tree_.root = node;
    } else if (item.front) {
      tree_.nodes[item.parent].front = node;
    } else {
      tree_.nodes[item.parent].back = node;
    }
    tree_.stats.depth = std::max(tree_.stats.depth, item.depth);

    const std::array<Vec3d, 3> r = tree_.reference[work_[splitter].polygon];
    WorkItem front_item{{}, node, true, item.depth + 1};
    WorkItem back_item{{}, node, false, item.depth + 1};
    std::vector<int>& signs = scratch_signs_;
    for (uint32_t p : item.polygons) {
      const Side s = p == splitter ? Side::kCoplanar : classify(work_[p], r, &signs);
      switch (s) {
        case Side::kCoplanar:
          emit(work_[p], node);
          break;
        case Side::kFront:
          front_item.polygons.push_back(p);
          break;
        case Side::kBack:
          back_item.polygons.push_back(p);
          break;
        case Side::kSpanning: {
          uint32_t f = 0, b = 0;
          Side whole = Side::kFront;
          const WorkPolygon w = work_[p];  // split() grows work_
          if (split(w, signs, node, f, b, whole)) {
            front_item.polygons.push_back(f);
            back_item.polygons.push_back(b);
          } else {
            (whole == Side::kFront ? front_item : back_item).polygons.push_back(p);
          }
          break;
        }
      }
    }
    tree_.nodes[node].fragment_count =
        uint32_t(tree_.fragments.size()) - tree_.nodes[node].first_fragment;
    item.polygons.clear();
    item.polygons.shrink_to_fit();
    if (!back_item.polygons.empty()) stack.push_back(std::move(back_item));
    if (!front_item.polygons.empty()) stack.push_back(std::move(front_item));
  }

  void emit(const WorkPolygon& w, uint32_t node) {
    BspFragment f;
    f.id = ids_[w.polygon];
    f.polygon = w.polygon;
    f.first_vertex = uint32_t(tree_.vertices.size());
    f.vertex_count = w.count;
    f.node = node;
    f.cut = w.cut;
    const std::span<const Vec3d> v = verts(w);
    tree_.vertices.insert(tree_.vertices.end(), v.begin(), v.end());
    tree_.fragments.push_back(f);
  }

 private:
  std::vector<uint32_t> ids_;  // payload per input polygon
  const BspOptions& opt_;
  BspTree& tree_;
  std::vector<Vec3d> pool_;
  std::vector<WorkPolygon> work_;
  std::vector<Vec3d> scratch_front_, scratch_back_;
  std::vector<int> scratch_signs_;
};

}  // namespace

Expected<BspTree> buildBsp(std::span<const Vec3d> vertices, std::span<const uint32_t> offsets,
                           std::span<const uint32_t> ids, const BspOptions& options) {
  const size_t n = offsets.empty() ? 0 : offsets.size() - 1;
  if (!ids.empty() && ids.size() != n)
    return Status::errorf("bsp: {} ids for {} polygons (give one per polygon, or none)", ids.size(),
                          n);
  if (options.candidates < 1)
    return Status::errorf("bsp: candidates is {}, needs at least 1", options.candidates);
  if (!(options.split_weight >= 0) || !(options.balance_weight >= 0) ||
      !(options.sliver_area >= 0 && options.sliver_area < 0.5))
    return Status::errorf(
        "bsp: weights must be ≥ 0 and sliver_area in [0, 0.5) (split {}, balance {}, sliver {})",
        options.split_weight, options.balance_weight, options.sliver_area);
  for (size_t i = 0; i < n; ++i) {
    if (offsets[i + 1] < offsets[i])
      return Status::errorf("bsp: offsets[{}] = {} is below offsets[{}] = {}", i + 1,
                            offsets[i + 1], i, offsets[i]);
    if (offsets[i + 1] > vertices.size())
      return Status::errorf("bsp: polygon {} ends at vertex {} but there are {} vertices", i,
                            offsets[i + 1], vertices.size());
    for (uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const Vec3d& p = vertices[k];
      if (!isFinite(p))
        return Status::errorf("bsp: polygon {} vertex {} is not finite ({}, {}, {})", i,
                              k - offsets[i], p.x, p.y, p.z);
      if (!inPredicateRange(p.x) || !inPredicateRange(p.y) || !inPredicateRange(p.z))
        return Status::errorf(
            "bsp: polygon {} vertex {} = ({}, {}, {}) is outside the exact predicates' range "
            "(0 or 2^-300 ≤ |x| ≤ 2^300)",
            i, k - offsets[i], p.x, p.y, p.z);
    }
  }

  BspTree tree;
  tree.stats.input_polygons = n;
  tree.reference.assign(n, {Vec3d{0, 0, 0}, Vec3d{0, 0, 0}, Vec3d{0, 0, 0}});
  std::vector<uint32_t> payload(n);
  for (size_t i = 0; i < n; ++i) payload[i] = ids.empty() ? uint32_t(i) : ids[i];
  Builder b(options, std::move(payload), tree);
  std::vector<uint32_t> all;
  all.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const std::span<const Vec3d> v = vertices.subspan(offsets[i], offsets[i + 1] - offsets[i]);
    if (!referenceTriangle(v, tree.reference[i])) {
      ++tree.stats.degenerate_skipped;
      continue;
    }
    all.push_back(b.addInput(v, uint32_t(i)));
  }
  b.build(std::move(all));
  tree.stats.nodes = tree.nodes.size();
  tree.stats.fragments = tree.fragments.size();
  return tree;
}

Expected<BspTree> buildBsp(std::span<const Vec3f> vertices, std::span<const uint32_t> offsets,
                           std::span<const uint32_t> ids, const BspOptions& options) {
  std::vector<Vec3d> v(vertices.size());
  for (size_t k = 0; k < v.size(); ++k) v[k] = vecCast<double>(vertices[k]);
  return buildBsp(std::span<const Vec3d>(v), offsets, ids, options);
}

int bspViewerSide(const BspTree& tree, const BspNode& node, const BspViewer& viewer) {
  if (viewer.direction == Vec3d{0, 0, 0}) {
    const std::array<Vec3d, 3>& r = tree.reference[node.polygon];
    return -orient3dSign(r[0], r[1], r[2], viewer.point);
  }
  // At infinity behind the direction: in front iff the normal points back towards the viewer.
  const double s = -dot(node.plane.normal, viewer.direction);
  return s > 0 ? 1 : s < 0 ? -1 : 0;
}

size_t bspTraverse(const BspTree& tree, const BspViewer& viewer, BspOrder order,
                   std::span<uint32_t> out) {
  TESSERA_ASSERT(out.size() >= tree.fragments.size(), "bspTraverse: output span too small");
  TESSERA_ASSERT(tree.nodes.size() < 0x80000000u, "bspTraverse: node index needs its top bit");
  if (tree.root == kBspNone) return 0;
  // Items: a node to expand (its index) or a node whose fragments to write (~index). Expanding
  // pushes three items and pops one, so the stack never exceeds 2·depth + 1.
  std::vector<uint32_t> stack;
  stack.reserve(2 * size_t(tree.stats.depth) + 2);
  stack.push_back(tree.root);
  size_t count = 0;
  const bool back_to_front = order == BspOrder::kBackToFront;
  while (!stack.empty()) {
    const uint32_t item = stack.back();
    stack.pop_back();
    if (item & 0x80000000u) {
      const BspNode& nd = tree.nodes[~item];
      for (uint32_t k = 0; k < nd.fragment_count; ++k) out[count++] = nd.first_fragment + k;
      continue;
    }
    const BspNode& nd = tree.nodes[item];
    const bool viewer_front = bspViewerSide(tree, nd, viewer) >= 0;
    // Back to front: the far subtree first (the back one when the viewer is in front).
    const uint32_t first = viewer_front == back_to_front ? nd.back : nd.front;
    const uint32_t last = viewer_front == back_to_front ? nd.front : nd.back;
    if (last != kBspNone) stack.push_back(last);
    stack.push_back(~item);
    if (first != kBspNone) stack.push_back(first);
  }
  return count;
}

std::vector<uint32_t> bspTraverse(const BspTree& tree, const BspViewer& viewer, BspOrder order) {
  std::vector<uint32_t> out(tree.fragments.size());
  out.resize(bspTraverse(tree, viewer, order, out));
  return out;
}

}  // namespace tessera

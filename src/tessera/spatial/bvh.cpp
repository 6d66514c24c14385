// Binned-SAH BVH build, collapse to 8-wide nodes, refit and ray/box queries — seed 000
// "Optimization structures", seed 004 "Ray casting". See bvh.h.
#include "tessera/spatial/bvh.h"

#include <tbb/global_control.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "tessera/core/parallel.h"
#include "tessera/spatial/detail/bvh_kernels.h"

namespace tessera {

namespace {

constexpr int kBins = 16;
constexpr size_t kParallelThreshold =
    8192;  // ranges larger than this build their halves in parallel
constexpr uint32_t kParallelBinning = 131072;  // ranges above this may bin in parallel
constexpr size_t kBinningGrain = 32768;        // primitives per chunk there
constexpr int kMaxSahDepth = 48;               // deeper, split at the median (bounds the depth)
constexpr int kStackSize = 1024;  // ≥ (kBvhWidth − 1) · depth + 1 of any tree build() makes

[[gnu::always_inline]] inline float area(const Aabb& b) {
  const float ex = b.max.x - b.min.x, ey = b.max.y - b.min.y, ez = b.max.z - b.min.z;
  if (!(ex >= 0 && ey >= 0 && ez >= 0)) return 0;  // empty
  return 2 * (ex * ey + ey * ez + ez * ex);
}

// A triangle during the build: its box, centroid and id. The build partitions these in place,
// so each range stays contiguous in memory.
using detail::BuildBin;
using detail::BuildPrim;
using Prim = BuildPrim;

Aabb primBox(const Prim& p) {
  Aabb b;
  b.min = {p.lo[0], p.lo[1], p.lo[2]};
  b.max = {p.hi[0], p.hi[1], p.hi[2]};
  return b;
}
Vec3f primCentre(const Prim& p) {
  return {p.c[0], p.c[1], p.c[2]};
}
Aabb binBox(const BuildBin& b) {
  if (b.count == 0) return {};
  Aabb a;
  a.min = {b.lo[0], b.lo[1], b.lo[2]};
  a.max = {b.hi[0], b.hi[1], b.hi[2]};
  return a;
}
Aabb binCentres(const BuildBin& b) {
  if (b.count == 0) return {};
  Aabb a;
  a.min = {b.clo[0], b.clo[1], b.clo[2]};
  a.max = {b.chi[0], b.chi[1], b.chi[2]};
  return a;
}

// The binary tree during the build: a leaf holds prims[first, first + count).
struct BinNode {
  Aabb box;
  uint32_t left = 0, right = 0;   // indices in the same list (inner)
  uint32_t first = 0, count = 0;  // leaf when count > 0
};

using Bins = std::array<std::array<BuildBin, kBins>, 3>;

// Threads the build may use (the arena's, capped by a ThreadLimit's global control).
size_t threadsAvailable() {
  return std::min<size_t>(
      size_t(tbb::this_task_arena::max_concurrency()),
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

void mergeBin(BuildBin& into, const BuildBin& b) {
  for (int k = 0; k < 4; ++k) {
    into.lo[k] = std::min(into.lo[k], b.lo[k]), into.hi[k] = std::max(into.hi[k], b.hi[k]);
    into.clo[k] = std::min(into.clo[k], b.clo[k]), into.chi[k] = std::max(into.chi[k], b.chi[k]);
  }
  into.count += b.count;
}

struct Builder {
  std::span<Prim> prims;
  const BvhOptions& options;
  bool parallel_top = false;  // several threads: the top levels bin and partition in parallel

  // Triangles are tested four at a time (a leaf block): the SAH counts blocks, not triangles.
  static float blocks(uint32_t n) { return float((n + 3) / 4); }

  // Builds prims[begin, end) (box: their union, centres: their centroids' box) into `out`,
  // its root at the returned index.
  uint32_t build(uint32_t begin, uint32_t end, const Aabb& box, const Aabb& centres, int depth,
                 std::vector<BinNode>& out) {
    const uint32_t index = uint32_t(out.size());
    out.push_back({});
    out[index].box = box;
    const uint32_t n = end - begin;
    const Vec3f ext = centres.extent();
    const int max_leaf = std::clamp(options.max_leaf, 1, 15);
    int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    if (n <= 1 || (!(ext[axis] > 0) && n <= uint32_t(max_leaf))) {
      out[index].first = begin, out[index].count = n;
      return index;
    }
    uint32_t mid = begin;
    Aabb left_box, right_box, left_centres, right_centres;
    bool median = depth >= kMaxSahDepth || !(ext[axis] > 0);
    if (!median) {
      // Binned SAH: one pass puts every primitive in a bin of each axis with extent.
      // Fewer bins for small ranges (their set-up would cost more than the binning).
      const int nb = int(std::min<uint32_t>(kBins, std::max<uint32_t>(4, n)));
      alignas(16) float lo[4] = {0, 0, 0, 0}, scale[4] = {0, 0, 0, 0};
      for (int a = 0; a < 3; ++a) {
        lo[a] = centres.min[a];
        scale[a] = ext[a] > 0 ? float(nb) * (1.0f - 1e-6f) / ext[a] : 0;
      }
      // Ranges bin into per-thread scratch (consumed before the recursion). With several
      // threads, large ones (the top levels, which would otherwise run on one thread) bin fixed
      // chunks in parallel into their own bins, merged in chunk order; min, max and counts make
      // the merge exact, so the bins — and the tree — are the same either way. Those must not
      // use the per-thread scratch: a thread waiting in parallelFor may run another range.
      static thread_local Bins scratch_bins;
      const bool large = parallel_top && n > kParallelBinning;
      const std::unique_ptr<Bins> large_bins = large ? std::make_unique<Bins>() : nullptr;
      Bins& bins = large ? *large_bins : scratch_bins;
      if (large) {
        std::vector<Bins> part(chunkCount(n, kBinningGrain));
        parallelFor(n, kBinningGrain, [&](size_t b, size_t e) {
          detail::binPrims(prims.data() + begin + b, uint32_t(e - b), lo, scale, nb,
                           part[b / kBinningGrain][0].data());
        });
        bins = part[0];
        for (size_t c = 1; c < part.size(); ++c)
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < nb; ++b)
              mergeBin(bins[size_t(a)][size_t(b)], part[c][size_t(a)][size_t(b)]);
      } else {
        detail::binPrims(prims.data() + begin, end - begin, lo, scale, nb, bins[0].data());
      }
      float best_cost = std::numeric_limits<float>::infinity();
      int best_axis = -1, best_split = 0;
      for (int a = 0; a < 3; ++a) {
        if (!(ext[a] > 0)) continue;
        // Sweep: the areas of every prefix and suffix of the bins, then the costs.
        std::array<float, kBins> left_area, right_area;
        detail::sweepBins(bins[size_t(a)].data(), nb, left_area.data(), right_area.data());
        std::array<uint32_t, kBins> right_n{};
        uint32_t cnt = 0;
        for (int b = nb - 1; b > 0; --b) right_n[size_t(b)] = cnt += bins[a][size_t(b)].count;
        cnt = 0;
        for (int b = 0; b + 1 < nb; ++b) {
          cnt += bins[a][size_t(b)].count;
          if (cnt == 0 || right_n[size_t(b) + 1] == 0) continue;
          const float cost = left_area[size_t(b)] * blocks(cnt) +
                             right_area[size_t(b) + 1] * blocks(right_n[size_t(b) + 1]);
          if (cost < best_cost) best_cost = cost, best_axis = a, best_split = b + 1;
        }
      }
      const float node_area = area(box);
      const float split_cost =
          options.traversal_cost +
          (node_area > 0 ? best_cost / node_area : float(n)) * options.intersection_cost;
      const float leaf_cost = blocks(n) * options.intersection_cost;
      if (best_axis < 0) {
        median = true;
      } else if (n <= uint32_t(max_leaf) && leaf_cost <= split_cost) {
        out[index].first = begin, out[index].count = n;
        return index;
      } else {
        // Branch-free, order-keeping partition through a per-thread scratch copy: each
        // primitive goes to the next slot of its side (the left count is known from the bins).
        uint32_t left_n = 0;
        for (int b = 0; b < best_split; ++b) left_n += bins[size_t(best_axis)][size_t(b)].count;
        const uint32_t shift = 8 * uint32_t(best_axis);
        auto isLeft = [&](const Prim& p) {
          return uint32_t(((p.bins >> shift) & 0xff) < uint32_t(best_split));
        };
        if (large) {
          // The same order-keeping partition over fixed chunks: count, offsets, scatter.
          const size_t chunks = chunkCount(n, kBinningGrain);
          std::vector<uint32_t> chunk_left(chunks, 0);
          parallelFor(n, kBinningGrain, [&](size_t b, size_t e) {
            uint32_t c = 0;
            for (size_t i = b; i < e; ++i) c += isLeft(prims[begin + i]);
            chunk_left[b / kBinningGrain] = c;
          });
          std::vector<uint32_t> left_at(chunks), right_at(chunks);
          uint32_t l = 0, r = left_n;
          for (size_t c = 0; c < chunks; ++c) {
            left_at[c] = l, right_at[c] = r;
            l += chunk_left[c];
            r += uint32_t(std::min<size_t>(kBinningGrain, n - c * kBinningGrain)) - chunk_left[c];
          }
          std::vector<Prim> out(n);
          parallelFor(n, kBinningGrain, [&](size_t b, size_t e) {
            uint32_t li = left_at[b / kBinningGrain], ri = right_at[b / kBinningGrain];
            for (size_t i = b; i < e; ++i) {
              const uint32_t left = isLeft(prims[begin + i]);
              out[left ? li : ri] = prims[begin + i];
              li += left, ri += 1 - left;
            }
          });
          parallelFor(n, kBinningGrain, [&](size_t b, size_t e) {
            std::copy(out.begin() + b, out.begin() + e, prims.begin() + begin + b);
          });
        } else {
          static thread_local std::vector<Prim> scratch;
          if (scratch.size() < n) scratch.resize(n);
          uint32_t l = 0, r = left_n;
          for (uint32_t i = begin; i < end; ++i) {
            const uint32_t left = isLeft(prims[i]);
            scratch[left ? l : r] = prims[i];
            l += left, r += 1 - left;
          }
          std::copy(scratch.begin(), scratch.begin() + n, prims.begin() + begin);
        }
        mid = begin + left_n;
        for (int b = 0; b < nb; ++b) {
          const BuildBin& bin = bins[size_t(best_axis)][size_t(b)];
          (b < best_split ? left_box : right_box).extend(binBox(bin));
          (b < best_split ? left_centres : right_centres).extend(binCentres(bin));
        }
      }
    }
    if (median) {
      // Median split by centroid along the widest axis, ties by id: always balanced, so the
      // depth stays O(log n) however the centroids lie.
      mid = begin + n / 2;
      std::nth_element(prims.data() + begin, prims.data() + mid, prims.data() + end,
                       [&](const Prim& a, const Prim& b) {
                         const float ca = a.c[axis], cb = b.c[axis];
                         return ca < cb || (ca == cb && a.id < b.id);
                       });
      for (uint32_t i = begin; i < mid; ++i)
        left_box.extend(primBox(prims[i])), left_centres.extend(primCentre(prims[i]));
      for (uint32_t i = mid; i < end; ++i)
        right_box.extend(primBox(prims[i])), right_centres.extend(primCentre(prims[i]));
    }
    if (options.parallel && n > kParallelThreshold) {
      std::vector<BinNode> l, r;
      tbb::parallel_invoke([&] { build(begin, mid, left_box, left_centres, depth + 1, l); },
                           [&] { build(mid, end, right_box, right_centres, depth + 1, r); });
      splice(out, l);
      out[index].left = uint32_t(out.size() - l.size());
      splice(out, r);
      out[index].right = uint32_t(out.size() - r.size());
    } else {
      const uint32_t left = build(begin, mid, left_box, left_centres, depth + 1, out);
      const uint32_t right = build(mid, end, right_box, right_centres, depth + 1, out);
      out[index].left = left, out[index].right = right;
    }
    return index;
  }

  // Appends `part` (indices relative to itself) to `out`.
  static void splice(std::vector<BinNode>& out, const std::vector<BinNode>& part) {
    const uint32_t offset = uint32_t(out.size());
    for (BinNode b : part) {
      if (b.count == 0) b.left += offset, b.right += offset;
      out.push_back(b);
    }
  }
};

double sahCost(const std::vector<BinNode>& nodes, const BvhOptions& o) {
  if (nodes.empty()) return 0;
  const float root = area(nodes[0].box);
  if (!(root > 0)) return 0;
  double cost = 0;
  for (const BinNode& b : nodes)
    cost += double(area(b.box) / root) *
            (b.count ? double(b.count) * o.intersection_cost : double(o.traversal_cost));
  return cost;
}

int32_t leafRef(uint32_t first, uint32_t count) {
  return ~int32_t((first << 4) | (count - 1));
}

void setSlot(BvhNode& n, int k, const Aabb& b, int32_t ref) {
  n.lo_x[k] = b.min.x, n.hi_x[k] = b.max.x;
  n.lo_y[k] = b.min.y, n.hi_y[k] = b.max.y;
  n.lo_z[k] = b.min.z, n.hi_z[k] = b.max.z;
  n.child[k] = ref;
}

void clearSlot(BvhNode& n, int k) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  n.lo_x[k] = n.lo_y[k] = n.lo_z[k] = inf;
  n.hi_x[k] = n.hi_y[k] = n.hi_z[k] = -inf;
  n.child[k] = kEmptyChild;
}

// Writes the triangles of binary leaves into padded blocks (leaf order = first use).
struct LeafWriter {
  std::span<const Prim> prims;
  std::span<const BvhTriangle> input;
  std::vector<BvhTriangle>& out;  // 4 per block

  int32_t leaf(uint32_t first, uint32_t count) {
    const uint32_t block = uint32_t(out.size() / 4);
    for (uint32_t i = 0; i < count; ++i) out.push_back(input[prims[first + i].id]);
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    while (out.size() % 4)
      out.push_back({{nan, nan, nan}, {nan, nan, nan}, {nan, nan, nan}, kNoHit});
    return leafRef(block, count);
  }
};

// Emits binary node b (inner) as a kBvhWidth-wide node at the end of `out`; returns its index.
int32_t collapse(const std::vector<BinNode>& bin, uint32_t b, std::vector<BvhNode>& out,
                 std::vector<int32_t>& parents, int32_t parent, uint32_t depth, uint32_t& max_depth,
                 LeafWriter& leaves) {
  max_depth = std::max(max_depth, depth);
  std::array<uint32_t, kBvhWidth> kids{bin[b].left, bin[b].right};
  int n = 2;
  while (n < kBvhWidth) {
    int best = -1;
    float best_area = -1;
    for (int k = 0; k < n; ++k)
      if (bin[kids[k]].count == 0 && area(bin[kids[k]].box) > best_area)
        best = k, best_area = area(bin[kids[k]].box);
    if (best < 0) break;
    const uint32_t open = kids[best];
    kids[best] = bin[open].left;
    kids[n++] = bin[open].right;
  }
  const int32_t index = int32_t(out.size());
  out.push_back({});
  parents.push_back(parent);
  for (int k = n; k < kBvhWidth; ++k) clearSlot(out[index], k);
  for (int k = 0; k < n; ++k) {
    const BinNode& c = bin[kids[k]];
    const int32_t ref =
        c.count ? leaves.leaf(c.first, c.count)
                : collapse(bin, kids[k], out, parents, index, depth + 1, max_depth, leaves);
    setSlot(out[index], k, c.box, ref);
  }
  return index;
}

Aabb triangleBox(const BvhTriangle& t) {
  Aabb b;
  b.extend(t.v0);
  b.extend(t.v1);
  b.extend(t.v2);
  return b;
}

bool finite(const Vec3f& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Slab test of the ray against the kBvhWidth boxes of n: entry distances in t0, a bit per box hit
// within [t_min, t_max]. The far distance is widened by 2 ulp-ish (Ize 2013) so a ray through
// an edge shared by two boxes enters at least one.
inline unsigned slabs(const BvhNode& n, const PreparedRay& r, float t_min, float t_max,
                      float t0[kBvhWidth]) {
  const float ox = r.origin.x, oy = r.origin.y, oz = r.origin.z;
  const float ix = r.inv_direction.x, iy = r.inv_direction.y, iz = r.inv_direction.z;
  const bool nx = ix < 0, ny = iy < 0, nz = iz < 0;
  const float* nxp = nx ? n.hi_x : n.lo_x;
  const float* fxp = nx ? n.lo_x : n.hi_x;
  const float* nyp = ny ? n.hi_y : n.lo_y;
  const float* fyp = ny ? n.lo_y : n.hi_y;
  const float* nzp = nz ? n.hi_z : n.lo_z;
  const float* fzp = nz ? n.lo_z : n.hi_z;
  float near[kBvhWidth], far[kBvhWidth];
  for (int k = 0; k < kBvhWidth; ++k) {
    const float a = (nxp[k] - ox) * ix, b = (nyp[k] - oy) * iy, c = (nzp[k] - oz) * iz;
    const float d = (fxp[k] - ox) * ix, e = (fyp[k] - oy) * iy, f = (fzp[k] - oz) * iz;
    float tn = a > b ? a : b;
    tn = tn > c ? tn : c;
    tn = tn > t_min ? tn : t_min;
    float tf = d < e ? d : e;
    tf = tf < f ? tf : f;
    tf = tf * 1.00000024f;
    tf = tf < t_max ? tf : t_max;
    near[k] = tn, far[k] = tf;
  }
  unsigned mask = 0;
  for (int k = 0; k < kBvhWidth; ++k) {
    t0[k] = near[k];
    mask |= unsigned(near[k] <= far[k]) << k;
  }
  return mask;
}

using StackEntry = detail::TraversalEntry;

}  // namespace

PreparedRay::PreparedRay(const Ray& ray) : origin(ray.origin), direction(ray.direction) {
  const Vec3f& d = direction;
  auto inv = [](float x) {
    // 1/x, with a huge finite value of the right sign for 0 so 0 · inv is never NaN.
    if (std::abs(x) < 1e-30f) return std::signbit(x) ? -1e30f : 1e30f;
    return 1.0f / x;
  };
  inv_direction = {inv(d.x), inv(d.y), inv(d.z)};
  const float ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
  kx = (kz + 1) % 3;
  ky = (kx + 1) % 3;
  if (d[kz] < 0) std::swap(kx, ky);  // keep the winding, so U, V, W keep their signs
  if (d[kz] != 0) {
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    sz = 1.0f / d[kz];
  }
}

bool intersectTriangle(const PreparedRay& r, const BvhTriangle& tri, float t_min, float t_max,
                       RayHit& hit) {
  const Vec3f a = tri.v0 - r.origin, b = tri.v1 - r.origin, c = tri.v2 - r.origin;
  const float ax = a[r.kx] - r.sx * a[r.kz], ay = a[r.ky] - r.sy * a[r.kz];
  const float bx = b[r.kx] - r.sx * b[r.kz], by = b[r.ky] - r.sy * b[r.kz];
  const float cx = c[r.kx] - r.sx * c[r.kz], cy = c[r.ky] - r.sy * c[r.kz];
  float u = cx * by - cy * bx;
  float v = ax * cy - ay * cx;
  float w = bx * ay - by * ax;
  if (u == 0 || v == 0 || w == 0) {
    // On an edge in float: decide it in double, as Woop et al. do.
    u = float(double(cx) * double(by) - double(cy) * double(bx));
    v = float(double(ax) * double(cy) - double(ay) * double(cx));
    w = float(double(bx) * double(ay) - double(by) * double(ax));
  }
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
  const float det = u + v + w;
  if (det == 0) return false;
  const float az = r.sz * a[r.kz], bz = r.sz * b[r.kz], cz = r.sz * c[r.kz];
  const float t = (u * az + v * bz + w * cz) / det;
  if (!(t >= t_min && t <= t_max)) return false;
  if (t > hit.t || (t == hit.t && tri.id >= hit.triangle)) return false;
  const float inv = 1.0f / det;
  hit.t = t;
  hit.triangle = tri.id;
  hit.u = v * inv;
  hit.v = w * inv;
  return true;
}

Expected<TriangleBvh> TriangleBvh::build(std::span<const Vec3f> positions,
                                         std::span<const uint32_t> indices,
                                         const BvhOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (indices.size() % 3 != 0)
    return Status::errorf("BVH: {} indices is not a whole number of triangles", indices.size());
  const size_t n = indices.size() / 3;
  if (n >= (size_t(1) << 27))
    return Status::errorf("BVH: {} triangles exceeds the limit of 2^27", n);
  TriangleBvh bvh;
  bvh.triangles_.resize(n);
  bvh.triangle_count_ = n;
  std::vector<Prim> prims(n);
  Aabb centres;
  // The primitives, in parallel over fixed chunks: per-chunk bounds and the first bad
  // triangle of each chunk, reduced in chunk order (the same answer on any thread count).
  constexpr size_t kGrain = 8192;
  const size_t chunks = chunkCount(n, kGrain);
  std::vector<Aabb> chunk_bounds(chunks), chunk_centres(chunks);
  std::vector<size_t> chunk_bad(chunks, SIZE_MAX);
  parallelFor(n, kGrain, [&](size_t begin, size_t end) {
    const size_t c = begin / kGrain;
    for (size_t t = begin; t < end; ++t) {
      const uint32_t i0 = indices[3 * t], i1 = indices[3 * t + 1], i2 = indices[3 * t + 2];
      BvhTriangle& tri = bvh.triangles_[t];
      if (i0 >= positions.size() || i1 >= positions.size() || i2 >= positions.size()) {
        chunk_bad[c] = t;
        return;
      }
      tri = {positions[i0], positions[i1], positions[i2], uint32_t(t)};
      if (!finite(tri.v0) || !finite(tri.v1) || !finite(tri.v2)) {
        chunk_bad[c] = t;
        return;
      }
      const Aabb box = triangleBox(tri);
      const Vec3f centre = box.center();
      Prim& p = prims[t];
      for (int a = 0; a < 3; ++a) p.lo[a] = box.min[a], p.hi[a] = box.max[a], p.c[a] = centre[a];
      p.id = uint32_t(t);
      p.bins = 0;
      p.c[3] = 0;
      chunk_bounds[c].extend(box);
      chunk_centres[c].extend(centre);
    }
  });
  for (size_t c = 0; c < chunks; ++c) {
    if (chunk_bad[c] != SIZE_MAX) {
      const size_t t = chunk_bad[c];
      const uint32_t* idx = indices.data() + 3 * t;
      if (idx[0] >= positions.size() || idx[1] >= positions.size() || idx[2] >= positions.size())
        return Status::errorf("BVH: triangle {} has a vertex index out of range (of {} vertices)",
                              t, positions.size());
      return Status::errorf("BVH: triangle {} has a non-finite vertex coordinate", t);
    }
    bvh.bounds_.extend(chunk_bounds[c]);
    centres.extend(chunk_centres[c]);
  }
  bvh.indices_.assign(indices.begin(), indices.end());
  if (n == 0) return bvh;
  std::vector<BinNode> bin;
  bin.reserve(2 * n);  // a binary tree with n leaves at most has 2n − 1 nodes
  Builder builder{prims, options, options.parallel && threadsAvailable() > 1};
  builder.build(0, uint32_t(n), bvh.bounds_, centres, 0, bin);
  bvh.stats_.sah_cost = sahCost(bin, options);
  // Triangles in leaf order, padded to whole blocks.
  std::vector<BvhTriangle> input = std::move(bvh.triangles_);
  bvh.triangles_.clear();
  size_t padded = 0;
  for (const BinNode& b : bin) padded += (size_t(b.count) + 3) / 4 * 4;
  bvh.triangles_.reserve(padded);
  LeafWriter leaves{prims, input, bvh.triangles_};
  uint32_t depth = 0;
  if (bin[0].count) {
    bvh.root_ = leaves.leaf(bin[0].first, bin[0].count);
  } else {
    bvh.nodes_.reserve(bin.size() / 2 + 1);
    bvh.root_ = collapse(bin, 0, bvh.nodes_, bvh.parents_, -1, 1, depth, leaves);
  }
  bvh.fillBlocks();
  bvh.stats_.nodes = uint32_t(bvh.nodes_.size());
  for (const BinNode& b : bin) bvh.stats_.leaves += b.count > 0;
  bvh.stats_.depth = depth;
  bvh.stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return bvh;
}

RayHit TriangleBvh::intersect(const Ray& ray, float t_min, float t_max) const {
  return intersect(PreparedRay(ray), t_min, t_max);
}

RayHit TriangleBvh::intersect(const PreparedRay& r, float t_min, float t_max) const {
  RayHit hit;
  if (root_ != kEmptyChild)
    detail::bvhIntersect1({nodes_.data(), blocks_.data(), root_}, r, t_min, t_max, hit);
  return hit;
}

void TriangleBvh::intersect(const RayPacket16& packet, RayHit hits[16]) const {
  for (int k = 0; k < 16; ++k) hits[k] = RayHit{};
  if (root_ == kEmptyChild) return;
  if (packet.coherent) {
    detail::bvhIntersect16({nodes_.data(), blocks_.data(), root_}, packet, hits);
    return;
  }
  for (int k = 0; k < packet.count; ++k)
    hits[k] = intersect(packet.prepared(k), 0, std::numeric_limits<float>::infinity());
}

RayHit TriangleBvh::intersectScalar(const Ray& ray, float t_min, float t_max) const {
  const PreparedRay r(ray);
  RayHit hit;
  if (root_ == kEmptyChild) return hit;
  StackEntry stack[kStackSize];
  int sp = 0;
  stack[sp++] = {root_, t_min};
  float best = t_max;
  while (sp > 0) {
    const StackEntry e = stack[--sp];
    if (e.t > best) continue;
    if (e.ref >= 0) {
      const BvhNode& n = nodes_[size_t(e.ref)];
      float t0[kBvhWidth];
      const unsigned mask = slabs(n, r, t_min, best, t0);
      if (mask) detail::pushNearestLast(n, mask, t0, stack, sp);
    } else {
      const uint32_t packed = uint32_t(~e.ref);
      const uint32_t first = 4 * (packed >> 4), count = (packed & 15) + 1;
      for (uint32_t i = first; i < first + count; ++i)
        if (intersectTriangle(r, triangles_[i], t_min, best, hit)) best = hit.t;
    }
  }
  return hit;
}

bool TriangleBvh::occluded(const Ray& ray, float t_min, float t_max) const {
  if (root_ == kEmptyChild) return false;
  return detail::bvhOccluded1({nodes_.data(), blocks_.data(), root_}, PreparedRay(ray), t_min,
                              t_max);
}

void TriangleBvh::intersectAll(const Ray& ray, float t_min, float t_max,
                               std::vector<RayHit>& out) const {
  out.clear();
  if (root_ == kEmptyChild) return;
  const PreparedRay r(ray);
  StackEntry stack[kStackSize];
  int sp = 0;
  stack[sp++] = {root_, t_min};
  while (sp > 0) {
    const StackEntry e = stack[--sp];
    if (e.ref >= 0) {
      const BvhNode& n = nodes_[size_t(e.ref)];
      float t0[kBvhWidth];
      unsigned mask = slabs(n, r, t_min, t_max, t0);
      for (; mask; mask &= mask - 1) stack[sp++] = {n.child[__builtin_ctz(mask)], 0};
    } else {
      const uint32_t packed = uint32_t(~e.ref);
      const uint32_t first = 4 * (packed >> 4), count = (packed & 15) + 1;
      for (uint32_t i = first; i < first + count; ++i) {
        RayHit h;
        if (intersectTriangle(r, triangles_[i], t_min, t_max, h)) out.push_back(h);
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const RayHit& a, const RayHit& b) {
    return a.t < b.t || (a.t == b.t && a.triangle < b.triangle);
  });
}

void TriangleBvh::overlapping(const Aabb& box, std::vector<uint32_t>& out) const {
  out.clear();
  if (root_ == kEmptyChild) return;
  int32_t stack[kStackSize];
  int sp = 0;
  stack[sp++] = root_;
  while (sp > 0) {
    const int32_t ref = stack[--sp];
    if (ref >= 0) {
      const BvhNode& n = nodes_[size_t(ref)];
      for (int k = 0; k < kBvhWidth; ++k)
        if (n.child[k] != kEmptyChild && n.lo_x[k] <= box.max.x && box.min.x <= n.hi_x[k] &&
            n.lo_y[k] <= box.max.y && box.min.y <= n.hi_y[k] && n.lo_z[k] <= box.max.z &&
            box.min.z <= n.hi_z[k])
          stack[sp++] = n.child[k];
    } else {
      const uint32_t packed = uint32_t(~ref);
      const uint32_t first = 4 * (packed >> 4), count = (packed & 15) + 1;
      for (uint32_t i = first; i < first + count; ++i)
        if (triangles_[i].id != kNoHit && triangleBox(triangles_[i]).overlaps(box))
          out.push_back(triangles_[i].id);
    }
  }
  std::sort(out.begin(), out.end());
}

Status TriangleBvh::refit(std::span<const Vec3f> positions) {
  for (const uint32_t i : indices_)
    if (i >= positions.size())
      return Status::errorf("BVH refit: {} positions for a mesh indexing vertex {}",
                            positions.size(), i);
  for (BvhTriangle& t : triangles_) {
    if (t.id == kNoHit) continue;  // padding
    const uint32_t* idx = indices_.data() + 3 * size_t(t.id);
    t.v0 = positions[idx[0]], t.v1 = positions[idx[1]], t.v2 = positions[idx[2]];
    if (!finite(t.v0) || !finite(t.v1) || !finite(t.v2))
      return Status::errorf("BVH refit: triangle {} has a non-finite vertex coordinate", t.id);
  }
  auto leafBox = [&](int32_t ref) {
    const uint32_t packed = uint32_t(~ref);
    const uint32_t first = 4 * (packed >> 4), count = (packed & 15) + 1;
    Aabb b;
    for (uint32_t i = first; i < first + count; ++i) b.extend(triangleBox(triangles_[i]));
    return b;
  };
  auto nodeBox = [&](const BvhNode& n) {
    Aabb b;
    for (int k = 0; k < kBvhWidth; ++k)
      if (n.child[k] != kEmptyChild) {
        b.extend(Vec3f{n.lo_x[k], n.lo_y[k], n.lo_z[k]});
        b.extend(Vec3f{n.hi_x[k], n.hi_y[k], n.hi_z[k]});
      }
    return b;
  };
  // Children come after their parent in the array: a reverse pass sees them first.
  for (size_t i = nodes_.size(); i-- > 0;) {
    BvhNode& n = nodes_[i];
    for (int k = 0; k < kBvhWidth; ++k) {
      if (n.child[k] == kEmptyChild) continue;
      setSlot(n, k, n.child[k] < 0 ? leafBox(n.child[k]) : nodeBox(nodes_[size_t(n.child[k])]),
              n.child[k]);
    }
  }
  fillBlocks();
  bounds_ = Aabb{};
  if (!nodes_.empty())
    bounds_ = nodeBox(nodes_[0]);
  else if (root_ != kEmptyChild)
    bounds_ = leafBox(root_);
  return Status::ok();
}

void TriangleBvh::fillBlocks() {
  blocks_.resize(triangles_.size() / 4);
  parallelFor(blocks_.size(), 8192, [&](size_t begin, size_t end) {
    for (size_t b = begin; b < end; ++b)
      for (int lane = 0; lane < 4; ++lane) {
        const BvhTriangle& t = triangles_[4 * b + size_t(lane)];
        const Vec3f* corner[3] = {&t.v0, &t.v1, &t.v2};
        for (int c = 0; c < 3; ++c)
          for (int a = 0; a < 3; ++a) blocks_[b].v[c][a][lane] = (*corner[c])[a];
        blocks_[b].id[lane] = t.id;
      }
  });
}

void RayPacket16::set(int k, const Ray& ray) {
  ox[k] = ray.origin.x, oy[k] = ray.origin.y, oz[k] = ray.origin.z;
  dx[k] = ray.direction.x, dy[k] = ray.direction.y, dz[k] = ray.direction.z;
}

void RayPacket16::prepare() {
  for (int k = count; k < 16; ++k)
    ox[k] = ox[0], oy[k] = oy[0], oz[k] = oz[0], dx[k] = dx[0], dy[k] = dy[0], dz[k] = dz[0];
  detail::preparePacket16(*this);
}

void RayPacket16::setPinhole(const PinholeRays& camera, int x0, int y0, int nx, int ny) {
  count = nx * ny;
  alignas(64) float px[16], py[16];
  for (int k = 0; k < 16; ++k) {
    const int i = k < count ? k : 0;  // unused lanes repeat pixel 0
    px[k] = float(x0 + i % nx) + 0.5f;
    py[k] = float(y0 + i / nx) + 0.5f;
  }
  detail::pinholePacket16(camera, px, py, *this);
  detail::preparePacket16(*this);
}

PreparedRay RayPacket16::prepared(int k) const {
  return PreparedRay(Ray{{ox[k], oy[k], oz[k]}, {dx[k], dy[k], dz[k]}});
}

// ---- two-level hierarchy ----

namespace {

Aabb worldBox(const BvhInstance& inst) {
  const Aabb b = inst.bvh->bounds();
  Aabb out;
  if (b.isEmpty()) return out;
  for (int k = 0; k < 8; ++k)
    out.extend(inst.world.applyPoint(
        {k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z}));
  return out;
}

bool rayBox(const PreparedRay& r, const Aabb& b, float t_min, float t_max) {
  for (int a = 0; a < 3; ++a) {
    float t0 = (b.min[a] - r.origin[a]) * r.inv_direction[a];
    float t1 = (b.max[a] - r.origin[a]) * r.inv_direction[a];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1 * 1.00000024f);
    if (t_min > t_max) return false;
  }
  return true;
}

Ray toLocal(const Transform& to_local, const Ray& ray) {
  return {to_local.applyPoint(ray.origin), to_local.applyVector(ray.direction)};
}

constexpr int kInstanceStack = 64;  // > the depth of the balanced instance tree (2^27 instances)

}  // namespace

Expected<InstanceBvh> InstanceBvh::build(std::span<const BvhInstance> instances) {
  InstanceBvh tlas;
  tlas.instances_.assign(instances.begin(), instances.end());
  std::vector<Aabb> boxes(instances.size());
  for (size_t i = 0; i < instances.size(); ++i) {
    const BvhInstance& inst = instances[i];
    if (!inst.bvh) return Status::errorf("instance {} has no BVH", i);
    if (!(inst.world.scale > 0) || !std::isfinite(inst.world.scale))
      return Status::errorf("instance {} has scale {} (must be finite and > 0)", i,
                            inst.world.scale);
    boxes[i] = worldBox(inst);
    tlas.to_local_.push_back(inst.world.inverse());
  }
  if (instances.empty()) return tlas;
  std::vector<uint32_t> refs(instances.size());
  for (size_t i = 0; i < refs.size(); ++i) refs[i] = uint32_t(i);
  // Median split along the widest axis of the centres (instances are few; the tree is
  // balanced, so its depth is ⌈log2 n⌉ + 1).
  struct Task {
    uint32_t begin, end;
    int32_t node;
  };
  tlas.nodes_.push_back({});
  std::vector<Task> tasks{{0, uint32_t(refs.size()), 0}};
  while (!tasks.empty()) {
    const Task t = tasks.back();
    tasks.pop_back();
    Aabb box, centres;
    for (uint32_t i = t.begin; i < t.end; ++i) {
      box.extend(boxes[refs[i]]);
      if (!boxes[refs[i]].isEmpty()) centres.extend(boxes[refs[i]].center());
    }
    tlas.nodes_[size_t(t.node)].box = box;
    if (t.end - t.begin == 1) {
      tlas.nodes_[size_t(t.node)].instance = refs[t.begin];
      continue;
    }
    const Vec3f e = centres.isEmpty() ? Vec3f{0, 0, 0} : centres.extent();
    const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    const uint32_t mid = t.begin + (t.end - t.begin) / 2;
    std::nth_element(refs.begin() + t.begin, refs.begin() + mid, refs.begin() + t.end,
                     [&](uint32_t a, uint32_t b) {
                       const float ca = boxes[a].isEmpty() ? 0 : boxes[a].center()[axis];
                       const float cb = boxes[b].isEmpty() ? 0 : boxes[b].center()[axis];
                       return ca < cb || (ca == cb && a < b);
                     });
    const int32_t left = int32_t(tlas.nodes_.size());
    tlas.nodes_.push_back({});
    tlas.nodes_.push_back({});
    tlas.nodes_[size_t(t.node)].left = left;
    tlas.nodes_[size_t(t.node)].right = left + 1;
    tasks.push_back({t.begin, mid, left});
    tasks.push_back({mid, t.end, left + 1});
  }
  return tlas;
}

InstanceHit InstanceBvh::intersect(const Ray& world_ray, float t_min, float t_max) const {
  InstanceHit best;
  best.hit.t = t_max;
  if (nodes_.empty()) return InstanceHit{};
  const PreparedRay r(world_ray);
  int32_t stack[kInstanceStack];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& n = nodes_[size_t(stack[--sp])];
    if (!rayBox(r, n.box, t_min, best.hit.t)) continue;
    if (n.instance == kNoHit) {
      stack[sp++] = n.left;
      stack[sp++] = n.right;
      continue;
    }
    const RayHit h = instances_[n.instance].bvh->intersect(
        toLocal(to_local_[n.instance], world_ray), t_min, best.hit.t);
    if (h.hit() && (h.t < best.hit.t || best.instance == kNoHit ||
                    (h.t == best.hit.t && n.instance < best.instance)))
      best.hit = h, best.instance = n.instance;
  }
  if (best.instance == kNoHit) return InstanceHit{};
  return best;
}

bool InstanceBvh::occluded(const Ray& world_ray, float t_min, float t_max) const {
  if (nodes_.empty()) return false;
  const PreparedRay r(world_ray);
  int32_t stack[kInstanceStack];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& n = nodes_[size_t(stack[--sp])];
    if (!rayBox(r, n.box, t_min, t_max)) continue;
    if (n.instance == kNoHit) {
      stack[sp++] = n.left;
      stack[sp++] = n.right;
    } else if (instances_[n.instance].bvh->occluded(toLocal(to_local_[n.instance], world_ray),
                                                    t_min, t_max)) {
      return true;
    }
  }
  return false;
}

void InstanceBvh::intersectAll(const Ray& world_ray, float t_min, float t_max,
                               std::vector<InstanceHit>& out) const {
  out.clear();
  if (nodes_.empty()) return;
  const PreparedRay r(world_ray);
  int32_t stack[kInstanceStack];
  int sp = 0;
  stack[sp++] = 0;
  std::vector<RayHit> hits;
  while (sp > 0) {
    const Node& n = nodes_[size_t(stack[--sp])];
    if (!rayBox(r, n.box, t_min, t_max)) continue;
    if (n.instance == kNoHit) {
      stack[sp++] = n.left;
      stack[sp++] = n.right;
      continue;
    }
    instances_[n.instance].bvh->intersectAll(toLocal(to_local_[n.instance], world_ray), t_min,
                                             t_max, hits);
    for (const RayHit& h : hits) out.push_back({h, n.instance});
  }
  std::sort(out.begin(), out.end(), [](const InstanceHit& a, const InstanceHit& b) {
    if (a.hit.t != b.hit.t) return a.hit.t < b.hit.t;
    if (a.instance != b.instance) return a.instance < b.instance;
    return a.hit.triangle < b.hit.triangle;
  });
}

}  // namespace tessera

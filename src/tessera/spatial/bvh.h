// Bounding-volume hierarchy over triangles, and a top-level BVH over instances — seed 000
// "Optimization structures" (hierarchies of bounding volumes; comparison with the octree and
// kd-tree), seed 002 §8 (picking through bounding volumes) and seed 004 "Ray casting" (the
// closest intersection along the ray from the centre of projection through a pixel).
//
// Build: top-down, binned surface-area heuristic (kBins bins per axis over the centroid bounds;
// the split minimising C_trav + Σ area(child)/area(node) · n(child) · C_isect, or a leaf when
// that does not pay or ≤ max_leaf triangles remain). The two halves of large ranges are built
// in parallel, each into its own node list spliced in a fixed order, so the tree — and every
// query answer — is the same on any thread count. The binary tree is then collapsed into a
// 8-wide tree (each node opens its largest-area children until it has eight), stored as a
// compact array of 256-byte nodes with the children's boxes in structure-of-arrays form, so a
// ray tests eight boxes in one pass of eight-lane arithmetic.
//
// Queries: closest hit and any hit of a ray (watertight ray/triangle test of Woop, Benthin and
// Wald 2013: no ray passes between two triangles sharing an edge; ties in t broken by the
// smaller triangle id, so the answer does not depend on the traversal order), and the
// triangles whose boxes overlap a box. refit() recomputes every box for moved vertices (a
// deforming mesh of the same connectivity) in O(n), bottom-up.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/transform.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/ray.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

inline constexpr uint32_t kNoHit = UINT32_MAX;

struct BvhOptions {
  int max_leaf = 12;               // triangles per leaf at most (1..15), tested in blocks of 4
  float traversal_cost = 1.5f;     // SAH cost of visiting a node, in 4-triangle block tests
  float intersection_cost = 1.0f;  // of testing one block of 4 triangles
  bool parallel = true;  // build the halves of large ranges on several threads (same tree)
};

// A hit: parameter t along the ray, the triangle (index into the mesh's triangles) and the
// barycentrics of the point, p = (1 − u − v)·v0 + u·v1 + v·v2.
struct RayHit {
  float t = std::numeric_limits<float>::infinity();
  uint32_t triangle = kNoHit;
  float u = 0, v = 0;
  bool hit() const { return triangle != kNoHit; }
};

// A ray prepared for the watertight test: the axis permutation and shear of Woop et al. and
// the reciprocal direction for the slab tests.
struct PreparedRay {
  Vec3f origin, direction, inv_direction;
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0, sz = 1;
  explicit PreparedRay(const Ray& ray);
};

struct BvhStats {
  uint32_t nodes = 0;   // kBvhWidth-wide nodes
  uint32_t leaves = 0;  // leaf slots
  uint32_t depth = 0;   // of the kBvhWidth-wide tree
  double sah_cost = 0;  // of the binary tree, relative to one triangle test
  double build_ms = 0;
};

// Children per node: eight boxes tested in one pass of eight lanes (AVX2, AVX-512; two passes
// of four on SSE4).
inline constexpr int kBvhWidth = 8;

// One node: the boxes of up to kBvhWidth children and their references. A child reference
// ≥ 0 is an inner node; a negative one is a leaf, ~ref = (first block << 4) | (count − 1): its
// count triangles fill ⌈count/4⌉ consecutive blocks; kEmptyChild marks an unused slot (its box
// is empty, so no ray enters it).
struct alignas(64) BvhNode {
  float lo_x[kBvhWidth], hi_x[kBvhWidth], lo_y[kBvhWidth], hi_y[kBvhWidth], lo_z[kBvhWidth],
      hi_z[kBvhWidth];
  int32_t child[kBvhWidth];
};
inline constexpr int32_t kEmptyChild = std::numeric_limits<int32_t>::min();

// A triangle: corners and its id (index in the input). In the tree's leaf order, padding
// entries (to whole blocks) have id kNoHit and NaN corners, which no ray hits.
struct BvhTriangle {
  Vec3f v0, v1, v2;
  uint32_t id;
};

// Four triangles of a leaf in structure-of-arrays form, v[corner][axis][lane], for the SIMD
// kernels; lanes past the leaf's count are padding (NaN corners, id kNoHit).
struct alignas(64) BvhBlock4 {
  float v[3][3][4];
  uint32_t id[4];
};

// A pinhole camera's primary rays in plain numbers (scene/camera.h's pickRay: the ray from the
// eye through pixel position (x, y) of a width × height image, viewport l, r, b, t on the near
// plane), so packets can be generated without the camera type.
struct PinholeRays {
  float width = 1, height = 1, l = -1, r = 1, b = -1, t = 1;
  Vec3f left{1, 0, 0}, up{0, 1, 0}, dir_near{0, 0, 1} /* D · n */, eye{0, 0, 0};
};

// Sixteen rays cast together (4 × 4 pixels of a camera): SoA origins, directions and their
// prepared forms. coherent: all share the watertight test's axis permutation (kx, ky, kz), as
// neighbouring primary rays nearly always do; otherwise they are cast one by one.
struct alignas(64) RayPacket16 {
  float ox[16], oy[16], oz[16], dx[16], dy[16], dz[16];
  float ix[16], iy[16], iz[16];  // PreparedRay::inv_direction
  float sx[16], sy[16], sz[16];  // PreparedRay shear
  int kx = 0, ky = 1, kz = 2;
  int count = 16;  // rays in use (the rest copy ray 0)
  bool coherent = true;
  // Ray k (k < 16): origin and direction (or write ox … dz directly); then prepare() once all
  // `count` rays are set: the reciprocals, the shear and `coherent`, by PreparedRay's formulas
  // (the same floats), and the unused lanes padded with ray 0.
  void set(int k, const Ray& ray);
  void prepare();
  // The rays of pixels (x0 + i, y0 + j), i < nx, j < ny, nx · ny ≤ 16 (row-major) through their
  // centres, by pickRay's arithmetic (the same floats), prepared.
  void setPinhole(const PinholeRays& camera, int x0, int y0, int nx, int ny);
  PreparedRay prepared(int k) const;
};

class TriangleBvh {
 public:
  TriangleBvh() = default;

  // Errors: an index out of range, a non-finite coordinate of a referenced vertex, more than
  // 2^27 triangles.
  static Expected<TriangleBvh> build(std::span<const Vec3f> positions,
                                     std::span<const uint32_t> indices,
                                     const BvhOptions& options = {});
  static Expected<TriangleBvh> build(const TriangleMesh& mesh, const BvhOptions& options = {}) {
    return build(mesh.positions, mesh.indices, options);
  }

  // Closest hit with t in [t_min, t_max] (none: hit() false).
  RayHit intersect(const Ray& ray, float t_min = 0,
                   float t_max = std::numeric_limits<float>::infinity()) const;
  RayHit intersect(const PreparedRay& ray, float t_min, float t_max) const;
  // Closest hits of a packet (t in [0, ∞)): hits[k] equals intersect(ray k) bit for bit.
  void intersect(const RayPacket16& packet, RayHit hits[16]) const;
  // The scalar reference of intersect(): one triangle at a time, no SIMD (tests compare).
  RayHit intersectScalar(const Ray& ray, float t_min = 0,
                         float t_max = std::numeric_limits<float>::infinity()) const;
  // Whether any triangle is hit with t in [t_min, t_max] (shadow rays; stops at the first).
  bool occluded(const Ray& ray, float t_min = 0,
                float t_max = std::numeric_limits<float>::infinity()) const;
  // Every hit along the ray with t in [t_min, t_max], sorted by t then triangle id.
  void intersectAll(const Ray& ray, float t_min, float t_max, std::vector<RayHit>& out) const;

  // Triangles whose (exact, triangle) bounding box overlaps `box`, sorted by id.
  void overlapping(const Aabb& box, std::vector<uint32_t>& out) const;

  // New positions for the same vertices (the indices given to build()): every box recomputed.
  // Errors: a size mismatch or a non-finite coordinate.
  Status refit(std::span<const Vec3f> positions);

  Aabb bounds() const { return bounds_; }
  size_t triangleCount() const { return triangle_count_; }
  const BvhStats& stats() const { return stats_; }
  std::span<const BvhNode> nodes() const { return nodes_; }
  std::span<const BvhTriangle> triangles() const { return triangles_; }  // leaf order, padded
  std::span<const BvhBlock4> blocks() const { return blocks_; }
  // The root reference (an inner node 0, or a leaf for a tree of ≤ max_leaf triangles;
  // kEmptyChild for an empty tree).
  int32_t root() const { return root_; }

 private:
  std::vector<BvhNode> nodes_;
  std::vector<BvhTriangle> triangles_;  // 4 per block
  std::vector<BvhBlock4> blocks_;
  size_t triangle_count_ = 0;
  std::vector<uint32_t> indices_;  // the build's index list (for refit)
  std::vector<int32_t> parents_;   // parent node of each node (−1 for the root), for refit
  Aabb bounds_;
  int32_t root_ = kEmptyChild;
  BvhStats stats_;
  void fillBlocks();
};

// The watertight ray/triangle test on a prepared ray: a hit with t in [t_min, t_max] updates
// `hit` when it is nearer, or as near with a smaller id. Returns whether it updated.
bool intersectTriangle(const PreparedRay& ray, const BvhTriangle& tri, float t_min, float t_max,
                       RayHit& hit);

// Two-level hierarchy: a BVH over instances, each a TriangleBvh placed by a ⟨sR∣T⟩ transform
// (instancing: many instances may share one mesh BVH, which must outlive this object).
struct BvhInstance {
  const TriangleBvh* bvh = nullptr;
  Transform world;  // model → world; s > 0
  uint32_t id = 0;  // the caller's (e.g. a scene node id)
};

struct InstanceHit {
  RayHit hit;                  // t along the world ray (transforms preserve t)
  uint32_t instance = kNoHit;  // index into the instances given to build()
};

class InstanceBvh {
 public:
  static Expected<InstanceBvh> build(std::span<const BvhInstance> instances);
  InstanceHit intersect(const Ray& world_ray, float t_min = 0,
                        float t_max = std::numeric_limits<float>::infinity()) const;
  bool occluded(const Ray& world_ray, float t_min = 0,
                float t_max = std::numeric_limits<float>::infinity()) const;
  // Every hit of every instance, sorted by t, then instance, then triangle.
  void intersectAll(const Ray& world_ray, float t_min, float t_max,
                    std::vector<InstanceHit>& out) const;
  std::span<const BvhInstance> instances() const { return instances_; }

 private:
  // The instances' world boxes in a TriangleBvh-like binary tree: nodes with a box and either
  // two children or one instance.
  struct Node {
    Aabb box;
    int32_t left = -1, right = -1;  // inner node children
    uint32_t instance = kNoHit;     // leaf
  };
  std::vector<BvhInstance> instances_;
  std::vector<Transform> to_local_;  // world → model of each instance
  std::vector<Node> nodes_;
};

}  // namespace tessera

// OBB trees (and AABB trees) over triangle meshes and the tree-versus-tree boolean query — seed 002
// §10
// ("OBB trees": a top-down tree of oriented boxes fitted to the triangles' vertices by their
// covariance, split by the mean or the median of the projected centroids along the box's
// longest axis; "double recursion": two trees are tested by descending both, box against box
// by the separating-axis test, triangle against triangle at the leaves).
//
// The tree is built once in the mesh's own frame; queries take a pose per tree (x_world =
// R x + t) and never rebuild. Nodes are a flat array (children of node i at child, child + 1),
// triangles are stored in tree order as double-precision copies, so a query touches only the
// tree. Trees are immutable after build: concurrent queries on shared trees are safe.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/mat.h"
#include "tessera/geometry/obb.h"
#include "tessera/geometry/rss.h"
#include "tessera/geometry/triangle.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

enum class ObbSplit : uint8_t { kMean, kMedian };

struct ObbTreeOptions {
  ObbSplit split = ObbSplit::kMean;
  uint32_t leaf_triangles = 1;  // at most this many triangles per leaf (≥ 1)
  // An AABB tree: every box has the mesh frame's axes (fitted to the points' coordinate
  // ranges, split along its longest side). Cheaper to build, looser than covariance boxes;
  // the queries are the same (a posed AABB is an OBB in the other mesh's frame).
  bool axis_aligned = false;
};

// A rigid placement: x_world = rotation · x + translation (rotation orthonormal).
struct Pose {
  Mat3<double> rotation = Mat3<double>::identity();
  Vec3d translation{0, 0, 0};

  Vec3d apply(const Vec3d& x) const { return rotation * x + translation; }
  Pose inverse() const {
    const Mat3<double> rt = transpose(rotation);
    return {rt, rt * -translation};
  }
};

// b's pose in a's frame: x_a = relative(pa, pb).apply(x_b) = Raᵀ (Rb x_b + tb − ta).
Pose relative(const Pose& pa, const Pose& pb);

// A box placed by a pose.
Obbd transformed(const Obbd& box, const Pose& p);

class ObbTree {
 public:
  // A node's box also carries a rectangle swept sphere in the same frame (tessera/geometry/
  // rss.h: the rectangle of half-lengths `rect` in the plane of axes 0 and 1, centred at
  // `rect_offset` along them from the box's centre; the radius the box's extent along axis 2),
  // the bound of the minimum-distance query.
  struct Node {
    Obbd box;
    double rect[2] = {0, 0};
    double rect_offset[2] = {0, 0};
    uint32_t first = 0, count = 0;  // triangles [first, first + count) when a leaf
    uint32_t child = 0;             // else children at child and child + 1
    bool isLeaf() const { return count > 0; }
    Rssd rss() const {
      return {box.toWorld({rect_offset[0], rect_offset[1], 0}),
              {box.axis[0], box.axis[1], box.axis[2]},
              {rect[0], rect[1]},
              box.extent.z};
    }
  };

  // Errors (naming the triangle) for an index outside the vertices or a non-finite
  // coordinate; an empty mesh gives an empty tree.
  static Expected<ObbTree> build(const TriangleMesh& mesh, const ObbTreeOptions& options = {});

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Triangle3d>& triangles() const { return triangles_; }  // in tree order
  // The mesh's triangle number of tree triangle i.
  uint32_t triangleId(uint32_t i) const { return ids_[i]; }
  bool empty() const { return nodes_.empty(); }

 private:
  std::vector<Node> nodes_;
  std::vector<Triangle3d> triangles_;
  std::vector<uint32_t> ids_;
};

// Does mesh a at pose pa touch mesh b at pose pb (closed triangles: touching counts)? The
// triangle pairs are decided by exact predicates (tessera/geometry/triangle_exact.h) on b's
// triangles as placed in a's frame (the placement itself is rounded once).
bool collide(const ObbTree& a, const Pose& pa, const ObbTree& b, const Pose& pb);

// Every intersecting triangle pair (mesh triangle numbers of a, of b), sorted; decided as in
// collide().
std::vector<std::pair<uint32_t, uint32_t>> contacts(const ObbTree& a, const Pose& pa,
                                                    const ObbTree& b, const Pose& pb);

// The minimum distance between the two placed meshes, with witness points (world space) and
// the mesh triangle numbers that realise it; distance 0 when they touch. Empty trees give
// +∞ and triangle numbers UINT32_MAX.
struct TreeDistance {
  double distance = 0;
  Vec3d point_a{}, point_b{};
  uint32_t triangle_a = 0, triangle_b = 0;
};
TreeDistance minimumDistance(const ObbTree& a, const Pose& pa, const ObbTree& b, const Pose& pb);

}  // namespace tessera

// Uniform 3D grid over triangles (or any boxes) — seed 000 "Optimization structures"
// ("exploit spatial configuration of data"; the voxel grid of "Adaptive Refinement" as the
// non-adaptive end of the octree/kd-tree family: O(h⁻³) cells for cell size h), traversed by the
// 3D-DDA of Amanatides and Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing" (1987).
//
// Resolution. The grid spans the stored items' bounding box with cells as near cubic as the
// box allows, about n / items_per_cell of them: with the extents e_a, the cell side s solves
// Π_a max(1, e_a / s) = target (axes flatter than one cell get one cell, and the others share
// the target), and dims_a = round(e_a / s). Then two caps keep memory bounded for any input:
// the cell count is at most max_cells, and the stored references (an item is listed in every
// cell its box overlaps) at most max_duplication × n — computed per item from its index range
// in O(n) before anything is allocated; while either cap is exceeded the largest dimension is
// halved. One big triangle over a fine grid therefore coarsens the grid instead of filling
// it, and identical items give a single cell.
//
// Storage. Compressed sparse rows: the items of cell c = x + dims.x · (y + dims.y · z) are
// cellItems()[cellOffsets()[c], cellOffsets()[c + 1]), ascending.
//
// Rays. Amanatides–Woo: start in the cell holding the ray's entry point, step to the neighbour
// across the nearest cell boundary (its t computed afresh from the boundary's coordinate each
// step, so errors do not accumulate), test the cell's triangles. A triangle hit in a cell may
// lie beyond it (triangles span cells), so the walk stops only when the best hit is no later
// than the current cell's exit — "the hit must lie in the current cell" — and any triangle
// hit before that exit would have been met in a cell already walked.
// For that to hold under rounding, each item is inserted into the cells its box grown by
//   build_pad = max(2⁻¹² · max extent, 64 ε · max |coordinate|)
// overlaps (octree.h "Conservative traversal" explains the rounding it covers). The answers equal
// closestHitBruteForce exactly while the watertight test's rounding, ~16 ε (max |coordinate| +
// |origin|∞), stays below build_pad: for a scene near the origin, any ray whose origin lies
// within ~60 extents of it. (The trees pad at query time instead and are exact for every ray;
// a DDA has no per-cell test to pad.)
//
// Skip rule: as octree.h (non-finite or empty boxes are not stored, never returned).
//
// Costs. Build O(n + cells + references). Box query: the cells of the box's index range, plus
// sorting the answers. Ray: O(cells walked + triangles in them); a ray walks at most
// dims.x + dims.y + dims.z cells.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/ray.h"
#include "tessera/mesh/polygon_mesh.h"
#include "tessera/spatial/octree.h"  // MeshHit, MeshItems, the skip rule, padded rays

namespace tessera {

struct UniformGridOptions {
  float items_per_cell = 2;       // target density (> 0): about n / items_per_cell cells
  uint32_t max_cells = 1u << 22;  // ≥ 1
  float max_duplication = 8;      // stored references ≤ this × stored items (≥ 1)
};

class UniformGrid {
 public:
  // Over the triangles of a mesh (ray queries available). Errors: see meshItems(), options
  // out of range.
  static Expected<UniformGrid> build(const TriangleMesh& mesh,
                                     const UniformGridOptions& options = {});
  // Over boxes (box queries only).
  static Expected<UniformGrid> build(std::span<const Aabb> boxes,
                                     const UniformGridOptions& options = {});

  // Items whose box overlaps `query` (closed), ascending, each once. `out` is overwritten.
  void overlapping(const Aabb& query, std::vector<uint32_t>& out) const;
  std::vector<uint32_t> overlapping(const Aabb& query) const;
  // Closest triangle hit with t in [0, t_max]; mesh grids only. Equal to closestHitBruteForce
  // within the origin range above.
  std::optional<MeshHit> closestHit(const Ray& ray,
                                    float t_max = std::numeric_limits<float>::infinity()) const;
  bool anyHit(const Ray& ray, float t_max = std::numeric_limits<float>::infinity()) const;

  const Aabb& bounds() const { return bounds_; }  // of the stored items (empty if none)
  Vec3i resolution() const { return dims_; }      // (0, 0, 0) for an empty grid
  Vec3f cellSize() const { return cell_size_; }   // 0 on an axis the items are flat on
  float buildPad() const { return build_pad_; }
  size_t cellCount() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::span<const uint32_t> cellOffsets() const { return offsets_; }
  std::span<const uint32_t> cellItems() const { return refs_; }
  std::span<const uint32_t> cell(int x, int y, int z) const;
  // The cell holding coordinate v on axis a (clamped into the grid).
  int cellCoordinate(float v, int a) const;
  size_t itemCount() const { return boxes_.size(); }
  size_t skippedCount() const { return skipped_; }
  bool hasTriangles() const { return !triangles_.empty(); }
  std::span<const Aabb> itemBoxes() const { return boxes_; }
  std::span<const Triangle3> triangles() const { return triangles_; }

 private:
  static Expected<UniformGrid> make(std::vector<Aabb> boxes, std::vector<Triangle3> triangles,
                                    const UniformGridOptions& options);
  size_t cellIndex(int x, int y, int z) const {
    return size_t(x) + size_t(dims_.x) * (size_t(y) + size_t(dims_.y) * size_t(z));
  }

  template <typename Visit>
  void walk(const detail::PaddedRay& r, float t0, float t1, Visit&& visit) const;

  std::vector<uint32_t> offsets_, refs_;
  std::vector<Aabb> boxes_;
  std::vector<Triangle3> triangles_;
  Aabb bounds_;
  Vec3i dims_{0, 0, 0};
  Vec3f cell_size_{0, 0, 0}, inv_cell_size_{0, 0, 0};
  float build_pad_ = 0, scene_abs_ = 0;
  size_t skipped_ = 0;
};

}  // namespace tessera

// Continuous level of detail from collapse records — seed 002 §19 "Dynamic change in LOD":
// decrease LOD by one collapse = the triangle quantity drops to the record's TQuantity and the
// record's index slots take VKeep; increase = the slots get VThrow back and the quantity grows.
// Both cost O(slots touched), so moving k levels costs O(indices those k collapses touched),
// and the triangles to draw are always the prefix [0, 3·triangleCount()) of indices().
//
// One ClodMesh per instance (it owns its index and position arrays); the CollapseSequence it
// reads is shared and immutable. Chosen by error: the records' errors are a running maximum,
// so "the most collapses whose error ≤ e" is a binary search, and a screen-space error in
// pixels becomes an object-space one through the distance and the projection.
#pragma once

#include <cstddef>
#include <memory>
#include <span>

#include "tessera/lod/decimate.h"

namespace tessera {

// The records' errors as measured distances. decimate() records each collapse's quadric error
// (an RMS distance to planes, typically 2–5× below the Hausdorff distance of the level), which
// orders levels but would let a screen-space test pick levels that stray more pixels than
// asked. This measures the Hausdorff distance between `input` (the mesh the sequence was made
// from) and the levels at 2, 4, 8, … collapses and the last one (mesh_distance.h at
// relative_spacing 0.01), and sets every record's error to the measure of the first measured
// level at or past it, kept non-decreasing: an upper envelope wherever the distance grows
// with the collapse count. O(log collapses) measures.
Status measureClodErrors(const TriangleMesh& input, CollapseSequence& sequence);

class ClodMesh {
 public:
  explicit ClodMesh(std::shared_ptr<const CollapseSequence> sequence);

  size_t maxCollapses() const { return seq_->records.size(); }
  size_t collapses() const { return collapses_; }
  // Moves to `count` collapses applied (clamped to maxCollapses()).
  void setCollapses(size_t count);

  size_t triangleCount() const;
  size_t vertexCount() const;
  // The current level: indices()[0, 3·triangleCount()) over positions()[0, vertexCount()).
  std::span<const uint32_t> indices() const { return {mesh_.indices.data(), 3 * triangleCount()}; }
  std::span<const Vec3f> positions() const { return {mesh_.positions.data(), vertexCount()}; }
  // The arrays whole, for a renderer: draw the first triangleCount() triangles. Normals are
  // the full-detail vertex normals (a kept vertex keeps its own).
  const TriangleMesh& mesh() const { return mesh_; }
  // The object-space error of the current level (0 at full detail).
  double error() const;

  // The most collapses whose error is ≤ max_error (object units).
  size_t collapsesForError(double max_error) const;
  // The most collapses whose error, seen at `distance` from the eye with a perspective of
  // vertical field of view fovy_radians on an image image_height pixels tall, covers at most
  // `pixels` pixels.
  size_t collapsesForScreenError(double pixels, double distance, double fovy_radians,
                                 int image_height) const;

  // The current level as a compact mesh (unreferenced vertices dropped).
  TriangleMesh toMesh() const;

 private:
  std::shared_ptr<const CollapseSequence> seq_;
  TriangleMesh mesh_;
  size_t collapses_ = 0;
};

}  // namespace tessera

// Continuous LOD runtime — seed 002 §19 "Dynamic change in LOD" (see clod_mesh.h).
#include "tessera/lod/clod_mesh.h"

#include <algorithm>
#include <cmath>

#include "tessera/lod/mesh_distance.h"

namespace tessera {

ClodMesh::ClodMesh(std::shared_ptr<const CollapseSequence> sequence) : seq_(std::move(sequence)) {
  mesh_.positions = seq_->positions;
  mesh_.normals = seq_->normals;
  mesh_.indices = seq_->indices;
}

void ClodMesh::setCollapses(size_t count) {
  count = std::min(count, maxCollapses());
  const auto& records = seq_->records;
  const auto& slots = seq_->index_slots;
  while (collapses_ < count) {  // decrease LOD: VThrow → VKeep in the record's slots
    const CollapseRecord& r = records[collapses_++];
    for (uint32_t i = 0; i < r.slot_count; ++i) mesh_.indices[slots[r.slot_begin + i]] = r.keep;
    mesh_.positions[r.keep] = r.keep_after;
  }
  while (collapses_ > count) {  // increase LOD: the slots get VThrow back
    const CollapseRecord& r = records[--collapses_];
    for (uint32_t i = 0; i < r.slot_count; ++i) mesh_.indices[slots[r.slot_begin + i]] = r.thrown;
    mesh_.positions[r.keep] = r.keep_before;
  }
}

size_t ClodMesh::triangleCount() const {
  return collapses_ == 0 ? seq_->indices.size() / 3 : seq_->records[collapses_ - 1].triangle_count;
}

size_t ClodMesh::vertexCount() const {
  return collapses_ == 0 ? seq_->positions.size() : seq_->records[collapses_ - 1].vertex_count;
}

double ClodMesh::error() const {
  return collapses_ == 0 ? 0.0 : double(seq_->records[collapses_ - 1].error);
}

size_t ClodMesh::collapsesForError(double max_error) const {
  const auto& records = seq_->records;
  // records[i].error is non-decreasing: the first record above max_error ends the run.
  auto it = std::upper_bound(records.begin(), records.end(), max_error,
                             [](double e, const CollapseRecord& r) { return e < double(r.error); });
  return size_t(it - records.begin());
}

// A length L at distance d spans L / (2 d tan(fovy / 2)) of the image height.
size_t ClodMesh::collapsesForScreenError(double pixels, double distance, double fovy_radians,
                                         int image_height) const {
  if (!(distance > 0) || !(image_height > 0)) return 0;
  double world_per_pixel = 2.0 * distance * std::tan(0.5 * fovy_radians) / image_height;
  return collapsesForError(pixels * world_per_pixel);
}

Status measureClodErrors(const TriangleMesh& input, CollapseSequence& sequence) {
  const size_t n = sequence.records.size();
  if (n == 0) return Status::ok();
  // The levels read the caller's sequence through a non-owning handle (the aliasing
  // constructor; no copy); its errors are written only after the last measure.
  ClodMesh lod(std::shared_ptr<const CollapseSequence>(std::shared_ptr<void>(), &sequence));
  MeshDistanceOptions how;
  how.relative_spacing = 0.01;
  // Levels whose triangle counts fall by 0.7 each step from full detail to the last level.
  std::vector<size_t> levels;
  const double full = double(sequence.indices.size() / 3);
  for (double want = 0.7 * full;; want *= 0.7) {
    // The first collapse count whose level has at most `want` triangles.
    auto it = std::partition_point(
        sequence.records.begin(), sequence.records.end(),
        [want](const CollapseRecord& r) { return double(r.triangle_count) > want; });
    size_t k = size_t(it - sequence.records.begin()) + 1;
    if (k >= n) break;
    if (levels.empty() || k > levels.back()) levels.push_back(k);
  }
  levels.push_back(n);
  std::vector<float> measured(levels.size());
  for (size_t i = 0; i < levels.size(); ++i) {
    lod.setCollapses(levels[i]);
    auto d = meshDistance(input, lod.toMesh(), how);
    if (!d) return d.status().withContext("measuring the continuous-LOD levels");
    measured[i] = float(d->hausdorff);
  }
  // Non-decreasing from the finest level on; record c − 1 (level c) takes the first measured
  // level ≥ c.
  for (size_t i = 1; i < measured.size(); ++i) measured[i] = std::max(measured[i], measured[i - 1]);
  size_t at = 0;
  for (size_t c = 1; c <= n; ++c) {
    while (levels[at] < c) ++at;
    sequence.records[c - 1].error = std::max(sequence.records[c - 1].error, measured[at]);
  }
  for (size_t c = 1; c < n; ++c)
    sequence.records[c].error = std::max(sequence.records[c].error, sequence.records[c - 1].error);
  return Status::ok();
}

TriangleMesh ClodMesh::toMesh() const {
  TriangleMesh out;
  std::vector<uint32_t> remap(vertexCount(), ~0u);
  for (uint32_t v : indices()) {
    if (remap[v] == ~0u) {
      remap[v] = uint32_t(out.positions.size());
      out.positions.push_back(mesh_.positions[v]);
    }
    out.indices.push_back(remap[v]);
  }
  return out;
}

}  // namespace tessera

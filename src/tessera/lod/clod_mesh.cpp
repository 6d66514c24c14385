// Continuous LOD runtime — seed 002 §19 "Dynamic change in LOD" (see clod_mesh.h).
#include "tessera/lod/clod_mesh.h"

#include <algorithm>
#include <cmath>

namespace tessera {

ClodMesh::ClodMesh(std::shared_ptr<const CollapseSequence> sequence)
    : seq_(std::move(sequence)), indices_(seq_->indices), positions_(seq_->positions) {}

void ClodMesh::setCollapses(size_t count) {
  count = std::min(count, maxCollapses());
  const auto& records = seq_->records;
  const auto& slots = seq_->index_slots;
  while (collapses_ < count) {  // decrease LOD: VThrow → VKeep in the record's slots
    const CollapseRecord& r = records[collapses_++];
    for (uint32_t i = 0; i < r.slot_count; ++i) indices_[slots[r.slot_begin + i]] = r.keep;
    positions_[r.keep] = r.keep_after;
  }
  while (collapses_ > count) {  // increase LOD: the slots get VThrow back
    const CollapseRecord& r = records[--collapses_];
    for (uint32_t i = 0; i < r.slot_count; ++i) indices_[slots[r.slot_begin + i]] = r.thrown;
    positions_[r.keep] = r.keep_before;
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

TriangleMesh ClodMesh::toMesh() const {
  TriangleMesh out;
  std::vector<uint32_t> remap(vertexCount(), ~0u);
  for (uint32_t v : indices()) {
    if (remap[v] == ~0u) {
      remap[v] = uint32_t(out.positions.size());
      out.positions.push_back(positions_[v]);
    }
    out.indices.push_back(remap[v]);
  }
  return out;
}

}  // namespace tessera

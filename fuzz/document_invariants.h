// Structural invariants every MeshDocument a reader returns must satisfy; the fuzz harnesses
// trap when one breaks, so a reader that returns a malformed mesh is a finding like a crash.
#pragma once

#include <cstdlib>

#include "tessera/mesh/io/mesh_io.h"

namespace tessera::fuzz {

inline void require(bool ok) {
  if (!ok) __builtin_trap();
}

inline void checkDocument(const io::MeshDocument& doc) {
  const PolygonMesh& m = doc.mesh;
  const size_t v = m.positions.size(), f = m.faceCount(), k = m.indices.size();
  require(!m.offsets.empty() && m.offsets[0] == 0 && m.offsets.back() == k);
  for (size_t i = 0; i < f; ++i) require(m.offsets[i + 1] >= m.offsets[i] + 3);
  for (uint32_t i : m.indices) require(i < v);
  require(m.normals.empty() || m.normals.size() == v);
  require(m.uvs.empty() || m.uvs.size() == v);
  require(m.colors.empty() || m.colors.size() == v);
  require(m.face_colors.empty() || m.face_colors.size() == f);
  require(m.corner_normals.empty() || m.corner_normals.size() == k);
  require(m.corner_uvs.empty() || m.corner_uvs.size() == k);
  for (const auto& p : doc.parts) {
    require(uint64_t(p.first_face) + p.face_count <= f);
    require(p.material >= -1 && p.material < int32_t(doc.materials.size()));
  }
  for (size_t i = 0; i < doc.nodes.size(); ++i) {
    const auto& n = doc.nodes[i];
    require(n.parent >= -1 && n.parent < int32_t(i));  // pre-order: parents first
    for (int32_t p : n.parts) require(p >= 0 && size_t(p) < doc.parts.size());
  }
}

}  // namespace tessera::fuzz

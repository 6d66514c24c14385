// Welding duplicate positions with a hash grid — seed 000 "File formats" (face set → shared
// vertex). See weld.h.
#include "tessera/mesh/weld.h"

#include <bit>
#include <cmath>
#include <vector>

#include "tessera/core/assert.h"
#include "tessera/mesh/detail/corner_edges.h"
#include "tessera/mesh/detail/union_find.h"

namespace tessera {
namespace {

struct Cell {
  int64_t x, y, z;
  bool operator==(const Cell&) const = default;
};

uint64_t hashCell(const Cell& c) {
  uint64_t h = uint64_t(c.x) * 0x9E3779B97F4A7C15ull;
  h ^= uint64_t(c.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= uint64_t(c.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  return h ^ (h >> 31);
}

// Exact mode: the cell is the position's bit pattern (with −0 folded onto +0).
int64_t bits(float p) {
  if (p == 0.0f) p = 0.0f;
  return int64_t(std::bit_cast<uint32_t>(p));
}

// Open-addressing map from cell to the head of a linked list of its points. A slot holds the
// head point and 32 bits of the cell's hash; a match is confirmed with the head's own cell, so
// the table costs 8 bytes a slot, not a copy of every cell.
template <typename CellOfPoint>
class CellTable {
 public:
  CellTable(size_t points, CellOfPoint cellOf) : cell_of_(cellOf) {
    size_t cap = 16;
    while (cap < points + points / 2) cap *= 2;
    slots_.assign(cap, {kNone, 0});
    mask_ = cap - 1;
  }
  static constexpr uint32_t kNone = ~0u;
  // The head of c's list, or kNone.
  uint32_t head(const Cell& c, uint64_t h) const {
    for (size_t s = h & mask_;; s = (s + 1) & mask_) {
      const Slot& slot = slots_[s];
      if (slot.head == kNone) return kNone;
      if (slot.tag == uint32_t(h >> 32) && cell_of_(slot.head) == c) return slot.head;
    }
  }
  // Makes point i the head of c's list; returns the previous head (or kNone).
  uint32_t push(const Cell& c, uint64_t h, uint32_t i) {
    for (size_t s = h & mask_;; s = (s + 1) & mask_) {
      Slot& slot = slots_[s];
      if (slot.head == kNone) {
        slot = {i, uint32_t(h >> 32)};
        return kNone;
      }
      if (slot.tag == uint32_t(h >> 32) && cell_of_(slot.head) == c) {
        uint32_t old = slot.head;
        slot.head = i;
        return old;
      }
    }
  }

 private:
  struct Slot {
    uint32_t head, tag;
  };
  CellOfPoint cell_of_;
  std::vector<Slot> slots_;
  size_t mask_ = 0;
};

}  // namespace

// Cells are 4·eps wide. A point within eps of p lies in a cell that p's eps-ball touches: p's
// own cell, and per axis the neighbour on the side p is within eps of (at most one side, since
// the cell is wider than 2·eps). For a uniformly placed p that side exists with probability
// ½ per axis, so a point probes (3/2)³ ≈ 3.4 cells on average instead of the 27 of eps-wide
// cells. Near-side tests keep a margin and give up on it (probe both sides) where the cell
// coordinate is too large for its fraction to be trusted; probing more is always safe, the
// distance test decides.
size_t weldRemap(std::span<const Vec3f> positions, float eps, std::span<uint32_t> remap) {
  TESSERA_ASSERT(remap.size() == positions.size(), "one remap entry per position");
  const size_t n = positions.size();
  const bool exact = !(eps > 0.0f) || !std::isfinite(eps);
  const double inv = exact ? 0.0 : 1.0 / (4.0 * double(eps));
  const double eps2 = exact ? 0.0 : double(eps) * double(eps);
  constexpr double kLimit = 4.0e18;  // clamp far cells; distances are still tested exactly
  auto coordinate = [&](float p) {
    double c = std::floor(double(p) * inv);
    return int64_t(c < -kLimit ? -kLimit : (c > kLimit ? kLimit : c));
  };
  auto cellOfPosition = [&](const Vec3f& p) -> Cell {
    if (exact) return {bits(p.x), bits(p.y), bits(p.z)};
    return {coordinate(p.x), coordinate(p.y), coordinate(p.z)};
  };

  auto cellOfPoint = [&](uint32_t i) { return cellOfPosition(positions[i]); };
  CellTable<decltype(cellOfPoint)> table(n, cellOfPoint);
  constexpr uint32_t kNone = decltype(table)::kNone;
  std::vector<uint32_t> next(n, kNone);
  detail::UnionFind sets(n);
  auto close = [&](const Vec3f& a, const Vec3f& b) {
    if (exact) return a == b;
    Vec3d d = vecCast<double>(a) - vecCast<double>(b);
    return dot(d, d) <= eps2;
  };
  // One pass: compare point i with the points before it in the cells it touches, then add it to
  // its own cell. Input that is coherent in space (a face set in face order) keeps hitting the
  // same few cells, so the table stays in cache.
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3f& p = positions[i];
    if (!isFinite(p)) continue;
    const Cell c = cellOfPosition(p);
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    if (!exact)
      for (int a = 0; a < 3; ++a) {
        double t = double(p[a]) * inv;
        if (!(std::fabs(t) < 1e12)) {
          lo[a] = -1, hi[a] = 1;
          continue;
        }
        double f = t - std::floor(t);  // position inside the cell, in [0, 1)
        if (f <= 0.25 + 1e-6) lo[a] = -1;
        if (f >= 0.75 - 1e-6) hi[a] = 1;
      }
    for (int dx = lo[0]; dx <= hi[0]; ++dx)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dz = lo[2]; dz <= hi[2]; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          Cell q{c.x + dx, c.y + dy, c.z + dz};
          for (uint32_t j = table.head(q, hashCell(q)); j != kNone; j = next[j])
            if (close(p, positions[j])) sets.unite(i, j);
        }
    next[i] = table.push(c, hashCell(c), i);
    for (uint32_t j = next[i]; j != kNone; j = next[j])
      if (close(p, positions[j])) sets.unite(i, j);
  }

  uint32_t kept = 0;
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t r = sets.find(i);
    remap[i] = r == i ? kept++ : remap[r];  // r ≤ i: already numbered
  }
  return kept;
}

PolygonMesh weld(const PolygonMesh& mesh, float eps, WeldStats* stats) {
  const size_t n = mesh.vertexCount();
  std::vector<uint32_t> remap(n);
  const size_t kept = weldRemap(mesh.positions, eps, remap);

  PolygonMesh out;
  const bool normals = mesh.normals.size() == n, uvs = mesh.uvs.size() == n;
  const bool colors = mesh.colors.size() == n;
  out.positions.resize(kept);
  if (normals) out.normals.resize(kept);
  if (uvs) out.uvs.resize(kept);
  if (colors) out.colors.resize(kept);
  std::vector<uint8_t> written(kept, 0);
  for (size_t i = 0; i < n; ++i) {
    uint32_t k = remap[i];
    if (written[k]) continue;  // the first (lowest) member of a class is the survivor
    written[k] = 1;
    out.positions[k] = mesh.positions[i];
    if (normals) out.normals[k] = mesh.normals[i];
    if (uvs) out.uvs[k] = mesh.uvs[i];
    if (colors) out.colors[k] = mesh.colors[i];
  }

  WeldStats s;
  s.vertices_before = n;
  s.vertices_after = kept;
  const bool face_colors = mesh.face_colors.size() == mesh.faceCount();
  const bool corner_normals = mesh.corner_normals.size() == mesh.indices.size();
  const bool corner_uvs = mesh.corner_uvs.size() == mesh.indices.size();
  out.indices.reserve(mesh.indices.size());
  out.offsets.reserve(mesh.offsets.size());
  std::vector<uint32_t> corners;  // kept corners of the current face, as input corner offsets
  std::vector<uint32_t> mapped;   // and their new vertex indices
  for (size_t f = 0; f < mesh.faceCount(); ++f) {
    const uint32_t begin = mesh.offsets[f], size = mesh.faceSize(f);
    corners.clear();
    bool invalid = false;
    for (uint32_t i = 0; i < size; ++i) invalid |= mesh.indices[begin + i] >= n;
    for (uint32_t i = 0; i < size && !invalid; ++i) {
      // Drop a corner equal to its predecessor (cyclically).
      uint32_t v = remap[mesh.indices[begin + i]];
      uint32_t prev = remap[mesh.indices[begin + (i + size - 1) % size]];
      if (size == 1 || v != prev) corners.push_back(begin + i);
    }
    mapped.clear();
    for (uint32_t c : corners) mapped.push_back(remap[mesh.indices[c]]);
    if (invalid || detail::checkFace(mapped, kept) != detail::FaceCheck::kValid) {
      ++s.faces_removed;
      continue;
    }
    s.corners_removed += size - corners.size();
    out.indices.insert(out.indices.end(), mapped.begin(), mapped.end());
    for (uint32_t c : corners) {
      if (corner_normals) out.corner_normals.push_back(mesh.corner_normals[c]);
      if (corner_uvs) out.corner_uvs.push_back(mesh.corner_uvs[c]);
    }
    out.offsets.push_back(uint32_t(out.indices.size()));
    if (face_colors) out.face_colors.push_back(mesh.face_colors[f]);
  }
  if (stats) *stats = s;
  return out;
}

}  // namespace tessera

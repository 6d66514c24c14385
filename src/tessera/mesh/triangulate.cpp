// Triangulating polygon faces: fans for convex faces, ear clipping in the plane of the Newell
// normal for the rest — seed 000 "Polygonal Meshes". See triangulate.h.
#include "tessera/mesh/triangulate.h"

#include <algorithm>
#include <cmath>

#include "tessera/core/assert.h"
#include "tessera/mesh/normals.h"

namespace tessera {
namespace {

struct P2 {
  double x, y;
  bool operator==(const P2&) const = default;
};

// Twice the signed area of (a, b, c): > 0 when c lies left of a → b.
double orient(const P2& a, const P2& b, const P2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Inside or on the boundary of the counter-clockwise triangle (a, b, c).
bool insideOrOn(const P2& p, const P2& a, const P2& b, const P2& c) {
  return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

size_t fan(size_t n, std::span<uint32_t> out) {
  for (size_t i = 1; i + 1 < n; ++i) {
    out[3 * (i - 1)] = 0;
    out[3 * (i - 1) + 1] = uint32_t(i);
    out[3 * (i - 1) + 2] = uint32_t(i + 1);
  }
  return n - 2;
}

}  // namespace

size_t triangulatePolygon(std::span<const Vec3f> positions, std::span<const uint32_t> face,
                          std::span<uint32_t> out, TriangulateStats* stats) {
  const size_t n = face.size();
  TESSERA_ASSERT(n >= 3, "a polygon has at least 3 corners");
  TESSERA_ASSERT(out.size() >= 3 * (n - 2), "room for n - 2 triangles");
  if (n == 3) return fan(n, out);
  Vec3d normal = newellVector(positions, face);
  if (normal == Vec3d{}) return fan(n, out);

  // Drop the normal's largest axis; order the other two so the polygon stays counter-clockwise:
  // (x, y) for +z, (y, z) for +x, (z, x) for +y, swapped for a negative component.
  int axis = 2;
  if (std::fabs(normal.x) >= std::fabs(normal.y) && std::fabs(normal.x) >= std::fabs(normal.z))
    axis = 0;
  else if (std::fabs(normal.y) >= std::fabs(normal.z))
    axis = 1;
  int u = (axis + 1) % 3, v = (axis + 2) % 3;
  if (normal[axis] < 0) std::swap(u, v);
  std::vector<P2> p(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3f& q = positions[face[i]];
    p[i] = {double(q[u]), double(q[v])};
  }

  // Strictly convex: every corner turns left and the turns add up to one turn (not a star).
  bool convex = true;
  double turning = 0;
  for (size_t i = 0; i < n && convex; ++i) {
    const P2& a = p[(i + n - 1) % n];
    const P2& b = p[i];
    const P2& c = p[(i + 1) % n];
    double o = orient(a, b, c);
    convex = o > 0;
    turning += std::atan2(o, (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y));
  }
  if (convex && turning < 3 * 3.14159265358979323846) return fan(n, out);

  if (stats) ++stats->ear_clipped;
  std::vector<uint32_t> prev(n), next(n);
  for (size_t i = 0; i < n; ++i) {
    prev[i] = uint32_t((i + n - 1) % n);
    next[i] = uint32_t((i + 1) % n);
  }
  // Only corners that do not turn strictly left can lie inside an ear (if any corner does, one
  // of those does), and clipping only makes corners more convex, so those corners are bucketed
  // once in a uniform grid of about n cells over the polygon's box; an ear test looks at the
  // cells under the ear's box only. Clipped corners are skipped.
  double x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
  for (const P2& q : p) {
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  // About n cells, shaped like the box (a long thin polygon gets a long thin grid).
  const double w = x1 - x0, h = y1 - y0;
  int gx = 1, gy = 1;
  if (w > 0 && h > 0) {
    gx = std::clamp(int(std::sqrt(double(n) * w / h)), 1, int(n));
    gy = std::clamp(int(double(n) / gx), 1, int(n));
  } else if (w > 0) {
    gx = int(n);
  } else if (h > 0) {
    gy = int(n);
  }
  const double sx = w > 0 ? gx / w : 0.0, sy = h > 0 ? gy / h : 0.0;
  auto cellX = [&](double x) { return std::clamp(int((x - x0) * sx), 0, gx - 1); };
  auto cellY = [&](double y) { return std::clamp(int((y - y0) * sy), 0, gy - 1); };
  auto cellOf = [&](const P2& q) { return size_t(cellY(q.y)) * gx + cellX(q.x); };
  std::vector<uint32_t> cell_begin(size_t(gx) * gy + 1, 0), cell_items;
  {
    std::vector<uint32_t> candidates;
    for (uint32_t i = 0; i < n; ++i)
      if (orient(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) <= 0) candidates.push_back(i);
    for (uint32_t i : candidates) ++cell_begin[cellOf(p[i]) + 1];
    for (size_t k = 1; k < cell_begin.size(); ++k) cell_begin[k] += cell_begin[k - 1];
    cell_items.resize(candidates.size());
    std::vector<uint32_t> cursor(cell_begin.begin(), cell_begin.end() - 1);
    for (uint32_t i : candidates) cell_items[cursor[cellOf(p[i])]++] = i;
  }
  std::vector<uint8_t> alive(n, 1);
  auto isEar = [&](uint32_t i) {
    const uint32_t a = prev[i], c = next[i];
    if (orient(p[a], p[i], p[c]) <= 0) return false;
    const int cx0 = cellX(std::min({p[a].x, p[i].x, p[c].x}));
    const int cx1 = cellX(std::max({p[a].x, p[i].x, p[c].x}));
    const int cy0 = cellY(std::min({p[a].y, p[i].y, p[c].y}));
    const int cy1 = cellY(std::max({p[a].y, p[i].y, p[c].y}));
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) {
        size_t cell = size_t(cy) * gx + cx;
        for (uint32_t k = cell_begin[cell]; k < cell_begin[cell + 1]; ++k) {
          uint32_t j = cell_items[k];
          if (!alive[j] || j == a || j == i || j == c) continue;
          const P2& q = p[j];
          if (q == p[a] || q == p[i] || q == p[c]) continue;  // touching corner, not inside
          if (insideOrOn(q, p[a], p[i], p[c])) return false;
        }
      }
    return true;
  };
  size_t written = 0;
  auto clip = [&](uint32_t i) {
    out[3 * written] = prev[i];
    out[3 * written + 1] = i;
    out[3 * written + 2] = next[i];
    ++written;
    next[prev[i]] = next[i];
    prev[next[i]] = prev[i];
    alive[i] = 0;
  };
  // After this many corners clipped without being ears the input is certainly not simple.
  constexpr size_t kMaxForcedEars = 8;
  size_t remaining = n, misses = 0, forced = 0;
  uint32_t i = 0;
  while (remaining > 3) {
    if (isEar(i)) {
      uint32_t back = prev[i];
      clip(i);
      --remaining;
      misses = 0;
      i = back;  // its ear status just changed
      continue;
    }
    i = next[i];
    if (++misses < remaining) continue;
    if (forced >= kMaxForcedEars) {
      // Clearly not a simple polygon: fan the rest, which bounds the time on such input.
      for (uint32_t j = next[i]; next[j] != i; j = next[j]) {
        out[3 * written] = i;
        out[3 * written + 1] = j;
        out[3 * written + 2] = next[j];
        ++written;
      }
      return written;
    }
    ++forced;
    // A full round without an ear: clip the most convex corner so the face still finishes.
    uint32_t best = i;
    double best_o = -INFINITY;
    uint32_t j = i;
    do {
      double o = orient(p[prev[j]], p[j], p[next[j]]);
      if (o > best_o) best_o = o, best = j;
      j = next[j];
    } while (j != i);
    uint32_t back = prev[best];
    clip(best);
    --remaining;
    misses = 0;
    i = back;
    if (stats) ++stats->forced_ears;
  }
  clip(i);
  return written;
}

TriangleMesh triangulate(const PolygonMesh& mesh, TriangulateStats* stats,
                         std::vector<uint32_t>* triangle_face) {
  TriangleMesh out;
  static_cast<VertexAttributes&>(out) = static_cast<const VertexAttributes&>(mesh);
  const size_t V = mesh.vertexCount();
  const bool face_colors = mesh.face_colors.size() == mesh.faceCount();
  const bool corner_normals = mesh.corner_normals.size() == mesh.indices.size();
  const bool corner_uvs = mesh.corner_uvs.size() == mesh.indices.size();
  TriangulateStats local;
  TriangulateStats& s = stats ? *stats : local;
  s = {};
  if (triangle_face) triangle_face->clear();

  std::vector<uint32_t> corners;
  out.indices.reserve(3 * mesh.triangleCount());
  for (size_t f = 0; f < mesh.faceCount(); ++f) {
    auto face = mesh.face(f);
    bool valid = face.size() >= 3;
    for (uint32_t v : face) valid &= v < V;
    if (!valid) {
      ++s.faces_dropped;
      continue;
    }
    corners.resize(3 * (face.size() - 2));
    size_t t = triangulatePolygon(mesh.positions, face, corners, &s);
    for (size_t k = 0; k < 3 * t; ++k) {
      uint32_t c = mesh.offsets[f] + corners[k];
      out.indices.push_back(mesh.indices[c]);
      if (corner_normals) out.corner_normals.push_back(mesh.corner_normals[c]);
      if (corner_uvs) out.corner_uvs.push_back(mesh.corner_uvs[c]);
    }
    for (size_t k = 0; k < t; ++k) {
      if (face_colors) out.face_colors.push_back(mesh.face_colors[f]);
      if (triangle_face) triangle_face->push_back(uint32_t(f));
    }
  }
  return out;
}

}  // namespace tessera

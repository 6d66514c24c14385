// Triangulating polygon faces — seed 000 "Polygonal Meshes" (faces of any valence) and
// "File formats" (triangle-only formats and pipelines); `tessera convert --triangulate`.
//
// Per face of n corners:
//   - a triangle is kept as it is;
//   - a strictly convex polygon (every corner turns left in the plane of its Newell normal and
//     the turns add up to one full turn) is fanned from its first corner;
//   - anything else (non-convex, or with collinear corners, where a fan could make zero-area
//     or overlapping triangles) is ear-clipped in the plane of its Newell normal: projected by
//     dropping the normal's largest axis (orientation kept), a corner is clipped when it turns
//     strictly left and no other remaining corner that does not turn strictly left lies inside
//     or on its triangle (corners at the same position as one of the triangle's are allowed:
//     touching polygons). A simple polygon always has such an ear while it has area left, so
//     its triangles lie inside it, none has zero area, and collinear corners are handled.
//     If no ear exists (self-intersecting or numerically degenerate input), the most convex
//     corner is clipped anyway (counted in stats); after 8 such corners the input is certainly
//     not simple and the rest is fanned instead of searched. The face always gives n − 2
//     triangles.
//   - a polygon with a zero Newell normal (all corners collinear, or no area) is fanned.
// Every face of n ≥ 3 corners gives exactly n − 2 triangles, so `tessera info`'s triangle
// count is kept. Faces with fewer than 3 corners or an index out of range are dropped (counted).
// Orientation tests are in double on the float input. Cost: O(n) for triangles and convex
// faces; ear clipping tests only the corners that do not turn left, found through a uniform
// grid over the polygon, so it is near O(n) for ordinary polygons, and O(n²) when many ears
// span much of the polygon (a 100 000-corner comb takes seconds; mesh faces are far smaller).
//
// Attributes: vertex attributes are copied; a triangle takes its face's colour; corner normals
// and uvs follow their corners.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

struct TriangulateStats {
  uint64_t faces_dropped = 0;  // fewer than 3 corners or an index out of range
  uint64_t ear_clipped = 0;    // faces that needed ear clipping
  uint64_t forced_ears = 0;    // corners clipped without being an ear (non-simple input)
};

// Triangulates one polygon given by `face` (indices into positions, all valid, n ≥ 3). Writes
// 3·(n − 2) corner numbers in [0, n) to out (out.size() ≥ 3·(n − 2)) and returns the number of
// triangles. Allocates scratch only for ear clipping.
size_t triangulatePolygon(std::span<const Vec3f> positions, std::span<const uint32_t> face,
                          std::span<uint32_t> out, TriangulateStats* stats = nullptr);

// If triangle_face is given it receives the input face of every triangle.
TriangleMesh triangulate(const PolygonMesh& mesh, TriangulateStats* stats = nullptr,
                         std::vector<uint32_t>* triangle_face = nullptr);

}  // namespace tessera

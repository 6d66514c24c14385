// Dual mesh — seed 000 "Polygonal Meshes" → "Dual Meshes" (the dual connects the centres of the
// faces of the input) and "Platonic Solids" → duality (cube {4,3} ↔ octahedron {3,4}).
//
// One dual vertex per face of the halfedge structure, at the face's vertex centroid; one dual
// face per interior vertex: a vertex that is not on the boundary and whose input vertex was not
// split as non-manifold (a vertex of a non-manifold input has no single disk to dualise). The
// dual face lists the faces around the vertex in the one-ring's counter-clockwise order, so
// when the input is consistently oriented the dual is too, with normals on the same side.
// Boundary and non-manifold vertices, and interior vertices with fewer than 3 faces, get no
// dual face. On a closed manifold the dual of the dual has the input's combinatorics: its
// vertices are the input's vertices and its faces the input's faces. O(V + F).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/mesh/halfedge.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

// Dual vertex f stands for structure face f (input face mesh.inputFace(f)). `positions` are the
// input positions. If face_vertex is given it receives, per dual face, the structure vertex
// it stands for.
PolygonMesh dualMesh(const HalfedgeMesh& mesh, std::span<const Vec3f> positions,
                     std::vector<uint32_t>* face_vertex = nullptr);
// Builds the halfedge structure first. With no degenerate or invalid faces, dual vertex f is
// input face f and face_vertex names input vertices.
PolygonMesh dualMesh(const PolygonMesh& mesh, std::vector<uint32_t>* face_vertex = nullptr);

}  // namespace tessera

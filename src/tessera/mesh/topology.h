// Topology analysis of a polygon mesh — seed 000 "Polygonal Meshes": mesh consistency
// (2-manifold: edge ordering → local disks; closed: no boundary edges; orientability — "a Möbius
// strip fulfils 1 & 2 but is not orientable") and Euler's formula V − E + F + H = 2(1 − g).
//
// What each count means (the keys of `tessera info --json`):
//   vertices               all positions, referenced or not
//   unreferenced_vertices  positions no valid face uses
//   edges                  unique undirected edges of the valid faces
//   faces                  all input faces;  triangles: Σ (size − 2) over all input faces
//   boundary_edges         edges with exactly one face
//   boundary_loops         holes: closed chains of boundary edges (see "non-manifold" below)
//   components             connected components, faces connected through shared vertices
//   nonmanifold_edges      edges with more than two faces
//   nonmanifold_vertices   vertices whose faces do not form a single disk or half-disk: they
//                          form several fans (connected through edges with two faces), or the
//                          vertex lies on a non-manifold edge
//   manifold               no non-manifold edge and no non-manifold vertex
//   closed                 manifold and no boundary edge
//   orientable             every component can be oriented consistently: flipping faces so
//                          that each edge with two faces is run once each way succeeds (checked
//                          by propagating orientation across those edges, a parity union-find)
//   euler                  χ = V_referenced − E + F_valid
//   genus                  Σ over components c of (2 − χ_c − b_c) / 2 for a manifold, orientable
//                          mesh (b_c = boundary loops of c); −1 when it is not defined: the mesh
//                          is non-manifold or a component is non-orientable. (A pipeline check
//                          "genus == 0" must not pass a bowtie or a Möbius strip by accident;
//                          `tessera info` prints null / "not defined".)
// Extra fields not in the JSON: degenerate_faces and invalid_faces (skipped, see below),
// inconsistent_edges (two faces run the edge the same way: orientable, but not oriented as
// given) and oriented (orientable and no inconsistent edge).
//
// Degenerate faces (a repeated vertex index, e.g. 0 0 1) and invalid faces (< 3 vertices, index
// out of range) are counted and left out of every other count except faces and triangles.
//
// Non-manifold input: boundary loops are counted on the surface cut apart at every non-manifold
// edge (each of its k faces keeps its own copy) and at every non-manifold vertex (one copy per
// fan); that surface is a 2-manifold with boundary, so its loops are well defined. For a
// manifold mesh it is the mesh itself and the loops are its holes.
//
// Cost: O(V + C) for C face corners: corners are grouped by edge with counting sorts, then a few
// union-find passes (fans, boundary loops, components, orientation). No maps.
#pragma once

#include <cstdint>

#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

struct TopologyReport {
  uint64_t vertices = 0;
  uint64_t unreferenced_vertices = 0;
  uint64_t edges = 0;
  uint64_t faces = 0;
  uint64_t triangles = 0;
  uint64_t boundary_edges = 0;
  uint64_t boundary_loops = 0;
  uint64_t components = 0;
  uint64_t nonmanifold_edges = 0;
  uint64_t nonmanifold_vertices = 0;
  bool manifold = true;
  bool closed = true;
  bool orientable = true;
  int64_t euler = 0;
  int64_t genus = 0;  // −1: not defined (non-manifold or non-orientable)

  uint64_t degenerate_faces = 0;
  uint64_t invalid_faces = 0;
  uint64_t inconsistent_edges = 0;
  bool oriented = true;
};

TopologyReport analyzeTopology(const PolygonMesh& mesh);

}  // namespace tessera

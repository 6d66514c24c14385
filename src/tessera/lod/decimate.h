// Triangle-mesh decimation by edge collapse — seed 002 §19 ("Triangle Mesh Decimation": the edge
// heap, EdgeCollapse(VKeep, VThrow), the fold look-ahead, infinite weights for boundary and
// non-manifold edges, the CollapseRecord) with Garland–Heckbert quadric weights.
//
// Every edge carries a weight from the quadric of its merged endpoints (the squared distances
// to the planes of the original triangles merged into them, area-weighted): Q(p)/√(area) at the
// collapsed position p (see Quadric::weightKey in decimate.cpp for why the square root). The
// edges sit in an indexed min-heap keyed by weight; the minimum is collapsed. The error of a
// collapse, reported and bounded, is √(Q(p)/area): the RMS plane distance, object units.
//
// The seed's rules, all of them:
//  - look-ahead: a collapse that turns any modified triangle by more than max_normal_angle, or
//    makes it degenerate, gets infinite weight until its neighbourhood changes;
//  - boundary edges keep their endpoints' boundary (boundary quadrics pull the collapsed vertex
//    onto the boundary line), or with lock_boundary get infinite weight;
//  - edges shared by three or more triangles, and vertices where the mesh is not a disc or a
//    half-disc, are kept;
//  - topology is preserved: the link condition (the common neighbours of the two endpoints are
//    exactly the opposite vertices of the edge's triangles) keeps genus, manifoldness and
//    boundary loops, and no collapse closes a tetrahedron.
//
// After a collapse the weights around the kept vertex are stale: its quadric grew. They are
// marked, not recomputed; an edge reaching the root stale is recomputed and, if its weight
// grew, pushed down (an O(log n) update) — most weights grow, since merging adds squared
// distances, so this costs far fewer heap updates than recomputing every edge around the
// vertex at once, and the edge collapsed is always one whose weight is current. The edges
// around the neighbours keep their weights, but those the look-ahead refused are offered
// again, since their triangles moved.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

enum class Placement : uint8_t {
  kOptimal,   // the point minimising the merged quadric (the edge's best point if singular)
  kEndpoint,  // the better of the two endpoints: vertices never move (a half-edge collapse)
};

struct DecimateOptions {
  // Stop at this many triangles or fewer (0: no count target) ...
  size_t target_triangles = 0;
  // ... or when the result would be farther than this from the input, in object units;
  // whichever comes first. With hausdorff_bound (the default) this bounds the measured
  // Hausdorff distance between input and output (tessera/lod/mesh_distance.h at its default
  // density); without, it bounds the quadric error of each collapse: the root-mean-square
  // distance from the collapsed vertex to the planes of the original triangles merged into it
  // (faster, but the Hausdorff distance is then typically 2–5× larger).
  double max_error = std::numeric_limits<double>::infinity();
  bool hausdorff_bound = true;
  Placement placement = Placement::kOptimal;
  // The look-ahead: a collapse may turn no triangle's normal by more than this (degrees).
  double max_normal_angle = 75.0;
  // true: boundary edges get infinite weight and boundary vertices never move (the seed's rule);
  // false: boundary quadrics, weighted by boundary_weight, keep the boundary in place.
  bool lock_boundary = false;
  double boundary_weight = 10.0;
  // Keep the link condition (genus, manifoldness, boundary loops). Off, only folds are refused.
  bool preserve_topology = true;
  // Record every collapse for continuous LOD (decimate()'s DecimateResult::records).
  bool record_collapses = false;
};

// One collapse, in the seed's terms: VKeep and VThrow, the vertex and triangle counts left after
// it, and the index slots (into the reordered index array of the LOD mesh) that held VThrow and
// now hold VKeep. The slots are index_slots[slot_begin, slot_begin + slot_count) of the owning
// array (the seed's IQuantity and Index[]). keep_before/keep_after: VKeep's position before and
// after (equal under endpoint placement).
struct CollapseRecord {
  uint32_t keep = 0, thrown = 0;
  uint32_t vertex_count = 0;    // VQuantity
  uint32_t triangle_count = 0;  // TQuantity
  uint32_t slot_begin = 0;
  uint32_t slot_count = 0;  // IQuantity
  Vec3f keep_before{}, keep_after{};
  float error = 0;  // this collapse's error, object units (non-decreasing along the sequence)
};

// A mesh ordered for continuous LOD (seed 002 §19 "Dynamic change in LOD"): the triangles and
// vertices sorted so that the last ones are the first a collapse deletes, so every level of
// detail is a prefix of both arrays. indices/positions hold the full-detail mesh.
struct CollapseSequence {
  std::vector<Vec3f> positions;   // full detail, reordered
  std::vector<Vec3f> normals;     // per vertex, of the full-detail mesh (kept at every level)
  std::vector<uint32_t> indices;  // full detail, reordered, 3 per triangle
  std::vector<CollapseRecord> records;
  std::vector<uint32_t> index_slots;   // Index[] of every record, concatenated
  std::vector<uint32_t> vertex_order;  // vertex_order[new] = input vertex index
};

struct DecimateStats {
  size_t triangles_in = 0, triangles_out = 0;
  size_t vertices_in = 0, vertices_out = 0;
  size_t collapses = 0;
  size_t rejected_fold = 0;      // look-ahead refusals (the edge waits for a change around it)
  size_t rejected_topology = 0;  // link condition, boundary pinches, non-manifold edges
  size_t heap_updates = 0;
  double max_error = 0;  // largest collapse error done, object units
};

struct DecimateResult {
  TriangleMesh mesh;  // positions only, unreferenced vertices dropped
  DecimateStats stats;
  CollapseSequence sequence;  // filled when options.record_collapses
};

// Decimates a triangle mesh. Bad input (NaN or infinite coordinates, out-of-range indices) is an
// error naming the vertex or triangle; degenerate triangles (a repeated index) are dropped.
Expected<DecimateResult> decimate(const TriangleMesh& mesh, const DecimateOptions& options);

}  // namespace tessera

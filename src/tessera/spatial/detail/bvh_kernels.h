// The BVH's traversal kernels (spatial/bvh_kernels.cpp), written once with Highway and compiled
// for every SIMD target with runtime dispatch: a single ray tests the eight child boxes of a
// node in one pass of eight lanes and the four triangles of a leaf block in one of four; a
// packet of 16 rays
// (SIMD over the rays) walks the tree once for all of them. Every lane does exactly the
// arithmetic of the scalar reference (intersectTriangle in bvh.cpp: the same operations in the
// same order, no FMA), and ties are broken by triangle id, so a ray gets the same hit — the
// same t, id and barycentric bits — from every kernel on every target.
#pragma once

#include <cstdint>

#include "tessera/spatial/bvh.h"

namespace tessera::detail {

// A traversal stack entry: a child reference and the distance at which the ray enters it.
struct TraversalEntry {
  int32_t ref;
  float t;
};

// Pushes the children in `mask` (bit k: child k, entry distance t0[k]) far to near, so the
// nearest pops first.
inline void pushNearestLast(const BvhNode& n, unsigned mask, const float t0[kBvhWidth],
                            TraversalEntry* stack, int& sp) {
  TraversalEntry hit[kBvhWidth];
  int count = 0;
  for (; mask; mask &= mask - 1) {
    const int k = __builtin_ctz(mask);
    const TraversalEntry e{n.child[k], t0[k]};
    int j = count++;
    while (j > 0 && hit[j - 1].t < e.t) hit[j] = hit[j - 1], --j;
    hit[j] = e;
  }
  for (int k = 0; k < count; ++k) stack[sp++] = hit[k];
}

struct BvhView {
  const BvhNode* nodes = nullptr;
  const BvhBlock4* blocks = nullptr;
  int32_t root = kEmptyChild;
};

// Closest hit of one ray with t in [t_min, t_max]; `hit` starts empty.
void bvhIntersect1(const BvhView& bvh, const PreparedRay& ray, float t_min, float t_max,
                   RayHit& hit);
// Any hit of one ray with t in [t_min, t_max].
bool bvhOccluded1(const BvhView& bvh, const PreparedRay& ray, float t_min, float t_max);
// Closest hits of a packet (t in [0, ∞)); every ray must share the packet's kx, ky, kz
// (RayPacket16::coherent), else the caller traces them one by one.
void bvhIntersect16(const BvhView& bvh, const RayPacket16& packet, RayHit hits[16]);

// The build's primitives and bins (bvh.cpp), in lanes: x, y, z and a fourth lane (the id in
// BuildPrim::lo's place, unused in the bins).
struct alignas(16) BuildPrim {
  float lo[3];
  uint32_t id;
  float hi[3];
  uint32_t bins;  // binPrims' bin on axis a in byte a (read by the partition)
  float c[4];     // the box centre, (lo + hi) · ½
};
struct alignas(16) BuildBin {
  float lo[4], hi[4], clo[4], chi[4];  // the primitives' box and their centres' box
  uint32_t count;
};

// Resets bins[a · 16 + b] for b < nb and puts each of the n primitives in the bin of its centre
// on each axis a, bin = min(nb − 1, int((c[a] − lo[a]) · scale[a])), recorded in its `bins`.
void binPrims(BuildPrim* prims, uint32_t n, const float lo[4], const float scale[4], int nb,
              BuildBin* bins);

// The SAH sweep of one axis's nb bins: left_area[b] = area of the union of bins 0..b,
// right_area[b] = of bins b..nb−1 (bvh.cpp's area(): 2(xy + yz + zx), 0 when empty).
void sweepBins(const BuildBin* bins, int nb, float* left_area, float* right_area);

// RayPacket16::prepare and setPinhole over the lanes.
void preparePacket16(RayPacket16& packet);
void pinholePacket16(const PinholeRays& camera, const float px[16], const float py[16],
                     RayPacket16& packet);

}  // namespace tessera::detail

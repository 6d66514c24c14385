// The BVH's traversal kernels (spatial/bvh_kernels.cpp), written once with Highway and compiled
// for every SIMD target with runtime dispatch: a single ray tests the four child boxes of a
// node and the four triangles of a leaf block in one pass of four lanes; a packet of 16 rays
// (SIMD over the rays) walks the tree once for all of them. Every lane does exactly the
// arithmetic of the scalar reference (intersectTriangle in bvh.cpp: the same operations in the
// same order, no FMA), and ties are broken by triangle id, so a ray gets the same hit — the
// same t, id and barycentric bits — from every kernel on every target.
#pragma once

#include <cstdint>

#include "tessera/spatial/bvh.h"

namespace tessera::detail {

struct BvhView {
  const BvhNode4* nodes = nullptr;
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

// RayPacket16::prepare and setPinhole over the lanes.
void preparePacket16(RayPacket16& packet);
void pinholePacket16(const PinholeRays& camera, const float px[16], const float py[16],
                     RayPacket16& packet);

}  // namespace tessera::detail
